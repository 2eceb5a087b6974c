//! Fixed-step fourth-order Runge–Kutta with the structural oscillators integrated exactly
//! (Lawson's integrating-factor RK4, Lawson, SIAM J. Numer. Anal. 4(3), 1967; Hochbruck &
//! Ostermann, Acta Numerica 19, 2010, §2.3), quaternion re-normalisation after each step and
//! divergence detection.
//!
//! The state is split into linear oscillator pairs `(yᵢ, ẏᵢ)` with `ÿᵢ + 2ζᵢωᵢẏᵢ + ωᵢ²yᵢ = Nᵢ(t, x)`
//! — the modal equations — and everything else. Write `ẋ = L x + N(t, x)` with `L` the
//! block-diagonal oscillator matrix (zero outside the pairs) and `E(τ) = e^{Lτ}`. One step is
//!
//! ```text
//! K₁ = N(tₙ, xₙ)
//! K₂ = N(tₙ + h/2, E(h/2)(xₙ + h/2 K₁))
//! K₃ = N(tₙ + h/2, E(h/2) xₙ + h/2 K₂)
//! K₄ = N(tₙ + h, E(h) xₙ + h E(h/2) K₃)
//! xₙ₊₁ = E(h) xₙ + h/6 [E(h) K₁ + 2 E(h/2)(K₂ + K₃) + K₄]
//! ```
//!
//! Outside the oscillator pairs `E = 1` and this is the classical RK4 (Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §II.1); with no oscillators declared it is exactly classical RK4. Inside the
//! pairs the free oscillation is propagated exactly: an undamped, unforced mode keeps its energy
//! `½(ẏ² + ω²y²)` to rounding at any step, where classical RK4 would lose `(ωh)⁶/72` of it per
//! step (1.7e−5 over 10 s for an 18.4 rad/s mode at 5 ms). The forcing `N` (aerodynamic and
//! thrust generalised forces) is integrated to fourth order as before.
//!
//! The scratch vectors are allocated once; a step does not allocate.

#![allow(clippy::needless_range_loop)] // index loops over several equal-length vectors

use crate::error::AircraftError;
use nalgebra::Matrix2;

/// A linear oscillator `ÿ + 2ζωẏ + ω²y = N` held in two states of the vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillator {
    /// Index of `y`.
    pub pos: usize,
    /// Index of `ẏ`.
    pub vel: usize,
    /// Natural frequency `ω` (rad/s, ≥ 0).
    pub omega_rad_s: f64,
    /// Damping ratio `ζ` (≥ 0).
    pub damping_ratio: f64,
}

impl Oscillator {
    /// The 2 × 2 matrix `L = [[0, 1], [−ω², −2ζω]]` acting on `(y, ẏ)`.
    pub fn matrix(&self) -> Matrix2<f64> {
        let w = self.omega_rad_s;
        Matrix2::new(0.0, 1.0, -w * w, -2.0 * self.damping_ratio * w)
    }

    /// The oscillator as a [`LinearBlock`] on `(y, ẏ)`.
    pub fn block(&self) -> LinearBlock {
        LinearBlock {
            a: self.pos,
            b: self.vel,
            l: self.matrix(),
        }
    }
}

/// A first-order system `ẋ = f(t, x)` the integrator can advance.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Write `f(t, x)` into `dx`.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
    /// Called after each step on the new state (e.g. re-normalise a quaternion).
    fn project(&self, _x: &mut [f64]) {}
    /// Check the physical bounds of the state after a step; return the offending state index,
    /// value and reason. The integrators themselves report non-finite values (as "not finite")
    /// before calling this.
    fn check(&self, _x: &[f64]) -> Option<(usize, f64, &'static str)> {
        None
    }
    /// Name of state `i` for error messages.
    fn state_name(&self, i: usize) -> String {
        format!("x{i}")
    }
    /// Diagonal linear part near the state of the last [`Self::rhs`] call, for exponential
    /// methods: `d[i]` such that `∂fᵢ/∂xᵢ ≈ dᵢ` for the fast linear lags (zero for states
    /// without one, the default).
    fn decay_rates(&self, d: &mut [f64]) {
        d.fill(0.0);
    }
    /// Fast linear 2 × 2 blocks near the state of the last [`Self::rhs`] call, for exponential
    /// methods (none by default; replaces the contents of `blocks`).
    fn linear_blocks(&self, blocks: &mut Vec<LinearBlock>) {
        blocks.clear();
    }
}

/// A 2 × 2 block `L` of a system's linear part: `(ẋ_a, ẋ_b) = L (x_a, x_b) + …`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearBlock {
    /// Index of the first state.
    pub a: usize,
    /// Index of the second state.
    pub b: usize,
    /// The block.
    pub l: Matrix2<f64>,
}

