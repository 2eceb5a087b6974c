//! The lifting-strip equations of [`super::strip`] evaluated for many strips at once, in
//! structure-of-arrays form so that the loops vectorise across strips.
//!
//! Per-element 3-vectors live in [`AeroWork`] as one array of `3 n₄` values (zero-padded to
//! whole chunks of the mode-shape products), axis-major: component `a` of element `k` at
//! `a·n₄ + k` (`n₄` the element count rounded up to a multiple of 4; padding lanes stay zero). A lifting strip is evaluated in three passes over the strips
//! of a surface range, each a branch-free loop:
//!
//! 1. [`LiftingTable::inputs`] — rotated section axes, `u_c`, `u_n`, `V_p`, `α`, `α_g`, `α_m`,
//!    `q`, `α_c` (the `SectionInput` of [`super::indicial`]);
//! 2. [`LiftingTable::rates`] — the indicial state derivatives, `α_E`, `c_n,nc`, `c_m,unsteady`
//!    and the attached-flow lift `a_i α_E`, then the stall limiter (a scalar pass: the limiter
//!    only bends the few strips above its knee);
//! 3. [`LiftingTable::loads`] — `c_m`, `c_d`, force and moment about the quarter chord.
//!
//! The angle `α = atan2(−u_n, u_c)` uses [`atan2`], a branch-free form of the Cephes arctangent
//! (error below 2 ulp against the C library's).
//!
//! The operations per strip and their order are those of the scalar formulas in
//! [`super::strip`]; only `atan2` differs from the C library's, by rounding.

use super::indicial::{idx, SectionIndicial, SectionInput, N_SECTION_STATES};
use super::model::N_CONTROLS;
use super::stall::limit_section_lift;
use super::strip::{control_increments, ControlEffect, V_MIN_M_S};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::ops::Range;

/// Strips per vectorised block.
const LANES: usize = 4;

/// Round `n` up to a multiple of 4 (the per-axis stride of the element arrays).
pub fn padded(n: usize) -> usize {
    n.div_ceil(4) * 4
}

/// `atan2(y, x)` (rad, in `[−π, π]`) without branches: the argument is reduced to
/// `t = min(|x|,|y|)/max(|x|,|y|) ∈ [0, 1]`, then to `[0, 0.66]` with `(t − 1)/(t + 1)` above
/// 0.66, and `atan` there is Cephes's rational approximation `t + t z P(z)/Q(z)`, `z = t²`
/// (S. L. Moshier, *Methods and Programs for Mathematical Functions*, 1989; relative error
/// ~1e-16). Quadrants follow from the signs and the ordering of `|x|`, `|y|`.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    const P: [f64; 5] = [
        -8.750_608_600_031_904e-1,
        -1.615_753_718_733_365e1,
        -7.500_855_792_314_705e1,
        -1.228_866_684_490_136e2,
        -6.485_021_904_942_025e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306e1,
        1.650_270_098_316_988_5e2,
        4.328_810_604_912_903e2,
        4.853_903_996_359_137e2,
        1.945_506_571_482_614e2,
    ];
    const MOREBITS: f64 = 6.123_233_995_736_766e-17;
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = (ax.min(ay), ax.max(ay));
    let t = if hi > 0.0 { lo / hi } else { 0.0 };
    let big = t > 0.66;
    let r = if big { (t - 1.0) / (t + 1.0) } else { t };
    let z = r * r;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    let (y0, mb) = if big {
        (FRAC_PI_4, 0.5 * MOREBITS)
    } else {
        (0.0, 0.0)
    };
    let mut a = y0 + ((r + r * (z * p / q)) + mb);
    if ay > ax {
        a = (FRAC_PI_2 - a) + MOREBITS;
    }
    if x < 0.0 {
        a = (PI - a) + 2.0 * MOREBITS;
    }
    a.copysign(y)
}

/// The indicial coefficients of one strip ([`SectionIndicial`]) along its eight states
/// ([`idx`] order), so that the state equations of [`super::indicial`] read
/// `ẋ = (λ V) ⊙ (A ⊙ u − x)` with `u = (α_c, α_c, α_g, α_g, α_m, q, q, q)`.
#[derive(Debug, Clone, Copy, Default)]
pub struct RateRow {
    /// `λ/V` per state (1/m): `lam_per_v`, `glam_per_v`, `inv_tau_{a,q,mq}_per_v`, `lam5_per_v`.
    pub lam_per_v: [f64; N_SECTION_STATES],
    /// Gain `A` per state: `A₁, A₂, G₁, G₂`, then 1 for the non-circulatory and pitch lags.
    pub gain: [f64; N_SECTION_STATES],
    /// `1 − A₁ − A₂`: the direct part of `α_E`.
    pub c_alpha: f64,
    /// `1 − G₁ − G₂`: the direct part of the gust's `α_Eg`.
    pub c_gust: f64,
    /// `1/M` (0 without the non-circulatory terms).
    pub inv_mach: f64,
    /// `π/(8β)`.
    pub cmq_circ: f64,
}

