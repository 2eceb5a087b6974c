//! One pilot-in-the-loop flight of the nonlinear flexible aircraft along a reference trajectory:
//! reference → flight director → pilot model → FCS → aircraft (+ turbulence), on the runtime's
//! runner (crate `aircraft`, `runner::run`), with the loads at every station.
//!
//! What many flights share — the aircraft built at the trajectory's Mach number and trimmed at
//! its start, its lift curve, the demand schedule, the FCS files — is one [`FlySetup`], built
//! once and read by every flight ([`fly`]); a flight owns only its simulation state, FCS, pilot
//! and recorders.

use crate::closed_loop::{FrameRecord, PilotInLoop, StartState, ThrottleMode, TrackingStats};
use crate::error::PvsError;
use crate::guidance::{DemandSchedule, GuidanceGains, LiftCurve};
use crate::reference::Reference;
use aircraft::dynamics::gust::{FrozenPathGust, GustField, NoGust, PathLine};
use aircraft::dynamics::quaternion;
use aircraft::fcs::{ActuatorsFile, FcsConfig, FlightControlSystem, Switchable};
use aircraft::loads::LoadsRecovery;
use aircraft::model::{Aircraft, Airframe, FlexibleAircraft, ModelOptions};
use aircraft::runner::recorder::{Extreme, TimeHistoryOptions};
use aircraft::runner::{self, frame_step, LoadAxes, LoadExtremes, Recorder, TimeHistory};
use aircraft::simulation::{default_step, Simulation};
use aircraft::structure::Component;
use aircraft::trim::{trim, FlightPoint, TrimOptions, TrimResult};
use pilot::PilotParams;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Altitude step (m) of the second trim that gives the trimmed lift slope.
const LIFT_SLOPE_DH_M: f64 = 500.0;

/// Continuous turbulence during a flight: von Kármán, isotropic (crate `atmos`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceOptions {
    /// rms gust velocity per axis (m/s), 0 < σ ≤ 30.
    pub sigma_mps: f64,
    /// Scale length (m), default 762 (2500 ft, CS 25.341(b)).
    #[serde(default = "default_scale")]
    pub scale_m: f64,
}

fn default_scale() -> f64 {
    762.0
}

/// Settings of a pilot-in-the-loop flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlyOptions {
    /// Display (computational) delay (s), 0 ..= 0.2; 13 ms as in the manual-control tasks.
    pub display_delay_s: f64,
    /// The flight director's path corrections.
    pub guidance: GuidanceGains,
    /// Who sets the throttle.
    pub throttle: ThrottleMode,
    /// Pitch or bank beyond this (deg) ends the flight as diverged, 10 ..= 90.
    pub max_attitude_deg: f64,
    /// Turbulence, if any.
    pub turbulence: Option<TurbulenceOptions>,
}

impl Default for FlyOptions {
    fn default() -> Self {
        Self {
            display_delay_s: 0.013,
            guidance: GuidanceGains::default(),
            throttle: ThrottleMode::Reference,
            max_attitude_deg: 60.0,
            turbulence: None,
        }
    }
}

impl FlyOptions {
    /// Check the ranges (the error names the field).
    pub fn validate(&self) -> Result<(), PvsError> {
        self.guidance.validate()?;
        let check = |field, value: f64, lo, hi, allowed| {
            if value >= lo && value <= hi {
                Ok(())
            } else {
                Err(PvsError::Setting {
                    field,
                    value,
                    allowed,
                })
            }
        };
        check(
            "display_delay_s",
            self.display_delay_s,
            0.0,
            0.2,
            "0 ..= 0.2 s",
        )?;
        check(
            "max_attitude_deg",
            self.max_attitude_deg,
            10.0,
            90.0,
            "10 ..= 90 deg",
        )?;
        if let Some(t) = self.turbulence {
            check(
                "turbulence.sigma_mps",
                t.sigma_mps,
                1e-9,
                30.0,
                "0 < σ ..= 30 m/s",
            )?;
            check("turbulence.scale_m", t.scale_m, 1.0, 1e5, "1 ..= 100000 m")?;
        }
        Ok(())
    }
}

/// Everything the flights of one reference share (module docs).
#[derive(Debug, Clone)]
pub struct FlySetup {
    /// The aircraft at the trajectory's start Mach number.
    pub model: FlexibleAircraft,
    /// Its level trim at the trajectory's start.
    pub trim: TrimResult,
    /// That flight point.
    pub flight_point: FlightPoint,
    /// The flight control system.
    pub fcs: FcsConfig,
    /// Its actuators.
    pub actuators: ActuatorsFile,
    /// The reference.
    pub reference: Reference,
    /// The trimmed lift curve at the start.
    pub lift: LiftCurve,
    /// The attitude demand schedule at the FCS frame rate.
    pub demands: DemandSchedule,
    /// The settings.
    pub options: FlyOptions,
    /// Integration step (s) and steps per FCS frame.
    step: (f64, usize),
    /// FCS frames of a flight.
    frames: usize,
}