/// One oscillator pair with its precomputed propagators `E(h/2)` and `E(h)`.
#[derive(Debug, Clone, Copy)]
struct Pair {
    osc: Oscillator,
    l: Matrix2<f64>,
    half: Matrix2<f64>,
    full: Matrix2<f64>,
}

fn half(p: &Pair) -> &Matrix2<f64> {
    &p.half
}

fn full(p: &Pair) -> &Matrix2<f64> {
    &p.full
}

/// Fixed-step integrating-factor RK4 with preallocated scratch space (see the module docs).
#[derive(Debug, Clone)]
pub struct Rk4 {
    /// Step (s).
    pub dt: f64,
    pairs: Vec<Pair>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Classical RK4 for `n` states with step `dt` (s).
    pub fn new(n: usize, dt: f64) -> Self {
        Self {
            dt,
            pairs: Vec::new(),
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
        }
    }

    /// Integrate the oscillator pairs `osc` exactly (integrating factor); the other states by
    /// classical RK4. Each index may belong to one pair only.
    pub fn with_oscillators(mut self, osc: &[Oscillator]) -> Self {
        let h = self.dt;
        self.pairs = osc
            .iter()
            .map(|o| {
                let l = o.matrix();
                Pair {
                    osc: *o,
                    l,
                    half: (l * (0.5 * h)).exp(),
                    full: (l * h).exp(),
                }
            })
            .collect();
        self
    }

    /// `k ← k − L u` on the oscillator pairs: from `f` to the nonlinear part `N`.
    #[inline]
    fn remove_linear(pairs: &[Pair], u: &[f64], k: &mut [f64]) {
        for p in pairs {
            let (a, b) = (p.osc.pos, p.osc.vel);
            let (ya, yb) = (u[a], u[b]);
            k[a] -= p.l[(0, 0)] * ya + p.l[(0, 1)] * yb;
            k[b] -= p.l[(1, 0)] * ya + p.l[(1, 1)] * yb;
        }
    }

    /// `v ← M v` on every oscillator pair, `M` chosen by `pick`.
    #[inline]
    fn propagate(pairs: &[Pair], pick: fn(&Pair) -> &Matrix2<f64>, v: &mut [f64]) {
        for p in pairs {
            let m = pick(p);
            let (a, b) = (p.osc.pos, p.osc.vel);
            let (va, vb) = (v[a], v[b]);
            v[a] = m[(0, 0)] * va + m[(0, 1)] * vb;
            v[b] = m[(1, 0)] * va + m[(1, 1)] * vb;
        }
    }

    /// Advance `x` from `t` to `t + dt`. On divergence returns [`AircraftError::Diverged`] naming
    /// the time at the end of the step and the state; `x` then holds the diverged state.
    #[inline(always)]
    pub fn step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &mut [f64],
    ) -> Result<(), AircraftError> {
        sys.rhs(t, x, &mut self.k1);
        self.advance(sys, t, x)
    }

    /// [`Self::step`] with `f(t, x)` already evaluated (`f0`), as a multistep method's starter
    /// has it: three more evaluations instead of four.
    #[inline(always)]
    pub fn step_from<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &mut [f64],
        f0: &[f64],
    ) -> Result<(), AircraftError> {
        self.k1.copy_from_slice(f0);
        self.advance(sys, t, x)
    }

    /// The step from `t` with `self.k1 = f(t, x)`.
    #[inline(always)]
    fn advance<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &mut [f64],
    ) -> Result<(), AircraftError> {
        let h = self.dt;
        let pairs = &self.pairs[..];
        // K₁ at xₙ.
        Self::remove_linear(pairs, x, &mut self.k1);
        // K₂ at E(h/2)(xₙ + h/2 K₁).
        for ((t, &xi), &k) in self.tmp.iter_mut().zip(x.iter()).zip(&self.k1) {
            *t = xi + 0.5 * h * k;
        }
        Self::propagate(pairs, half, &mut self.tmp);
        sys.rhs(t + 0.5 * h, &self.tmp, &mut self.k2);
        Self::remove_linear(pairs, &self.tmp, &mut self.k2);
        // K₃ at E(h/2) xₙ + h/2 K₂.
        self.tmp.copy_from_slice(x);
        Self::propagate(pairs, half, &mut self.tmp);
        for (t, &k) in self.tmp.iter_mut().zip(&self.k2) {
            *t += 0.5 * h * k;
        }
        sys.rhs(t + 0.5 * h, &self.tmp, &mut self.k3);
        Self::remove_linear(pairs, &self.tmp, &mut self.k3);
        // K₄ at E(h) xₙ + h E(h/2) K₃ (k4 holds E(h/2) K₃ for a moment).
        self.k4.copy_from_slice(&self.k3);
        Self::propagate(pairs, half, &mut self.k4);
        self.tmp.copy_from_slice(x);
        Self::propagate(pairs, full, &mut self.tmp);
        for (t, &k) in self.tmp.iter_mut().zip(&self.k4) {
            *t += h * k;
        }
        sys.rhs(t + h, &self.tmp, &mut self.k4);
        Self::remove_linear(pairs, &self.tmp, &mut self.k4);
        // xₙ₊₁ = E(h)(xₙ + h/6 K₁) + h/3 E(h/2)(K₂ + K₃) + h/6 K₄.
        for (((xi, &k1), k2), &k3) in x.iter_mut().zip(&self.k1).zip(&mut self.k2).zip(&self.k3) {
            *xi += h / 6.0 * k1;
            *k2 += k3;
        }
        Self::propagate(pairs, full, x);
        Self::propagate(pairs, half, &mut self.k2);
        let mut mark = 0;
        for ((xi, &k2), &k4) in x.iter_mut().zip(&self.k2).zip(&self.k4) {
            *xi = flush_subnormal(*xi + (h / 3.0 * k2 + h / 6.0 * k4));
            mark |= non_finite_mark(*xi);
        }
        finish_step(sys, t + h, x, mark >> 63 != 0)
    }
}

