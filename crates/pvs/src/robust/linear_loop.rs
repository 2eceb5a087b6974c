//! The linear pilot-vehicle loop of paper Fig. 12: the pilot (Eq. 23 per axis) ⊗ the aircraft
//! + FCS ([`Plant`]), in discrete time at the FCS frame `T` (see [`super`] for the choices).
//!
//! # The interconnection by signal names ([`PilotVehicleLoop::interconnection`])
//!
//! Blocks, all discrete with sample time `T`, joined with [`lti::interconnect`] (through
//! [`aircraft::fcs::connect_discrete`]):
//!
//! * the plant: `pitch_stick, roll_stick → theta_rad, phi_rad, q_rad_s, p_rad_s, nz_pilot`;
//! * per axis `a ∈ {pitch, roll}` the pilot, Eq. 23 discretised with a zero-order hold
//!   ([`pilot::DiscreteAxis`]): `a_r, a_e, a_edot → a_stick` (no feed-through);
//! * the error junctions `a_e_true = a_w − attitude`, `a_edot_true = a_wdot − rate`;
//! * the display delay on each of them, the delay line of [`pilot::task::DelayLine`]:
//!   `y[k] = (1 − f) x[k − n] + f x[k − n − 1]`, `n + f = τ_display/T` (an FIR of `n + 1`
//!   shift states).
//!
//! External inputs `pitch_w, pitch_wdot, roll_w, roll_wdot` (the perceived error and its rate)
//! and `pitch_r, roll_r` (the demand, zero here); outputs `theta_rad, phi_rad, nz_pilot`.
//!
//! # The same loop per frequency ([`PilotVehicleLoop::closed_loop_at`])
//!
//! With `P(z)` of the plant (rows `att = [θ, φ]`, `rate = [q, p]`, `n_z`), the pilots'
//! `k_e,a(z), k_ė,a(z)` (`C (zI − Ad)⁻¹ Bd`, columns `e, ė`), the delay `Dl(z) = (1 − f) z^{−n}
//! + f z^{−n−1}`, `K_e = diag(k_e)`, `K_ė = diag(k_ė)` and `w` at `ω` (so `ẇ = jω w`):
//!
//! ```text
//! u = Dl [K_e (w − P_att u) + K_ė (jω w − P_rate u)]
//! L = Dl (K_e P_att + K_ė P_rate)                  (2×2, loop broken at the sticks)
//! u = (I + L)⁻¹ Dl (K_e + jω K_ė) w,   T_att = P_att (…),   T_nz = P_nz (…)
//! ```
//!
//! The attitude output's singular value is `σ̄(T_att)` (rad/rad), the acceleration output's is
//! `‖T_nz‖₂` (g/rad; a 1×2 row has one). Only the states the error and its rate drive are used
//! (Eq. 23 without the feed-forward states `x_f1, x_f2`, which `e, ė` do not reach: `A` is block
//! lower triangular), a 7×7 complex solve per axis and frequency.

use super::param_box::{ParamBox, FEEDFORWARD};
use super::plant::{Plant, PlantMatrix, PLANT_OUTPUTS, STICKS};
use super::stability::{assess, sigma_min_det_2x2, LoopStability, StabilityGrid};
use super::{Result, RobustError};
use aircraft::fcs::connect_discrete;
use lti::{Complex, DiscreteStateSpace, StateSpace};
use nalgebra::{DMatrix, Matrix2, SMatrix};
use pilot::params::AxisParams;
use pilot::DiscreteAxis;

/// The display (computational) delay of the tasks, s (DESIGN §4.3; [`pilot::TaskSpec`]'s
/// default).
pub const DISPLAY_DELAY_S: f64 = 0.013;

/// Names of the two outputs whose singular values are bounded.
pub const OUTPUT_NAMES: [&str; 2] = ["attitude", "acceleration"];

/// The fractional delay `n + f = delay/dt` of [`pilot::task::DelayLine`].
fn delay_split(delay_s: f64, dt: f64) -> (usize, f64) {
    let steps = delay_s / dt;
    let n = steps.floor() as usize;
    (n, steps - n as f64)
}