impl RateRow {
    /// The row of a strip's coefficients.
    pub fn new(s: &SectionIndicial) -> Self {
        Self {
            lam_per_v: [
                s.lam_per_v[0],
                s.lam_per_v[1],
                s.glam_per_v[0],
                s.glam_per_v[1],
                s.inv_tau_a_per_v,
                s.inv_tau_q_per_v,
                s.inv_tau_mq_per_v,
                s.lam5_per_v,
            ],
            gain: [s.a[0], s.a[1], s.ga[0], s.ga[1], 1.0, 1.0, 1.0, 1.0],
            c_alpha: 1.0 - s.a[0] - s.a[1],
            c_gust: 1.0 - s.ga[0] - s.ga[1],
            inv_mach: s.inv_mach,
            cmq_circ: s.cmq_circ,
        }
    }
}

/// `true` if the processor runs the AVX2 forms of [`avx2`].
#[inline(always)]
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// The lane sums of [`AeroWork::resultant`]: `Σ_c F`, `Σ_c M + r × F` per lane, over the
/// chunks of the axis arrays `f`, `m`, `r`.
#[inline(always)]
fn resultant_portable(
    f: [&[[f64; 4]]; 3],
    m: [&[[f64; 4]]; 3],
    r: [&[[f64; 4]]; 3],
) -> [[f64; 4]; 6] {
    let mut acc = [[0.0; 4]; 6];
    for c in 0..f[0].len() {
        let (fx, fy, fz) = (f[0][c], f[1][c], f[2][c]);
        let (mx, my, mz) = (m[0][c], m[1][c], m[2][c]);
        let (rx, ry, rz) = (r[0][c], r[1][c], r[2][c]);
        for l in 0..4 {
            acc[0][l] += fx[l];
            acc[1][l] += fy[l];
            acc[2][l] += fz[l];
            acc[3][l] += mx[l] + (ry[l] * fz[l] - rz[l] * fy[l]);
            acc[4][l] += my[l] + (rz[l] * fx[l] - rx[l] * fz[l]);
            acc[5][l] += mz[l] + (rx[l] * fy[l] - ry[l] * fx[l]);
        }
    }
    acc
}

/// Inputs and outputs of the indicial-rate loop for a range of strips (equal lengths): airspeed
/// `V_p`, `α_c`, `α_g`, `α_m`, `q` and the lift slope in; `c_n,nc`, `c_m,unsteady` and the
/// attached-flow `c_l` out.
pub(crate) struct RateIo<'a> {
    pub vp: &'a [f64],
    pub alpha_c: &'a [f64],
    pub alpha_g: &'a [f64],
    pub alpha_m: &'a [f64],
    pub q: &'a [f64],
    pub slope: &'a [f64],
    pub cn_nc: &'a mut [f64],
    pub cm_unsteady: &'a mut [f64],
    pub cl: &'a mut [f64],
}

/// The portable per-strip indicial rates (see [`LiftingTable::rates`]).
fn rates_portable(xs: &[f64], ds: &mut [f64], rows: &[RateRow], io: RateIo<'_>) {
    use idx::*;
    const NS: usize = N_SECTION_STATES;
    let states = xs
        .as_chunks::<NS>()
        .0
        .iter()
        .zip(ds.as_chunks_mut::<NS>().0);
    let n = io.cl.len();
    for (j, ((xl, dl), row)) in states.zip(rows).enumerate().take(n) {
        let (v, ac, ag) = (io.vp[j], io.alpha_c[j], io.alpha_g[j]);
        let input = [ac, ac, ag, ag, io.alpha_m[j], io.q[j], io.q[j], io.q[j]];
        // e = A ⊙ input − x, ẋ = (λ V) ⊙ e (the lags with unit gain give e = input − x).
        let mut e = [0.0; NS];
        for i in 0..NS {
            e[i] = row.gain[i] * input[i] - xl[i];
        }
        for i in 0..NS {
            dl[i] = row.lam_per_v[i] * v * e[i];
        }
        let alpha_e = row.c_alpha * ac + xl[Z1] + xl[Z2] + row.c_gust * ag + xl[G1] + xl[G2];
        let im = row.inv_mach;
        io.cn_nc[j] = im * (4.0 * e[XA] + e[XQ]);
        io.cm_unsteady[j] = -im * (e[XA] + 7.0 / 12.0 * e[XMQ]) - row.cmq_circ * xl[XCQ];
        io.cl[j] = io.slope[j] * alpha_e;
    }
}

#[cfg(target_arch = "x86_64")]
#[path = "kernel_avx2.rs"]
mod avx2;