impl FlySetup {
    /// Build the aircraft of `airframe` with `model_options` at the Mach number of the
    /// reference's start (its speed and altitude, ISA), trim it in level flight there, find
    /// its trimmed lift slope from a second trim [`LIFT_SLOPE_DH_M`] higher at the same Mach
    /// number (`CLα = ΔCL/Δα`), and lay out the demand schedule at the FCS's frame rate.
    pub fn new(
        airframe: &Arc<Airframe>,
        model_options: ModelOptions,
        fcs: FcsConfig,
        actuators: ActuatorsFile,
        reference: Reference,
        options: FlyOptions,
    ) -> Result<Self, PvsError> {
        options.validate()?;
        let s0 = *reference.start();
        let alt_m = -s0.p_m[2];
        let atm = atmos::Atmosphere::at(alt_m)?;
        let fp = FlightPoint::new(s0.va_mps / atm.speed_of_sound_mps, alt_m)?;
        let ac = Aircraft::on_airframe(airframe.clone(), fp.mach(), model_options)?;
        let mut model = FlexibleAircraft::from_shared(Arc::new(ac));
        let topts = TrimOptions::default();
        let trim0 = trim(&mut model, &fp, &topts)?;
        let fp2 = FlightPoint::new(fp.mach(), alt_m + LIFT_SLOPE_DH_M)?;
        let trim2 = trim(&mut model, &fp2, &topts)?;
        let lift = LiftCurve {
            cl_trim: trim0.cl,
            alpha_trim_rad: trim0.alpha_rad,
            cl_alpha_per_rad: (trim2.cl - trim0.cl) / (trim2.alpha_rad - trim0.alpha_rad),
        };
        let frame_s = 1.0 / fcs.frame_rate_hz;
        let demands = DemandSchedule::new(&reference, &lift, frame_s)?;
        let dt = frame_step(Some(frame_s), default_step(&model, trim0.tas_m_s));
        let spf = (frame_s / dt).round() as usize;
        let frames = (reference.duration_s() / frame_s).round() as usize;
        Ok(Self {
            model,
            trim: trim0,
            flight_point: fp,
            fcs,
            actuators,
            reference,
            lift,
            demands,
            options,
            step: (dt, spf),
            frames,
        })
    }

    /// Flight duration (s): the reference's, in whole FCS frames.
    pub fn duration_s(&self) -> f64 {
        self.frames as f64 * self.demands.dt_s
    }

    /// The load stations every flight of this setup reports, in its extremes' order.
    pub fn stations(&self) -> Result<Vec<StationInfo>, PvsError> {
        Ok(station_infos(&LoadsRecovery::new(&self.model)?))
    }

    fn start_state(&self) -> StartState {
        let l = self.model.layout();
        let x = &self.trim.x;
        let e = quaternion::to_euler(&x[l.quat..l.quat + 4]);
        StartState {
            phi0_rad: e[0],
            theta0_rad: e[1],
            p0_m: [x[l.pos], x[l.pos + 1], x[l.pos + 2]],
            psi0_rad: e[2],
            lever0: self.trim.controls.throttle[0],
        }
    }
}

/// One spanwise load station of the flight's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationInfo {
    /// Station name (`wing_right_y4.62`).
    pub name: String,
    /// Component (`wing_right`, `htp_left`, …).
    pub component: String,
    /// Spanwise coordinate (m, negative on the left).
    pub y_m: f64,
    /// The wing's side-of-body station (its root).
    pub side_of_body: bool,
}

