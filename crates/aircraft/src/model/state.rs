//! State utilities of [`FlexibleAircraft`]: physical bounds (divergence detection), mechanical
//! energy, a level-flight initial state and the elastic deflection at a point.

use super::FlexibleAircraft;
use crate::dynamics::integrator::non_finite_mark;
use crate::dynamics::quaternion;
use crate::dynamics::rigid::dot;

impl FlexibleAircraft {
    /// Physical bounds of the state: returns the first offending index, value and reason (a
    /// non-finite value first, then [`Self::check_bounds`]).
    pub fn check_state(&self, x: &[f64]) -> Option<(usize, f64, &'static str)> {
        // Eight lanes of marks: the fold vectorises.
        let (chunks, rest) = x.as_chunks::<8>();
        let mut lanes = [0u64; 8];
        for c in chunks {
            for (a, &v) in lanes.iter_mut().zip(c) {
                *a |= non_finite_mark(v);
            }
        }
        let carry = rest.iter().fold(0u64, |acc, &v| acc | non_finite_mark(v));
        let carry = lanes.iter().fold(carry, |acc, &a| acc | a);
        if carry >> 63 != 0 {
            if let Some(i) = x.iter().position(|v| !v.is_finite()) {
                return Some((i, x[i], "not finite"));
            }
        }
        self.check_bounds(x)
    }

    /// The physical bounds of a finite state (altitude within the atmosphere model, airspeed,
    /// body rates, modal strain energy): the first offending index, value and reason.
    pub fn check_bounds(&self, x: &[f64]) -> Option<(usize, f64, &'static str)> {
        let l = &self.layout;
        let alt = -x[l.pos + 2];
        if !(-2000.0..=20000.0).contains(&alt) {
            return Some((
                l.pos + 2,
                x[l.pos + 2],
                "altitude outside the ISA model -2000..20000 m",
            ));
        }
        let v = [x[l.vel], x[l.vel + 1], x[l.vel + 2]];
        let speed = dot(v, v).sqrt();
        if speed > 600.0 {
            return Some((l.vel, x[l.vel], "airspeed above 600 m/s"));
        }
        for i in 0..3 {
            if x[l.rates + i].abs() > 10.0 {
                return Some((l.rates + i, x[l.rates + i], "body rate above 10 rad/s"));
            }
        }
        // Elastic deflection: ωᵢ²ηᵢ²/2 is the strain energy of mode i (J); a strain energy of
        // 1e9 J is far beyond any airframe's ultimate load.
        for i in 0..l.n_modes {
            let w = self.modal.omega_rad_s[i];
            if 0.5 * (w * x[l.eta + i]).powi(2) > 1e9 {
                return Some((l.eta + i, x[l.eta + i], "elastic strain energy above 1e9 J"));
            }
        }
        None
    }

    /// Total mechanical energy without gravity, for conservation checks (J): translational and
    /// rotational kinetic energy of the rigid body plus modal kinetic and strain energy.
    pub fn mechanical_energy(&self, x: &[f64]) -> f64 {
        let l = &self.layout;
        let v = [x[l.vel], x[l.vel + 1], x[l.vel + 2]];
        let w = [x[l.rates], x[l.rates + 1], x[l.rates + 2]];
        0.5 * self.rigid.mass_kg * dot(v, v)
            + self.rigid.rotational_energy(w)
            + self.modal.energy(l, x)
    }

    /// A level-flight initial state: CG at altitude `alt_m` (m), true airspeed `tas` (m/s), angle
    /// of attack `alpha` and pitch `theta` (rad), heading North, wings level, structure
    /// undeformed, engines at `throttle`.
    pub fn level_state(
        &self,
        alt_m: f64,
        tas: f64,
        alpha: f64,
        theta: f64,
        throttle: f64,
    ) -> Vec<f64> {
        let l = self.layout;
        let mut x = l.zeros();
        x[l.pos + 2] = -alt_m;
        x[l.vel] = tas * alpha.cos();
        x[l.vel + 2] = tas * alpha.sin();
        let q = quaternion::from_euler(0.0, theta, 0.0);
        x[l.quat..l.quat + 4].copy_from_slice(&q);
        x[l.engines..l.engines + l.n_engines].fill(throttle);
        x
    }

    /// Elastic displacement/rotation `Σᵢ φᵢ ηᵢ` at a point given its per-mode shapes.
    pub fn elastic_at(&self, shapes: &[[f64; 6]], x: &[f64]) -> [f64; 6] {
        let l = &self.layout;
        let mut d = [0.0; 6];
        for (i, s) in shapes.iter().enumerate().take(l.n_modes) {
            let eta = x[l.eta + i];
            for a in 0..6 {
                d[a] += s[a] * eta;
            }
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use crate::config::AircraftConfig;
    use crate::model::{FlexibleAircraft, ModelOptions};

    /// A NaN or infinity anywhere in the state (the eight-lane chunks and the remainder) is
    /// reported at its index; the largest finite, subnormal and signed-zero values are not.
    #[test]
    fn check_state_finds_every_non_finite_value() {
        let cfg = AircraftConfig::default_aircraft();
        let m = FlexibleAircraft::new(&cfg, 0.6, ModelOptions::default()).unwrap();
        let x0 = m.level_state(3700.0, 196.0, 0.05, 0.05, 0.6);
        assert_eq!(m.check_state(&x0), None);
        let n = x0.len();
        for i in [0, 7, 8, n / 2, n - 1] {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut x = x0.clone();
                x[i] = bad;
                let (j, v, why) = m.check_state(&x).expect("caught");
                assert_eq!((j, why), (i, "not finite"));
                assert!(v.is_nan() == bad.is_nan());
            }
        }
        let l = m.layout;
        let mut x = x0.clone();
        x[l.aero] = f64::MAX;
        x[l.aero + 1] = f64::MIN_POSITIVE / 4.0;
        x[l.aero + 2] = -0.0;
        assert_eq!(m.check_state(&x), None);
    }
}