/// Constants of every lifting strip, one array entry per strip (element order). Strip `k` owns
/// the aero states `8k .. 8k + 8` (the lifting strips lead the element and state lists).
#[derive(Debug, Clone, Default)]
pub struct LiftingTable {
    /// Chord, normal and pitch-axis directions (body axes), per axis.
    pub chord_dir: [Vec<f64>; 3],
    /// See `chord_dir`.
    pub normal: [Vec<f64>; 3],
    /// See `chord_dir`.
    pub pitch_axis: [Vec<f64>; 3],
    /// Chord (m) and area (m²).
    pub chord_m: Vec<f64>,
    /// See `chord_m`.
    pub area_m2: Vec<f64>,
    /// 3-D lift slope (/rad), `c_l,max`, `c_m0`, `c_d0`, induced-drag factor, `0.25 − x_ac/c`,
    /// `q_local/q∞`, twist (rad), zero-lift angle (rad).
    pub lift_slope: Vec<f64>,
    /// See `lift_slope`.
    pub cl_max: Vec<f64>,
    /// See `lift_slope`.
    pub cm0: Vec<f64>,
    /// See `lift_slope`.
    pub cd0: Vec<f64>,
    /// See `lift_slope`.
    pub k_induced: Vec<f64>,
    /// See `lift_slope`.
    pub cm_arm: Vec<f64>,
    /// See `lift_slope`.
    pub q_ratio: Vec<f64>,
    /// See `lift_slope`.
    pub twist_rad: Vec<f64>,
    /// See `lift_slope`.
    pub alpha0_rad: Vec<f64>,
    /// Indicial coefficients (the fields of [`SectionIndicial`]).
    pub indicial: Vec<SectionIndicial>,
    /// The same per state ([`RateRow`]).
    pub rate_rows: Vec<RateRow>,
    /// Control effects of each strip.
    pub controls: Vec<Vec<ControlEffect>>,
    /// Wing side whose lift the strip adds to for the downwash (0 right, 1 left, 2 none).
    pub wing_side: Vec<usize>,
    /// Downwash line feeding the strip (0 right, 1 left, 2 none).
    pub downwash_line: Vec<usize>,
}

/// One strip's lifting data as pushed into a [`LiftingTable`].
#[derive(Debug, Clone)]
pub struct LiftingRow<'a> {
    /// Chord, normal, pitch-axis directions.
    pub axes: [[f64; 3]; 3],
    /// Chord (m), area (m²).
    pub chord_area: [f64; 2],
    /// `a_i, c_l,max, c_m0, c_d0, k, 0.25 − x_ac, q ratio, twist, α₀`.
    pub coeffs: [f64; 9],
    /// Indicial coefficients.
    pub indicial: SectionIndicial,
    /// Control effects.
    pub controls: &'a [ControlEffect],
    /// Wing side (downwash source), if a wing strip.
    pub wing_side: Option<usize>,
    /// Downwash line, if an HTP strip.
    pub downwash_line: Option<usize>,
}

/// Scratch and per-element inputs/outputs of one evaluation (see the module docs for the
/// layout). Built by [`super::AeroModel::work`]; the dynamics fills `vel`, `gust`, `rot` and
/// `omega`, the aerodynamics fills `force` and `moment`.
#[derive(Debug, Clone)]
pub struct AeroWork {
    /// Number of elements and the per-axis stride `n₄`.
    pub n: usize,
    /// See `n`.
    pub n4: usize,
    /// Velocity of each element relative to the still air mass, rigid + elastic (m/s).
    pub vel: Vec<f64>,
    /// Gust velocity at each element (m/s).
    pub gust: Vec<f64>,
    /// Small elastic rotation of each element (rad).
    pub rot: Vec<f64>,
    /// Angular velocity of each element, rigid + elastic (rad/s).
    pub omega: Vec<f64>,
    /// Force on each element (N), body axes.
    pub force: Vec<f64>,
    /// Moment about each element's reference point (N·m), body axes.
    pub moment: Vec<f64>,
    /// Downwash angle at each lifting strip (rad).
    pub downwash_rad: Vec<f64>,
    /// Circulatory lift coefficient of each lifting strip (stall-limited).
    pub cl: Vec<f64>,
    /// `|v − gust|` of each element, at least [`V_MIN_M_S`] (m/s).
    pub airspeed: Vec<f64>,
    // Lifting-strip intermediates.
    axes: [Vec<f64>; 9],
    uc: Vec<f64>,
    un: Vec<f64>,
    vp: Vec<f64>,
    alpha_c: Vec<f64>,
    alpha_g: Vec<f64>,
    alpha_m: Vec<f64>,
    q: Vec<f64>,
    cn_nc: Vec<f64>,
    cm_unsteady: Vec<f64>,
    // Control increments Δα, Δc_m, Δc_d for the controls in `controls_of`.
    d_alpha: Vec<f64>,
    d_cm: Vec<f64>,
    d_cd: Vec<f64>,
    controls_of: Option<[f64; N_CONTROLS]>,
    /// Scratch state derivatives (equilibrium).
    dx_scratch: Vec<f64>,
}