/// The summary of one flight (`fly.json`; a campaign's per-sample row).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightSummary {
    /// Flight time (s).
    pub duration_s: f64,
    /// Largest and smallest CG normal load factor (g) and their times (s).
    pub nz_max: f64,
    /// Time of `nz_max` (s).
    pub t_nz_max_s: f64,
    /// Smallest CG normal load factor (g).
    pub nz_min: f64,
    /// The reference's largest and smallest load factor (g).
    pub nz_ref_max: f64,
    /// The reference's smallest load factor (g).
    pub nz_ref_min: f64,
    /// Largest distance to the reference path (m) and its time (s).
    pub max_path_deviation_m: f64,
    /// Time of the largest distance to the path (s).
    pub t_max_path_deviation_s: f64,
    /// Largest distance to the same-time reference point (m).
    pub max_same_time_deviation_m: f64,
    /// Tunnel radius `R_circ` (m).
    pub tunnel_radius_m: f64,
    /// Whether the flown path stayed inside the tunnel throughout.
    pub inside_tunnel: bool,
    /// Fraction of frames outside the tunnel.
    pub outside_tunnel_fraction: f64,
    /// RMS true tracking error, pitch and roll (deg).
    pub rms_error_pitch_deg: f64,
    /// RMS true roll tracking error (deg).
    pub rms_error_roll_deg: f64,
    /// Largest absolute pitch and roll tracking errors (deg).
    pub max_error_pitch_deg: f64,
    /// Largest absolute roll tracking error (deg).
    pub max_error_roll_deg: f64,
    /// Largest absolute pitch and roll sticks.
    pub max_stick_pitch: f64,
    /// Largest absolute roll stick.
    pub max_stick_roll: f64,
    /// Fraction of frames with the pitch / roll stick on its stop.
    pub saturated_pitch_fraction: f64,
    /// Fraction of frames with the roll stick on its stop.
    pub saturated_roll_fraction: f64,
    /// Right-wing root (side-of-body) bending moment about the streamwise axis, largest (N m).
    pub root_bending_max_nm: f64,
    /// Smallest right-wing root bending moment (N m).
    pub root_bending_min_nm: f64,
    /// Right-wing root torsion about the body y axis through it, largest (N m).
    pub root_torsion_max_nm: f64,
    /// Smallest right-wing root torsion (N m).
    pub root_torsion_min_nm: f64,
}

/// A flown flight.
#[derive(Debug, Clone)]
pub struct Flight {
    /// The summary.
    pub summary: FlightSummary,
    /// Per station `[shear, bending, torsion]` extremes over every integration step, bending and
    /// torsion about the streamwise axes (those of the loads envelope and the paper's Figs.
    /// 15–16: [`LoadAxes::Streamwise`]).
    pub extremes: Vec<[Extreme; 3]>,
    /// The stations.
    pub stations: Vec<StationInfo>,
    /// Every FCS frame, when recorded.
    pub frames: Vec<FrameRecord>,
    /// Outputs, states and every load at every station at the recording rate, when recorded.
    pub history: Option<TimeHistory>,
}

fn station_infos(r: &LoadsRecovery) -> Vec<StationInfo> {
    r.stations
        .iter()
        .map(|s| StationInfo {
            name: s.name.clone(),
            component: s.name.split("_y").next().unwrap_or("").to_string(),
            y_m: s.y_m,
            side_of_body: s.side_of_body,
        })
        .collect()
}

/// Running extremes of the CG load factor over every evaluation.
#[derive(Debug, Default)]
struct NzExtremes(Extreme);

impl Recorder for NzExtremes {
    fn record(&mut self, s: &runner::Snapshot<'_>) -> Result<(), aircraft::AircraftError> {
        let (v, t) = (s.outputs.nz_cg, s.t_s);
        if v > self.0.max {
            self.0.max = v;
            self.0.t_max_s = t;
        }
        if v < self.0.min {
            self.0.min = v;
            self.0.t_min_s = t;
        }
        Ok(())
    }
}

/// Fly `setup`'s reference with the pilot `params`: remnant from `seed` (stream per axis),
/// sensor noise from a seed derived from it, turbulence (when the options have it) from
/// `turbulence_seed`. With `record_rate_hz` the frames and the time histories (with every load)
/// at that rate are kept; a campaign keeps the extremes only.
pub fn fly(
    setup: &FlySetup,
    params: &PilotParams,
    seed: u64,
    turbulence_seed: u64,
    record_rate_hz: Option<f64>,
) -> Result<Flight, PvsError> {
    params.validate()?;
    let o = &setup.options;
    let start = setup.start_state();
    let pilot = PilotInLoop::new(
        params,
        seed,
        &setup.reference,
        &setup.demands,
        o.guidance,
        o.throttle,
        start,
        o.display_delay_s,
        o.max_attitude_deg.to_radians(),
        record_rate_hz.is_some(),
    );
    let sensor_seed = pilot::seed::split_mix64(seed ^ SENSOR_SEED_SALT);
    let mut fcs = FlightControlSystem::new(
        &setup.fcs,
        &setup.actuators,
        &setup.model,
        &setup.trim.controls,
        &setup.trim.x,
        pilot,
        sensor_seed,
    )?;
    if o.throttle == ThrottleMode::Autothrottle {
        fcs.engage(Switchable::Autothrottle, true)?;
    }
    let (dt, spf) = setup.step;
    let steps = setup.frames * spf;
    let mut sim = Simulation::new(setup.model.clone(), setup.trim.x.clone(), dt)?;
    let mut extremes = LoadExtremes::with_axes(&setup.model, LoadAxes::Streamwise)?;
    let mut nz = NzExtremes::default();
    let mut history = record_rate_hz
        .map(|r| {
            TimeHistory::new(
                &setup.model,
                r,
                TimeHistoryOptions {
                    n_states: setup.model.layout().aero,
                    loads: true,
                },
            )
        })
        .transpose()?;
    let gust: Box<dyn GustField> = match o.turbulence {
        None => Box::new(NoGust),
        Some(t) => Box::new(turbulence_field(setup, &start, t, turbulence_seed)?),
    };
    {
        let mut recs: Vec<&mut dyn Recorder> = vec![&mut extremes, &mut nz];
        if let Some(h) = history.as_mut() {
            recs.push(h);
        }
        runner::run(
            &mut sim,
            gust.as_ref(),
            &mut fcs,
            &setup.trim.controls,
            spf,
            steps,
            &mut recs,
        )?;
    }
    let p = fcs.pilot_mut();
    let root = extremes
        .recovery()
        .root(Component::WingRight)
        .ok_or_else(|| {
            aircraft::AircraftError::Model("the aircraft has no right-wing root station".into())
        })?;
    let summary = summarize(
        setup,
        &p.stats,
        &p.deviation,
        &nz.0,
        &extremes.extremes[root],
    );
    let stations = station_infos(extremes.recovery());
    Ok(Flight {
        summary,
        extremes: extremes.extremes,
        stations,
        frames: p.frames.take().unwrap_or_default(),
        history,
    })
}

