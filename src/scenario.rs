//! The scenario file: which pipeline stages `flightloads run` runs, with which seed.
//!
//! The default scenario (`data/scenario/default.toml`) is embedded in the binary. Unknown fields
//! are rejected so a misspelt stage is an error, not silently skipped.

use crate::error::{CliError, CliResult};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The embedded default scenario.
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../data/scenario/default.toml");

/// A whole scenario.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Master seed; stage seeds derive from it.
    pub seed: u64,
    /// Trajectory generation stage.
    #[serde(default)]
    pub trajectory: TrajectoryStage,
    /// Pilot stages.
    #[serde(default)]
    pub pilot: PilotStage,
    /// Turbulence stage.
    #[serde(default)]
    pub turbulence: TurbulenceStage,
    /// Flexible-aircraft stages.
    #[serde(default)]
    pub aircraft: AircraftStage,
    /// Monte Carlo pilot-in-the-loop campaigns.
    #[serde(default)]
    pub campaign: CampaignStage,
    /// Robust analysis of the linear pilot-vehicle loop.
    #[serde(default)]
    pub robust: RobustStage,
}

/// `[robust]`: singular-value bounds of the pilot-vehicle loop over the population's quartile
/// box (`flightloads robust`, tasks A and B).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustStage {
    /// Run the stage.
    #[serde(default)]
    pub enabled: bool,
}

/// `[campaign]`: Monte Carlo pilot-in-the-loop campaigns of the run's trajectory tasks.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignStage {
    /// Tasks to fly (each must be solved by the run's `[trajectory]` stage).
    #[serde(default)]
    pub tasks: Vec<String>,
    /// Samples per task, 1 ..= 10 000 000.
    #[serde(default = "default_campaign_samples")]
    pub samples: u64,
    /// Continuous turbulence (m/s rms, all three axes), none when absent.
    #[serde(default)]
    pub turbulence_sigma_mps: Option<f64>,
}

fn default_campaign_samples() -> u64 {
    100
}

impl Default for CampaignStage {
    fn default() -> Self {
        Self {
            tasks: vec![],
            samples: default_campaign_samples(),
            turbulence_sigma_mps: None,
        }
    }
}

/// `[trajectory]`: the tasks to solve.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryStage {
    /// Built-in task names (`a`, `b`) or paths of task files.
    #[serde(default)]
    pub tasks: Vec<String>,
}

/// `[pilot]`: manual-control simulation and the synthetic panel.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PilotStage {
    /// Run one compensatory task with the typical pilot.
    #[serde(default)]
    pub simulate: bool,
    /// Run the synthetic subject panel (simulate → identify → population).
    #[serde(default)]
    pub panel: bool,
}

/// `[turbulence]`: a von Kármán record and its spectrum check.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceStage {
    /// Run the stage.
    #[serde(default)]
    pub enabled: bool,
}

/// `[aircraft]`: modes and trim of the flexible aircraft.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftStage {
    /// Free-free modal analysis.
    #[serde(default)]
    pub modes: bool,
    /// Level trim at M 0.6 / 12 000 ft.
    #[serde(default)]
    pub trim: bool,
    /// Open-loop elevator doublet from that trim, with loads recovery.
    #[serde(default)]
    pub simulate: bool,
    /// A pitch-stick step through the flight control system at that point, judged by the C*
    /// criterion (`flightloads fcs step`).
    #[serde(default)]
    pub fcs_step: bool,
    /// The loads envelope on the reduced 3-point grid (`flightloads envelope --reduced
    /// --gradients 4`): every case family, 300 s turbulence records.
    #[serde(default)]
    pub envelope: bool,
}

impl Scenario {
    /// Parse a scenario; `source` names the file in errors.
    pub fn from_toml_str(text: &str, source: &str) -> CliResult<Self> {
        toml::from_str(text).map_err(|e| {
            // Name the offending line as written, so the field is visible in the message.
            let at = e
                .span()
                .map(|s| {
                    let start = s.start.min(text.len());
                    let n = text[..start].matches('\n').count();
                    let line = text.lines().nth(n).unwrap_or("").trim();
                    format!("line {} (`{line}`): ", n + 1)
                })
                .unwrap_or_default();
            CliError::input(format!("{source}: {at}{}", e.message().replace('\n', " ")))
        })
    }

