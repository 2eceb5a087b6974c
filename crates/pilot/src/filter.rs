//! The pilot model of one axis discretised with a zero-order hold, for fast, allocation-free
//! filter passes: the model stick from measured `r`, `e`, `ė` histories (what output-error
//! identification evaluates ~10⁵ times) and, both axes side by side, the pilot inside the task
//! simulation ([`DualAxisStep`]).

use crate::model::{axis_matrices, AXIS_STATES, A_ROW_COLUMNS, B_ROW_INPUTS, C_COLUMNS};
use crate::params::AxisParams;
use nalgebra::{SMatrix, SVector};

/// `(e^(A dt), ∫₀^dt e^(A s) ds B, C)` of Eq. 23 from `exp([[A, B], [0, 0]] dt)`, as computed.
fn zoh(p: &AxisParams, dt: f64) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 3>, SMatrix<f64, 1, 9>) {
    let (a, b, c) = axis_matrices(p);
    let mut m = SMatrix::<f64, 12, 12>::zeros();
    m.fixed_view_mut::<9, 9>(0, 0).copy_from(&(a * dt));
    m.fixed_view_mut::<9, 3>(0, 9).copy_from(&(b * dt));
    let e = m.exp();
    (
        e.fixed_view::<9, 9>(0, 0).into_owned(),
        e.fixed_view::<9, 3>(0, 9).into_owned(),
        c,
    )
}

/// Eq. 23 of one axis discretised (ZOH, sample time `dt`) in fixed-size matrices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteAxis {
    /// `Ad = e^(A dt)`.
    pub a: SMatrix<f64, 9, 9>,
    /// `Bd = ∫₀^dt e^(A s) ds B`.
    pub b: SMatrix<f64, 9, 3>,
    /// `C` (stick = C x).
    pub c: SMatrix<f64, 1, 9>,
    /// Sample time, s.
    pub dt: f64,
}

impl DiscreteAxis {
    /// Discretise the axis model: `exp([[A, B], [0, 0]] dt)` on a 12×12 fixed-size matrix
    /// (nalgebra scaling-and-squaring Padé; no heap allocation). The Padé solve leaves
    /// rounding noise (~1e-16) in blocks that are exactly zero in `e^(A dt)`
    /// ([`A_ROW_COLUMNS`], [`B_ROW_INPUTS`]); those entries are set to zero.
    pub fn new(p: &AxisParams, dt: f64) -> Self {
        let (mut a, mut b, c) = zoh(p, dt);
        for i in 0..AXIS_STATES {
            let (lo, hi) = A_ROW_COLUMNS[i];
            (0..9)
                .filter(|j| !(lo..hi).contains(j))
                .for_each(|j| a[(i, j)] = 0.0);
            let (lo, hi) = B_ROW_INPUTS[i];
            (0..3)
                .filter(|j| !(lo..hi).contains(j))
                .for_each(|j| b[(i, j)] = 0.0);
        }
        Self { a, b, c, dt }
    }

    /// Stick output of state `x`.
    #[inline]
    pub fn output(&self, x: &SVector<f64, 9>) -> f64 {
        (self.c * x)[0]
    }

    /// Advance `x` one sample with inputs `u = [r, e, ė]` (rad, rad, rad/s).
    #[inline]
    pub fn advance(&self, x: &mut SVector<f64, 9>, u: &SVector<f64, 3>) {
        *x = self.a * *x + self.b * u;
    }

    /// Model stick `δ_m[k]` for measured histories (all the same length as `out`), from a zero
    /// initial state: `δ_m[k] = C x[k]`, `x[k+1] = Ad x[k] + Bd [r[k], e[k], ė[k]]`.
    /// Pass `r = None` for a compensatory task (no feed-forward input). No allocation.
    pub fn filter(&self, r: Option<&[f64]>, e: &[f64], edot: &[f64], out: &mut [f64]) {
        let n = out
            .len()
            .min(e.len())
            .min(edot.len())
            .min(r.map_or(usize::MAX, <[f64]>::len));
        let mut x = SVector::<f64, 9>::zeros();
        for k in 0..n {
            out[k] = self.output(&x);
            let rk = r.map_or(0.0, |r| r[k]);
            self.advance(&mut x, &SVector::<f64, 3>::new(rk, e[k], edot[k]));
        }
    }
}

