//! The settings of an envelope run.

use super::cases::Family;
use super::error::EnvelopeError;
use serde::{Deserialize, Serialize};

/// Settings of an envelope run (defaults: every family, 12 gust gradients 9–107 m, 300 s of
/// turbulence at a quarter of the design intensity, `R1 = 0.8`, `R2 = 0.7`, `Z_mo = 12 500 m`,
/// limit load factor 2.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeOptions {
    /// The families flown.
    pub families: Vec<Family>,
    /// Number of gust gradients, evenly from 9 to 107 m (≥ 2).
    pub n_gradients: usize,
    /// Length of each turbulence record (s), 10 ..= 3600.
    pub turbulence_s: f64,
    /// rms of the turbulence flown as a fraction of `U_σ` (0 < f ≤ 1): the response is linear
    /// enough at a quarter of the design intensity, and Ā does not depend on it if it is.
    pub turbulence_fraction: f64,
    /// Sample rate of the turbulence field (Hz of flight at the trim speed).
    pub turbulence_rate_hz: f64,
    /// CS 25.341(a)(6) `R1 = MLW/MTOW`.
    pub r1: f64,
    /// `R2 = MZFW/MTOW`.
    pub r2: f64,
    /// `Z_mo`, maximum operating altitude (m).
    pub zmo_m: f64,
    /// Positive limit manoeuvring load factor (g), CS 25.337: 2.5 for this class.
    pub limit_n_g: f64,
    /// Negative limit manoeuvring load factor (g).
    pub negative_n_g: f64,
    /// Base seed of the turbulence fields and sensor noise (per-case seeds from it and the
    /// case id).
    pub seed: u64,
}

impl Default for EnvelopeOptions {
    fn default() -> Self {
        Self {
            families: Family::ALL.to_vec(),
            n_gradients: 12,
            turbulence_s: 300.0,
            turbulence_fraction: 0.25,
            turbulence_rate_hz: 100.0,
            r1: 0.8,
            r2: 0.7,
            zmo_m: 12_500.0,
            limit_n_g: 2.5,
            negative_n_g: -1.0,
            seed: 2014,
        }
    }
}

impl EnvelopeOptions {
    /// Check the ranges; the error names the field.
    pub fn validate(&self) -> Result<(), EnvelopeError> {
        if self.families.is_empty() {
            return Err(EnvelopeError::range(
                "cases",
                "(none)",
                "at least one of pitch, roll, yaw, gust, turbulence",
            ));
        }
        if !(2..=50).contains(&self.n_gradients) {
            return Err(EnvelopeError::range(
                "n_gradients",
                self.n_gradients,
                "2 ..= 50",
            ));
        }
        if !(self.turbulence_s.is_finite() && (10.0..=3600.0).contains(&self.turbulence_s)) {
            return Err(EnvelopeError::range(
                "turbulence_s",
                self.turbulence_s,
                "10 ..= 3600 s",
            ));
        }
        if !(self.turbulence_fraction > 0.0 && self.turbulence_fraction <= 1.0) {
            return Err(EnvelopeError::range(
                "turbulence_fraction",
                self.turbulence_fraction,
                "0 < f <= 1",
            ));
        }
        if !(self.turbulence_rate_hz.is_finite()
            && (20.0..=1000.0).contains(&self.turbulence_rate_hz))
        {
            return Err(EnvelopeError::range(
                "turbulence_rate_hz",
                self.turbulence_rate_hz,
                "20 ..= 1000 Hz",
            ));
        }
        if !(self.limit_n_g > 1.0 && self.limit_n_g <= 4.0) {
            return Err(EnvelopeError::range(
                "limit_n_g",
                self.limit_n_g,
                "1 < n <= 4",
            ));
        }
        if !(self.negative_n_g >= -2.0 && self.negative_n_g < 1.0) {
            return Err(EnvelopeError::range(
                "negative_n_g",
                self.negative_n_g,
                "-2 <= n < 1",
            ));
        }
        atmos::cs25::ProfileAlleviation::new(self.r1, self.r2, self.zmo_m)?;
        Ok(())
    }

    /// The gust gradients (m).
    pub fn gradients_m(&self) -> Vec<f64> {
        atmos::cs25::gradient_set(self.n_gradients).unwrap_or_default()
    }

    /// A stable text of the settings that change results (the journal's fingerprint).
    pub fn fingerprint_text(&self) -> String {
        format!(
            "g{} t{} f{} r{} {} {} {} n{} {} s{}",
            self.n_gradients,
            self.turbulence_s,
            self.turbulence_fraction,
            self.turbulence_rate_hz,
            self.r1,
            self.r2,
            self.zmo_m,
            self.limit_n_g,
            self.negative_n_g,
            self.seed
        )
    }
}

/// FNV-1a 64-bit hash of `s`: stable across runs, platforms and compiler versions.
pub fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// SplitMix64 of `x`: the per-case seed `splitmix64(seed ^ fnv1a(case id))`, independent of
/// thread order.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
