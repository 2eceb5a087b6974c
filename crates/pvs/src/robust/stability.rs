//! Stability of a sampled loop by the Nyquist criterion, and its return-difference margin.
//!
//! A loop broken at one point with loop transfer `L(z)` has `Z_out = P_out − N` closed-loop
//! poles outside the unit circle, where `P_out` is the number of open-loop poles outside (the
//! aircraft + FCS in its roll-rate-command branch has one just outside, `|z| ≈ 1.00002`: the
//! bank angle integrates the commanded rate and the spiral is neutral; the pilot models of a
//! valid box and the display delay have none) and `N` the number of counter-clockwise
//! encirclements of the origin by `f(z) = det(I + L(z))` as `z` goes once round the unit circle
//! (the argument principle on the exterior of the unit circle; `f(∞)` is finite and non-zero).
//! `f(z̄) = f(z)̄` for a real system, so `N = Δ arg f / π` along the upper half, from `z = 1`
//! (`ω = 0`) to `z = −1` (`ω = π/T`), on the grid of [`StabilityGrid`].
//!
//! The phase increment between neighbouring grid points is taken in `(−π, π]`; it is only
//! trustworthy when small, so an increment larger than [`MAX_PHASE_STEP_RAD`] marks the result
//! *unresolved* (the caller then decides by the closed loop's eigenvalues).
//!
//! The margin is `m = min_ω σ_min(I + L(e^{jωT}))`, the distance of the return difference from
//! singularity: every perturbation `Δ` at the loop break with `σ̄(Δ) < m` (relative to the
//! loop, `L → L + Δ`) leaves the loop stable. For a SISO loop `m` is the least distance of the
//! Nyquist plot from −1, and guarantees gain margins `[1/(1+m), 1/(1−m)]` and a phase margin
//! `2 asin(m/2)`.

use lti::Complex;
use serde::Serialize;

/// Largest trusted phase step of `det(I + L)` between two grid points (rad).
pub const MAX_PHASE_STEP_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// Frequencies of the Nyquist test: `n` log-spaced points from `lo` to `0.999 π/T` (rad/s),
/// plus 17 points `ω_p + k σ_p / 2`, `k = −8 … 8`, across each lightly damped resonance
/// `(ω_p, σ_p)` of the plant (where the phase of `det(I + L)` turns by up to π within a few
/// `σ_p`). `ω = 0` itself is left out: the aircraft's altitude integrator sits at `z = 1` (hidden
/// from the loop, but it makes `zI − A` singular there); the sweep starts at `lo` on what is,
/// to within the phase there, the real axis.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityGrid {
    /// The frequencies, ascending (rad/s).
    pub omega_rad_s: Vec<f64>,
}

impl StabilityGrid {
    /// `n` log-spaced points from `lo_rad_s` to `0.999 π/dt`, plus the points across each
    /// `(ω_p, σ_p)` of `resonances` (see the type's docs) inside that range.
    pub fn new(dt: f64, lo_rad_s: f64, n: usize, resonances: &[(f64, f64)]) -> Self {
        let hi = 0.999 * std::f64::consts::PI / dt;
        let mut omega_rad_s = lti::logspace(lo_rad_s, hi, n);
        for &(w, s) in resonances {
            let h = 0.5 * s.abs().max(1e-4 * w);
            for k in -8..=8 {
                let x = w + k as f64 * h;
                if x > lo_rad_s && x < hi {
                    omega_rad_s.push(x);
                }
            }
        }
        omega_rad_s.sort_by(f64::total_cmp);
        omega_rad_s.dedup();
        Self { omega_rad_s }
    }
}

/// The outcome of the Nyquist test of one loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopStability {
    /// Number of closed-loop poles outside the unit circle implied by the winding number
    /// (`P_out − N`; 0 = stable).
    pub unstable_poles: i64,
    /// Whether every phase step was below [`MAX_PHASE_STEP_RAD`] (else the count is not to be
    /// trusted).
    pub resolved: bool,
    /// `min_ω σ_min(I + L)` over the grid (see the module docs).
    pub margin: f64,
    /// The frequency of that minimum (rad/s).
    pub margin_omega_rad_s: f64,
}

impl LoopStability {
    /// Stable and resolved.
    pub fn is_stable(&self) -> bool {
        self.resolved && self.unstable_poles == 0
    }
}

