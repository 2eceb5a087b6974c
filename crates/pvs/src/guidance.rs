//! The flight director in the loop: the attitude demands the pilot tracks while flying the
//! flexible aircraft along a reference trajectory.
//!
//! # The reference attitude, for this aircraft
//!
//! The point mass flies with flight-path angle γ, bank μ and lift coefficient `CL_ref`; the
//! aircraft flying the same path at the same load factor needs the incidence of *its* lift
//! curve. With the aircraft trimmed at the trajectory's start (`CL_trim`, `α_trim`) and its
//! trimmed lift slope `CLα` (both from the flexible aircraft, [`LiftCurve`]), the incidence is
//! `α = α_trim + (CL − CL_trim)/CLα` at `CL = CL_ref · CL_trim/CL_ref(0)` (the two wing
//! loadings scaled to agree at the start), and the attitude demand the wind-to-body rotation
//! (crate::flight_director): `θ_ref = asin(sin γ cos α + cos γ sin α cos μ)`, `φ_ref = μ`.
//!
//! # Path corrections
//!
//! An attitude schedule flown open loop drifts off the path (speed, incidence and turn-rate
//! differences integrate into position), so the director adds, as a real one does, slow path
//! loops on the errors to the same-time reference point (`p_ref − p`, NED):
//!
//! * vertical: `e_h = h_ref − h`, `Δθ_c = (2ζ_v ω_v ė_h + ω_v² e_h)/V` — a flight-path-angle
//!   correction flown as pitch attitude at constant incidence;
//! * lateral: the cross-track error `e_y = (p_ref − p)·n̂`, `n̂ = (−sin χ_ref, cos χ_ref, 0)`
//!   (positive: the path lies to the right), `Δφ_c = atan((2ζ_y ω_y ė_y + ω_y² e_y)/g)` — the
//!   bank whose lateral acceleration `g tan φ` closes the error as a second-order system;
//!
//! each limited to [`GuidanceGains::max_pitch_correction_deg`] and
//! [`GuidanceGains::max_bank_correction_deg`]. Along-track errors are not corrected (speed is
//! the throttle's); with both frequencies zero the director replays the reference attitudes.
//! The path loops (0.2 and 0.15 rad/s by default) sit well below the pilot's attitude loop
//! (crossover ≈ 1–2 rad/s), so they do not change the pilot's task, only keep it on the path.

use crate::error::PvsError;
use crate::flight_director::FlightDirector;
use crate::reference::Reference;
use serde::{Deserialize, Serialize};

const G0: f64 = 9.80665;

/// Gains and limits of the path corrections (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GuidanceGains {
    /// Vertical path loop natural frequency `ω_v` (rad/s), 0 ..= 1 (0: off).
    pub vertical_omega_rad_s: f64,
    /// Vertical path loop damping ratio `ζ_v`, 0.3 ..= 2.
    pub vertical_zeta: f64,
    /// Lateral path loop natural frequency `ω_y` (rad/s), 0 ..= 1 (0: off).
    pub lateral_omega_rad_s: f64,
    /// Lateral path loop damping ratio `ζ_y`, 0.3 ..= 2.
    pub lateral_zeta: f64,
    /// Largest pitch-attitude correction (deg), 0 ..= 10.
    pub max_pitch_correction_deg: f64,
    /// Largest bank correction (deg), 0 ..= 30.
    pub max_bank_correction_deg: f64,
}

impl Default for GuidanceGains {
    fn default() -> Self {
        Self {
            vertical_omega_rad_s: 0.2,
            vertical_zeta: 0.9,
            lateral_omega_rad_s: 0.15,
            lateral_zeta: 0.9,
            max_pitch_correction_deg: 3.0,
            max_bank_correction_deg: 10.0,
        }
    }
}

