//! Gust fields seen by the aircraft: the air-mass velocity at a time and an Earth-fixed point.
//!
//! Every aerodynamic strip asks for the gust at its own position, so a gust front reaches the
//! nose, the wing and the tail at different times (gust penetration). The atmosphere crate
//! (`atmos`) describes frozen turbulence and discrete gusts as functions of the distance flown
//! through the air mass, `s`; [`FrozenPathGust`] and [`DiscreteGustField`] place such a field
//! along a straight line through the air mass (Taylor's frozen-turbulence hypothesis): a point at
//! NED position `p` sees the field at `s = (p − p₀)·d`, `d` the unit path direction.

/// An air-mass velocity field (NED, m/s) as a function of time (s) and NED position (m).
pub trait GustField {
    /// Air-mass (gust) velocity `[N, E, D]` (m/s) at time `t_s` and NED position `pos_ned_m`.
    /// An up-gust has a negative D component.
    fn velocity_ned(&self, t_s: f64, pos_ned_m: [f64; 3]) -> [f64; 3];

    /// `true` if the field is zero everywhere and always (still air): the model then skips the
    /// per-element gust evaluation.
    fn is_calm(&self) -> bool {
        false
    }

    /// `true` if the field is zero at time `t_s` at every point within `radius_m` (m) of
    /// `centre_ned_m` (NED, m): the model then skips the per-element evaluation while the whole
    /// aircraft is clear of a discrete gust. The default, [`Self::is_calm`], is always correct.
    fn is_zero_near(&self, _t_s: f64, _centre_ned_m: [f64; 3], _radius_m: f64) -> bool {
        self.is_calm()
    }
}

/// Still air.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoGust;

impl GustField for NoGust {
    #[inline]
    fn velocity_ned(&self, _t_s: f64, _pos_ned_m: [f64; 3]) -> [f64; 3] {
        [0.0; 3]
    }

    fn is_calm(&self) -> bool {
        true
    }
}

/// Straight path through the air mass: origin `p₀` (NED, m) and heading `ψ` (rad from North),
/// level; unit direction `d = (cos ψ, sin ψ, 0)`.
#[derive(Debug, Clone, Copy)]
pub struct PathLine {
    origin_ned_m: [f64; 3],
    heading_rad: f64,
    /// `(sin ψ, cos ψ)`, computed once.
    sin_cos: (f64, f64),
}

impl PathLine {
    /// The line through `origin_ned_m` (m) with heading `heading_rad` (rad, clockwise from North).
    pub fn new(origin_ned_m: [f64; 3], heading_rad: f64) -> Self {
        Self {
            origin_ned_m,
            heading_rad,
            sin_cos: heading_rad.sin_cos(),
        }
    }

    /// Where `s = 0` (NED, m).
    pub fn origin_ned_m(&self) -> [f64; 3] {
        self.origin_ned_m
    }

    /// Heading (rad, clockwise from North).
    pub fn heading_rad(&self) -> f64 {
        self.heading_rad
    }

    /// `s = (p − p₀)·d` (m).
    #[inline]
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        let (s, c) = self.sin_cos;
        (p[0] - self.origin_ned_m[0]) * c + (p[1] - self.origin_ned_m[1]) * s
    }

    /// `true` if every point within `radius_m` of `centre_ned_m` has its path distance `s`
    /// outside `[s0, s1]`. Because `d` is a unit vector, `|s(p) − s(c)| ≤ |p − c|`; the radius
    /// is widened by `1e−9` relative plus 1 mm so that rounding in the callers' positions cannot
    /// put a point inside.
    #[inline]
    pub fn clear_of(&self, centre_ned_m: [f64; 3], radius_m: f64, s0: f64, s1: f64) -> bool {
        let s = self.distance(centre_ned_m);
        let r = radius_m * (1.0 + 1e-9) + 1e-3;
        s + r < s0 || s - r > s1
    }

    /// Path-axis velocity `[u along, v right, w down]` to NED.
    #[inline]
    pub fn to_ned(&self, uvw: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.sin_cos;
        [uvw[0] * c - uvw[1] * s, uvw[0] * s + uvw[1] * c, uvw[2]]
    }
}

/// Frozen turbulence (`atmos::FrozenField`, path axes u, v, w) laid along a [`PathLine`].
/// Outside a non-periodic field the gust is taken as zero (the field should cover the run).
#[derive(Debug, Clone)]
pub struct FrozenPathGust {
    /// The sampled field.
    pub field: atmos::FrozenField,
    /// Where it lies in the air mass.
    pub path: PathLine,
}

