//! What one case at one grid point gives: its peaks at every station (the values it
//! contributes to the envelope) and what the family adds (gust input, turbulence statistics).

use super::cases::{CaseKind, Family};
use super::recorder::StationPeaks;
use serde::{Deserialize, Serialize};

/// The discrete gust flown.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GustInfo {
    /// Gradient H (m).
    pub h_m: f64,
    /// Design gust velocity `U_ds = U_ref F_g (H/107)^(1/6)` (m/s EAS).
    pub u_ds_eas_mps: f64,
    /// `U_ds` in TAS at the point's altitude (m/s).
    pub u_ds_tas_mps: f64,
    /// Largest vertical velocity of the field the aircraft flew through, sampled along its
    /// path every 0.1 m (m/s TAS, signed: up positive): `±U_ds` for a 1 − cos gust.
    pub peak_input_tas_mps: f64,
}

/// Continuous-turbulence statistics of one station and quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TurbulenceLoad {
    /// The 1 g load `P_1g` (value at the trimmed start).
    pub p_1g: f64,
    /// Mean over the record.
    pub mean: f64,
    /// `σ_load` over the record.
    pub sigma: f64,
    /// `Ā = σ_load/σ_gust` (load per m/s).
    pub a_bar: f64,
    /// `N₀`: up-crossings of `P_1g` per second.
    pub n0_per_s: f64,
    /// Limit load `P_1g + U_σ Ā`.
    pub limit_max: f64,
    /// Limit load `P_1g − U_σ Ā`.
    pub limit_min: f64,
}

/// The continuous-turbulence result of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TurbulenceInfo {
    /// Record length (s).
    pub duration_s: f64,
    /// rms of the run's turbulence on every axis it has (m/s TAS): the spectrum's σ.
    pub sigma_run_mps: f64,
    /// Realised rms of the gust component the Ā refer to over the length flown (w for the
    /// vertical and all-axes runs, v for the lateral run; m/s).
    pub sigma_gust_mps: f64,
    /// Design intensity `U_σ = U_σref F_g` (m/s TAS).
    pub u_sigma_tas_mps: f64,
    /// Per station `[shear, bending, torsion]`.
    pub loads: Vec<[TurbulenceLoad; 3]>,
    /// Per station, correlation coefficient of bending and torsion.
    pub rho_bending_torsion: Vec<f64>,
    /// Root bending exceedance: levels `P_1g + kσ` (k = 0, 0.5, … 4), counted up-crossings
    /// per second and Rice's `N(y) = N₀ exp(−(y − ȳ)²/2σ²)`.
    pub root_exceedance: Vec<Exceedance>,
}

/// One level of an exceedance curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Exceedance {
    /// Level (N·m).
    pub level: f64,
    /// Level in σ above `P_1g`.
    pub k_sigma: f64,
    /// Up-crossings per second counted in the record.
    pub counted_per_s: f64,
    /// Rice's formula.
    pub rice_per_s: f64,
}

/// One case at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// `<point>/<case label>`.
    pub id: String,
    /// Point name.
    pub point: String,
    /// Point index in the grid.
    pub point_index: usize,
    /// The case.
    pub case: CaseKind,
    /// Its family.
    pub family: Family,
    /// Smallest and largest CG load factor in the counted window (g).
    pub nz_range_g: (f64, f64),
    /// Length flown (s).
    pub flown_s: f64,
    /// The counted window's end (s).
    pub counted_until_s: f64,
    /// Per station `[shear, bending, torsion]`: the case's envelope values (for turbulence the
    /// limit loads `P_1g ± U_σ Ā`, with the correlated loads of the equal-probability ellipse).
    pub peaks: Vec<[StationPeaks; 3]>,
    /// Per station the 1 g loads at the start.
    pub one_g: Vec<[f64; 3]>,
    /// The gust, for gust cases.
    pub gust: Option<GustInfo>,
    /// The statistics, for turbulence cases.
    pub turbulence: Option<TurbulenceInfo>,
    /// Wall time of the case (s).
    pub wall_s: f64,
}