impl AeroWork {
    /// Zeroed work for `n` elements of which `n_lift` are lifting strips, `n_states` aero states.
    pub fn new(n: usize, n_lift: usize, n_states: usize) -> Self {
        let n4 = padded(n);
        let v = |m: usize| vec![0.0; m];
        // Lane arrays padded to whole chunks of the mode-shape products.
        let nl = (3 * n4).div_ceil(crate::dynamics::shapes::LANES) * crate::dynamics::shapes::LANES;
        Self {
            n,
            n4,
            vel: v(nl),
            gust: v(nl),
            rot: v(nl),
            omega: v(nl),
            force: v(nl),
            moment: v(nl),
            downwash_rad: v(n_lift),
            cl: v(n_lift),
            airspeed: v(n),
            axes: std::array::from_fn(|_| v(n_lift)),
            uc: v(n_lift),
            un: v(n_lift),
            vp: v(n_lift),
            alpha_c: v(n_lift),
            alpha_g: v(n_lift),
            alpha_m: v(n_lift),
            q: v(n_lift),
            cn_nc: v(n_lift),
            cm_unsteady: v(n_lift),
            d_alpha: v(n_lift),
            d_cm: v(n_lift),
            d_cd: v(n_lift),
            controls_of: None,
            dx_scratch: v(n_states),
        }
    }

    /// `Σ c_l S` of the strips `range` for each wing side (right, left).
    pub fn wing_lift(&self, lt: &LiftingTable, range: Range<usize>) -> [f64; 2] {
        let mut cl_side = [0.0; 3];
        for k in range {
            cl_side[lt.wing_side[k]] += self.cl[k] * lt.area_m2[k];
        }
        [cl_side[0], cl_side[1]]
    }

    /// Resultant of the element loads: `(Σ F_k, Σ M_k + arm_k × F_k)` with `arm` the element
    /// arms from the moment centre in the same axis-major layout (padding lanes zero).
    #[inline(always)]
    pub fn resultant(&self, arm: &[f64]) -> ([f64; 3], [f64; 3]) {
        let (n4, nc) = (self.n4, self.n4 / 4);
        // Axis `a` of a lane array as `nc` chunks of 4.
        fn ax(v: &[f64], n4: usize, nc: usize) -> [&[[f64; 4]]; 3] {
            std::array::from_fn(|a| &v[a * n4..(a + 1) * n4].as_chunks::<4>().0[..nc])
        }
        let (f, m, r) = (
            ax(&self.force, n4, nc),
            ax(&self.moment, n4, nc),
            ax(arm, n4, nc),
        );
        #[cfg(target_arch = "x86_64")]
        let acc = if avx2_available() {
            // SAFETY: the processor supports AVX2 (checked just above).
            unsafe { avx2::resultant(f, m, r) }
        } else {
            resultant_portable(f, m, r)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let acc = resultant_portable(f, m, r);
        let s = |a: [f64; 4]| (a[0] + a[1]) + (a[2] + a[3]);
        (
            [s(acc[0]), s(acc[1]), s(acc[2])],
            [s(acc[3]), s(acc[4]), s(acc[5])],
        )
    }

    /// Component `a` of 3-vector array `arr` at element `k`.
    #[inline]
    pub fn get(&self, arr: &[f64], k: usize) -> [f64; 3] {
        [arr[k], arr[self.n4 + k], arr[2 * self.n4 + k]]
    }

    /// Set element `k` of 3-vector array `arr` (an array of this work, by selector).
    #[inline]
    pub fn set(n4: usize, arr: &mut [f64], k: usize, v: [f64; 3]) {
        arr[k] = v[0];
        arr[n4 + k] = v[1];
        arr[2 * n4 + k] = v[2];
    }
}

impl LiftingTable {
    /// Number of strips.
    pub fn len(&self) -> usize {
        self.chord_m.len()
    }

    /// `true` without strips.
    pub fn is_empty(&self) -> bool {
        self.chord_m.is_empty()
    }

    /// Append a strip.
    pub fn push(&mut self, r: LiftingRow<'_>) {
        for a in 0..3 {
            self.chord_dir[a].push(r.axes[0][a]);
            self.normal[a].push(r.axes[1][a]);
            self.pitch_axis[a].push(r.axes[2][a]);
        }
        self.chord_m.push(r.chord_area[0]);
        self.area_m2.push(r.chord_area[1]);
        let c = r.coeffs;
        for (v, x) in [
            &mut self.lift_slope,
            &mut self.cl_max,
            &mut self.cm0,
            &mut self.cd0,
            &mut self.k_induced,
            &mut self.cm_arm,
            &mut self.q_ratio,
            &mut self.twist_rad,
            &mut self.alpha0_rad,
        ]
        .into_iter()
        .zip(c)
        {
            v.push(x);
        }
        self.indicial.push(r.indicial);
        self.rate_rows.push(RateRow::new(&r.indicial));
        self.controls.push(r.controls.to_vec());
        self.wing_side.push(r.wing_side.map_or(2, |j| j.min(1)));
        self.downwash_line
            .push(r.downwash_line.map_or(2, |j| j.min(1)));
    }