/// `Dl(z) = (1 − f) z^{−n} + f z^{−n−1}` at `z = e^{jωT}`.
pub fn display_delay_response(delay_s: f64, dt: f64, omega_rad_s: f64) -> Complex {
    let (n, f) = delay_split(delay_s, dt);
    let zi = Complex::from_polar(1.0, -omega_rad_s * dt);
    zi.powi(n as i32) * ((1.0 - f) + f * zi)
}

/// The delay line as a discrete state-space block `input → output` (see the module docs).
pub fn display_delay_block(delay_s: f64, dt: f64, input: &str, output: &str) -> DiscreteStateSpace {
    let (n, f) = delay_split(delay_s, dt);
    let m = n + 1;
    let mut a = DMatrix::zeros(m, m);
    for i in 1..m {
        a[(i, i - 1)] = 1.0;
    }
    let mut b = DMatrix::zeros(m, 1);
    b[(0, 0)] = 1.0;
    let mut c = DMatrix::zeros(1, m);
    let mut d = DMatrix::zeros(1, 1);
    if n == 0 {
        d[(0, 0)] = 1.0 - f;
    } else {
        c[(0, n - 1)] = 1.0 - f;
    }
    c[(0, n)] = f;
    DiscreteStateSpace {
        a,
        b,
        c,
        d,
        dt,
        inputs: vec![input.into()],
        outputs: vec![output.into()],
        states: (1..=m).map(|i| format!("display.{output}.z{i}")).collect(),
    }
}

/// One pilot axis reduced to the states its error inputs drive (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct ErrorPath {
    a: SMatrix<f64, 7, 7>,
    b: SMatrix<f64, 7, 2>,
    c: SMatrix<f64, 1, 7>,
}

impl ErrorPath {
    /// From the ZOH-discretised axis (states 2..9, inputs `e, ė`).
    pub fn new(d: &DiscreteAxis) -> Self {
        Self {
            a: d.a.fixed_view::<7, 7>(2, 2).into_owned(),
            b: d.b.fixed_view::<7, 2>(2, 1).into_owned(),
            c: d.c.fixed_view::<1, 7>(0, 2).into_owned(),
        }
    }

    /// The error path of `p` discretised directly: `exp([[A₂₂, B₂], [0, 0]] T)` on the 9×9
    /// Van Loan matrix of the 7 states and 2 inputs (`A₂₂ = A[2.., 2..]`, `B₂ = B[2.., 1..]` of
    /// Eq. 23). `A` being block lower triangular with the feed-forward states first, this is
    /// the same block of the full 12×12 ZOH ([`pilot::DiscreteAxis`]) at a third of the cost.
    pub fn from_params(p: &AxisParams, dt: f64) -> Self {
        let (a, b, c) = pilot::model::axis_matrices(p);
        let mut m = SMatrix::<f64, 9, 9>::zeros();
        m.fixed_view_mut::<7, 7>(0, 0)
            .copy_from(&(a.fixed_view::<7, 7>(2, 2) * dt));
        m.fixed_view_mut::<7, 2>(0, 7)
            .copy_from(&(b.fixed_view::<7, 2>(2, 1) * dt));
        let e = m.exp();
        Self {
            a: e.fixed_view::<7, 7>(0, 0).into_owned(),
            b: e.fixed_view::<7, 2>(0, 7).into_owned(),
            c: c.fixed_view::<1, 7>(0, 2).into_owned(),
        }
    }

