//! Ā from the linearised aircraft in the frequency domain: the cross-check of the time-domain
//! continuous-turbulence analysis.
//!
//! The linear aircraft (`aircraft::linearize`, rigid + elastic + aerodynamic states, about the
//! level trim) gets one gust input per 1 m slab of the flight path along the body's length:
//! column `B_k`, row `D_k` of a vertical gust `w_k` acting on the aerodynamic elements whose
//! NED north coordinate lies in slab `k` (central differences of the model's right-hand side
//! and of the force summation, ±0.01 m/s). A frozen field flown through at the true airspeed
//! `V` reaches slab `k` (centre `x_k` ahead of the CG) `x_k/V` earlier than the CG, so the
//! response of output `y` to the vertical gust `w` at the CG is
//!
//! `H(jω) = C (jωI − A)⁻¹ Σ_k B_k e^{jωx_k/V} + Σ_k D_k e^{jωx_k/V}`
//!
//! (controls held at trim: the FCS is not in this loop), and with the one-sided von Kármán
//! spectrum `Φ_w(ω)` of `atmos` (integrating to σ_w²)
//!
//! `Ā² = ∫ |H(jω)|² Φ_w(ω) dω / ∫ Φ_w(ω) dω`, `N₀ = (1/2π) √(∫ ω²|H|²Φ_w dω / ∫ |H|²Φ_w dω)`
//!
//! over `ω_min ≤ ω ≤ 200 rad/s` on 4000 logarithmically spaced frequencies (trapezoids), where
//! `ω_min = 2π/T` drops what a record of `T` seconds cannot hold. `A` is reduced to Hessenberg
//! form once (`A = Q H Qᵀ`), each frequency then costs O(n²).

use super::error::EnvelopeError;
use aircraft::dynamics::gust::GustField;
use aircraft::linearize::{linearize, N_RIGID_LIN};
use aircraft::loads::{LoadsRecovery, SectionLoads};
use aircraft::model::FlexibleAircraft;
use aircraft::structure::Component;
use aircraft::trim::TrimResult;
use nalgebra::{Complex, DMatrix};

/// A vertical gust `w_down_mps` on every point whose north coordinate is in `[lo, hi)`.
struct SlabGust {
    lo: f64,
    hi: f64,
    w_down_mps: f64,
}

impl GustField for SlabGust {
    fn velocity_ned(&self, _t: f64, p: [f64; 3]) -> [f64; 3] {
        if p[0] >= self.lo && p[0] < self.hi {
            [0.0, 0.0, self.w_down_mps]
        } else {
            [0.0; 3]
        }
    }
}

/// The frequency-domain result for one output.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SpectralAbar {
    /// The output (`wing_right_root_bending_nm`, elastic-axis bending at the side of body).
    pub output: String,
    /// `Ā` (output unit per m/s).
    pub a_bar: f64,
    /// `N₀` (1/s).
    pub n0_per_s: f64,
    /// Gust slabs with a non-zero effect.
    pub slabs: usize,
    /// Lowest frequency integrated (rad/s).
    pub omega_min_rad_s: f64,
    /// Linear states.
    pub states: usize,
}