/// The pitch and roll pilots of [`DiscreteAxis`] advanced together, as the task simulation
/// needs them: every coefficient holds the pitch and the roll value side by side (two lanes,
/// one vector operation for both axes), and only the structurally non-zero blocks of Eq. 23
/// are visited ([`A_ROW_COLUMNS`], [`B_ROW_INPUTS`], [`C_COLUMNS`]; 67 of the 117
/// multiply-adds of a dense step, 46 without the feed-forward path). Each lane computes
/// `x ← Ad x + Bd u` in the same order as [`DiscreteAxis::advance`], so the two agree exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct DualAxisStep {
    a: [[[f64; 2]; AXIS_STATES]; AXIS_STATES],
    b: [[[f64; 2]; 3]; AXIS_STATES],
    c: [[f64; 2]; AXIS_STATES],
    x: [[f64; 2]; AXIS_STATES],
}

impl DualAxisStep {
    /// Both axes from their discretisations (lane 0 pitch, lane 1 roll), state zero.
    pub fn new(pitch: &DiscreteAxis, roll: &DiscreteAxis) -> Self {
        let mut s = Self {
            a: [[[0.0; 2]; AXIS_STATES]; AXIS_STATES],
            b: [[[0.0; 2]; 3]; AXIS_STATES],
            c: [[0.0; 2]; AXIS_STATES],
            x: [[0.0; 2]; AXIS_STATES],
        };
        for (l, d) in [pitch, roll].into_iter().enumerate() {
            for i in 0..AXIS_STATES {
                for j in 0..AXIS_STATES {
                    s.a[i][j][l] = d.a[(i, j)];
                }
                for j in 0..3 {
                    s.b[i][j][l] = d.b[(i, j)];
                }
                s.c[i][l] = d.c[(0, i)];
            }
        }
        s
    }

    /// Sticks `[pitch, roll] = C x` (before remnant and saturation).
    #[inline]
    pub fn output(&self) -> [f64; 2] {
        let (lo, hi) = C_COLUMNS;
        let mut y = [0.0; 2];
        for (c, x) in self.c[lo..hi].iter().zip(&self.x[lo..hi]) {
            lanes_mul_add(&mut y, c, x);
        }
        y
    }

    /// Advance one sample with inputs `u[k] = [pitch, roll]` of `[r, e, ė]`. With
    /// `FEEDFORWARD = false` the feed-forward states and the `r` input are skipped: they are
    /// then zero (zero initial state, `r = 0`), so the result is the same.
    #[inline]
    pub fn advance<const FEEDFORWARD: bool>(&mut self, u: [[f64; 2]; 3]) {
        let x = [
            self.row::<0, FEEDFORWARD>(&u),
            self.row::<1, FEEDFORWARD>(&u),
            self.row::<2, FEEDFORWARD>(&u),
            self.row::<3, FEEDFORWARD>(&u),
            self.row::<4, FEEDFORWARD>(&u),
            self.row::<5, FEEDFORWARD>(&u),
            self.row::<6, FEEDFORWARD>(&u),
            self.row::<7, FEEDFORWARD>(&u),
            self.row::<8, FEEDFORWARD>(&u),
        ];
        self.x = x;
    }