    /// `[k_e(z), k_ė(z)]` (stick per rad, stick per rad/s) at `z`: `C (zI − A)⁻¹ B` by block
    /// forward substitution, `zI − A` being block lower triangular with the diagonal blocks
    /// `x_e` (1), `x_ė` (1), delay (2), neuromuscular (3) ([`pilot::model::A_ROW_COLUMNS`]);
    /// each block by Gaussian elimination with partial pivoting.
    pub fn at(&self, z: Complex) -> [Complex; 2] {
        let zero = Complex::new(0.0, 0.0);
        let m = |i: usize, j: usize| {
            if i == j {
                z - self.a[(i, j)]
            } else {
                Complex::new(-self.a[(i, j)], 0.0)
            }
        };
        let mut x = [[zero; 2]; 7];
        for (lo, hi) in [(0, 1), (1, 2), (2, 4), (4, 7)] {
            let nb = hi - lo;
            let mut blk = [[zero; 3]; 3];
            let mut r = [[zero; 2]; 3];
            for i in lo..hi {
                for c in 0..2 {
                    let mut acc = Complex::new(self.b[(i, c)], 0.0);
                    for (j, xj) in x.iter().enumerate().take(lo) {
                        acc -= m(i, j) * xj[c];
                    }
                    r[i - lo][c] = acc;
                }
                for j in lo..hi {
                    blk[i - lo][j - lo] = m(i, j);
                }
            }
            let sol = solve_small(nb, blk, r);
            x[lo..hi].copy_from_slice(&sol[..nb]);
        }
        let mut out = [zero; 2];
        for (i, xi) in x.iter().enumerate() {
            for c in 0..2 {
                out[c] += xi[c] * self.c[(0, i)];
            }
        }
        out
    }
}

/// Solve the `n × n` (n ≤ 3) system `m x = r` (two right-hand sides) by Gaussian elimination
/// with partial pivoting.
#[allow(clippy::needless_range_loop)] // index form mirrors the elimination formulas
fn solve_small(n: usize, mut m: [[Complex; 3]; 3], mut r: [[Complex; 2]; 3]) -> [[Complex; 2]; 3] {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].norm_sqr().total_cmp(&m[j][k].norm_sqr()))
            .unwrap_or(k);
        m.swap(k, p);
        r.swap(k, p);
        for i in k + 1..n {
            let f = m[i][k] / m[k][k];
            for j in k..n {
                let v = m[k][j];
                m[i][j] -= f * v;
            }
            for c in 0..2 {
                let v = r[k][c];
                r[i][c] -= f * v;
            }
        }
    }
    for k in (0..n).rev() {
        for c in 0..2 {
            let mut acc = r[k][c];
            for j in k + 1..n {
                acc -= m[k][j] * r[j][c];
            }
            r[k][c] = acc / m[k][k];
        }
    }
    r
}

/// A parameter point made ready for evaluation: both pilot axes discretised.
#[derive(Debug, Clone)]
pub struct PreparedPilot {
    /// Pitch and roll error paths.
    pub axes: [ErrorPath; 2],
}

/// The loop at one frequency.
#[derive(Debug, Clone, Copy)]
pub struct LoopAt {
    /// `T_att` (2×2, rad/rad).
    pub t_att: Matrix2<Complex>,
    /// `T_nz` (1×2, g/rad).
    pub t_nz: [Complex; 2],
    /// `I + L` (return difference at the sticks).
    pub return_difference: Matrix2<Complex>,
}

/// The pilot-vehicle loop on fixed frequency grids, with the plant's responses precomputed.
#[derive(Debug, Clone)]
pub struct PilotVehicleLoop {
    /// The aircraft + FCS.
    pub plant: Plant,
    /// Display delay (s).
    pub display_delay_s: f64,
    /// The analysis grid (rad/s).
    pub omega_rad_s: Vec<f64>,
    /// The Nyquist grid.
    pub stability_grid: StabilityGrid,
    p_grid: Vec<PlantMatrix>,
    p_stab: Vec<PlantMatrix>,
    dl_grid: Vec<Complex>,
    dl_stab: Vec<Complex>,
}