/// Salt of the FCS sensor-noise seed of a flight (`split_mix64(seed ^ salt)`; the remnant uses
/// the seed itself on its own streams).
pub const SENSOR_SEED_SALT: u64 = 0x5e45_0a15_e000_0001;

fn summarize(
    setup: &FlySetup,
    st: &TrackingStats,
    dev: &crate::tunnel::PathDeviation,
    nz: &Extreme,
    root: &[Extreme; 3],
) -> FlightSummary {
    let rms = st.rms_error_deg();
    let n = st.frames.max(1) as f64;
    let (nz_ref_max, nz_ref_min) = setup.reference.nz_range();
    FlightSummary {
        duration_s: setup.duration_s(),
        nz_max: nz.max,
        t_nz_max_s: nz.t_max_s,
        nz_min: nz.min,
        nz_ref_max,
        nz_ref_min,
        max_path_deviation_m: dev.max_path_m.0,
        t_max_path_deviation_s: dev.max_path_m.1,
        max_same_time_deviation_m: dev.max_same_time_m.0,
        tunnel_radius_m: dev.radius_m(),
        inside_tunnel: dev.inside(),
        outside_tunnel_fraction: dev.samples.1 as f64 / dev.samples.0.max(1) as f64,
        rms_error_pitch_deg: rms[0],
        rms_error_roll_deg: rms[1],
        max_error_pitch_deg: st.max_abs_error[0].to_degrees(),
        max_error_roll_deg: st.max_abs_error[1].to_degrees(),
        max_stick_pitch: st.max_abs_stick[0],
        max_stick_roll: st.max_abs_stick[1],
        saturated_pitch_fraction: st.saturated[0] as f64 / n,
        saturated_roll_fraction: st.saturated[1] as f64 / n,
        root_bending_max_nm: root[1].max,
        root_bending_min_nm: root[1].min,
        root_torsion_max_nm: root[2].max,
        root_torsion_min_nm: root[2].min,
    }
}

/// The frozen turbulence of a flight along the reference's initial heading through the start:
/// a von Kármán record with Gaussian FFT amplitudes (a sample of the random process, with its
/// natural scatter), 2 m spacing at the start speed, long enough for the flight at 1.3 times
/// that speed.
fn turbulence_field(
    setup: &FlySetup,
    start: &StartState,
    t: TurbulenceOptions,
    seed: u64,
) -> Result<FrozenPathGust, PvsError> {
    use atmos::{generate, FftAmplitudes, FieldRequest, Method, SpectrumModel, TurbulenceSpec};
    let spec = TurbulenceSpec::isotropic(SpectrumModel::VonKarman, t.sigma_mps, t.scale_m)?;
    let method = Method::Fft(FftAmplitudes::Gaussian);
    let v = setup.trim.tas_m_s;
    let req = FieldRequest::for_time(
        v,
        1.3 * setup.duration_s() + 10.0,
        v / 2.0,
        seed,
        method,
        atmos::DEFAULT_MEMORY_BUDGET_BYTES,
    )?;
    let field = generate(&spec, method, &req)?;
    Ok(FrozenPathGust {
        field,
        path: PathLine::new(start.p0_m, start.psi0_rad),
    })
}