impl GustField for FrozenPathGust {
    fn velocity_ned(&self, _t_s: f64, pos_ned_m: [f64; 3]) -> [f64; 3] {
        match self.field.velocity(self.path.distance(pos_ned_m)) {
            Ok(g) => self.path.to_ned(g.to_array()),
            Err(_) => [0.0; 3],
        }
    }
}

/// A CS 25.341(a) 1 − cos vertical gust (`atmos::DiscreteGust`, up-gust positive) laid along a
/// [`PathLine`], starting at `s = 0`.
#[derive(Debug, Clone, Copy)]
pub struct DiscreteGustField {
    /// The gust (gradient `H`, amplitude in TAS).
    pub gust: atmos::cs25::DiscreteGust,
    /// Where it lies in the air mass.
    pub path: PathLine,
}

impl GustField for DiscreteGustField {
    fn velocity_ned(&self, _t_s: f64, pos_ned_m: [f64; 3]) -> [f64; 3] {
        let up = self.gust.velocity_tas_mps(self.path.distance(pos_ned_m));
        [0.0, 0.0, -up]
    }

    /// Zero outside `0 ≤ s ≤ 2H` (the support of `atmos::cs25::DiscreteGust::shape`); the field
    /// is frozen in space, so the time does not enter.
    fn is_zero_near(&self, _t_s: f64, centre_ned_m: [f64; 3], radius_m: f64) -> bool {
        self.path
            .clear_of(centre_ned_m, radius_m, 0.0, 2.0 * self.gust.h_m)
    }
}

/// A vertical 1 − cos gust of amplitude `w_up_mps` (m/s, up positive) and gradient `h_m` starting at
/// `s = 0` of `path` — a self-contained discrete gust for tests and scripted inputs.
#[derive(Debug, Clone, Copy)]
pub struct OneMinusCosine {
    /// Peak up-gust (m/s).
    pub w_up_mps: f64,
    /// Gust gradient `H` (m): distance to the peak.
    pub h_m: f64,
    /// Where it lies in the air mass.
    pub path: PathLine,
}

impl GustField for OneMinusCosine {
    fn velocity_ned(&self, _t_s: f64, pos_ned_m: [f64; 3]) -> [f64; 3] {
        let s = self.path.distance(pos_ned_m);
        let up = if (0.0..=2.0 * self.h_m).contains(&s) {
            0.5 * self.w_up_mps * (1.0 - (std::f64::consts::PI * s / self.h_m).cos())
        } else {
            0.0
        };
        [0.0, 0.0, -up]
    }

    /// Zero outside `0 ≤ s ≤ 2H`; the field is frozen in space, so the time does not enter.
    fn is_zero_near(&self, _t_s: f64, centre_ned_m: [f64; 3], radius_m: f64) -> bool {
        self.path
            .clear_of(centre_ned_m, radius_m, 0.0, 2.0 * self.h_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_near_means_zero_at_every_point_of_the_ball() {
        let g = OneMinusCosine {
            w_up_mps: 5.0,
            h_m: 100.0,
            path: PathLine::new([2000.0, 50.0, 0.0], 0.3),
        };
        let r = 40.0;
        let mut seen = [false; 2];
        for i in 0..400 {
            // Centres along the path before, inside and after the gust.
            let s = -100.0 + i as f64 * 1.0;
            let c = [2000.0 + s * 0.3f64.cos(), 50.0 + s * 0.3f64.sin(), -3000.0];
            let clear = g.is_zero_near(0.0, c, r);
            seen[clear as usize] = true;
            if clear {
                for j in 0..200 {
                    let (a, b) = (j as f64 * 0.7, j as f64 * 1.3);
                    let d = [a.cos() * b.sin(), a.sin() * b.sin(), b.cos()];
                    let p = [c[0] + r * d[0], c[1] + r * d[1], c[2] + r * d[2]];
                    assert_eq!(g.velocity_ned(0.0, p)[2], 0.0, "s {s}");
                }
            } else {
                // Not clear: some point of the ball is within the gust's extent.
                assert!(s + r >= -1e-3 && s - r <= 200.0 + 1e-3, "s {s}");
            }
        }
        assert_eq!(seen, [true, true]);
        assert!(!NoGust.is_calm() || NoGust.is_zero_near(0.0, [0.0; 3], 1e9));
    }
}
