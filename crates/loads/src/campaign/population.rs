//! The pilot population a campaign draws from: per axis and parameter the box-plot statistics
//! of the identified runs of one task (`population.json` of `flightloads pilot population` /
//! `pilot panel`), on top of a base pilot for what the population does not vary.
//!
//! # The distribution: the quantile function through the box plot
//!
//! Each drawn parameter is `x = Q(u)`, `u ~ U(0, 1)`, with `Q` the piecewise-linear quantile
//! function through `(0, min) (¼, q1) (½, median) (¾, q3) (1, max)` — the non-outlier minimum
//! and maximum at the ends. So a draw has exactly the population's median and quartiles however
//! asymmetric they are (a normal fitted to them could not have both), it never leaves the
//! range identified pilots were found in (no negative time constant, no gain of a pilot nobody
//! was), and within each quarter it is uniform — the least-informative choice between four
//! points. The box-plot outliers (beyond two standard deviations of the quartiles) are not
//! drawn from: they are what the paper's Figs. 9–11 mark as not representative.
//!
//! Resampling the identified runs themselves would keep the correlation between parameters, but
//! `population.json` holds the statistics, not the runs (and a panel of 15 runs per task would
//! repeat each run ~70 times in a 1000-sample campaign); the parameters are drawn independently,
//! which spreads the population over its box rather than over its runs.
//!
//! The identification frees a subset of the 15 parameters per axis (`Ke, Kė, τ, τn, ζn, ωn`
//! and, in tracking tasks, `Kf`; `pilot::identify`), and the remnant variance is identified with
//! them: those [`REQUIRED`] must be in the population, any further parameter it holds is drawn
//! too, and the rest keep the base pilot's value.

use crate::campaign::error::CampaignError;
use pilot::params::PARAM_NAMES;
use pilot::population::{BoxStats, Population};
use pilot::{AxisParams, PilotParams};
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Values a campaign's population must give per axis (module docs).
pub const REQUIRED: [&str; 8] = [
    "k_e_per_deg",
    "k_edot_per_deg_s",
    "k_f_per_deg",
    "tau_s",
    "tau_n_s",
    "zeta_n",
    "omega_n_rad_s",
    "remnant_variance",
];

/// The axes, in draw order.
pub const AXES: [&str; 2] = ["pitch", "roll"];

/// One drawn value: axis, name, and its box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drawn {
    /// `pitch` or `roll`.
    pub axis: &'static str,
    /// Parameter name (a [`PARAM_NAMES`] entry or `remnant_variance`).
    pub name: String,
    /// Its statistics.
    pub stats: BoxStats,
}

/// The sampling population of one task (module docs).
#[derive(Debug, Clone)]
pub struct PilotPopulation {
    /// The population's task.
    pub task: String,
    /// The base pilot (values the population does not vary).
    pub base: PilotParams,
    /// What is drawn, pitch first, in [`PARAM_NAMES`] order then the remnant variance.
    pub drawn: Vec<Drawn>,
}