    /// Control increments of every strip for channel inputs `u` (rad, [`N_CONTROLS`] of them),
    /// recomputed only when `u` differs from the last call's (controls are held over an
    /// integration step).
    pub fn update_controls(&self, u: &[f64], w: &mut AeroWork) {
        let u: [f64; N_CONTROLS] = u[..N_CONTROLS].try_into().expect("N_CONTROLS inputs");
        if w.controls_of == Some(u) {
            return;
        }
        for (k, c) in self.controls.iter().enumerate() {
            let (da, dcm, dcd) = control_increments(c, &u);
            w.d_alpha[k] = da;
            w.d_cm[k] = dcm;
            w.d_cd[k] = dcd;
        }
        w.controls_of = Some(u);
    }

    /// Pass 1 for strips `range` (see the module docs): section inputs from the element
    /// kinematics in `w` and the downwash `w.downwash_rad`. Needs [`Self::update_controls`].
    #[inline(always)]
    pub fn inputs(&self, range: Range<usize>, w: &mut AeroWork) {
        let mut k = range.start;
        while k + LANES <= range.end {
            self.inputs_block::<LANES>(k, w);
            k += LANES;
        }
        while k < range.end {
            self.inputs_block::<1>(k, w);
            k += 1;
        }
    }

    /// [`Self::inputs`] for the `W` strips from `k0`, lane by lane on local arrays (vectorises
    /// across the lanes).
    #[inline(always)]
    fn inputs_block<const W: usize>(&self, k0: usize, w: &mut AeroWork) {
        let n4 = w.n4;
        let ld = |v: &[f64], o: usize| -> [f64; W] { v[o..o + W].try_into().expect("W") };
        let ld3 = |v: &[f64]| -> [[f64; W]; 3] { std::array::from_fn(|a| ld(v, a * n4 + k0)) };
        let ldv = |v: &[Vec<f64>; 3]| -> [[f64; W]; 3] { std::array::from_fn(|a| ld(&v[a], k0)) };
        let (th, vel, g, om) = (ld3(&w.rot), ld3(&w.vel), ld3(&w.gust), ld3(&w.omega));
        let (cd, nd, ed) = (
            ldv(&self.chord_dir),
            ldv(&self.normal),
            ldv(&self.pitch_axis),
        );
        let (chord, twist, alpha0) = (
            ld(&self.chord_m, k0),
            ld(&self.twist_rad, k0),
            ld(&self.alpha0_rad, k0),
        );
        let (d_alpha, eps) = (ld(&w.d_alpha, k0), ld(&w.downwash_rad, k0));
        let mut o = [[0.0; W]; 8];
        let mut axes = [[0.0; W]; 9];
        for l in 0..W {
            let t = [th[0][l], th[1][l], th[2][l]];
            let small = |d: &[[f64; W]; 3]| {
                let a = [d[0][l], d[1][l], d[2][l]];
                [
                    a[0] + (t[1] * a[2] - t[2] * a[1]),
                    a[1] + (t[2] * a[0] - t[0] * a[2]),
                    a[2] + (t[0] * a[1] - t[1] * a[0]),
                ]
            };
            let c = small(&cd);
            let n = small(&nd);
            let ep = small(&ed);
            let gl = [g[0][l], g[1][l], g[2][l]];
            let u = [vel[0][l] - gl[0], vel[1][l] - gl[1], vel[2][l] - gl[2]];
            let uc = u[0] * c[0] + u[1] * c[1] + u[2] * c[2];
            let un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
            let vp = (uc * uc + un * un).sqrt().max(V_MIN_M_S);
            let speed = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
                .sqrt()
                .max(V_MIN_M_S);
            let alpha = atan2(-un, uc);
            let alpha_g = (gl[0] * n[0] + gl[1] * n[1] + gl[2] * n[2]) / uc.abs().max(V_MIN_M_S);
            let alpha_m = alpha - alpha_g;
            let q = (om[0][l] * ep[0] + om[1][l] * ep[1] + om[2][l] * ep[2]) * chord[l] / vp;
            let alpha_c = alpha_m + 0.5 * q + twist[l] + d_alpha[l] - alpha0[l] - eps[l];
            for (oj, v) in o
                .iter_mut()
                .zip([alpha_c, alpha_g, alpha_m, q, uc, un, vp, speed])
            {
                oj[l] = v;
            }
            for a in 0..3 {
                axes[a][l] = c[a];
                axes[3 + a][l] = n[a];
                axes[6 + a][l] = ep[a];
            }
        }
        let r = k0..k0 + W;
        for (dst, src) in [
            &mut w.alpha_c,
            &mut w.alpha_g,
            &mut w.alpha_m,
            &mut w.q,
            &mut w.uc,
            &mut w.un,
            &mut w.vp,
            &mut w.airspeed,
        ]
        .into_iter()
        .zip(&o)
        {
            dst[r.clone()].copy_from_slice(src);
        }
        for (dst, src) in w.axes.iter_mut().zip(&axes) {
            dst[r.clone()].copy_from_slice(src);
        }
    }

