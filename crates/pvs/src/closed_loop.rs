//! The pilot model flying the flexible aircraft: at every frame of the flight control system
//! (100 Hz), the flight director's demands for the aircraft's own state
//! ([`crate::guidance`]), the displayed errors (display delay), the dual-channel pilot with
//! feed-forward and remnant ([`pilot::PilotStepper`], the same model that is identified) and
//! the sticks it sends to the FCS ([`aircraft::fcs::PilotInput`]).
//!
//! Per axis at frame `k` (attitudes as increments from the trim at the start):
//!
//! ```text
//! r   = r_ref[k] + Δ_c              (reference demand + path correction, rad)
//! e   = r − (θ − θ₀),  ė = ṙ − θ̇     (pitch; roll with φ, φ̇; Euler rates from p, q, r)
//! stick[k] from the pilot's state, then the pilot shown delay(r, e, ė)
//! ```
//!
//! The stick is the pilot's of the frame (set by what was shown before it: the pilot has no
//! direct feed-through), so the loop has the display delay, the pilot's Padé delay and one frame.
//! The throttle follows the reference's schedule as an increment from the trim setting
//! ([`ThrottleMode::Reference`]), is held ([`ThrottleMode::Hold`]), or is left to the
//! autothrottle ([`ThrottleMode::Autothrottle`]).

use crate::guidance::{path_corrections, DemandSchedule, GuidanceGains};
use crate::reference::Reference;
use crate::tunnel::PathDeviation;
use aircraft::dynamics::quaternion;
use aircraft::fcs::{PilotCommands, PilotInput};
use aircraft::runner::Frame;
use aircraft::AircraftError;
use pilot::{Displayed, PilotParams, PilotStepper};
use serde::{Deserialize, Serialize};

/// Who sets the throttle during a pilot-in-the-loop flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrottleMode {
    /// The reference's throttle schedule as an increment from the trim lever:
    /// `lever = lever_trim + T̄_ref(t) − T̄_ref(0)` (a test card's power settings).
    #[default]
    Reference,
    /// The trim lever held.
    Hold,
    /// The FCS's autothrottle holds the trim speed (the FCS file must fit one).
    Autothrottle,
}

/// One frame of a recorded pilot-in-the-loop flight (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FrameRecord {
    /// Time (s).
    pub t_s: f64,
    /// Per axis `[pitch, roll]`: demand increment with the path correction (rad).
    pub demand_rad: [f64; 2],
    /// Path corrections in the demands `[Δθ_c, Δφ_c]` (rad).
    pub correction_rad: [f64; 2],
    /// True errors `e` (rad).
    pub error_rad: [f64; 2],
    /// Displayed (delayed) errors (rad).
    pub displayed_error_rad: [f64; 2],
    /// Sticks after remnant and travel limit.
    pub stick: [f64; 2],
    /// Remnant in the sticks.
    pub remnant: [f64; 2],
    /// Euler angles `φ, θ, ψ` (rad).
    pub euler_rad: [f64; 3],
    /// Position in the reference's frame (NED m).
    pub p_m: [f64; 3],
    /// The reference's position at this time (NED m).
    pub p_ref_m: [f64; 3],
    /// Distance to the reference path (m).
    pub path_deviation_m: f64,
    /// Distance to the same-time reference point (m).
    pub same_time_deviation_m: f64,
    /// Normal load factor at the CG and the pilot station (g), of the last evaluation.
    pub nz: [f64; 2],
    /// The reference's load factor (g).
    pub nz_ref: f64,
    /// True airspeed (m/s).
    pub tas_m_s: f64,
    /// Throttle lever sent (0..1; the trim's when held or under the autothrottle).
    pub throttle_lever: f64,
}

