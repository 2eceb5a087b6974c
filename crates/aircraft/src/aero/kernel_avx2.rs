//! AVX2 forms of two loops of [`super`] (the kernel module): the per-strip indicial rates and
//! the load resultant. Only multiplications, subtractions and additions in the order of the
//! portable loops — no fused multiply–adds — so both forms give identical results bit for bit
//! (tested). Selected at run time by the caller.

use super::{RateIo, RateRow};
use crate::aero::indicial::{idx, N_SECTION_STATES};
use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_set_pd,
    _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd,
};

#[inline(always)]
fn load(a: &[f64; 4]) -> __m256d {
    // SAFETY: `a` is four readable f64 (unaligned load).
    unsafe { _mm256_loadu_pd(a.as_ptr()) }
}

#[inline(always)]
fn store(out: &mut [f64; 4], v: __m256d) {
    // SAFETY: `out` is four writable f64 (unaligned store).
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) }
}

/// Halves `[0..4]`, `[4..8]` of an eight-state row.
#[inline(always)]
fn halves(a: &[f64; N_SECTION_STATES]) -> (&[f64; 4], &[f64; 4]) {
    let (lo, hi) = a.as_chunks::<4>().0.split_at(1);
    (&lo[0], &hi[0])
}

/// [`super::LiftingTable::rates`] (before the stall limiter) on the strips of `io`: states `xs`
/// and derivatives `ds`, eight per strip; one strip's states as two 256-bit vectors.
#[target_feature(enable = "avx2")]
pub fn rates(xs: &[f64], ds: &mut [f64], rows: &[RateRow], io: RateIo<'_>) {
    use idx::*;
    const NS: usize = N_SECTION_STATES;
    let states = xs
        .as_chunks::<NS>()
        .0
        .iter()
        .zip(ds.as_chunks_mut::<NS>().0);
    let n = io.cl.len();
    for (j, ((xl, dl), row)) in states.zip(rows).enumerate().take(n) {
        let (v, ac, ag, am, q) = (
            io.vp[j],
            io.alpha_c[j],
            io.alpha_g[j],
            io.alpha_m[j],
            io.q[j],
        );
        let (x0, x1) = halves(xl);
        let (g0, g1) = halves(&row.gain);
        let (l0, l1) = halves(&row.lam_per_v);
        // Inputs (α_c, α_c, α_g, α_g) and (α_m, q, q, q) (`set_pd` lists the lanes high to low).
        let (in0, in1) = (_mm256_set_pd(ag, ag, ac, ac), _mm256_set_pd(q, q, q, am));
        let e0 = _mm256_sub_pd(_mm256_mul_pd(load(g0), in0), load(x0));
        let e1 = _mm256_sub_pd(_mm256_mul_pd(load(g1), in1), load(x1));
        let vv = _mm256_set1_pd(v);
        let (d0, d1) = dl.as_chunks_mut::<4>().0.split_at_mut(1);
        store(&mut d0[0], _mm256_mul_pd(_mm256_mul_pd(load(l0), vv), e0));
        store(&mut d1[0], _mm256_mul_pd(_mm256_mul_pd(load(l1), vv), e1));
        let mut e = [0.0; 4];
        store(&mut e, e1);
        let (ea, eq, emq) = (e[XA - 4], e[XQ - 4], e[XMQ - 4]);
        let alpha_e = row.c_alpha * ac + xl[Z1] + xl[Z2] + row.c_gust * ag + xl[G1] + xl[G2];
        let im = row.inv_mach;
        io.cn_nc[j] = im * (4.0 * ea + eq);
        io.cm_unsteady[j] = -im * (ea + 7.0 / 12.0 * emq) - row.cmq_circ * xl[XCQ];
        io.cl[j] = io.slope[j] * alpha_e;
    }
}

/// [`super::AeroWork::resultant`] on the axis arrays (`nc` chunks of 4 each): force, moment and
/// arm components `f`, `m`, `r`.
#[target_feature(enable = "avx2")]
pub fn resultant(f: [&[[f64; 4]]; 3], m: [&[[f64; 4]]; 3], r: [&[[f64; 4]]; 3]) -> [[f64; 4]; 6] {
    let z = _mm256_setzero_pd();
    let mut acc = [z; 6];
    let nc = f[0].len();
    for c in 0..nc.min(f[1].len()).min(f[2].len()) {
        let (fx, fy, fz) = (load(&f[0][c]), load(&f[1][c]), load(&f[2][c]));
        let (mx, my, mz) = (load(&m[0][c]), load(&m[1][c]), load(&m[2][c]));
        let (rx, ry, rz) = (load(&r[0][c]), load(&r[1][c]), load(&r[2][c]));
        let cr = |a: __m256d, b: __m256d, c: __m256d, d: __m256d| {
            _mm256_sub_pd(_mm256_mul_pd(a, b), _mm256_mul_pd(c, d))
        };
        acc[0] = _mm256_add_pd(acc[0], fx);
        acc[1] = _mm256_add_pd(acc[1], fy);
        acc[2] = _mm256_add_pd(acc[2], fz);
        acc[3] = _mm256_add_pd(acc[3], _mm256_add_pd(mx, cr(ry, fz, rz, fy)));
        acc[4] = _mm256_add_pd(acc[4], _mm256_add_pd(my, cr(rz, fx, rx, fz)));
        acc[5] = _mm256_add_pd(acc[5], _mm256_add_pd(mz, cr(rx, fy, ry, fx)));
    }
    let mut out = [[0.0; 4]; 6];
    for (o, a) in out.iter_mut().zip(acc) {
        store(o, a);
    }
    out
}