impl PilotVehicleLoop {
    /// The loop on the analysis grid `omega_rad_s` and a Nyquist grid of `n_stability`
    /// log-spaced points from 10⁻⁵ rad/s to just below π/T, refined across the plant's
    /// resonances with a decay rate below 0.5 rad/s ([`Plant::resonances`]).
    pub fn new(
        plant: Plant,
        display_delay_s: f64,
        omega_rad_s: Vec<f64>,
        n_stability: usize,
    ) -> Result<Self> {
        let dt = plant.dt();
        let nyq = std::f64::consts::PI / dt;
        if let Some(w) = omega_rad_s.iter().find(|w| !(**w > 0.0 && **w < nyq)) {
            return Err(RobustError::Input(format!(
                "analysis frequency {w} rad/s must be in (0, {nyq:.1}) rad/s (below Nyquist)"
            )));
        }
        if !(0.0..=1.0).contains(&display_delay_s) {
            return Err(RobustError::Input(format!(
                "display_delay_s = {display_delay_s} must be in [0, 1] s"
            )));
        }
        let stability_grid = StabilityGrid::new(dt, 1e-5, n_stability, &plant.resonances(0.5));
        let p_grid = plant.responses(&omega_rad_s);
        let p_stab = plant.responses(&stability_grid.omega_rad_s);
        let dl = |w: &f64| display_delay_response(display_delay_s, dt, *w);
        Ok(Self {
            dl_grid: omega_rad_s.iter().map(dl).collect(),
            dl_stab: stability_grid.omega_rad_s.iter().map(dl).collect(),
            plant,
            display_delay_s,
            omega_rad_s,
            stability_grid,
            p_grid,
            p_stab,
        })
    }

    /// Discretise both pilot axes of the 30-coordinate physical point `x`.
    pub fn prepare_pilot(&self, x: &[f64]) -> PreparedPilot {
        PreparedPilot {
            axes: [self.axis_path(x, 0), self.axis_path(x, 1)],
        }
    }

    fn axis_path(&self, x: &[f64], k: usize) -> ErrorPath {
        let a: [f64; 15] = x[15 * k..15 * (k + 1)].try_into().expect("15 values");
        ErrorPath::from_params(&AxisParams::from_array(&a), self.plant.dt())
    }

    /// [`Self::prepare_pilot`] reusing the axes of `prev` (prepared at `x_prev`) whose 15
    /// parameters did not change.
    pub fn prepare_pilot_from(
        &self,
        prev: &PreparedPilot,
        x_prev: &[f64],
        x: &[f64],
    ) -> PreparedPilot {
        let axis = |k: usize| {
            let r = 15 * k..15 * (k + 1);
            if x_prev[r.clone()] == x[r] {
                prev.axes[k]
            } else {
                self.axis_path(x, k)
            }
        };
        PreparedPilot {
            axes: [axis(0), axis(1)],
        }
    }

    /// The loop algebra of the module docs with plant `p`, delay `dl` at `omega`.
    fn algebra(pt: &PreparedPilot, p: &PlantMatrix, dl: Complex, omega: f64, dt: f64) -> LoopAt {
        let z = Complex::from_polar(1.0, omega * dt);
        let k = [pt.axes[0].at(z), pt.axes[1].at(z)];
        let jw = Complex::new(0.0, omega);
        let mut rd = Matrix2::<Complex>::identity();
        for i in 0..2 {
            for j in 0..2 {
                rd[(i, j)] += dl * (k[i][0] * p[(i, j)] + k[i][1] * p[(2 + i, j)]);
            }
        }
        let g = [dl * (k[0][0] + jw * k[0][1]), dl * (k[1][0] + jw * k[1][1])];
        // U = (I + L)⁻¹ diag(g)
        let det = rd[(0, 0)] * rd[(1, 1)] - rd[(0, 1)] * rd[(1, 0)];
        let inv = Matrix2::new(rd[(1, 1)], -rd[(0, 1)], -rd[(1, 0)], rd[(0, 0)]) / det;
        let mut u = inv;
        for i in 0..2 {
            for c in 0..2 {
                u[(i, c)] *= g[c];
            }
        }
        let mut t_att = Matrix2::<Complex>::zeros();
        let mut t_nz = [Complex::new(0.0, 0.0); 2];
        for c in 0..2 {
            for r in 0..2 {
                t_att[(r, c)] = p[(r, 0)] * u[(0, c)] + p[(r, 1)] * u[(1, c)];
            }
            t_nz[c] = p[(4, 0)] * u[(0, c)] + p[(4, 1)] * u[(1, c)];
        }
        LoopAt {
            t_att,
            t_nz,
            return_difference: rd,
        }
    }