    /// Row `I` of `Ad x + Bd u`, both lanes. The column and input ranges are constants of
    /// `I`, so the loops unroll completely.
    #[inline(always)]
    fn row<const I: usize, const FEEDFORWARD: bool>(&self, u: &[[f64; 2]; 3]) -> [f64; 2] {
        let (first_state, first_input) = if FEEDFORWARD { (0, 0) } else { (2, 1) };
        let (lo, hi) = A_ROW_COLUMNS[I];
        let lo = lo.max(first_state);
        let mut ax = [0.0; 2];
        for (a, x) in self.a[I][lo..hi].iter().zip(&self.x[lo..hi]) {
            lanes_mul_add(&mut ax, a, x);
        }
        let (lo, hi) = B_ROW_INPUTS[I];
        let lo = lo.max(first_input);
        let mut bu = [0.0; 2];
        for (b, u) in self.b[I][lo..hi].iter().zip(&u[lo..hi]) {
            lanes_mul_add(&mut bu, b, u);
        }
        [ax[0] + bu[0], ax[1] + bu[1]]
    }
}

/// `acc ← acc + a ⊙ x` on both lanes.
#[inline(always)]
fn lanes_mul_add(acc: &mut [f64; 2], a: &[f64; 2], x: &[f64; 2]) {
    acc[0] += a[0] * x[0];
    acc[1] += a[1] * x[1];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PilotParams;

    /// Two pilots unlike the typical one (the roll axis with longer lags and a faster
    /// neuromuscular system) so that the lanes hold different numbers.
    fn pilots() -> (AxisParams, AxisParams) {
        let p = PilotParams::typical();
        let mut roll = p.roll;
        roll.tau_s *= 1.4;
        roll.tau_l_s *= 0.6;
        roll.tau_if_s *= 1.8;
        roll.omega_n_rad_s *= 1.3;
        (p.pitch, roll)
    }

    #[test]
    fn structural_zeros_of_the_discretisation_are_rounding_only() {
        let (pitch, roll) = pilots();
        for (p, dt) in [(pitch, 0.01), (roll, 0.01), (pitch, 0.05)] {
            let (a, b, _) = zoh(&p, dt);
            let b_max = b.amax();
            let mut outside = 0.0f64;
            for i in 0..AXIS_STATES {
                let (lo, hi) = A_ROW_COLUMNS[i];
                for j in (0..9).filter(|j| !(lo..hi).contains(j)) {
                    outside = outside.max(a[(i, j)].abs());
                }
                let (lo, hi) = B_ROW_INPUTS[i];
                for j in (0..3).filter(|j| !(lo..hi).contains(j)) {
                    outside = outside.max(b[(i, j)].abs() / b_max);
                }
            }
            // e^(A dt) has entries of order 1; what lies outside the pattern is Padé rounding
            assert!(outside < 1e-13, "{outside:e}");
        }
    }

    #[test]
    fn dual_step_equals_two_single_axis_steps() {
        let (pitch, roll) = pilots();
        let (dp, dr) = (
            DiscreteAxis::new(&pitch, 0.01),
            DiscreteAxis::new(&roll, 0.01),
        );
        for feedforward in [true, false] {
            let mut dual = DualAxisStep::new(&dp, &dr);
            let (mut xp, mut xr) = (SVector::<f64, 9>::zeros(), SVector::<f64, 9>::zeros());
            for k in 0..3000 {
                let t = k as f64 * 0.01;
                let r = if feedforward {
                    [(0.3 * t).sin(), (0.2 * t).cos()]
                } else {
                    [0.0; 2]
                };
                let u = [
                    r,
                    [(1.7 * t).sin(), (2.3 * t).cos()],
                    [(3.1 * t).cos(), -(0.9 * t).sin()],
                ];
                assert_eq!(dual.output(), [dp.output(&xp), dr.output(&xr)], "k = {k}");
                if feedforward {
                    dual.advance::<true>(u);
                } else {
                    dual.advance::<false>(u);
                }
                dp.advance(&mut xp, &SVector::<f64, 3>::new(u[0][0], u[1][0], u[2][0]));
                dr.advance(&mut xr, &SVector::<f64, 3>::new(u[0][1], u[1][1], u[2][1]));
            }
            assert!(dual.output()[0].abs() > 1e-3, "the inputs drive the sticks");
        }
    }
}
