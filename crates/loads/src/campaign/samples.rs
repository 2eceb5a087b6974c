//! The per-sample results of a campaign, one CSV row each (`samples.csv`), appended durably as
//! samples finish and read back to resume, merge and reduce.
//!
//! Columns: `index, status (ok|failed), reason, remnant_seed, turbulence_seed`, the drawn pilot
//! values (`pitch.k_e_per_deg`, …), the flight's summary ([`METRICS`]), then per station and
//! quantity (`shear_n`, `bending_stream_nm`, `torsion_stream_nm`: bending about the streamwise
//! body x axis and torsion about body y through the station, the loads envelope's axes) its peak, the peak's time, its trough and
//! the trough's time: `<station>.<quantity>.max`, `.t_max_s`, `.min`, `.t_min_s`. Floats are
//! written in Rust's shortest round-trip form, so a row read back is bit for bit the row
//! written. A failed sample has empty summary and load fields. Rows are in the order samples
//! finished (any thread count gives the same rows, not the same order): every reduction is
//! independent of the order.

use crate::campaign::error::CampaignError;
use pvs::FlightSummary;
use std::collections::BTreeSet;
use std::fs::{File, OpenOptions};
use std::io::Seek;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The summary fields written per sample, in order (names of [`FlightSummary`]).
pub const METRICS: [&str; 12] = [
    "nz_max",
    "nz_min",
    "max_path_deviation_m",
    "max_same_time_deviation_m",
    "outside_tunnel_fraction",
    "rms_error_pitch_deg",
    "rms_error_roll_deg",
    "max_error_pitch_deg",
    "max_error_roll_deg",
    "saturated_pitch_fraction",
    "saturated_roll_fraction",
    "duration_s",
];

/// Load quantities per station, in order.
pub const QUANTITIES: [&str; 3] = ["shear_n", "bending_stream_nm", "torsion_stream_nm"];

/// The values of [`METRICS`] of a summary.
pub fn metrics(s: &FlightSummary) -> [f64; 12] {
    [
        s.nz_max,
        s.nz_min,
        s.max_path_deviation_m,
        s.max_same_time_deviation_m,
        s.outside_tunnel_fraction,
        s.rms_error_pitch_deg,
        s.rms_error_roll_deg,
        s.max_error_pitch_deg,
        s.max_error_roll_deg,
        s.saturated_pitch_fraction,
        s.saturated_roll_fraction,
        s.duration_s,
    ]
}

/// One sample's result.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRow {
    /// Sample index (0-based).
    pub index: u64,
    /// Why the sample failed (diverged, …); `None` when it flew.
    pub failure: Option<String>,
    /// Seed of the remnant (and of the FCS sensor noise).
    pub remnant_seed: u64,
    /// Seed of the turbulence.
    pub turbulence_seed: u64,
    /// The drawn pilot values.
    pub params: Vec<f64>,
    /// [`METRICS`] (empty when failed).
    pub metrics: Vec<f64>,
    /// Per station and quantity `[max, t_max, min, t_min]`, flattened (empty when failed).
    pub loads: Vec<f64>,
}