    /// The loop at analysis-grid index `k`.
    pub fn closed_loop_at(&self, pt: &PreparedPilot, k: usize) -> LoopAt {
        Self::algebra(
            pt,
            &self.p_grid[k],
            self.dl_grid[k],
            self.omega_rad_s[k],
            self.plant.dt(),
        )
    }

    /// `[σ̄(T_att), ‖T_nz‖₂]` at analysis-grid index `k` (absolute, rad/rad and g/rad).
    pub fn sigmas_at(&self, pt: &PreparedPilot, k: usize) -> [f64; 2] {
        let l = self.closed_loop_at(pt, k);
        let t = l.t_att.iter().map(|z| z.norm_sqr()).sum::<f64>();
        let det = (l.t_att[(0, 0)] * l.t_att[(1, 1)] - l.t_att[(0, 1)] * l.t_att[(1, 0)]).norm();
        let smax = (0.5 * t + (0.25 * t * t - det * det).max(0.0).sqrt()).sqrt();
        [smax, (l.t_nz[0].norm_sqr() + l.t_nz[1].norm_sqr()).sqrt()]
    }

    /// The Nyquist test of the loop at `pt` on [`Self::stability_grid`] (a phase step too large
    /// is bisected with the plant evaluated anew, see [`assess`]).
    pub fn stability(&self, pt: &PreparedPilot) -> LoopStability {
        let dt = self.plant.dt();
        let rd = |p: &PlantMatrix, dl: Complex, w: f64| {
            let l = Self::algebra(pt, p, dl, w, dt);
            let (s, d) = sigma_min_det_2x2(&l.return_difference);
            (d, s)
        };
        assess(
            &self.stability_grid,
            self.plant.unstable_poles,
            |i| {
                rd(
                    &self.p_stab[i],
                    self.dl_stab[i],
                    self.stability_grid.omega_rad_s[i],
                )
            },
            |w| {
                rd(
                    &self.plant.response(w),
                    display_delay_response(self.display_delay_s, dt, w),
                    w,
                )
            },
        )
    }

    /// [`Self::stability`] on the grid alone (no bisection: a large phase step leaves the test
    /// unresolved) — the cheap check of the refinement's steps.
    pub fn stability_on_grid(&self, pt: &PreparedPilot) -> LoopStability {
        let dt = self.plant.dt();
        let nan = Complex::new(f64::NAN, f64::NAN);
        assess(
            &self.stability_grid,
            self.plant.unstable_poles,
            |i| {
                let w = self.stability_grid.omega_rad_s[i];
                let l = Self::algebra(pt, &self.p_stab[i], self.dl_stab[i], w, dt);
                let (s, d) = sigma_min_det_2x2(&l.return_difference);
                (d, s)
            },
            |_| (nan, f64::NAN),
        )
    }

