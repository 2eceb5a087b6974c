//! The flight-point grid: Mach × altitude × mass, each point trimmed in level flight.
//!
//! The default grid ([`default_grid`], 53 points) spans the transport's envelope at four
//! masses — 200 t (light, near zero fuel), 250 t, 290 t (the paper's Table 1 mass) and 333 t
//! (maximum take-off of the class) — over 13 Mach–altitude pairs:
//!
//! | altitude (ft) | Mach |
//! |---|---|
//! | 0 | 0.30, 0.45, 0.55 |
//! | 10 000 | 0.50, 0.65 |
//! | 20 000 | 0.50, 0.65, 0.80 |
//! | 30 000 | 0.70, 0.85 |
//! | 35 000 | 0.80, 0.90 |
//! | 40 000 | 0.85 |
//!
//! (13 × 4 = 52 points) plus the paper's Table 1 point, M 0.6 / 12 000 ft / 290 t: 53. The
//! dynamic pressures run from 6.4 kPa (M 0.3, sea level) to 30 kPa (M 0.65, 10 000 ft), inside
//! the FCS's gain schedules (3–36 kPa, M 0.2–0.95); the heavy high-altitude points ask for lift
//! coefficients near the model's validity and may not trim (they are then skipped by name).
//!
//! A grid file is a CSV table with the header `name,mach,alt_ft,mass_kg` (one row per point;
//! altitude in feet at the boundary, metres inside).

use super::error::EnvelopeError;
use serde::{Deserialize, Serialize};

/// Feet to metres.
pub const FT_TO_M: f64 = 0.3048;

/// One flight point of the grid: Mach number, ISA altitude (m) and mass (kg).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridPoint {
    /// Unique name (used in case ids and reports).
    pub name: String,
    /// Mach number.
    pub mach: f64,
    /// Altitude (m, ISA geopotential).
    pub alt_m: f64,
    /// Aircraft mass (kg); the difference from the structural mass is ballast at the CG.
    pub mass_kg: f64,
}

impl GridPoint {
    /// The point `name` at Mach `mach`, altitude `alt_ft` (ft) and mass `mass_kg` (kg).
    pub fn new(name: impl Into<String>, mach: f64, alt_ft: f64, mass_kg: f64) -> Self {
        Self {
            name: name.into(),
            mach,
            alt_m: alt_ft * FT_TO_M,
            mass_kg,
        }
    }

    /// The point's altitude in feet.
    pub fn alt_ft(&self) -> f64 {
        self.alt_m / FT_TO_M
    }
}

/// The 13 Mach–altitude pairs of the default grid: `(alt_ft, mach)`.
pub const DEFAULT_MACH_ALT: [(f64, f64); 13] = [
    (0.0, 0.30),
    (0.0, 0.45),
    (0.0, 0.55),
    (10_000.0, 0.50),
    (10_000.0, 0.65),
    (20_000.0, 0.50),
    (20_000.0, 0.65),
    (20_000.0, 0.80),
    (30_000.0, 0.70),
    (30_000.0, 0.85),
    (35_000.0, 0.80),
    (35_000.0, 0.90),
    (40_000.0, 0.85),
];

/// The four masses of the default grid (kg).
pub const DEFAULT_MASSES_KG: [f64; 4] = [200_000.0, 250_000.0, 290_000.0, 333_000.0];

fn point_name(mach: f64, alt_ft: f64, mass_kg: f64) -> String {
    format!(
        "M{:.2}_FL{:03.0}_{:.0}t",
        mach,
        alt_ft / 100.0,
        mass_kg / 1000.0
    )
}

/// The default 53-point grid (module docs): the Table 1 point first, then mass by mass the
/// 13 Mach–altitude pairs.
pub fn default_grid() -> Vec<GridPoint> {
    let mut g = vec![GridPoint::new(
        point_name(0.6, 12_000.0, 290_000.0),
        0.6,
        12_000.0,
        290_000.0,
    )];
    for &m in &DEFAULT_MASSES_KG {
        for &(h, mach) in &DEFAULT_MACH_ALT {
            g.push(GridPoint::new(point_name(mach, h, m), mach, h, m));
        }
    }
    g
}