/// Running tracking statistics of a flight.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingStats {
    /// Frames seen.
    pub frames: u64,
    /// Sums of the squared true errors `[pitch, roll]` (rad²).
    pub sum_sq_error: [f64; 2],
    /// Largest absolute true error (rad).
    pub max_abs_error: [f64; 2],
    /// Frames with a stick at its stop `[pitch, roll]`.
    pub saturated: [u64; 2],
    /// Largest absolute stick.
    pub max_abs_stick: [f64; 2],
}

impl TrackingStats {
    /// RMS of the true errors `[pitch, roll]` (deg).
    pub fn rms_error_deg(&self) -> [f64; 2] {
        let n = self.frames.max(1) as f64;
        self.sum_sq_error.map(|s| (s / n).sqrt().to_degrees())
    }
}

/// Where the flight starts: the trim's attitude, position and heading, and the reference's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartState {
    /// Trim bank and pitch attitude (rad).
    pub phi0_rad: f64,
    /// Trim pitch attitude (rad).
    pub theta0_rad: f64,
    /// Trim position (NED m).
    pub p0_m: [f64; 3],
    /// Trim heading (rad).
    pub psi0_rad: f64,
    /// Trim throttle lever (0..1).
    pub lever0: f64,
}

/// The pilot in the loop, as the FCS's pilot input (module docs).
pub struct PilotInLoop<'a> {
    reference: &'a Reference,
    demands: &'a DemandSchedule,
    gains: GuidanceGains,
    throttle: ThrottleMode,
    start: StartState,
    pilot: PilotStepper,
    max_attitude_rad: f64,
    /// Rotation of the aircraft's horizontal frame onto the reference's (rad).
    yaw_offset: (f64, f64),
    /// Deviation from the reference path.
    pub deviation: PathDeviation,
    /// Tracking statistics.
    pub stats: TrackingStats,
    /// The frames, when recorded.
    pub frames: Option<Vec<FrameRecord>>,
    last_correction: [f64; 2],
}

impl<'a> PilotInLoop<'a> {
    /// The pilot of `params` (remnant from `seed`) flying `reference` with the schedule
    /// `demands` from `start`, path corrections `gains`, display delay `display_delay_s`; the
    /// run stops as diverged past `max_attitude_rad` of pitch or bank. Frames are recorded
    /// when `record`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        params: &PilotParams,
        seed: u64,
        reference: &'a Reference,
        demands: &'a DemandSchedule,
        gains: GuidanceGains,
        throttle: ThrottleMode,
        start: StartState,
        display_delay_s: f64,
        max_attitude_rad: f64,
        record: bool,
    ) -> Self {
        let psi_ref0 = reference.start().chi_rad;
        Self {
            reference,
            demands,
            gains,
            throttle,
            start,
            pilot: PilotStepper::new(params, demands.dt_s, display_delay_s, true, seed),
            max_attitude_rad,
            yaw_offset: (psi_ref0 - start.psi0_rad).sin_cos(),
            deviation: PathDeviation::new(reference),
            stats: TrackingStats::default(),
            frames: record
                .then(|| Vec::with_capacity((reference.duration_s() / demands.dt_s) as usize + 2)),
            last_correction: [0.0; 2],
        }
    }

    /// A vector of the aircraft's NED frame in the reference's (rotated about the vertical).
    fn to_reference_frame(&self, v: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.yaw_offset;
        [v[0] * c - v[1] * s, v[0] * s + v[1] * c, v[2]]
    }
}

