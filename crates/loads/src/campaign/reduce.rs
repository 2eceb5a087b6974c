//! Reductions of a campaign's rows: the worst case per station and quantity (with the sample
//! and time that set it), percentiles of the per-sample peaks and troughs, exceedance counts,
//! and the campaign-level statistics.
//!
//! Every reduction is independent of the order of the rows (ties go to the lower sample
//! index), so one run, a run on another thread count, merged shards and a resumed run give the
//! same bits. Memory: the worst case is O(stations); percentiles need one column of N values
//! at a time, read in passes of at most [`PERCENTILE_PASS_VALUES`] values.

use crate::campaign::error::CampaignError;
use crate::campaign::samples::{read_rows, RowLayout, SampleRow, METRICS, QUANTITIES};
use serde::Serialize;
use std::path::Path;

/// Values held in memory per percentile pass (8 B each: 32 MB).
pub const PERCENTILE_PASS_VALUES: usize = 4 << 20;

/// Percentile levels reported (of the per-sample peaks and troughs).
pub const PERCENTILES: [f64; 4] = [0.5, 0.9, 0.99, 0.999];

/// The worst value of one quantity at one station over the samples, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Worst {
    /// The value (N or N m).
    pub value: f64,
    /// The sample that set it.
    pub sample: u64,
    /// Its time in that flight (s).
    pub t_s: f64,
}

impl Worst {
    fn none(sign: f64) -> Self {
        Self {
            value: -sign * f64::INFINITY,
            sample: u64::MAX,
            t_s: f64::NAN,
        }
    }

    /// Take `(v, i, t)` if it is beyond the current one in the direction `sign` (+1 max, −1
    /// min), or equal from a lower sample index.
    fn offer(&mut self, sign: f64, v: f64, i: u64, t: f64) {
        let beyond = sign * (v - self.value) > 0.0;
        if beyond || (v == self.value && i < self.sample) {
            *self = Self {
                value: v,
                sample: i,
                t_s: t,
            };
        }
    }
}

/// The reduction of a campaign's rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reduction {
    /// Samples read.
    pub samples: u64,
    /// Failed samples: `(index, reason)`, by index.
    pub failures: Vec<(u64, String)>,
    /// Per station, per quantity: `(max, min)`.
    pub worst: Vec<[(Worst, Worst); 3]>,
    /// Worst of each [`METRICS`] entry over the flown samples: `(max, min)`.
    pub metrics: Vec<(Worst, Worst)>,
    /// Flown samples that left the tunnel.
    pub outside_tunnel: u64,
}

/// Reduce the rows of `path` (layout `layout`, `n_stations` stations).
pub fn reduce(
    path: &Path,
    layout: &RowLayout,
    n_stations: usize,
) -> Result<Reduction, CampaignError> {
    let mut r = Reduction {
        samples: 0,
        failures: vec![],
        worst: vec![[(Worst::none(1.0), Worst::none(-1.0)); 3]; n_stations],
        metrics: vec![(Worst::none(1.0), Worst::none(-1.0)); METRICS.len()],
        outside_tunnel: 0,
    };
    let tunnel = METRICS
        .iter()
        .position(|m| *m == "outside_tunnel_fraction")
        .expect("metric");
    read_rows(path, layout, |row: SampleRow| {
        r.samples += 1;
        if let Some(why) = row.failure {
            r.failures.push((row.index, why));
            return Ok(());
        }
        for (s, w) in r.worst.iter_mut().enumerate() {
            for (q, (hi, lo)) in w.iter_mut().enumerate() {
                let v = &row.loads[(s * QUANTITIES.len() + q) * 4..][..4];
                hi.offer(1.0, v[0], row.index, v[1]);
                lo.offer(-1.0, v[2], row.index, v[3]);
            }
        }
        for (m, (hi, lo)) in r.metrics.iter_mut().enumerate() {
            let v = row.metrics[m];
            hi.offer(1.0, v, row.index, f64::NAN);
            lo.offer(-1.0, v, row.index, f64::NAN);
        }
        if row.metrics[tunnel] > 0.0 {
            r.outside_tunnel += 1;
        }
        Ok(())
    })?;
    r.failures.sort();
    Ok(r)
}