    /// Pass 2 for strips `range`: indicial state derivatives into `dx` (aero states `x`), the
    /// non-circulatory terms, and the stall-limited circulatory lift `w.cl`. A strip's eight
    /// states are contiguous, so its derivatives are one 8-wide operation (see [`RateRow`]).
    #[inline(always)]
    pub fn rates(&self, range: Range<usize>, x: &[f64], dx: &mut [f64], w: &mut AeroWork) {
        const NS: usize = N_SECTION_STATES;
        let r = range.clone();
        let xs = &x[r.start * NS..r.end * NS];
        let ds = &mut dx[r.start * NS..r.end * NS];
        let rows = &self.rate_rows[r.clone()];
        let io = RateIo {
            vp: &w.vp[r.clone()],
            alpha_c: &w.alpha_c[r.clone()],
            alpha_g: &w.alpha_g[r.clone()],
            alpha_m: &w.alpha_m[r.clone()],
            q: &w.q[r.clone()],
            slope: &self.lift_slope[r.clone()],
            cn_nc: &mut w.cn_nc[r.clone()],
            cm_unsteady: &mut w.cm_unsteady[r.clone()],
            cl: &mut w.cl[r.clone()],
        };
        #[cfg(target_arch = "x86_64")]
        if avx2_available() {
            // SAFETY: the processor supports AVX2 (checked just above).
            unsafe { avx2::rates(xs, ds, rows, io) };
        } else {
            rates_portable(xs, ds, rows, io);
        }
        #[cfg(not(target_arch = "x86_64"))]
        rates_portable(xs, ds, rows, io);
        for (c, &m) in w.cl[r].iter_mut().zip(&self.cl_max[range]) {
            *c = limit_section_lift(*c, m);
        }
    }

    /// Set the indicial states of strips `range` in `x` to their equilibrium for the inputs of
    /// the last [`Self::inputs`] pass, then run [`Self::rates`] on them (for `w.cl`).
    pub fn equilibrium(&self, range: Range<usize>, x: &mut [f64], w: &mut AeroWork) {
        let ns = N_SECTION_STATES;
        for k in range.clone() {
            let input = SectionInput {
                alpha_c: w.alpha_c[k],
                alpha_g: w.alpha_g[k],
                alpha_m: w.alpha_m[k],
                q: w.q[k],
            };
            self.indicial[k].equilibrium(&input, &mut x[k * ns..(k + 1) * ns]);
        }
        let mut dx = std::mem::take(&mut w.dx_scratch);
        self.rates(range, x, &mut dx, w);
        w.dx_scratch = dx;
    }

    /// Pass 3 for strips `range`: force and moment (about the quarter chord) into `w.force`,
    /// `w.moment` at air density `rho` (kg/m³).
    #[inline(always)]
    pub fn loads(&self, range: Range<usize>, rho: f64, w: &mut AeroWork) {
        let mut k = range.start;
        while k + LANES <= range.end {
            self.loads_block::<LANES>(k, rho, w);
            k += LANES;
        }
        while k < range.end {
            self.loads_block::<1>(k, rho, w);
            k += 1;
        }
    }