impl PilotInput for PilotInLoop<'_> {
    fn commands(&mut self, frame: &Frame<'_>) -> Result<PilotCommands, AircraftError> {
        let l = frame.model.layout();
        let t = frame.t_s;
        let k = (t / self.demands.dt_s).round() as usize;
        let euler = frame.euler_rad();
        let (phi, theta) = (euler[0], euler[1]);
        for (name, v) in [("phi_rad", phi), ("theta_rad", theta)] {
            if !(v.is_finite() && v.abs() <= self.max_attitude_rad) {
                return Err(AircraftError::Diverged {
                    time_s: t,
                    state: name.into(),
                    value: v,
                    reason: format!(
                        "the pilot-in-the-loop flight's attitude limit is ±{:.0} deg",
                        self.max_attitude_rad.to_degrees()
                    ),
                });
            }
        }
        // Position and velocity in the reference's frame.
        let x = frame.x;
        let dp = [
            x[l.pos] - self.start.p0_m[0],
            x[l.pos + 1] - self.start.p0_m[1],
            x[l.pos + 2] - self.start.p0_m[2],
        ];
        let p0_ref = self.reference.start().p_m;
        let d = self.to_reference_frame(dp);
        let p = [p0_ref[0] + d[0], p0_ref[1] + d[1], p0_ref[2] + d[2]];
        let q = &x[l.quat..l.quat + 4];
        let v_body = [x[l.vel], x[l.vel + 1], x[l.vel + 2]];
        let v = self.to_reference_frame(quaternion::apply(&quaternion::dcm_body_to_ned(q), v_body));
        let r_now = self.reference.at(t);
        let (dev_path, dev_same) = self.deviation.add(t, p, r_now.p_m);
        // Demands with the path corrections; the corrections' rates by backward differences.
        let corr = {
            let (a, b) = path_corrections(&self.gains, &r_now, p, v);
            [a, b]
        };
        let sched = self.demands.at(k);
        let euler_rates = quaternion::euler_rates(phi, theta, frame.rates_rad_s());
        let attitude = [theta - self.start.theta0_rad, phi - self.start.phi0_rad];
        let att_rate = [euler_rates[1], euler_rates[0]];
        let dt = self.demands.dt_s;
        if k == 0 {
            // No correction history at the first frame: its rate is taken as zero.
            self.last_correction = corr;
        }
        let truth: [Displayed; 2] = std::array::from_fn(|i| {
            let r = sched[i].0 + corr[i];
            let rdot = sched[i].1 + (corr[i] - self.last_correction[i]) / dt;
            Displayed {
                demand: r,
                error: r - attitude[i],
                error_rate: rdot - att_rate[i],
            }
        });
        let sticks = self.pilot.stick();
        let shown = self.pilot.show(truth);
        self.last_correction = corr;
        let st = &mut self.stats;
        st.frames += 1;
        for i in 0..2 {
            let e = truth[i].error;
            st.sum_sq_error[i] += e * e;
            st.max_abs_error[i] = st.max_abs_error[i].max(e.abs());
            let s = sticks[i].stick;
            st.max_abs_stick[i] = st.max_abs_stick[i].max(s.abs());
            if s.abs() >= 1.0 {
                st.saturated[i] += 1;
            }
        }
        let lever = match self.throttle {
            ThrottleMode::Reference => Some(
                (self.start.lever0 + r_now.throttle - self.reference.start().throttle)
                    .clamp(0.0, 1.0),
            ),
            ThrottleMode::Hold => Some(self.start.lever0),
            ThrottleMode::Autothrottle => None,
        };
        if let Some(rec) = &mut self.frames {
            rec.push(FrameRecord {
                t_s: t,
                demand_rad: [truth[0].demand, truth[1].demand],
                correction_rad: corr,
                error_rad: [truth[0].error, truth[1].error],
                displayed_error_rad: [shown[0].error, shown[1].error],
                stick: [sticks[0].stick, sticks[1].stick],
                remnant: [sticks[0].remnant, sticks[1].remnant],
                euler_rad: euler,
                p_m: p,
                p_ref_m: r_now.p_m,
                path_deviation_m: dev_path,
                same_time_deviation_m: dev_same,
                nz: [frame.outputs.nz_cg, frame.outputs.nz_pilot],
                nz_ref: r_now.nz,
                tas_m_s: frame.outputs.tas_m_s,
                throttle_lever: lever.unwrap_or(self.start.lever0),
            });
        }
        Ok(PilotCommands {
            pitch_stick: sticks[0].stick,
            roll_stick: sticks[1].stick,
            pedal: 0.0,
            throttle_lever: lever,
        })
    }
}
