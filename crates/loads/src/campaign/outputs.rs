//! A campaign folder's result files and the merge of shard folders.
//!
//! * `identity.json` — [`super::FolderIdentity`]: the campaign and the folder's shard;
//! * `samples.csv` — one row per sample ([`super::samples`]);
//! * `worst.csv` — per station: `station_y_m, component, station`, then `shear_max_n,
//!   shear_min_n, bending_max_nm, bending_min_nm, torsion_max_nm, torsion_min_nm`, then for each
//!   the sample that set it and its time (`shear_max_sample, shear_max_t_s`, …);
//! * `percentiles.csv` — per station and quantity the percentiles of the per-sample peaks and
//!   troughs ([`super::reduce::PERCENTILES`]);
//! * `campaign.json` — [`CampaignSummary`].
//!
//! Every file is written whole to a temporary name and renamed, so a folder never holds a
//! half-written result.

use super::reduce::{percentiles, reduce, Reduction, Worst, PERCENTILES};
use super::samples::{read_rows, SampleStore, METRICS, QUANTITIES};
use super::{CampaignError, CampaignIdentity, FolderIdentity, RunCounts, Shard};
use pvs::StationInfo;
use serde::Serialize;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Write `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CampaignError> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, bytes).map_err(|e| CampaignError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| CampaignError::io(path, e))
}

/// The fields in which two folder identities differ, in words.
pub fn difference(a: &FolderIdentity, b: &FolderIdentity) -> String {
    let (x, y) = (&a.campaign, &b.campaign);
    let mut d = vec![];
    if x.task != y.task {
        d.push(format!("task {} vs {}", x.task, y.task));
    }
    if x.seed != y.seed {
        d.push(format!("seed {} vs {}", x.seed, y.seed));
    }
    if x.samples != y.samples {
        d.push(format!("samples {} vs {}", x.samples, y.samples));
    }
    if x.population_hash != y.population_hash {
        d.push("population".into());
    }
    if x.reference_hash != y.reference_hash {
        d.push("reference trajectory".into());
    }
    if x.fly_options != y.fly_options {
        d.push("flight settings (turbulence, guidance, throttle)".into());
    }
    if x.build != y.build {
        d.push(format!("build {} vs {}", x.build, y.build));
    }
    if a.params != b.params || a.stations != b.stations {
        d.push("pilot or load-station columns".into());
    }
    if a.shard != b.shard {
        d.push(format!("shard {} vs {}", a.shard, b.shard));
    }
    d.join(", ")
}

/// A worst value with the sample and time that set it (`campaign.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorstAt {
    /// The value.
    pub value: f64,
    /// The sample (index).
    pub sample: u64,
    /// Time in that flight (s).
    pub t_s: f64,
}

impl From<Worst> for WorstAt {
    fn from(w: Worst) -> Self {
        Self {
            value: w.value,
            sample: w.sample,
            t_s: w.t_s,
        }
    }
}

/// A failed sample (`campaign.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// Sample index.
    pub sample: u64,
    /// Why.
    pub reason: String,
}

/// `campaign.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignSummary {
    /// The campaign (task, seed, samples, hashes, settings, build).
    pub campaign: CampaignIdentity,
    /// The folder's shard (`0/1`: the whole campaign).
    pub shard: Shard,
    /// Samples in the folder (all of the shard's when `complete`).
    pub samples_done: u64,
    /// Whether every sample of the shard is in the folder.
    pub complete: bool,
    /// This invocation's counts and wall time (`None` for a merge).
    pub run: Option<RunCounts>,
    /// Wall time of this invocation (s).
    pub wall_time_s: Option<f64>,
    /// Failed samples (count).
    pub failed: u64,
    /// The failed samples, by index, with their reasons.
    pub failures: Vec<Failure>,
    /// Flown samples that left the reference tunnel at some time.
    pub outside_tunnel: u64,
    /// The right-wing root's station name (its side of body).
    pub root_station: String,
    /// Worst right-wing root bending moment, largest (N m).
    pub root_bending_max_nm: WorstAt,
    /// Worst right-wing root bending moment, smallest (N m).
    pub root_bending_min_nm: WorstAt,
    /// Worst right-wing root torsion, largest (N m).
    pub root_torsion_max_nm: WorstAt,
    /// Worst right-wing root torsion, smallest (N m).
    pub root_torsion_min_nm: WorstAt,
    /// Largest CG load factor of any sample (g).
    pub nz_max: WorstAt,
    /// Smallest CG load factor of any sample (g).
    pub nz_min: WorstAt,
    /// Largest distance to the reference path of any sample (m).
    pub max_path_deviation_m: WorstAt,
    /// How the pilots were drawn.
    pub distribution: &'static str,
}