/// `v`, or `±0` if `v` is subnormal (magnitude below the smallest normal `f64`, `2.2e−308`):
/// what both methods do to every new state value.
///
/// States that relax to an exactly zero input (the gust lags outside the gust, the fin's lags in
/// symmetric flight) decay geometrically into the subnormal range and then stay there: near the
/// smallest subnormal, `0.55 · x` rounds back to `x`. Every arithmetic operation on a subnormal
/// operand costs a ~100-cycle microcode assist on x86 processors, which made these few states
/// cost a fifth of the run. The change to the solution is below `2.2e−308` in absolute value per
/// state and step.
///
/// Branch-free, by a mask on the bits: normal, zero and non-finite values are kept, and no
/// arithmetic touches the subnormal. In a loop it vectorises to a compare and an `and` (a
/// conditional store would compile to a masked store, slow on some processors).
#[inline(always)]
pub fn flush_subnormal(v: f64) -> f64 {
    // Kept: `|v|` not below the smallest normal, NaN included.
    let keep = ((v.abs() < f64::MIN_POSITIVE) as u64).wrapping_sub(1);
    f64::from_bits(v.to_bits() & keep)
}

/// Bit 63 of the result is set if and only if `v` is infinite or NaN: such a value has all
/// exponent bits set, and adding one unit of the exponent field (2⁵²) to the exponent bits then
/// carries into bit 63, which no finite value reaches. OR-ed over a state (integer `and`, `add`
/// and `or` only: it vectorises) it tells whether any value is not finite.
#[inline(always)]
pub fn non_finite_mark(v: f64) -> u64 {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    const EXP_ONE: u64 = 1 << 52;
    (v.to_bits() & EXP) + EXP_ONE
}

/// Finish the step to `t_end`: a non-finite value in the new state `x` (looked for only if the
/// method says there may be one, `suspect`), then [`OdeSystem::project`] and
/// [`OdeSystem::check`]; divergence becomes [`AircraftError::Diverged`] naming `t_end` and the
/// state.
#[inline(always)]
pub(super) fn finish_step<S: OdeSystem>(
    sys: &S,
    t_end: f64,
    x: &mut [f64],
    suspect: bool,
) -> Result<(), AircraftError> {
    let bad = match suspect
        .then(|| x.iter().position(|v| !v.is_finite()))
        .flatten()
    {
        Some(i) => Some((i, x[i], "not finite")),
        None => {
            // A finite state stays finite (re-normalising a quaternion, say).
            sys.project(x);
            sys.check(x)
        }
    };
    if let Some((i, value, reason)) = bad {
        return Err(AircraftError::Diverged {
            time_s: t_end,
            state: sys.state_name(i),
            value,
            reason: reason.to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{flush_subnormal, non_finite_mark};

    #[test]
    fn only_subnormals_are_flushed_and_only_non_finite_values_marked() {
        let tiny = f64::MIN_POSITIVE;
        let x = [
            tiny,
            -tiny,
            tiny / 2.0,
            -5e-324,
            0.0,
            -0.0,
            1.0,
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let y = x.map(flush_subnormal);
        assert_eq!(&y[..2], &[tiny, -tiny]);
        assert!(y[2..6].iter().all(|v| *v == 0.0));
        assert_eq!(&y[6..9], &x[6..9]);
        assert!(y[9] == f64::INFINITY && y[10] == f64::NEG_INFINITY && y[11].is_nan());
        for v in x {
            assert_eq!(non_finite_mark(v) >> 63 != 0, !v.is_finite(), "{v}");
        }
    }
}