impl PilotPopulation {
    /// The population of `task` in `population` over `base`. Errors name the task, axis and
    /// parameter: a task the file lacks (with the ones it has), a [`REQUIRED`] value missing,
    /// statistics out of order (`min ≤ q1 ≤ median ≤ q3 ≤ max`, finite), or a value whose range
    /// leaves the parameter's physical range (checked on the pilots at `min` and `max`).
    pub fn new(
        population: &Population,
        task: &str,
        base: PilotParams,
    ) -> Result<Self, CampaignError> {
        let axes = population.tasks.get(task).ok_or_else(|| {
            CampaignError::Population(format!(
                "has no task `{task}` (it has: {})",
                population
                    .tasks
                    .keys()
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        let mut drawn = Vec::new();
        for axis in AXES {
            let values = axes.get(axis).ok_or_else(|| {
                CampaignError::Population(format!("task `{task}` has no `{axis}` axis"))
            })?;
            for name in REQUIRED {
                if !values.contains_key(name) {
                    return Err(CampaignError::Population(format!(
                        "tasks.{task}.{axis}: lacks `{name}` (a campaign draws {})",
                        REQUIRED.join(", ")
                    )));
                }
            }
            let names = PARAM_NAMES.iter().copied().chain(["remnant_variance"]);
            for name in names {
                let Some(s) = values.get(name) else { continue };
                let at = format!("tasks.{task}.{axis}.{name}");
                let v = [s.min, s.q1, s.median, s.q3, s.max];
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(CampaignError::Population(format!(
                        "{at}: values must be finite"
                    )));
                }
                if s.q1 > s.q3 {
                    return Err(CampaignError::Population(format!(
                        "{at}: q1 = {} > q3 = {}",
                        s.q1, s.q3
                    )));
                }
                if !(s.min <= s.q1 && s.q1 <= s.median && s.median <= s.q3 && s.q3 <= s.max) {
                    return Err(CampaignError::Population(format!(
                        "{at}: needs min <= q1 <= median <= q3 <= max, got {} {} {} {} {}",
                        s.min, s.q1, s.median, s.q3, s.max
                    )));
                }
                drawn.push(Drawn {
                    axis,
                    name: name.to_string(),
                    stats: s.clone(),
                });
            }
        }
        let pop = Self {
            task: task.to_string(),
            base,
            drawn,
        };
        for (which, u) in [("min", 0.0), ("max", 1.0), ("median", 0.5)] {
            let p = pop.pilot_at(&vec![u; pop.drawn.len()]);
            p.validate().map_err(|e| {
                CampaignError::Population(format!("task `{task}`: the pilot at every {which}: {e}"))
            })?;
        }
        Ok(pop)
    }

    /// The pilot whose drawn values are at the quantiles `u` (one per [`Self::drawn`]).
    pub fn pilot_at(&self, u: &[f64]) -> PilotParams {
        let mut p = self.base.clone();
        let mut arrays = [p.pitch.to_array(), p.roll.to_array()];
        for (d, &u) in self.drawn.iter().zip(u) {
            let x = quantile(&d.stats, u);
            let lane = usize::from(d.axis == "roll");
            if d.name == "remnant_variance" {
                if lane == 0 {
                    p.remnant.pitch_variance = x;
                } else {
                    p.remnant.roll_variance = x;
                }
            } else if let Some(j) = PARAM_NAMES.iter().position(|n| *n == d.name) {
                arrays[lane][j] = x;
            }
        }
        p.pitch = AxisParams::from_array(&arrays[0]);
        p.roll = AxisParams::from_array(&arrays[1]);
        p
    }

    /// The median pilot.
    pub fn median(&self) -> PilotParams {
        self.pilot_at(&vec![0.5; self.drawn.len()])
    }

    /// A pilot drawn with `seed`: the quantiles `u` from `ChaCha8Rng(seed)` (stream 0), one
    /// per drawn value in order.
    pub fn draw(&self, seed: u64) -> PilotParams {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let u: Vec<f64> = (0..self.drawn.len()).map(|_| rng.random::<f64>()).collect();
        self.pilot_at(&u)
    }

    /// Column names of the drawn values (`pitch.k_e_per_deg`, …).
    pub fn columns(&self) -> Vec<String> {
        self.drawn
            .iter()
            .map(|d| format!("{}.{}", d.axis, d.name))
            .collect()
    }

    /// The drawn values of `p` in [`Self::columns`] order.
    pub fn values(&self, p: &PilotParams) -> Vec<f64> {
        let arrays = [p.pitch.to_array(), p.roll.to_array()];
        self.drawn
            .iter()
            .map(|d| {
                let lane = usize::from(d.axis == "roll");
                match PARAM_NAMES.iter().position(|n| *n == d.name) {
                    Some(j) => arrays[lane][j],
                    None if lane == 0 => p.remnant.pitch_variance,
                    None => p.remnant.roll_variance,
                }
            })
            .collect()
    }
}

/// The piecewise-linear quantile function through the box (module docs) at `u ∈ [0, 1]`.
pub fn quantile(s: &BoxStats, u: f64) -> f64 {
    let knots = [s.min, s.q1, s.median, s.q3, s.max];
    let x = (u.clamp(0.0, 1.0) * 4.0).min(4.0);
    let k = (x.floor() as usize).min(3);
    let w = x - k as f64;
    knots[k] + w * (knots[k + 1] - knots[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn stats(min: f64, q1: f64, median: f64, q3: f64, max: f64) -> BoxStats {
        BoxStats {
            n: 15,
            median,
            q1,
            q3,
            min,
            max,
            outliers: vec![],
            std: 0.0,
        }
    }

    #[test]
    fn draws_have_the_asymmetric_quartiles_of_the_box() {
        let s = stats(0.1, 0.15, 0.18, 0.3, 0.5);
        assert_eq!(quantile(&s, 0.25), 0.15);
        assert_eq!(quantile(&s, 0.5), 0.18);
        assert_eq!(quantile(&s, 1.0), 0.5);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut x: Vec<f64> = (0..40_000).map(|_| quantile(&s, rng.random())).collect();
        x.sort_by(f64::total_cmp);
        let q = |p: f64| pilot::population::quantile_sorted(&x, p);
        assert!((q(0.25) - 0.15).abs() < 2e-3, "{}", q(0.25));
        assert!((q(0.5) - 0.18).abs() < 2e-3, "{}", q(0.5));
        assert!((q(0.75) - 0.3).abs() < 4e-3, "{}", q(0.75));
        assert!(x[0] >= 0.1 && x[x.len() - 1] <= 0.5);
    }
}