/// `σ_min` and `det` of a 2×2 complex matrix: `σ_max² = t/2 + √(t²/4 − |det|²)` with
/// `t = ‖M‖_F²`, `σ_min = |det|/σ_max`.
pub fn sigma_min_det_2x2(m: &nalgebra::Matrix2<Complex>) -> (f64, Complex) {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let t = m.iter().map(|z| z.norm_sqr()).sum::<f64>();
    let ad = det.norm();
    let smax = (0.5 * t + (0.25 * t * t - ad * ad).max(0.0).sqrt()).sqrt();
    (if smax > 0.0 { ad / smax } else { 0.0 }, det)
}

/// The angle of `d` from the nearest real half-axis, in `[−π/2, π/2]`.
fn from_real(d: Complex) -> f64 {
    let a = d.arg();
    if d.re >= 0.0 {
        a
    } else {
        a - a.signum() * std::f64::consts::PI
    }
}

/// Most extra evaluations one test may spend bisecting large phase steps.
pub const MAX_BISECTIONS: usize = 32;

/// Run the test on `grid` for a loop with `open_loop_unstable` open-loop poles outside the unit
/// circle: `f(i)` returns `(det(I + L), σ_min(I + L))` at `grid.omega_rad_s[i]`, `f_at(ω)` the
/// same at any `ω` (used to bisect a phase step larger than [`MAX_PHASE_STEP_RAD`], at most
/// [`MAX_BISECTIONS`] times and 10 levels deep; beyond that the result is unresolved). A
/// non-finite value marks the result unresolved.
pub fn assess(
    grid: &StabilityGrid,
    open_loop_unstable: usize,
    mut f: impl FnMut(usize) -> (Complex, f64),
    mut f_at: impl FnMut(f64) -> (Complex, f64),
) -> LoopStability {
    let mut prev: Option<(f64, Complex)> = None;
    let mut total = 0.0;
    let mut resolved = true;
    let mut budget = MAX_BISECTIONS;
    let (mut margin, mut at) = (f64::INFINITY, 0.0);
    for (i, &w) in grid.omega_rad_s.iter().enumerate() {
        let (d, s) = f(i);
        if !(d.re.is_finite() && d.im.is_finite() && s.is_finite()) || d.norm() == 0.0 {
            resolved = false;
            continue;
        }
        if s < margin {
            margin = s;
            at = w;
        }
        match prev {
            Some((wp, p)) => {
                let step = (d / p).arg();
                if step.abs() <= MAX_PHASE_STEP_RAD {
                    total += step;
                } else {
                    let mut extra = |x: f64| {
                        let (dx, sx) = f_at(x);
                        if sx < margin {
                            margin = sx;
                            at = x;
                        }
                        dx
                    };
                    match bisect(wp, p, w, d, 10, &mut budget, &mut extra) {
                        Some(v) => total += v,
                        None => {
                            resolved = false;
                            total += step;
                        }
                    }
                }
            }
            // the sweep starts on the real axis (f(1) is real; at ω = lo nearly so)
            None => total += from_real(d),
        }
        prev = Some((w, d));
    }
    // close the half-sweep on the real axis at z = −1 (f real there)
    if let Some((_, p)) = prev {
        total -= from_real(p);
    }
    LoopStability {
        unstable_poles: open_loop_unstable as i64 - (total / std::f64::consts::PI).round() as i64,
        resolved,
        margin,
        margin_omega_rad_s: at,
    }
}

/// Phase change of `det` from `(wa, da)` to `(wb, db)` by bisection until every step is below
/// [`MAX_PHASE_STEP_RAD`]; `None` when the depth or the budget runs out.
fn bisect(
    wa: f64,
    da: Complex,
    wb: f64,
    db: Complex,
    depth: usize,
    budget: &mut usize,
    f: &mut impl FnMut(f64) -> Complex,
) -> Option<f64> {
    let step = (db / da).arg();
    if step.abs() <= MAX_PHASE_STEP_RAD {
        return Some(step);
    }
    if depth == 0 || *budget == 0 {
        return None;
    }
    *budget -= 1;
    let wm = 0.5 * (wa + wb);
    let dm = f(wm);
    if !(dm.re.is_finite() && dm.im.is_finite()) || dm.norm() == 0.0 {
        return None;
    }
    Some(
        bisect(wa, da, wm, dm, depth - 1, budget, f)?
            + bisect(wm, dm, wb, db, depth - 1, budget, f)?,
    )
}