/// The CSV header of a campaign with drawn-value columns `params` and stations `stations`.
pub fn header(params: &[String], stations: &[String]) -> Vec<String> {
    let mut h: Vec<String> = [
        "index",
        "status",
        "reason",
        "remnant_seed",
        "turbulence_seed",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(params.iter().cloned());
    h.extend(METRICS.iter().map(|s| s.to_string()));
    for s in stations {
        for q in QUANTITIES {
            for k in ["max", "t_max_s", "min", "t_min_s"] {
                h.push(format!("{s}.{q}.{k}"));
            }
        }
    }
    h
}

impl SampleRow {
    fn record(&self, n_loads: usize) -> Vec<String> {
        let f = |v: &f64| format!("{v:?}");
        let mut r = vec![
            self.index.to_string(),
            if self.failure.is_some() {
                "failed"
            } else {
                "ok"
            }
            .to_string(),
            self.failure.clone().unwrap_or_default(),
            self.remnant_seed.to_string(),
            self.turbulence_seed.to_string(),
        ];
        r.extend(self.params.iter().map(f));
        if self.failure.is_some() {
            r.extend(std::iter::repeat_n(String::new(), METRICS.len()));
        } else {
            r.extend(self.metrics.iter().map(f));
        }
        if self.failure.is_some() {
            r.extend(std::iter::repeat_n(String::new(), n_loads));
        } else {
            r.extend(self.loads.iter().map(f));
        }
        r
    }

    /// Parse a record of a file with `n_params` drawn values and `n_loads` load values.
    fn parse(rec: &csv::StringRecord, n_params: usize, n_loads: usize) -> Option<Self> {
        let n = 5 + n_params + METRICS.len() + n_loads;
        if rec.len() != n {
            return None;
        }
        let num = |s: &str| s.parse::<f64>().ok();
        let failed = match &rec[1] {
            "ok" => false,
            "failed" => true,
            _ => return None,
        };
        let params: Option<Vec<f64>> = (5..5 + n_params).map(|j| num(&rec[j])).collect();
        let (metrics, loads) = if failed {
            (vec![], vec![])
        } else {
            let m: Option<Vec<f64>> = (5 + n_params..5 + n_params + METRICS.len())
                .map(|j| num(&rec[j]))
                .collect();
            let l: Option<Vec<f64>> = (n - n_loads..n).map(|j| num(&rec[j])).collect();
            (m?, l?)
        };
        Some(Self {
            index: rec[0].parse().ok()?,
            failure: failed.then(|| rec[2].to_string()),
            remnant_seed: rec[3].parse().ok()?,
            turbulence_seed: rec[4].parse().ok()?,
            params: params?,
            metrics,
            loads,
        })
    }
}

/// The layout of a campaign's rows: drawn values and load columns.
#[derive(Debug, Clone, PartialEq)]
pub struct RowLayout {
    /// The full header.
    pub header: Vec<String>,
    /// Number of drawn values.
    pub n_params: usize,
    /// Number of load values.
    pub n_loads: usize,
}

impl RowLayout {
    /// The layout for drawn columns `params` and `stations`.
    pub fn new(params: &[String], stations: &[String]) -> Self {
        Self {
            header: header(params, stations),
            n_params: params.len(),
            n_loads: stations.len() * QUANTITIES.len() * 4,
        }
    }
}

/// Read every complete row of `path` with `layout` and call `each` on it in file order; returns
/// the byte length of the complete rows (a torn last line, from a run killed while writing it,
/// is not complete). Errors if the header is not `layout`'s (another campaign's file) or a row
/// before the last is unreadable.
pub fn read_rows(
    path: &Path,
    layout: &RowLayout,
    mut each: impl FnMut(SampleRow) -> Result<(), CampaignError>,
) -> Result<u64, CampaignError> {
    let file = File::open(path).map_err(|e| CampaignError::io(path, e))?;
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(file);
    let name = path.display().to_string();
    let head = rd.headers().map_err(|e| CampaignError::Results {
        file: name.clone(),
        message: format!("header: {e}"),
    })?;
    if head.iter().ne(layout.header.iter().map(|s| s.as_str())) {
        return Err(CampaignError::Mismatch(format!(
            "{name}: its columns are not this campaign's (another task, population or aircraft)"
        )));
    }
    let mut good = rd.position().byte();
    let mut rec = csv::StringRecord::new();
    let mut pending: Option<(u64, String)> = None;
    loop {
        match rd.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {
                if let Some((line, msg)) = pending.take() {
                    return Err(CampaignError::Results {
                        file: name,
                        message: format!("line {line}: {msg}"),
                    });
                }
                let line = rec.position().map_or(0, |p| p.line());
                match SampleRow::parse(&rec, layout.n_params, layout.n_loads) {
                    Some(row) => {
                        each(row)?;
                        good = rd.position().byte();
                    }
                    None => pending = Some((line, "unreadable row".into())),
                }
            }
            // A record the reader cannot take (an unterminated quote) can only be a torn last
            // line: nothing after it is read.
            Err(_) => break,
        }
    }
    // An unreadable *last* row is a torn write: dropped (its sample runs again).
    Ok(good)
}

