//! Loads and stores of one half (four lanes) of an eight-lane chunk as a 256-bit vector: the
//! shared memory access of the AVX2 kernels of [`super::shapes`] and [`super::adams`].
//!
//! Safe to call only where the processor has AVX; every caller is a
//! `#[target_feature(enable = "avx2")]` function run after the feature check.

use std::arch::x86_64::{__m256d, _mm256_loadu_pd, _mm256_storeu_pd};

/// Lanes `4h .. 4h + 4` of `a` (`h` = 0 or 1).
#[inline(always)]
pub(super) fn half(a: &[f64; 8], h: usize) -> __m256d {
    let p = a[4 * h..4 * h + 4].as_ptr();
    // SAFETY: `p` points to four readable f64 (the slice above; unaligned load). Only called
    // from `#[target_feature(enable = "avx2")]` functions (see the module docs).
    unsafe { _mm256_loadu_pd(p) }
}

/// Store `v` into lanes `4h .. 4h + 4` of `out`.
#[inline(always)]
pub(super) fn store_half(out: &mut [f64; 8], h: usize, v: __m256d) {
    let p = out[4 * h..4 * h + 4].as_mut_ptr();
    // SAFETY: `p` points to four writable f64 (the slice above; unaligned store); as [`half`].
    unsafe { _mm256_storeu_pd(p, v) }
}