    /// [`Self::loads`] for the `W` strips from `k0`.
    #[inline(always)]
    fn loads_block<const W: usize>(&self, k0: usize, rho: f64, w: &mut AeroWork) {
        let n4 = w.n4;
        let ld = |v: &[f64], o: usize| -> [f64; W] { v[o..o + W].try_into().expect("W") };
        let ld3 = |v: &[f64]| -> [[f64; W]; 3] { std::array::from_fn(|a| ld(v, a * n4 + k0)) };
        let (vel, gust) = (ld3(&w.vel), ld3(&w.gust));
        let axes: [[f64; W]; 9] = std::array::from_fn(|j| ld(&w.axes[j], k0));
        let (cls, cm_u, cn_nc) = (ld(&w.cl, k0), ld(&w.cm_unsteady, k0), ld(&w.cn_nc, k0));
        let (d_cm, d_cd) = (ld(&w.d_cm, k0), ld(&w.d_cd, k0));
        let (vps, ucs, uns) = (ld(&w.vp, k0), ld(&w.uc, k0), ld(&w.un, k0));
        let airspeed = ld(&w.airspeed, k0);
        let (cm0, cd0, k_ind) = (
            ld(&self.cm0, k0),
            ld(&self.cd0, k0),
            ld(&self.k_induced, k0),
        );
        let (cm_arm, q_ratio) = (ld(&self.cm_arm, k0), ld(&self.q_ratio, k0));
        let (area, chord) = (ld(&self.area_m2, k0), ld(&self.chord_m, k0));
        let mut force = [[0.0; W]; 3];
        let mut moment = [[0.0; W]; 3];
        for l in 0..W {
            let cl = cls[l];
            let cm = cm0[l] + d_cm[l] + cl * cm_arm[l] + cm_u[l];
            let cd = cd0[l] + k_ind[l] * cl * cl + d_cd[l];
            let vp = vps[l];
            let qp = 0.5 * rho * vp * vp * q_ratio[l];
            let qs = qp * area[l];
            let iv = 1.0 / vp;
            let iu = 1.0 / airspeed[l];
            let (uc, un, cn) = (ucs[l], uns[l], cn_nc[l]);
            let m = qs * chord[l] * cm;
            for a in 0..3 {
                let (c, n, ep) = (axes[a][l], axes[3 + a][l], axes[6 + a][l]);
                let ua = vel[a][l] - gust[a][l];
                let lift_dir = (uc * n - un * c) * iv;
                force[a][l] = qs * (cl * lift_dir + cn * n - cd * (ua * iu));
                moment[a][l] = m * ep;
            }
        }
        for a in 0..3 {
            let o = a * n4 + k0;
            w.force[o..o + W].copy_from_slice(&force[a]);
            w.moment[o..o + W].copy_from_slice(&moment[a]);
        }
    }
}

/// Constants of the quasi-steady bodies — fuselage segments and nacelles, the elements
/// `first..` after the lifting strips — for one vectorised pass. Both load laws of
/// [`super::bodies`] have the form
///
/// ```text
/// F = [(−ρ u_a ΔS − ½ρ X |U_c|) − ½ρ L |U|] U_c − ½ρ D |U| U
/// ```
///
/// (`u_a = U·x′`, `U_c = U − u_a x′`, `x′` the elastically rotated axis, `|U|` at least
/// [`V_MIN_M_S`]) with `(ΔS, X, L, D)` = (area growth, crossflow area, 0, drag area) for a
/// fuselage segment and (0, 0, `C_Lα D c`, drag area) for a nacelle; the zero terms add exact
/// zeros, so the results are bit for bit those of `eval_body` and `eval_nacelle`. No moment
/// about the element's reference point.
#[derive(Debug, Clone, Default)]
pub struct BodyTable {
    /// Index of the first body element.
    pub first: usize,
    /// Unrotated axis `x` of each body (body axes), per axis.
    pub axis: [Vec<f64>; 3],
    /// `ΔS` (m²), `X` (m²), `L` (m²/rad), `D` (m²) of each body.
    pub delta_area_m2: Vec<f64>,
    /// See `delta_area_m2`.
    pub crossflow_area_m2: Vec<f64>,
    /// See `delta_area_m2`.
    pub lift_area_m2: Vec<f64>,
    /// See `delta_area_m2`.
    pub drag_area_m2: Vec<f64>,
}

impl BodyTable {
    /// Append a body with axis `axis` and coefficients `[ΔS, X, L, D]`.
    pub fn push(&mut self, axis: [f64; 3], c: [f64; 4]) {
        for (a, v) in self.axis.iter_mut().zip(axis) {
            a.push(v);
        }
        self.delta_area_m2.push(c[0]);
        self.crossflow_area_m2.push(c[1]);
        self.lift_area_m2.push(c[2]);
        self.drag_area_m2.push(c[3]);
    }

    /// Forces (and zero moments) of all bodies into `w.force`, `w.moment` at density `rho`.
    #[inline(always)]
    pub fn loads(&self, rho: f64, w: &mut AeroWork) {
        let n = self.drag_area_m2.len();
        let mut j = 0;
        while j + LANES <= n {
            self.loads_block::<LANES>(j, rho, w);
            j += LANES;
        }
        while j < n {
            self.loads_block::<1>(j, rho, w);
            j += 1;
        }
    }