/// The append-only file of a campaign's rows, shared by the worker threads.
pub struct SampleStore {
    path: PathBuf,
    n_loads: usize,
    writer: Mutex<csv::Writer<File>>,
}

impl SampleStore {
    /// Open `path` for `layout`: a new file gets the header; an existing one is read, cut back
    /// to its last complete row, and its finished sample indices returned.
    pub fn open(path: &Path, layout: &RowLayout) -> Result<(Self, BTreeSet<u64>), CampaignError> {
        let mut done = BTreeSet::new();
        let exists = path.exists();
        if exists {
            let good = read_rows(path, layout, |r| {
                done.insert(r.index);
                Ok(())
            })?;
            let f = OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(|e| CampaignError::io(path, e))?;
            f.set_len(good).map_err(|e| CampaignError::io(path, e))?;
        }
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| CampaignError::io(path, e))?;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(|e| CampaignError::io(path, e))?;
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(file);
        if !exists {
            w.write_record(&layout.header)
                .and_then(|_| w.flush().map_err(Into::into))
                .map_err(|e| CampaignError::io(path, std::io::Error::other(e)))?;
        }
        Ok((
            Self {
                path: path.to_path_buf(),
                n_loads: layout.n_loads,
                writer: Mutex::new(w),
            },
            done,
        ))
    }

    /// Append `row` and flush it to the operating system (a killed process keeps it).
    pub fn append(&self, row: &SampleRow) -> Result<(), CampaignError> {
        let mut w = self.writer.lock().unwrap_or_else(|p| p.into_inner());
        w.write_record(row.record(self.n_loads))
            .map_err(|e| CampaignError::io(&self.path, std::io::Error::other(e)))?;
        // csv's flush writes its buffer and flushes the file
        w.flush().map_err(|e| CampaignError::io(&self.path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn layout() -> RowLayout {
        RowLayout::new(&["pitch.k".into()], &["w_y1".into()])
    }

    fn row(i: u64, failed: bool) -> SampleRow {
        SampleRow {
            index: i,
            failure: failed.then(|| "diverged, at t = 3 s: \"theta\"".to_string()),
            remnant_seed: 7 + i,
            turbulence_seed: u64::MAX - i,
            params: vec![0.1 + i as f64 / 3.0],
            metrics: if failed { vec![] } else { vec![1.0 / 3.0; 12] },
            loads: if failed { vec![] } else { vec![1e7 / 7.0; 12] },
        }
    }

    #[test]
    fn rows_round_trip_bit_for_bit_and_a_torn_line_is_dropped() {
        let dir = std::env::temp_dir().join(format!("fl_samples_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("samples.csv");
        let _ = std::fs::remove_file(&p);
        let l = layout();
        {
            let (s, done) = SampleStore::open(&p, &l).unwrap();
            assert!(done.is_empty());
            for i in 0..3 {
                s.append(&row(i, i == 1)).unwrap();
            }
        }
        // a torn write after the last complete row
        let mut f = OpenOptions::new().append(true).open(&p).unwrap();
        f.write_all(b"3,ok,,1,2,0.5,1").unwrap();
        drop(f);
        let (s, done) = SampleStore::open(&p, &l).unwrap();
        assert_eq!(done.into_iter().collect::<Vec<_>>(), vec![0, 1, 2]);
        s.append(&row(3, false)).unwrap();
        drop(s);
        let mut back = vec![];
        read_rows(&p, &l, |r| {
            back.push(r);
            Ok(())
        })
        .unwrap();
        assert_eq!(back, (0..4).map(|i| row(i, i == 1)).collect::<Vec<_>>());
        let other = RowLayout::new(&["roll.k".into()], &["w_y1".into()]);
        assert!(matches!(
            SampleStore::open(&p, &other),
            Err(CampaignError::Mismatch(_))
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
