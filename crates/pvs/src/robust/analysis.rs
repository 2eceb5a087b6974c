//! The robust analysis of tasks A and B (paper Sec. V, Fig. 13): per task the parameter box of
//! its identified population, the singular-value bounds of both outputs, stability over the
//! box and the worst margin; plus what the report needs to say about the curves (the
//! low-frequency width of each band, the resonance peaks of the acceleration response).

use super::bounds::{compute_bounds, Bounds, BoundsConfig, Evaluator};
use super::linear_loop::{PilotVehicleLoop, PreparedPilot, DISPLAY_DELAY_S, OUTPUT_NAMES};
use super::param_box::ParamBox;
use super::plant::Plant;
use super::stability::LoopStability;
use super::{Result, RobustError};
use pilot::population::Population;
use pilot::PilotParams;
use serde::Serialize;

/// The embedded default population: `population.json` of `flightloads pilot panel --out
/// /tmp/panel` (seed 1, 3 subjects × 5 runs × tasks a and b), `data/pilot/population_panel.json`.
pub const DEFAULT_POPULATION_JSON: &str =
    include_str!("../../../../data/pilot/population_panel.json");

/// Settings of the analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustConfig {
    /// Tasks analysed (population task labels).
    pub tasks: Vec<String>,
    /// Number of log-spaced analysis frequencies.
    pub n_omega: usize,
    /// Lowest analysis frequency (rad/s).
    pub omega_lo_rad_s: f64,
    /// Highest analysis frequency (rad/s).
    pub omega_hi_rad_s: f64,
    /// Points of the Nyquist grid.
    pub n_stability: usize,
    /// Display delay (s).
    pub display_delay_s: f64,
    /// Sampling and refinement.
    pub bounds: BoundsConfig,
}

impl Default for RobustConfig {
    fn default() -> Self {
        Self {
            tasks: vec!["a".into(), "b".into()],
            n_omega: 241,
            omega_lo_rad_s: 0.01,
            omega_hi_rad_s: 100.0,
            n_stability: 1000,
            display_delay_s: DISPLAY_DELAY_S,
            bounds: BoundsConfig::default(),
        }
    }
}

impl RobustConfig {
    /// The analysis grid.
    pub fn omega_rad_s(&self) -> Vec<f64> {
        lti::logspace(self.omega_lo_rad_s, self.omega_hi_rad_s, self.n_omega)
    }
}

impl Evaluator for PilotVehicleLoop {
    type Point = PreparedPilot;

    fn n_outputs(&self) -> usize {
        2
    }

    fn omega_rad_s(&self) -> &[f64] {
        &self.omega_rad_s
    }

    fn prepare(&self, x: &[f64]) -> PreparedPilot {
        self.prepare_pilot(x)
    }

    fn prepare_from(&self, prev: &PreparedPilot, x_prev: &[f64], x: &[f64]) -> PreparedPilot {
        self.prepare_pilot_from(prev, x_prev, x)
    }

    fn sigma(&self, pt: &PreparedPilot, k: usize, out: &mut [f64]) {
        out.copy_from_slice(&self.sigmas_at(pt, k));
    }

    fn stability(&self, pt: &PreparedPilot) -> LoopStability {
        PilotVehicleLoop::stability(self, pt)
    }

    fn stable_on_grid(&self, pt: &PreparedPilot) -> bool {
        self.stability_on_grid(pt).is_stable()
    }

    fn stable_by_eigenvalues(&self, x: &[f64]) -> Option<bool> {
        let sys = self.interconnection(x).ok()?;
        let poles = aircraft::eigen::eigenvalues(&sys.a).ok()?;
        let outside = poles.iter().filter(|z| z.norm() > 1.0 + 1e-9).count();
        Some(outside <= self.plant.hidden_unstable())
    }

    fn refinable(&self, j: usize) -> bool {
        PilotVehicleLoop::in_loop(j)
    }
}

/// A local maximum of a curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Frequency (rad/s).
    pub omega_rad_s: f64,
    /// Value (dB).
    pub db: f64,
    /// Height above the lower of the two neighbouring minima (dB).
    pub prominence_db: f64,
}

/// Local maxima of `y_db` on `omega` within `[lo, hi]` rad/s with a prominence of at least
/// `min_prominence_db`, by descending prominence.
pub fn peaks(omega: &[f64], y_db: &[f64], lo: f64, hi: f64, min_prominence_db: f64) -> Vec<Peak> {
    let mut out = Vec::new();
    for i in 1..y_db.len().saturating_sub(1) {
        if !(omega[i] >= lo && omega[i] <= hi && y_db[i] > y_db[i - 1] && y_db[i] >= y_db[i + 1]) {
            continue;
        }
        let left = y_db[..i]
            .iter()
            .rev()
            .take_while(|&&v| v <= y_db[i])
            .fold(y_db[i], |a, &b| a.min(b));
        let right = y_db[i + 1..]
            .iter()
            .take_while(|&&v| v <= y_db[i])
            .fold(y_db[i], |a, &b| a.min(b));
        let prominence_db = y_db[i] - left.max(right);
        if prominence_db >= min_prominence_db {
            out.push(Peak {
                omega_rad_s: omega[i],
                db: y_db[i],
                prominence_db,
            });
        }
    }
    out.sort_by(|a, b| b.prominence_db.total_cmp(&a.prominence_db));
    out
}