impl GuidanceGains {
    /// Check every gain against its range (module docs); the error names the field.
    pub fn validate(&self) -> Result<(), PvsError> {
        for (field, value, lo, hi, allowed) in [
            (
                "guidance.vertical_omega_rad_s",
                self.vertical_omega_rad_s,
                0.0,
                1.0,
                "0 ..= 1 rad/s",
            ),
            (
                "guidance.vertical_zeta",
                self.vertical_zeta,
                0.3,
                2.0,
                "0.3 ..= 2",
            ),
            (
                "guidance.lateral_omega_rad_s",
                self.lateral_omega_rad_s,
                0.0,
                1.0,
                "0 ..= 1 rad/s",
            ),
            (
                "guidance.lateral_zeta",
                self.lateral_zeta,
                0.3,
                2.0,
                "0.3 ..= 2",
            ),
            (
                "guidance.max_pitch_correction_deg",
                self.max_pitch_correction_deg,
                0.0,
                10.0,
                "0 ..= 10 deg",
            ),
            (
                "guidance.max_bank_correction_deg",
                self.max_bank_correction_deg,
                0.0,
                30.0,
                "0 ..= 30 deg",
            ),
        ] {
            if !(value >= lo && value <= hi) {
                return Err(PvsError::Setting {
                    field,
                    value,
                    allowed,
                });
            }
        }
        Ok(())
    }
}

/// The aircraft's trimmed lift curve at the trajectory's start (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiftCurve {
    /// Lift coefficient at the start trim.
    pub cl_trim: f64,
    /// Incidence at the start trim (rad).
    pub alpha_trim_rad: f64,
    /// Trimmed lift slope `dCL/dα` (1/rad) of the flexible aircraft.
    pub cl_alpha_per_rad: f64,
}

/// The attitude demand schedule of a reference for one aircraft, sampled every `dt_s` from
/// `t = 0`: `θ_ref(t) − θ_ref(0)` and `φ_ref(t) − φ_ref(0)` (rad).
#[derive(Debug, Clone)]
pub struct DemandSchedule {
    /// Sample time (s).
    pub dt_s: f64,
    /// Pitch-attitude increments (rad).
    pub pitch_rad: Vec<f64>,
    /// Bank increments (rad).
    pub roll_rad: Vec<f64>,
}

impl DemandSchedule {
    /// The schedule of `reference` for the aircraft of `lift` (module docs), every `dt_s`.
    pub fn new(reference: &Reference, lift: &LiftCurve, dt_s: f64) -> Result<Self, PvsError> {
        let cl0_ref = reference.start().cl;
        if !(cl0_ref > 0.0 && lift.cl_trim > 0.0 && lift.cl_alpha_per_rad > 0.0) {
            return Err(PvsError::Reference(format!(
                "the start's lift coefficients must be > 0 (reference {cl0_ref}, aircraft {}) \
                 and the lift slope > 0 ({} per rad)",
                lift.cl_trim, lift.cl_alpha_per_rad
            )));
        }
        let scale = lift.cl_trim / cl0_ref;
        let fd = FlightDirector {
            cl0: lift.cl_trim - lift.cl_alpha_per_rad * lift.alpha_trim_rad,
            cl_alpha_per_rad: lift.cl_alpha_per_rad,
            dt_s,
        };
        let points: Vec<_> = reference
            .samples
            .iter()
            .map(|s| crate::TrajectoryPoint {
                t_s: s.t_s,
                gamma_rad: s.gamma_rad,
                mu_rad: s.mu_rad,
                cl: s.cl * scale,
            })
            .collect();
        let d = fd.demands(&points)?;
        Ok(Self {
            dt_s,
            pitch_rad: d.pitch_rad,
            roll_rad: d.roll_rad,
        })
    }

    /// Demands `[pitch, roll]` and their rates at sample `k` (held after the end; rates by
    /// central differences, one-sided at the ends, zero after the end).
    pub fn at(&self, k: usize) -> [(f64, f64); 2] {
        let rate = |v: &[f64]| {
            let last = v.len() - 1;
            let at = |i: usize| v[i.min(last)];
            let r = if k == 0 {
                (at(1) - at(0)) / self.dt_s
            } else if k >= last {
                0.0
            } else {
                (at(k + 1) - at(k - 1)) / (2.0 * self.dt_s)
            };
            (at(k), r)
        };
        [rate(&self.pitch_rad), rate(&self.roll_rad)]
    }
}