    /// The whole loop as one discrete model built by signal names (see the module docs) for
    /// the 30-coordinate physical point `x`.
    pub fn interconnection(&self, x: &[f64]) -> Result<DiscreteStateSpace> {
        let dt = self.plant.dt();
        let mut blocks: Vec<DiscreteStateSpace> = vec![self.plant.sys.clone()];
        let att = [PLANT_OUTPUTS[0], PLANT_OUTPUTS[1]];
        let rate = [PLANT_OUTPUTS[2], PLANT_OUTPUTS[3]];
        for (k, axis) in ["pitch", "roll"].iter().enumerate() {
            let a: [f64; 15] = x[15 * k..15 * (k + 1)].try_into().expect("15 values");
            let d = DiscreteAxis::new(&AxisParams::from_array(&a), dt);
            let names = |v: &[&str]| v.iter().map(|s| format!("{axis}_{s}")).collect();
            blocks.push(DiscreteStateSpace {
                a: DMatrix::from_column_slice(9, 9, d.a.as_slice()),
                b: DMatrix::from_column_slice(9, 3, d.b.as_slice()),
                c: DMatrix::from_column_slice(1, 9, d.c.as_slice()),
                d: DMatrix::zeros(1, 3),
                dt,
                inputs: names(&pilot::model::AXIS_INPUTS),
                outputs: vec![STICKS[k].to_string()],
                states: pilot::model::AXIS_STATE_NAMES
                    .iter()
                    .map(|s| format!("{axis}.{s}"))
                    .collect(),
            });
            let junction = |terms: &[(&str, f64)], out: &str| {
                let g: StateSpace = lti::summing_junction(terms, out);
                DiscreteStateSpace {
                    a: g.a,
                    b: g.b,
                    c: g.c,
                    d: g.d,
                    dt,
                    inputs: g.inputs,
                    outputs: g.outputs,
                    states: g.states,
                }
            };
            let (w, wdot) = (format!("{axis}_w"), format!("{axis}_wdot"));
            let (e_true, edot_true) = (format!("{axis}_e_true"), format!("{axis}_edot_true"));
            blocks.push(junction(&[(&w, 1.0), (att[k], -1.0)], &e_true));
            blocks.push(junction(&[(&wdot, 1.0), (rate[k], -1.0)], &edot_true));
            let delay = self.display_delay_s;
            blocks.push(display_delay_block(
                delay,
                dt,
                &e_true,
                &format!("{axis}_e"),
            ));
            blocks.push(display_delay_block(
                delay,
                dt,
                &edot_true,
                &format!("{axis}_edot"),
            ));
        }
        let refs: Vec<&DiscreteStateSpace> = blocks.iter().collect();
        let inputs = [
            "pitch_w",
            "pitch_wdot",
            "roll_w",
            "roll_wdot",
            "pitch_r",
            "roll_r",
        ];
        let outputs = [PLANT_OUTPUTS[0], PLANT_OUTPUTS[1], PLANT_OUTPUTS[4]];
        Ok(connect_discrete(&refs, |ss| {
            let r: Vec<&StateSpace> = ss.iter().collect();
            lti::interconnect(&r, &inputs, &outputs)
        })?)
    }

    /// Which box coordinates can move the result: not the feed-forward ones.
    pub fn in_loop(j: usize) -> bool {
        !FEEDFORWARD.contains(&(j % 15))
    }

    /// The nominal pilot of a box, prepared.
    pub fn prepare_nominal(&self, b: &ParamBox) -> PreparedPilot {
        self.prepare_pilot(&b.nominal)
    }

    /// The plant's responses on the analysis grid.
    pub fn plant_on_grid(&self) -> &[PlantMatrix] {
        &self.p_grid
    }
}

/// `G(z) = C (zI − A)⁻¹ B + D` of a discrete model at `z = e^{jωT}` by a dense complex LU
/// solve (an independent check of the fast paths; O(n³)).
pub fn discrete_eval(sys: &DiscreteStateSpace, omega_rad_s: f64) -> Option<DMatrix<Complex>> {
    let z = Complex::from_polar(1.0, omega_rad_s * sys.dt);
    let n = sys.a.nrows();
    let mut m = sys.a.map(|v| Complex::new(-v, 0.0));
    for i in 0..n {
        m[(i, i)] += z;
    }
    let x = m.lu().solve(&sys.b.map(|v| Complex::new(v, 0.0)))?;
    Some(sys.c.map(|v| Complex::new(v, 0.0)) * x + sys.d.map(|v| Complex::new(v, 0.0)))
}

/// `[σ̄(T_att), ‖T_nz‖₂]` from the interconnection's response (`G_w + jω G_ẇ`) at `omega`.
pub fn sigmas_of_interconnection(sys: &DiscreteStateSpace, omega_rad_s: f64) -> Option<[f64; 2]> {
    let g = discrete_eval(sys, omega_rad_s)?;
    let jw = Complex::new(0.0, omega_rad_s);
    // inputs: pitch_w, pitch_wdot, roll_w, roll_wdot, …; outputs θ, φ, n_z
    let t = |r: usize, c: usize| g[(r, 2 * c)] + jw * g[(r, 2 * c + 1)];
    let att = DMatrix::from_fn(2, 2, t);
    let s = att.singular_values();
    let nz = (t(2, 0).norm_sqr() + t(2, 1).norm_sqr()).sqrt();
    Some([s.max(), nz])
}