    /// [`Self::loads`] for the `W` bodies from `j0`.
    #[inline(always)]
    fn loads_block<const W: usize>(&self, j0: usize, rho: f64, w: &mut AeroWork) {
        let (n4, k0) = (w.n4, self.first + j0);
        let ld = |v: &[f64], o: usize| -> [f64; W] { v[o..o + W].try_into().expect("W") };
        let ld3 = |v: &[f64]| -> [[f64; W]; 3] { std::array::from_fn(|a| ld(v, a * n4 + k0)) };
        let (vel, g, th) = (ld3(&w.vel), ld3(&w.gust), ld3(&w.rot));
        let ax: [[f64; W]; 3] = std::array::from_fn(|a| ld(&self.axis[a], j0));
        let (ds, xc) = (ld(&self.delta_area_m2, j0), ld(&self.crossflow_area_m2, j0));
        let (la, da) = (ld(&self.lift_area_m2, j0), ld(&self.drag_area_m2, j0));
        let mut force = [[0.0; W]; 3];
        for l in 0..W {
            let (a, t) = (
                [ax[0][l], ax[1][l], ax[2][l]],
                [th[0][l], th[1][l], th[2][l]],
            );
            let x = [
                a[0] + (t[1] * a[2] - t[2] * a[1]),
                a[1] + (t[2] * a[0] - t[0] * a[2]),
                a[2] + (t[0] * a[1] - t[1] * a[0]),
            ];
            let u = [
                vel[0][l] - g[0][l],
                vel[1][l] - g[1][l],
                vel[2][l] - g[2][l],
            ];
            let ua = u[0] * x[0] + u[1] * x[1] + u[2] * x[2];
            let uc = [u[0] - ua * x[0], u[1] - ua * x[1], u[2] - ua * x[2]];
            let vm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
                .sqrt()
                .max(V_MIN_M_S);
            let ucm = (uc[0] * uc[0] + uc[1] * uc[1] + uc[2] * uc[2]).sqrt();
            let pot = -rho * ua * ds[l];
            let visc = -0.5 * rho * xc[l] * ucm;
            let lift = -0.5 * rho * vm * la[l];
            let drag = -0.5 * rho * vm * da[l];
            let coef = (pot + visc) + lift;
            for i in 0..3 {
                force[i][l] = coef * uc[i] + drag * u[i];
            }
        }
        for (a, f) in force.iter().enumerate() {
            let o = a * n4 + k0;
            w.force[o..o + W].copy_from_slice(f);
            w.moment[o..o + W].fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random numbers in (−1, 1), reproducible.
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut z = seed;
        (0..n)
            .map(|_| {
                z = z
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((z >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    /// The AVX2 rates and resultant equal the portable loops bit for bit.
    #[test]
    fn avx2_forms_match_the_portable_loops() {
        if !avx2_available() {
            return;
        }
        let n = 7;
        let ind = SectionIndicial::new(
            2.5,
            0.6,
            &super::super::indicial::LEISHMAN_NGUYEN,
            &super::super::indicial::KUSSNER,
            0.5,
            true,
        );
        let rows = vec![RateRow::new(&ind); n];
        let xs = noise(8 * n, 1);
        let inp: Vec<Vec<f64>> = (0..6).map(|i| noise(n, 10 + i)).collect();
        let run = |avx: bool| {
            let mut ds = vec![0.0; 8 * n];
            let (mut cn, mut cm, mut cl) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let io = RateIo {
                vp: &inp[0],
                alpha_c: &inp[1],
                alpha_g: &inp[2],
                alpha_m: &inp[3],
                q: &inp[4],
                slope: &inp[5],
                cn_nc: &mut cn,
                cm_unsteady: &mut cm,
                cl: &mut cl,
            };
            if avx {
                // SAFETY: AVX2 is available (checked at the top of the test).
                #[cfg(target_arch = "x86_64")]
                unsafe {
                    avx2::rates(&xs, &mut ds, &rows, io)
                };
            } else {
                rates_portable(&xs, &mut ds, &rows, io);
            }
            (ds, cn, cm, cl)
        };
        let (a, b) = (run(false), run(true));
        assert!(a == b, "rates differ");
        assert!(a.0.iter().all(|v| *v != 0.0));

        let nc = 3;
        let v: Vec<Vec<f64>> = (0..9).map(|i| noise(4 * nc, 20 + i)).collect();
        let ax = |i: usize| -> [&[[f64; 4]]; 3] {
            std::array::from_fn(|a| v[3 * i + a].as_chunks::<4>().0)
        };
        let p = resultant_portable(ax(0), ax(1), ax(2));
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: AVX2 is available (checked at the top of the test).
            let q = unsafe { avx2::resultant(ax(0), ax(1), ax(2)) };
            assert_eq!(p, q);
        }
    }

    #[test]
    fn atan2_matches_the_c_library() {
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let th = -PI + (i as f64 + 0.37) * (2.0 * PI / 2000.0);
            for r in [1e-3, 0.7, 1.0, 250.0] {
                let (y, x) = (r * th.sin(), r * th.cos());
                let (a, b) = (atan2(y, x), y.atan2(x));
                worst = worst.max((a - b).abs() / b.abs().max(1e-300));
            }
        }
        assert!(worst < 4.5e-16, "{worst:e}");
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (0.0, 0.0),
        ] {
            assert!((atan2(y, x) - f64::atan2(y, x)).abs() < 1e-15, "{y} {x}");
        }
        assert_eq!(atan2(-0.0, 1.0).to_bits(), (-0.0f64).to_bits());
        assert!((atan2(-0.0, -1.0) + PI).abs() < 1e-15);
    }
}
