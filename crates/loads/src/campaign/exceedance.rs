//! The campaign against the loads envelope: at every station and quantity, how many samples'
//! peaks exceed the envelope's maximum (or troughs its minimum), and the probability of it.
//!
//! The envelope is `envelope.csv` of `flightloads envelope` (`station_y_m, station, component`,
//! then per quantity `shear_n`, `bending_nm`, `torsion_nm` — shear, and bending and torsion
//! about the streamwise axes, as the campaign's — the `…_max, …_max_case, …_min, …_min_case`);
//! stations are matched by name. The probability is the fraction of flown samples, with its
//! binomial standard error `√(p(1 − p)/n)` (and, when no sample exceeds, the 95 % upper bound
//! `3/n` of the rule of three).

use super::reduce::{exceedances, reduce};
use super::{CampaignError, FolderIdentity};
use crate::campaign::outputs::write_atomic;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The envelope's `(max, min)` per quantity at each station, by station name.
pub type EnvelopeLevels = BTreeMap<String, [(f64, f64); 3]>;

/// Read the levels of an `envelope.csv`.
pub fn read_envelope(path: &Path) -> Result<EnvelopeLevels, CampaignError> {
    let bad = |m: String| CampaignError::Results {
        file: path.display().to_string(),
        message: m,
    };
    let mut r = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let h = r.headers().map_err(|e| bad(e.to_string()))?.clone();
    let col = |n: &str| {
        h.iter().position(|x| x == n).ok_or_else(|| {
            bad(format!(
                "no column `{n}` (not an envelope.csv of flightloads envelope)"
            ))
        })
    };
    let js = col("station")?;
    let mut cols = vec![];
    for q in ["shear_n", "bending_nm", "torsion_nm"] {
        cols.push((col(&format!("{q}_max"))?, col(&format!("{q}_min"))?));
    }
    let mut out = BTreeMap::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let num = |j: usize| {
            rec[j]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("row {}: `{}` is not a number", i + 2, &rec[j])))
        };
        let mut lv = [(0.0, 0.0); 3];
        for (q, (jmax, jmin)) in cols.iter().enumerate() {
            lv[q] = (num(*jmax)?, num(*jmin)?);
        }
        out.insert(rec[js].to_string(), lv);
    }
    Ok(out)
}

/// One station and quantity against the envelope (`exceedance.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationExceedance {
    /// Station name.
    pub station: String,
    /// Component.
    pub component: String,
    /// Spanwise y (m).
    pub station_y_m: f64,
    /// `shear_n`, `bending_stream_nm` or `torsion_stream_nm`.
    pub quantity: &'static str,
    /// The envelope's maximum and minimum.
    pub envelope_max: f64,
    /// The envelope's minimum.
    pub envelope_min: f64,
    /// The campaign's worst peak and trough.
    pub campaign_max: f64,
    /// The campaign's worst trough.
    pub campaign_min: f64,
    /// Samples whose peak exceeds the envelope's maximum, and whose trough is below its minimum.
    pub samples_above: u64,
    /// Samples below the envelope's minimum.
    pub samples_below: u64,
    /// Probability of exceeding the maximum, and of falling below the minimum.
    pub p_above: f64,
    /// Probability of falling below the minimum.
    pub p_below: f64,
}

/// The summary of the comparison (`exceedance.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExceedanceSummary {
    /// The envelope file.
    pub envelope: String,
    /// Flown samples compared.
    pub flown: u64,
    /// Stations of the campaign the envelope has.
    pub stations_compared: usize,
    /// Station–quantity pairs where some sample leaves the envelope.
    pub exceeded: usize,
    /// Whether every sample stays inside the envelope everywhere.
    pub inside: bool,
    /// The 95 % upper bound of an exceedance probability no sample showed (`3/n`).
    pub p_upper_95_if_none: f64,
    /// Per station and quantity.
    pub stations: Vec<StationExceedance>,
}

/// Compare the campaign in `dir` with the envelope of `envelope_csv`; writes `exceedance.csv`
/// and `exceedance.json` there.
pub fn write_exceedance(
    dir: &Path,
    id: &FolderIdentity,
    envelope_csv: &Path,
) -> Result<ExceedanceSummary, CampaignError> {
    let env = read_envelope(envelope_csv)?;
    let layout = id.layout();
    let path = dir.join("samples.csv");
    let red = reduce(&path, &layout, id.stations.len())?;
    let flown = red.samples - red.failures.len() as u64;
    if flown == 0 {
        return Err(CampaignError::Mismatch(format!(
            "{}: no flown sample to compare with the envelope",
            dir.display()
        )));
    }
    // Levels for every station (a station the envelope lacks is never exceeded: ±∞).
    let levels: Vec<[(f64, f64); 3]> = id
        .stations
        .iter()
        .map(|s| {
            env.get(&s.name)
                .copied()
                .unwrap_or([(f64::INFINITY, f64::NEG_INFINITY); 3])
        })
        .collect();
    let counts = exceedances(&path, &layout, &levels)?;
    let n = flown.max(1) as f64;
    let mut rows = vec![];
    for (k, s) in id.stations.iter().enumerate() {
        let Some(lv) = env.get(&s.name) else { continue };
        for (q, name) in super::samples::QUANTITIES.iter().enumerate() {
            let (above, below) = counts[k][q];
            rows.push(StationExceedance {
                station: s.name.clone(),
                component: s.component.clone(),
                station_y_m: s.y_m,
                quantity: name,
                envelope_max: lv[q].0,
                envelope_min: lv[q].1,
                campaign_max: red.worst[k][q].0.value,
                campaign_min: red.worst[k][q].1.value,
                samples_above: above,
                samples_below: below,
                p_above: above as f64 / n,
                p_below: below as f64 / n,
            });
        }
    }
    let exceeded = rows
        .iter()
        .filter(|r| r.samples_above + r.samples_below > 0)
        .count();
    let summary = ExceedanceSummary {
        envelope: envelope_csv.display().to_string(),
        flown,
        stations_compared: rows.len() / 3,
        exceeded,
        inside: exceeded == 0,
        p_upper_95_if_none: 3.0 / n,
        stations: rows,
    };
    let mut w = csv::Writer::from_writer(vec![]);
    let io =
        |e: csv::Error| CampaignError::io(&dir.join("exceedance.csv"), std::io::Error::other(e));
    for r in &summary.stations {
        w.serialize(r).map_err(io)?;
    }
    let bytes = w.into_inner().map_err(|e| {
        CampaignError::io(
            &dir.join("exceedance.csv"),
            std::io::Error::other(e.to_string()),
        )
    })?;
    write_atomic(&dir.join("exceedance.csv"), &bytes)?;
    write_atomic(
        &dir.join("exceedance.json"),
        &serde_json::to_vec_pretty(&summary).expect("json"),
    )?;
    Ok(summary)
}