/// The path corrections (module docs) at one frame: `(Δθ_c, Δφ_c)` (rad) from the reference
/// point and the aircraft's position and velocity (NED, m and m/s, in the reference's frame).
pub fn path_corrections(
    gains: &GuidanceGains,
    reference: &trajectory::Sample,
    p_m: [f64; 3],
    v_m_s: [f64; 3],
) -> (f64, f64) {
    let (sg, cg) = reference.gamma_rad.sin_cos();
    let (sc, cc) = reference.chi_rad.sin_cos();
    let va = reference.va_mps;
    let v_ref = [va * cg * cc, va * cg * sc, -va * sg];
    // vertical: h = −p_D
    let e_h = -(reference.p_m[2] - p_m[2]);
    let e_h_dot = -(v_ref[2] - v_m_s[2]);
    let (wv, zv) = (gains.vertical_omega_rad_s, gains.vertical_zeta);
    let speed = (v_m_s[0].powi(2) + v_m_s[1].powi(2) + v_m_s[2].powi(2))
        .sqrt()
        .max(1.0);
    let lim_t = gains.max_pitch_correction_deg.to_radians();
    let d_theta = ((2.0 * zv * wv * e_h_dot + wv * wv * e_h) / speed).clamp(-lim_t, lim_t);
    // lateral: cross-track along n = (−sin χ, cos χ, 0)
    let e_y = -(reference.p_m[0] - p_m[0]) * sc + (reference.p_m[1] - p_m[1]) * cc;
    let e_y_dot = -(v_ref[0] - v_m_s[0]) * sc + (v_ref[1] - v_m_s[1]) * cc;
    let (wy, zy) = (gains.lateral_omega_rad_s, gains.lateral_zeta);
    let lim_p = gains.max_bank_correction_deg.to_radians();
    let d_phi = ((2.0 * zy * wy * e_y_dot + wy * wy * e_y) / G0)
        .atan()
        .clamp(-lim_p, lim_p);
    (d_theta, d_phi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::tests::straight;

    #[test]
    fn corrections_steer_back_to_the_path() {
        let g = GuidanceGains::default();
        let r = straight(10.0).at(5.0);
        // 50 m low and 40 m left of the path, flying parallel to it: pitch up, bank right.
        let p = [r.p_m[0], r.p_m[1] - 40.0, r.p_m[2] + 50.0];
        let (dt, dp) = path_corrections(&g, &r, p, [195.0, 0.0, 0.0]);
        assert!((dt - 0.04 * 50.0 / 195.0).abs() < 1e-12, "{dt}");
        assert!((dp - (0.0225f64 * 40.0 / G0).atan()).abs() < 1e-12, "{dp}");
        // On the path with the reference's velocity: nothing to correct.
        let (dt, dp) = path_corrections(&g, &r, r.p_m, [195.0, 0.0, 0.0]);
        assert_eq!((dt, dp), (0.0, 0.0));
        // Far above and right of it: limited, pitch down and bank left.
        let (dt, dp) = path_corrections(&g, &r, [r.p_m[0], 5e3, -9e3], [195.0, 0.0, 0.0]);
        assert!((dt + 3f64.to_radians()).abs() < 1e-12);
        assert!((dp + 10f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn schedule_of_a_level_reference_is_zero_and_bad_gains_are_named() {
        let r = straight(1.0);
        let lift = LiftCurve {
            cl_trim: 0.4,
            alpha_trim_rad: 0.05,
            cl_alpha_per_rad: 5.5,
        };
        let d = DemandSchedule::new(&r, &lift, 0.01).unwrap();
        assert_eq!(d.pitch_rad.len(), 101);
        assert!(d
            .pitch_rad
            .iter()
            .chain(&d.roll_rad)
            .all(|v| v.abs() < 1e-15));
        let bad = GuidanceGains {
            lateral_zeta: 0.1,
            ..Default::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("guidance.lateral_zeta"), "{e}");
    }
}