    /// Read a scenario file, or the embedded default when `path` is `None`. Task files named
    /// by a relative path are resolved against the scenario file's folder (not the current
    /// folder), and every task must map to its own stage folder ([`task_stage_name`]).
    pub fn load(path: Option<&Path>) -> CliResult<Self> {
        let sc = match path {
            None => Self::from_toml_str(DEFAULT_SCENARIO_TOML, "default scenario")?,
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|e| CliError::input_in(p, e))?;
                let mut sc = Self::from_toml_str(&text, &p.display().to_string())?;
                let base = p.parent().unwrap_or(Path::new(""));
                for t in &mut sc.trajectory.tasks {
                    if trajectory::Task::builtin(t).is_none() && Path::new(t.as_str()).is_relative()
                    {
                        *t = base.join(t.as_str()).to_string_lossy().into_owned();
                    }
                }
                sc
            }
        };
        let source = path.map_or("default scenario".to_string(), |p| p.display().to_string());
        let mut seen: Vec<String> = Vec::new();
        for t in &sc.trajectory.tasks {
            let name = task_stage_name(t);
            if seen.contains(&name) {
                return Err(CliError::input(format!(
                    "{source}: [trajectory] tasks: two tasks share the stage folder \
                     trajectory/{name} (task file names must differ)"
                )));
            }
            seen.push(name);
        }
        Ok(sc)
    }

    /// Seed of a named stage: [`pilot::seed::stage_seed`] (a SplitMix64 hash of the master seed
    /// and the stage name, listed in the seed registry), so each stage's random stream is fixed
    /// by the scenario alone.
    pub fn stage_seed(&self, stage: &str) -> u64 {
        pilot::seed::stage_seed(self.seed, stage)
    }
}

/// The stage folder name of a trajectory task: a builtin task's name (`a`, `b`), or a task
/// file's stem with every character but ASCII letters, digits, `_` and `-` replaced by `_`, so
/// the folder is always `trajectory/<name>` inside `--out` (no path separator, no `..`).
pub fn task_stage_name(task: &str) -> String {
    if trajectory::Task::builtin(task).is_some() {
        return task.to_string();
    }
    let stem = Path::new(task)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let safe: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() || safe.chars().all(|c| c == '_') {
        "task".to_string()
    } else {
        safe
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scenario_parses_and_unknown_fields_are_rejected() {
        let s = Scenario::load(None).unwrap();
        assert_eq!(s.trajectory.tasks, vec!["a", "b"]);
        let e =
            Scenario::from_toml_str("seed = 1\n[pilots]\nsimulate = true\n", "x.toml").unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("x.toml") && e.message.contains("pilots"),
            "{}",
            e.message
        );
    }

    #[test]
    fn task_stage_names_stay_inside_the_output_folder() {
        assert_eq!(task_stage_name("a"), "a");
        assert_eq!(task_stage_name("../../escaped_task.toml"), "escaped_task");
        assert_eq!(task_stage_name("data/tasks/my task.toml"), "my_task");
        assert_eq!(task_stage_name(".."), "task");
        for t in [
            "../../x.toml",
            "/etc/passwd",
            "a/../../b.toml",
            "..",
            "...toml",
        ] {
            let n = task_stage_name(t);
            assert!(
                !n.contains('/') && !n.contains('\\') && n != ".." && n != ".",
                "{t}: {n}"
            );
        }
    }

    #[test]
    fn stage_seeds_differ_and_are_stable() {
        let s = Scenario::load(None).unwrap();
        assert_ne!(s.stage_seed("trajectory"), s.stage_seed("pilot"));
        assert_eq!(s.stage_seed("pilot"), s.stage_seed("pilot"));
    }
}