/// Per station and quantity, the percentiles of the per-sample peaks and of the troughs (one
/// value per [`PERCENTILES`] level each).
pub type StationPercentiles = Vec<[(Vec<f64>, Vec<f64>); 3]>;

/// Percentiles ([`PERCENTILES`]) of the per-sample peak (`max`) and trough (`min`) of every
/// station and quantity over the flown samples: `[station][quantity] = (peaks, troughs)`, each
/// one value per level (linear interpolation between order statistics, type 7). Columns are
/// read in passes that hold at most [`PERCENTILE_PASS_VALUES`] values.
pub fn percentiles(
    path: &Path,
    layout: &RowLayout,
    n_stations: usize,
    flown: u64,
) -> Result<StationPercentiles, CampaignError> {
    let columns = n_stations * QUANTITIES.len() * 2;
    let per_pass = (PERCENTILE_PASS_VALUES / (flown.max(1) as usize)).max(1);
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(columns);
    let mut first = 0;
    while first < columns {
        let last = (first + per_pass).min(columns);
        let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(flown as usize); last - first];
        read_rows(path, layout, |row| {
            if row.failure.is_none() {
                for (c, col) in (first..last).zip(cols.iter_mut()) {
                    // column c: (station·3 + quantity)·2 + {0 peak, 1 trough}
                    let (sq, k) = (c / 2, c % 2);
                    col.push(row.loads[sq * 4 + 2 * k]);
                }
            }
            Ok(())
        })?;
        for mut col in cols {
            col.sort_by(f64::total_cmp);
            out.push(
                PERCENTILES
                    .iter()
                    .map(|&p| {
                        if col.is_empty() {
                            f64::NAN
                        } else {
                            pilot::population::quantile_sorted(&col, p)
                        }
                    })
                    .collect(),
            );
        }
        first = last;
    }
    let mut it = out.into_iter();
    Ok((0..n_stations)
        .map(|_| {
            std::array::from_fn(|_| {
                let peak = it.next().unwrap_or_default();
                let trough = it.next().unwrap_or_default();
                (peak, trough)
            })
        })
        .collect())
}

/// Per station and quantity, how many flown samples exceed `levels` — `(count above max,
/// count below min)` for each `(max, min)` level pair.
pub fn exceedances(
    path: &Path,
    layout: &RowLayout,
    levels: &[[(f64, f64); 3]],
) -> Result<Vec<[(u64, u64); 3]>, CampaignError> {
    let mut n = vec![[(0u64, 0u64); 3]; levels.len()];
    read_rows(path, layout, |row| {
        if row.failure.is_none() {
            for (s, lv) in levels.iter().enumerate() {
                for q in 0..3 {
                    let v = &row.loads[(s * 3 + q) * 4..][..4];
                    if v[0] > lv[q].0 {
                        n[s][q].0 += 1;
                    }
                    if v[2] < lv[q].1 {
                        n[s][q].1 += 1;
                    }
                }
            }
        }
        Ok(())
    })?;
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_go_to_the_lower_index_in_any_order() {
        let mut a = Worst::none(1.0);
        a.offer(1.0, 5.0, 9, 1.0);
        a.offer(1.0, 5.0, 3, 2.0);
        a.offer(1.0, 4.0, 1, 3.0);
        let mut b = Worst::none(1.0);
        b.offer(1.0, 5.0, 3, 2.0);
        b.offer(1.0, 5.0, 9, 1.0);
        assert_eq!(a, b);
        assert_eq!((a.sample, a.t_s), (3, 2.0));
        let mut lo = Worst::none(-1.0);
        lo.offer(-1.0, -2.0, 4, 0.0);
        lo.offer(-1.0, -1.0, 1, 0.0);
        assert_eq!(lo.value, -2.0);
    }
}
