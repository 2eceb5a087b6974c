//! `flightloads run`: every built stage of the pipeline on a scenario, into one output folder.
//!
//! Stages run in order, each into its own sub-folder of one staging folder for `--out`; the run
//! ends with `summary.json` ([`RunSummary`]: every finished stage, its folder, its seed, its own
//! summary and, for a failed run, the error) and one commit that replaces `--out` as a whole
//! ([`Staging::commit`]). So `--out` always holds exactly the folders `summary.json` lists: a
//! stage that fails leaves the stages before it complete (finished work is kept) and nothing
//! half-written, and no folder of an earlier run stays beside them. The pilot panel flies the `trajectory.csv` files
//! that the run's `trajectory/a` and `trajectory/b` stages wrote (so the scenario must solve
//! both when it switches the panel on).

use crate::error::{CliError, CliResult};
use crate::output::Staging;
use crate::scenario::{task_stage_name, Scenario};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `flightloads run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML); the embedded default scenario when omitted.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Override the scenario's master seed.
    #[arg(long)]
    pub seed: Option<u64>,
}

/// The work of a stage: given its seed and its folder, fill the folder and return its summary.
type StageWork<'a> = Box<dyn Fn(u64, &Path) -> CliResult<StageSummary> + 'a>;

/// One pipeline stage: a name (also its sub-folder) and the work that fills that folder.
struct Stage<'a> {
    name: String,
    seed: u64,
    work: StageWork<'a>,
}

/// The summary of one stage, as the stage's own command writes it.
///
/// Written as the inner summary with sorted keys (as `summary.json` always had them); read back
/// by shape (`untagged`: the first variant whose required fields are all present), so a report
/// gets the typed summary of every stage whose command has one.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum StageSummary {
    /// `trajectory/<task>`: `trajectory.json`.
    Trajectory(trajectory::Summary),
    /// `pilot/simulate`: `run.json`.
    PilotSimulate(super::pilot::simulate::SimulateSummary),
    /// `pilot/panel`: `panel.json`.
    PilotPanel(super::pilot::panel::PanelSummary),
    /// `turbulence`: `turbulence.json`.
    Turbulence(super::turbulence::TurbulenceSummary),
    /// `aircraft/simulate`: `simulate.json`.
    Simulate(super::simulate::SimulateSummary),
    /// The other aircraft stages' summaries (built as JSON by their commands).
    Other(serde_json::Value),
}

impl Serialize for StageSummary {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let value = match self {
            StageSummary::Trajectory(v) => serde_json::to_value(v),
            StageSummary::PilotSimulate(v) => serde_json::to_value(v),
            StageSummary::PilotPanel(v) => serde_json::to_value(v),
            StageSummary::Turbulence(v) => serde_json::to_value(v),
            StageSummary::Simulate(v) => serde_json::to_value(v),
            StageSummary::Other(v) => Ok(v.clone()),
        }
        .map_err(serde::ser::Error::custom)?;
        value.serialize(s)
    }
}

/// What `summary.json` records about one stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageRecord {
    /// Stage name, e.g. `trajectory/a`.
    pub name: String,
    /// Its folder, relative to the run's `--out`.
    pub dir: String,
    /// Its seed, derived from the master seed ([`pilot::seed::stage_seed`]).
    pub seed: u64,
    /// Wall time, s.
    pub seconds: f64,
    /// The stage's own summary.
    pub summary: StageSummary,
}

/// `summary.json`, the summary of `flightloads run` (fields documented in the README).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Version of the program that wrote it.
    pub flightloads_version: String,
    /// `default` or the scenario file's path.
    pub scenario: String,
    /// Master seed.
    pub seed: u64,
    /// Whether every stage finished.
    pub completed: bool,
    /// The failing stage's error, else `null`.
    pub error: Option<String>,
    /// Every finished stage, in order.
    pub stages: Vec<StageRecord>,
}

/// Folder of trajectory task `task`'s stage inside the run's output folder.
fn trajectory_dir(out: &Path, task: &str) -> PathBuf {
    out.join(format!("trajectory/{}", task_stage_name(task)))
}

/// The stages of `sc`, writing into the staging folder `root` of the run's `out`.
fn stages<'a>(sc: &'a Scenario, root: &Path, out: &Path) -> CliResult<Vec<Stage<'a>>> {
    let mut v: Vec<Stage> = Vec::new();
    let mut add = |name: String, work: StageWork<'static>| {
        let seed = sc.stage_seed(&name);
        v.push(Stage { name, seed, work });
    };
    for task in &sc.trajectory.tasks {
        let t = task.clone();
        add(
            format!("trajectory/{}", task_stage_name(task)),
            Box::new(move |seed, dir| {
                super::trajectory::stage(&t, seed, dir).map(StageSummary::Trajectory)
            }),
        );
    }
    if sc.pilot.simulate {
        add(
            "pilot/simulate".into(),
            Box::new(|seed, dir| {
                super::pilot::simulate::stage(seed, dir).map(StageSummary::PilotSimulate)
            }),
        );
    }
    if sc.pilot.panel {
        // The panel flies the reference trajectories the trajectory stages of this run wrote.
        for task in ["a", "b"] {
            if !sc.trajectory.tasks.iter().any(|t| t == task) {
                return Err(CliError::input(format!(
                    "[pilot] panel = true flies the trajectories of tasks a and b written by \
                     this run: [trajectory] tasks must include \"{task}\""
                )));
            }
        }
        let file = |base: &Path, t: &str| trajectory_dir(base, t).join("trajectory.csv");
        let (a, b) = (file(root, "a"), file(root, "b"));
        let (shown_a, shown_b) = (file(out, "a"), file(out, "b"));
        add(
            "pilot/panel".into(),
            Box::new(move |seed, dir| {
                super::pilot::panel::stage(seed, dir, &a, &b, [&shown_a, &shown_b])
                    .map(StageSummary::PilotPanel)
            }),
        );
    }
    if sc.aircraft.modes {
        add(
            "aircraft/modes".into(),
            Box::new(|seed, dir| super::aircraft::modes::stage(seed, dir).map(StageSummary::Other)),
        );
    }
    if sc.aircraft.trim {
        add(
            "aircraft/trim".into(),
            Box::new(|seed, dir| super::aircraft::trim::stage(seed, dir).map(StageSummary::Other)),
        );
    }
    if sc.aircraft.simulate {
        add(
            "aircraft/simulate".into(),
            Box::new(|seed, dir| super::simulate::stage(seed, dir).map(StageSummary::Simulate)),
        );
    }
    if sc.aircraft.fcs_step {
        add(
            "aircraft/fcs_step".into(),
            Box::new(|seed, dir| super::fcs_step::stage(seed, dir).map(StageSummary::Other)),
        );
    }
    if sc.aircraft.envelope {
        add(
            "aircraft/envelope".into(),
            Box::new(|seed, dir| super::envelope::stage(seed, dir).map(StageSummary::Other)),
        );
    }
    if sc.robust.enabled {
        // The panel's population when the run identifies one, else the embedded one.
        let population = sc
            .pilot
            .panel
            .then(|| root.join("pilot/panel/population.json"));
        add(
            "robust".into(),
            Box::new(move |seed, dir| {
                super::robust::stage(seed, dir, population.as_deref()).map(StageSummary::Other)
            }),
        );
    }
    for task in &sc.campaign.tasks {
        if !sc.trajectory.tasks.iter().any(|t| t == task) {
            return Err(CliError::input(format!(
                "[campaign] tasks flies the trajectories written by this run: [trajectory] \
                 tasks must include \"{task}\""
            )));
        }
        let reference = trajectory_dir(root, task).join("trajectory.csv");
        // The panel's population when the run identifies one, else the embedded one; the
        // run's loads envelope to compare with when it computes one.
        let population = sc
            .pilot
            .panel
            .then(|| root.join("pilot/panel/population.json"));
        let envelope = sc
            .aircraft
            .envelope
            .then(|| root.join("aircraft/envelope/envelope.csv"));
        let (t, c) = (task.clone(), sc.campaign.clone());
        add(
            format!("campaign/{}", task_stage_name(task)),
            Box::new(move |seed, dir| {
                super::campaign::stage(
                    &t,
                    &c,
                    seed,
                    dir,
                    &reference,
                    population.as_deref(),
                    envelope.as_deref(),
                )
                .map(StageSummary::Other)
            }),
        );
    }
    if sc.turbulence.enabled {
        add(
            "turbulence".into(),
            Box::new(|seed, dir| super::turbulence::stage(seed, dir).map(StageSummary::Turbulence)),
        );
    }
    Ok(v)
}

/// Run the command.
pub fn run(args: &Args) -> CliResult {
    let mut sc = Scenario::load(args.scenario.as_deref())?;
    if let Some(seed) = args.seed {
        sc.seed = seed;
    }
    let scenario_name = args
        .scenario
        .as_ref()
        .map_or("default".to_string(), |p| p.display().to_string());
    let staging = Staging::new(&args.out)?;
    let root = staging.path("");
    let list = stages(&sc, &root, &args.out)
        .map_err(|e| CliError::input(format!("{scenario_name}: {}", e.message)))?;
    if list.is_empty() {
        return Err(CliError::input(format!(
            "{scenario_name}: the scenario switches on no stage that is built"
        )));
    }
    let mut records = Vec::new();
    let mut error = None;
    for (i, stage) in list.iter().enumerate() {
        eprintln!("[{}/{}] {} …", i + 1, list.len(), stage.name);
        let dir = root.join(&stage.name);
        let t0 = Instant::now();
        match (stage.work)(stage.seed, &dir) {
            Ok(summary) => {
                let seconds = t0.elapsed().as_secs_f64();
                eprintln!(
                    "      done in {seconds:.1} s → {}",
                    args.out.join(&stage.name).display()
                );
                records.push(StageRecord {
                    name: stage.name.clone(),
                    dir: stage.name.clone(),
                    seed: stage.seed,
                    seconds,
                    summary,
                });
            }
            Err(e) => {
                error = Some(e);
                break;
            }
        }
    }
    let summary = RunSummary {
        flightloads_version: env!("CARGO_PKG_VERSION").into(),
        scenario: scenario_name,
        seed: sc.seed,
        completed: error.is_none(),
        error: error.as_ref().map(|e| e.to_string()),
        stages: records,
    };
    staging.write_json("summary.json", &summary)?;
    staging.commit()?;
    eprintln!("summary: {}", args.out.join("summary.json").display());
    match error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