/// The reduced grid of `flightloads run`'s envelope stage: the Table 1 point, a low-altitude
/// high-dynamic-pressure point (M 0.55, sea level) and a cruise point (M 0.85, 30 000 ft), at
/// 290 t.
pub fn reduced_grid() -> Vec<GridPoint> {
    [(0.6, 12_000.0), (0.55, 0.0), (0.85, 30_000.0)]
        .iter()
        .map(|&(mach, h)| GridPoint::new(point_name(mach, h, 290_000.0), mach, h, 290_000.0))
        .collect()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Row {
    name: String,
    mach: f64,
    alt_ft: f64,
    mass_kg: f64,
}

/// Parse a grid CSV (`name,mach,alt_ft,mass_kg`); `file` names it in errors. Values are checked
/// for being numbers and names for being unique and non-empty here; whether a point can be
/// flown (atmosphere, Mach range, FCS schedule, trim) is decided when it is trimmed, and a
/// point that cannot is skipped by name, not refused.
pub fn parse_grid_csv(text: &str, file: &str) -> Result<Vec<GridPoint>, EnvelopeError> {
    let err = |message: String| EnvelopeError::Grid {
        file: file.into(),
        message,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = rdr
        .headers()
        .map_err(|e| err(format!("header: {e}")))?
        .clone();
    let want = ["name", "mach", "alt_ft", "mass_kg"];
    if header.iter().collect::<Vec<_>>() != want {
        return Err(err(format!(
            "header must be `{}`, found `{}`",
            want.join(","),
            header.iter().collect::<Vec<_>>().join(",")
        )));
    }
    let mut out: Vec<GridPoint> = Vec::new();
    for (i, r) in rdr.deserialize::<Row>().enumerate() {
        let r = r.map_err(|e| err(format!("row {}: {e}", i + 1)))?;
        for (f, v) in [
            ("mach", r.mach),
            ("alt_ft", r.alt_ft),
            ("mass_kg", r.mass_kg),
        ] {
            if !v.is_finite() {
                return Err(err(format!(
                    "row {} ({}): {f} = {v} is not finite",
                    i + 1,
                    r.name
                )));
            }
        }
        if r.name.is_empty() || out.iter().any(|p| p.name == r.name) {
            return Err(err(format!(
                "row {}: name `{}` must be non-empty and unique",
                i + 1,
                r.name
            )));
        }
        out.push(GridPoint::new(r.name, r.mach, r.alt_ft, r.mass_kg));
    }
    if out.is_empty() {
        return Err(err("no points".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_grid_has_53_unique_points() {
        let g = default_grid();
        assert_eq!(g.len(), 53);
        let mut names: Vec<_> = g.iter().map(|p| p.name.clone()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 53);
        assert_eq!(g[0].name, "M0.60_FL120_290t");
    }

    #[test]
    fn grid_files_parse_and_bad_ones_name_the_row() {
        let ok = "name,mach,alt_ft,mass_kg\na,0.6,12000,290000\nb, 0.5 ,0,250000\n";
        let g = parse_grid_csv(ok, "g.csv").unwrap();
        assert_eq!(g.len(), 2);
        assert!((g[0].alt_m - 3657.6).abs() < 1e-9);
        let bad = "name,mach,alt_ft,mass_kg\na,x,12000,290000\n";
        let e = parse_grid_csv(bad, "g.csv").unwrap_err().to_string();
        assert!(e.contains("g.csv") && e.contains("row 1"), "{e}");
        let dup = "name,mach,alt_ft,mass_kg\na,0.6,1,1\na,0.6,1,1\n";
        assert!(parse_grid_csv(dup, "g.csv").is_err());
    }
}
