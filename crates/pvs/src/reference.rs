//! The reference trajectory a pilot-in-the-loop flight follows: the point-mass solution of a
//! trajectory task (10 ms samples of position, speed, heading, flight-path angle, bank, lift
//! coefficient, throttle and load factor) with the radius of the tunnel around it.

use crate::error::PvsError;
use trajectory::Sample;

/// Tunnel radius `R_circ` (m) when the task names none (the paper's tasks use 200 m).
pub const DEFAULT_TUNNEL_RADIUS_M: f64 = 200.0;

/// A reference trajectory (SI, NED, time from 0).
#[derive(Debug, Clone)]
pub struct Reference {
    /// Task name (`a`, `b`, a file's stem).
    pub name: String,
    /// Samples, times strictly increasing from 0.
    pub samples: Vec<Sample>,
    /// Tunnel radius `R_circ` around the path (m).
    pub tunnel_radius_m: f64,
}

impl Reference {
    /// A reference from samples; errors if there are fewer than two, the first is not at
    /// `t = 0`, times do not increase, a value is not finite, or the radius is not > 0.
    pub fn new(
        name: impl Into<String>,
        samples: Vec<Sample>,
        tunnel_radius_m: f64,
    ) -> Result<Self, PvsError> {
        let bad = |m: String| Err(PvsError::Reference(m));
        if samples.len() < 2 {
            return bad("needs at least two samples".into());
        }
        if samples[0].t_s != 0.0 {
            return bad(format!(
                "the first sample is at t = {} s, not 0",
                samples[0].t_s
            ));
        }
        for (i, s) in samples.iter().enumerate() {
            if !s.values().iter().all(|x| x.is_finite()) {
                return bad(format!("sample {}: values must be finite", i + 1));
            }
            if i > 0 && s.t_s <= samples[i - 1].t_s {
                return bad(format!("sample {}: t_s must increase", i + 1));
            }
        }
        if !(tunnel_radius_m.is_finite() && tunnel_radius_m > 0.0) {
            return Err(PvsError::Setting {
                field: "tunnel_radius_m",
                value: tunnel_radius_m,
                allowed: "> 0 m",
            });
        }
        Ok(Self {
            name: name.into(),
            samples,
            tunnel_radius_m,
        })
    }

    /// The reference of a solved task, with the task's tunnel radius (its obstacle's `R_circ`,
    /// else [`DEFAULT_TUNNEL_RADIUS_M`]).
    pub fn of_solution(sol: &trajectory::Solution) -> Result<Self, PvsError> {
        let r = sol
            .task
            .obstacle
            .as_ref()
            .map_or(DEFAULT_TUNNEL_RADIUS_M, |o| o.tunnel_radius_m);
        Self::new(sol.task.name.clone(), sol.samples.clone(), r)
    }

    /// Duration `t_f` (s).
    pub fn duration_s(&self) -> f64 {
        self.samples[self.samples.len() - 1].t_s
    }

    /// The first sample (the trim point of the flight).
    pub fn start(&self) -> &Sample {
        &self.samples[0]
    }

    /// The sample at `t_s` by linear interpolation (held beyond the ends); angles are
    /// interpolated as they are (headings are continuous along a solved path).
    pub fn at(&self, t_s: f64) -> Sample {
        let s = &self.samples;
        let n = s.len();
        if t_s <= s[0].t_s {
            return s[0];
        }
        if t_s >= s[n - 1].t_s {
            return s[n - 1];
        }
        let j = s.partition_point(|x| x.t_s <= t_s).clamp(1, n - 1) - 1;
        let (a, b) = (&s[j], &s[j + 1]);
        let w = (t_s - a.t_s) / (b.t_s - a.t_s);
        let l = |x: f64, y: f64| x + w * (y - x);
        Sample {
            t_s,
            p_m: std::array::from_fn(|k| l(a.p_m[k], b.p_m[k])),
            va_mps: l(a.va_mps, b.va_mps),
            chi_rad: l(a.chi_rad, b.chi_rad),
            gamma_rad: l(a.gamma_rad, b.gamma_rad),
            throttle: l(a.throttle, b.throttle),
            cl: l(a.cl, b.cl),
            mu_rad: l(a.mu_rad, b.mu_rad),
            nz: l(a.nz, b.nz),
        }
    }

    /// Largest and smallest load factor of the reference (g).
    pub fn nz_range(&self) -> (f64, f64) {
        self.samples
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), s| {
                (hi.max(s.nz), lo.min(s.nz))
            })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A level, straight reference at 195 m/s and 3660 m for `tf` s, every 10 ms.
    pub fn straight(tf: f64) -> Reference {
        let n = (tf / 0.01).round() as usize;
        let samples = (0..=n)
            .map(|k| {
                let t = k as f64 * 0.01;
                Sample {
                    t_s: t,
                    p_m: [195.0 * t, 0.0, -3660.0],
                    va_mps: 195.0,
                    chi_rad: 0.0,
                    gamma_rad: 0.0,
                    throttle: 0.3,
                    cl: 0.35,
                    mu_rad: 0.0,
                    nz: 1.0,
                }
            })
            .collect();
        Reference::new("straight", samples, 200.0).unwrap()
    }

    #[test]
    fn interpolates_and_holds() {
        let r = straight(2.0);
        let s = r.at(0.505);
        assert!((s.p_m[0] - 195.0 * 0.505).abs() < 1e-9);
        assert_eq!(r.at(5.0).t_s, 2.0);
        assert_eq!(r.at(-1.0).t_s, 0.0);
        assert_eq!(r.nz_range(), (1.0, 1.0));
    }

    #[test]
    fn bad_samples_are_named() {
        let mut s = straight(0.05).samples;
        s[2].t_s = s[1].t_s;
        let e = Reference::new("x", s, 200.0).unwrap_err().to_string();
        assert!(e.contains("sample 3"), "{e}");
        let e = Reference::new("x", straight(0.05).samples, 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("tunnel_radius_m"), "{e}");
    }
}