/// Ā and N₀ of the right-wing root's elastic-axis bending (`linearize`'s output
/// `wing_right_root_bending_nm`) for vertical von Kármán turbulence of `spec` (its w axis) at
/// the trim of `model`, controls held, records of `record_s` seconds (module docs).
pub fn vertical_a_bar(
    model: &FlexibleAircraft,
    trim: &TrimResult,
    spec: &atmos::TurbulenceSpec,
    record_s: f64,
) -> Result<SpectralAbar, EnvelopeError> {
    let mut m = model.clone();
    let lin = linearize(&mut m, trim)?;
    let name = "wing_right_root_bending_nm";
    let row = lin
        .outputs
        .iter()
        .position(|o| o == name)
        .ok_or_else(|| EnvelopeError::range("output", name, "an output of the linear model"))?;
    let l = m.layout();
    let n = lin.a.nrows();
    let mut rec = LoadsRecovery::new(&m)?;
    let root = rec
        .root(Component::WingRight)
        .ok_or_else(|| EnvelopeError::range("stations", "none", "a right-wing root"))?;
    let mut sections = vec![SectionLoads::default(); rec.n_stations()];
    let x = trim.x.clone();
    let u = trim.controls;
    let mut dx = vec![0.0; l.len];
    let h = 0.01;
    let mut eval = |m: &mut FlexibleAircraft, g: &SlabGust, f: &mut Vec<f64>| -> f64 {
        m.derivatives(0.0, &x, &u, g, &mut dx);
        let mut fl = vec![0.0; n];
        fl[0..3].copy_from_slice(&dx[l.vel..l.vel + 3]);
        fl[3..6].copy_from_slice(&dx[l.rates..l.rates + 3]);
        fl[N_RIGID_LIN..].copy_from_slice(&dx[l.eta..]);
        *f = fl;
        rec.force_summation(m, &x, &dx, &mut sections);
        sections[root].bending_nm
    };
    let (mut cols, mut ds, mut xs) = (Vec::new(), Vec::new(), Vec::new());
    let (mut fp, mut fm) = (Vec::new(), Vec::new());
    for k in -90..70 {
        let (lo, hi) = (k as f64, k as f64 + 1.0);
        let yp = eval(
            &mut m,
            &SlabGust {
                lo,
                hi,
                w_down_mps: h,
            },
            &mut fp,
        );
        let ym = eval(
            &mut m,
            &SlabGust {
                lo,
                hi,
                w_down_mps: -h,
            },
            &mut fm,
        );
        let b: Vec<f64> = fp
            .iter()
            .zip(&fm)
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect();
        let d = (yp - ym) / (2.0 * h);
        if b.iter().any(|v| *v != 0.0) || d != 0.0 {
            cols.push(b);
            ds.push(d);
            xs.push(0.5 * (lo + hi));
        }
    }
    let (q, hm) = nalgebra::Hessenberg::new(lin.a.clone()).unpack();
    let qt = q.transpose();
    let bq: Vec<Vec<f64>> = cols
        .iter()
        .map(|b| {
            (&qt * nalgebra::DVector::from_column_slice(b))
                .iter()
                .copied()
                .collect()
        })
        .collect();
    let cq: Vec<f64> = (lin.c.row(row) * &q).iter().copied().collect();
    let v = trim.tas_m_s;
    let omega_min = 2.0 * std::f64::consts::PI / record_s;
    let n_w = 4000;
    let (lw0, lw1) = (omega_min.ln(), 200f64.ln());
    let mut prev: Option<(f64, f64, f64, f64)> = None;
    let (mut i_load, mut i_load2, mut i_gust) = (0.0, 0.0, 0.0);
    for i in 0..n_w {
        let w = (lw0 + (lw1 - lw0) * i as f64 / (n_w - 1) as f64).exp();
        let phase: Vec<Complex<f64>> = xs
            .iter()
            .map(|&xk| Complex::from_polar(1.0, w * xk / v))
            .collect();
        let mut rhs = vec![Complex::new(0.0, 0.0); n];
        let mut dsum = Complex::new(0.0, 0.0);
        for (k, p) in phase.iter().enumerate() {
            for (r, bv) in rhs.iter_mut().zip(&bq[k]) {
                *r += *p * *bv;
            }
            dsum += *p * ds[k];
        }
        let y = solve_hessenberg(&hm, Complex::new(0.0, w), rhs);
        let hw: Complex<f64> = cq.iter().zip(&y).map(|(c, v)| v * *c).sum::<Complex<f64>>() + dsum;
        let phi = spec.temporal_psd(atmos::Axis::W, w, v);
        let (g2, s) = (hw.norm_sqr() * phi, phi);
        if let Some((w0, g0, s0, _)) = prev {
            let dw = w - w0;
            i_load += 0.5 * dw * (g0 + g2);
            i_load2 += 0.5 * dw * (w0 * w0 * g0 + w * w * g2);
            i_gust += 0.5 * dw * (s0 + s);
        }
        prev = Some((w, g2, s, 0.0));
    }
    Ok(SpectralAbar {
        output: name.into(),
        a_bar: (i_load / i_gust).sqrt(),
        n0_per_s: (i_load2 / i_load).sqrt() / (2.0 * std::f64::consts::PI),
        slabs: xs.len(),
        omega_min_rad_s: omega_min,
        states: n,
    })
}

/// Solve `(s I − H) y = rhs` for upper-Hessenberg `H` by Gaussian elimination with pivoting
/// between adjacent rows (O(n²)).
fn solve_hessenberg(
    h: &DMatrix<f64>,
    s: Complex<f64>,
    mut y: Vec<Complex<f64>>,
) -> Vec<Complex<f64>> {
    let n = h.nrows();
    let mut m: Vec<Complex<f64>> = vec![Complex::new(0.0, 0.0); n * n];
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            m[i * n + j] = Complex::new(-h[(i, j)], 0.0);
        }
        m[i * n + i] += s;
    }
    for k in 0..n.saturating_sub(1) {
        let (r0, r1) = (k * n, (k + 1) * n);
        if m[r1 + k].norm_sqr() > m[r0 + k].norm_sqr() {
            for j in k..n {
                m.swap(r0 + j, r1 + j);
            }
            y.swap(k, k + 1);
        }
        if m[r0 + k].norm_sqr() == 0.0 {
            continue;
        }
        let f = m[r1 + k] / m[r0 + k];
        if f.norm_sqr() != 0.0 {
            for j in k..n {
                let v = m[r0 + j];
                m[r1 + j] -= f * v;
            }
            let v = y[k];
            y[k + 1] -= f * v;
        }
    }
    for i in (0..n).rev() {
        let mut acc = y[i];
        for j in i + 1..n {
            acc -= m[i * n + j] * y[j];
        }
        y[i] = acc / m[i * n + i];
    }
    y
}