/// How pilots are drawn (`campaign.json`).
pub const DISTRIBUTION: &str = "each drawn parameter independently from the piecewise-linear \
quantile function through (0, min) (1/4, q1) (1/2, median) (3/4, q3) (1, max) of the population \
box (exact asymmetric quartiles, within the non-outlier range); the rest at the base pilot";

/// The right-wing root: its side-of-body station (as `aircraft::loads::LoadsRecovery::root`).
fn root_station(stations: &[StationInfo]) -> Result<usize, CampaignError> {
    stations
        .iter()
        .position(|s| s.component == "wing_right" && s.side_of_body)
        .or_else(|| stations.iter().position(|s| s.component == "wing_right"))
        .ok_or_else(|| CampaignError::Mismatch("no right-wing station".into()))
}

fn worst_csv(stations: &[StationInfo], r: &Reduction) -> Result<Vec<u8>, CampaignError> {
    let mut w = csv::Writer::from_writer(vec![]);
    let units = ["n", "nm", "nm"];
    let short = ["shear", "bending", "torsion"];
    let mut h = vec![
        "station_y_m".to_string(),
        "component".into(),
        "station".into(),
    ];
    for (q, u) in short.iter().zip(units) {
        h.push(format!("{q}_max_{u}"));
        h.push(format!("{q}_min_{u}"));
    }
    for q in short {
        for k in ["max", "min"] {
            h.push(format!("{q}_{k}_sample"));
            h.push(format!("{q}_{k}_t_s"));
        }
    }
    let io = |e: csv::Error| CampaignError::io(Path::new("worst.csv"), std::io::Error::other(e));
    w.write_record(&h).map_err(io)?;
    // No flown sample (every one failed): empty fields, never an infinity or a NaN.
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v:?}")
        } else {
            String::new()
        }
    };
    for (s, worst) in stations.iter().zip(&r.worst) {
        let mut row = vec![num(s.y_m), s.component.clone(), s.name.clone()];
        for (hi, lo) in worst {
            row.push(num(hi.value));
            row.push(num(lo.value));
        }
        for (hi, lo) in worst {
            for x in [hi, lo] {
                let flown = x.sample != u64::MAX;
                row.push(if flown {
                    x.sample.to_string()
                } else {
                    String::new()
                });
                row.push(num(x.t_s));
            }
        }
        w.write_record(&row).map_err(io)?;
    }
    w.into_inner().map_err(|e| {
        CampaignError::io(Path::new("worst.csv"), std::io::Error::other(e.to_string()))
    })
}

fn percentiles_csv(
    stations: &[StationInfo],
    p: &[[(Vec<f64>, Vec<f64>); 3]],
) -> Result<Vec<u8>, CampaignError> {
    let mut w = csv::Writer::from_writer(vec![]);
    let tag = |x: f64| format!("{}", x * 100.0).replace('.', "_");
    let mut h = vec![
        "station_y_m".to_string(),
        "component".into(),
        "station".into(),
        "quantity".into(),
    ];
    h.extend(PERCENTILES.iter().map(|&x| format!("peak_p{}", tag(x))));
    h.extend(PERCENTILES.iter().map(|&x| format!("trough_p{}", tag(x))));
    let io =
        |e: csv::Error| CampaignError::io(Path::new("percentiles.csv"), std::io::Error::other(e));
    w.write_record(&h).map_err(io)?;
    for (s, per) in stations.iter().zip(p) {
        for (q, (peak, trough)) in QUANTITIES.iter().zip(per) {
            let mut row = vec![
                format!("{:?}", s.y_m),
                s.component.clone(),
                s.name.clone(),
                q.to_string(),
            ];
            row.extend(peak.iter().chain(trough).map(|v| {
                if v.is_finite() {
                    format!("{v:?}")
                } else {
                    String::new()
                }
            }));
            w.write_record(&row).map_err(io)?;
        }
    }
    w.into_inner().map_err(|e| {
        CampaignError::io(
            Path::new("percentiles.csv"),
            std::io::Error::other(e.to_string()),
        )
    })
}