/// One task's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskReport {
    /// Task label.
    pub task: String,
    /// The parameter box.
    pub param_box: ParamBox,
    /// The bounds and stability.
    pub bounds: Bounds,
    /// Mean band width `upper − lower` (dB) for ω ≤ 1 rad/s, per output ([`OUTPUT_NAMES`]).
    pub low_frequency_width_db: [f64; 2],
    /// Mean band width over the whole grid, per output.
    pub mean_width_db: [f64; 2],
    /// Resonance peaks of the nominal acceleration response, 1–100 rad/s, prominence ≥ 0.5 dB.
    pub acceleration_peaks: Vec<Peak>,
    /// The same of the acceleration upper bound.
    pub acceleration_upper_peaks: Vec<Peak>,
}

impl TaskReport {
    /// Whether the loop was stable at every sampled and refined point.
    pub fn stable_everywhere(&self) -> bool {
        self.bounds.stable_everywhere()
    }
}

/// The analysis of every task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustReport {
    /// The settings.
    pub config: RobustConfig,
    /// States of the aircraft + FCS model.
    pub plant_states: usize,
    /// Its largest pole modulus.
    pub plant_max_pole_modulus: f64,
    /// Elastic modes of the open-loop aircraft `(name, ω rad/s)`.
    pub elastic_modes: Vec<(String, f64)>,
    /// Output names in [`crate::robust::bounds::Bounds::outputs`] order.
    pub outputs: Vec<String>,
    /// Per task.
    pub tasks: Vec<TaskReport>,
}

/// Parse a `population.json` (the format of [`Population`]).
pub fn parse_population(text: &str) -> Result<Population> {
    serde_json::from_str(text).map_err(|e| RobustError::Input(format!("population: {e}")))
}

/// The analysis loop on the configured grids.
pub fn build_loop(plant: Plant, cfg: &RobustConfig) -> Result<PilotVehicleLoop> {
    PilotVehicleLoop::new(
        plant,
        cfg.display_delay_s,
        cfg.omega_rad_s(),
        cfg.n_stability,
    )
}

/// Analyse every task of `cfg` on the loop `lp`: boxes from `population` (parameters it does
/// not list held at `fixed`'s values). Every box is validated before any work.
pub fn analyse(
    lp: &PilotVehicleLoop,
    population: &Population,
    fixed: &PilotParams,
    cfg: &RobustConfig,
) -> Result<RobustReport> {
    let boxes: Vec<ParamBox> = cfg
        .tasks
        .iter()
        .map(|t| ParamBox::pilot(population, t, fixed))
        .collect::<Result<_>>()?;
    let mut tasks = Vec::new();
    for (task, bx) in cfg.tasks.iter().zip(boxes) {
        let bounds = compute_bounds(lp, &bx, &cfg.bounds);
        if bounds.stable_samples == 0 {
            return Err(RobustError::Failure(format!(
                "task '{task}': the loop is unstable at every sampled point of the box (nominal: \
                 {} closed-loop poles outside the unit circle)",
                bounds.nominal_stability.unstable_poles
            )));
        }
        let width = |o: usize, lim: f64| {
            let b = &bounds.outputs[o];
            let v: Vec<f64> = bounds
                .omega_rad_s
                .iter()
                .enumerate()
                .filter(|(_, w)| **w <= lim)
                .map(|(k, _)| b.upper_db[k] - b.lower_db[k])
                .collect();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        };
        let acceleration_peaks = peaks(
            &bounds.omega_rad_s,
            &bounds.outputs[1].nominal_db,
            1.0,
            100.0,
            0.5,
        );
        let acceleration_upper_peaks = peaks(
            &bounds.omega_rad_s,
            &bounds.outputs[1].upper_db,
            1.0,
            100.0,
            0.5,
        );
        tasks.push(TaskReport {
            acceleration_upper_peaks,
            task: task.clone(),
            low_frequency_width_db: [width(0, 1.0), width(1, 1.0)],
            mean_width_db: [width(0, f64::INFINITY), width(1, f64::INFINITY)],
            acceleration_peaks,
            param_box: bx,
            bounds,
        });
    }
    Ok(RobustReport {
        config: cfg.clone(),
        plant_states: lp.plant.n_states(),
        plant_max_pole_modulus: lp.plant.max_pole_modulus,
        elastic_modes: lp.plant.elastic.clone(),
        outputs: OUTPUT_NAMES.iter().map(|s| s.to_string()).collect(),
        tasks,
    })
}