/// Reduce the rows in `dir` and write `worst.csv`, `percentiles.csv` and `campaign.json`
/// (module docs); returns the summary.
pub fn write_outputs(
    dir: &Path,
    id: &FolderIdentity,
    run: Option<RunCounts>,
    wall_time_s: Option<f64>,
) -> Result<(CampaignSummary, Reduction), CampaignError> {
    let path = dir.join("samples.csv");
    let (layout, stations) = (&id.layout(), &id.stations[..]);
    let r = reduce(&path, layout, stations.len())?;
    let flown = r.samples - r.failures.len() as u64;
    let p = percentiles(&path, layout, stations.len(), flown)?;
    write_atomic(&dir.join("worst.csv"), &worst_csv(stations, &r)?)?;
    write_atomic(
        &dir.join("percentiles.csv"),
        &percentiles_csv(stations, &p)?,
    )?;
    let root = root_station(stations)?;
    let metric = |name: &str| METRICS.iter().position(|m| *m == name).expect("metric");
    let s = CampaignSummary {
        campaign: id.campaign.clone(),
        shard: id.shard,
        samples_done: r.samples,
        complete: r.samples == id.shard.len(id.campaign.samples),
        run,
        wall_time_s,
        failed: r.failures.len() as u64,
        failures: r
            .failures
            .iter()
            .map(|(i, why)| Failure {
                sample: *i,
                reason: why.clone(),
            })
            .collect(),
        outside_tunnel: r.outside_tunnel,
        root_station: stations[root].name.clone(),
        root_bending_max_nm: r.worst[root][1].0.into(),
        root_bending_min_nm: r.worst[root][1].1.into(),
        root_torsion_max_nm: r.worst[root][2].0.into(),
        root_torsion_min_nm: r.worst[root][2].1.into(),
        nz_max: r.metrics[metric("nz_max")].0.into(),
        nz_min: r.metrics[metric("nz_min")].1.into(),
        max_path_deviation_m: r.metrics[metric("max_path_deviation_m")].0.into(),
        distribution: DISTRIBUTION,
    };
    write_atomic(
        &dir.join("campaign.json"),
        &serde_json::to_vec_pretty(&s).expect("json"),
    )?;
    Ok((s, r))
}

fn read_identity(dir: &Path) -> Result<FolderIdentity, CampaignError> {
    let p = dir.join("identity.json");
    let text = std::fs::read_to_string(&p).map_err(|e| CampaignError::io(&p, e))?;
    serde_json::from_str(&text).map_err(|e| CampaignError::Results {
        file: p.display().to_string(),
        message: e.to_string(),
    })
}

/// Merge the shard folders `dirs` of one campaign into `out` (replaced as a whole, written
/// only when every check passes): every folder must hold the same campaign, their shards must
/// be the `n` distinct shards `i/n`, and each must be complete. The merged folder is what one
/// unsharded run writes (its rows in shard order).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<CampaignSummary, CampaignError> {
    let ids: Vec<FolderIdentity> = dirs
        .iter()
        .map(|d| read_identity(d))
        .collect::<Result<_, _>>()?;
    let first = ids
        .first()
        .ok_or_else(|| CampaignError::Mismatch("nothing to merge".into()))?;
    for (d, id) in dirs.iter().zip(&ids) {
        if id.campaign != first.campaign
            || id.params != first.params
            || id.stations != first.stations
        {
            let a = FolderIdentity {
                shard: id.shard,
                ..first.clone()
            };
            return Err(CampaignError::Mismatch(format!(
                "{} and {} are shards of different campaigns ({})",
                dirs[0].display(),
                d.display(),
                difference(&a, id)
            )));
        }
    }
    let count = first.shard.count;
    let indices: BTreeSet<u64> = ids.iter().map(|i| i.shard.index).collect();
    if ids.iter().any(|i| i.shard.count != count)
        || indices.len() != ids.len()
        || indices.len() as u64 != count
    {
        let got: Vec<String> = ids.iter().map(|i| i.shard.to_string()).collect();
        return Err(CampaignError::Mismatch(format!(
            "the shards given are {}: a merge needs each of 0/{count} .. {}/{count} once",
            got.join(", "),
            count - 1
        )));
    }
    let n = first.campaign.samples;
    let layout = &first.layout();
    let staging = out.with_extension("merging");
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(&staging).map_err(|e| CampaignError::io(&staging, e))?;
    let id = FolderIdentity {
        shard: Shard::ALL,
        ..first.clone()
    };
    let result = (|| {
        write_atomic(
            &staging.join("identity.json"),
            &serde_json::to_vec_pretty(&id).expect("json"),
        )?;
        let (store, _) = SampleStore::open(&staging.join("samples.csv"), layout)?;
        for (d, sid) in dirs.iter().zip(&ids) {
            let mut got = 0u64;
            read_rows(&d.join("samples.csv"), layout, |r| {
                got += 1;
                store.append(&r)
            })?;
            if got != sid.shard.len(n) {
                return Err(CampaignError::Mismatch(format!(
                    "{} holds {got} of shard {}'s {} samples: finish it first (run it again)",
                    d.display(),
                    sid.shard,
                    sid.shard.len(n)
                )));
            }
        }
        drop(store);
        write_outputs(&staging, &id, None, None)
    })();
    let s = match result {
        Ok((s, _)) => s,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(e);
        }
    };
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(|e| CampaignError::io(out, e))?;
    }
    std::fs::rename(&staging, out).map_err(|e| CampaignError::io(out, e))?;
    Ok(s)
}
