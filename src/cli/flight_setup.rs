//! What `flightloads fly` and `flightloads campaign` share: the reference trajectory (a task
//! solved here, or a `trajectory.csv`), the aircraft and its flight control system, the
//! flight's settings, built once into a [`pvs::FlySetup`].

use crate::cli::aircraft::model_error;
use crate::cli::aircraft::modes::load_aircraft;
use crate::cli::trajectory::{load_task, solve_task};
use crate::error::{CliError, CliResult};
use aircraft::fcs::{ActuatorsFile, FcsConfig};
use aircraft::model::{Airframe, ModelOptions};
use pvs::reference::DEFAULT_TUNNEL_RADIUS_M;
use pvs::{FlyOptions, FlySetup, PvsError, Reference, ThrottleMode, TurbulenceOptions};
use std::path::PathBuf;

/// `--throttle` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ThrottleArg {
    /// The reference's throttle schedule, as an increment from the trim setting.
    Reference,
    /// The trim setting held.
    Hold,
    /// The autothrottle holds the trim speed.
    Autothrottle,
}

/// Options of the reference, the aircraft and the flight.
#[derive(Debug, Clone, clap::Args)]
pub struct SetupArgs {
    /// Trajectory task: `a`, `b` or a task file (TOML); solved here unless `--reference` is
    /// given.
    #[arg(long, default_value = "a")]
    pub task: String,
    /// The task's reference trajectory (`trajectory.csv` of `flightloads trajectory`) instead
    /// of solving the task.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Seed of the trajectory optimiser when the task is solved here.
    #[arg(long, default_value_t = 1)]
    pub trajectory_seed: u64,
    /// Aircraft file (TOML); default: the embedded transport4. Its mass is the task's.
    #[arg(long)]
    pub aircraft: Option<PathBuf>,
    /// Flight-control file (TOML); default: the embedded `data/aircraft/fcs.toml`.
    #[arg(long)]
    pub fcs: Option<PathBuf>,
    /// Continuous von Kármán turbulence (all three axes, L = 762 m) of this rms (m/s), 0 < σ <= 30.
    #[arg(long)]
    pub turbulence_sigma_mps: Option<f64>,
    /// Who sets the throttle.
    #[arg(long, value_enum, default_value_t = ThrottleArg::Reference)]
    pub throttle: ThrottleArg,
}

/// A library error of the setup or a flight as a command-line error: bad settings and
/// references are input errors (exit 2), the rest failures.
pub fn pvs_error(e: PvsError) -> CliError {
    match e {
        PvsError::Setting { .. } | PvsError::Reference(_) | PvsError::FlightDirector(_) => {
            CliError::input(e.to_string())
        }
        PvsError::Pilot(p) => CliError::input(format!("pilot: {p}")),
        PvsError::Aircraft(a) => model_error("aircraft", a),
        other => CliError::failure(other.to_string()),
    }
}

impl SetupArgs {
    /// The flight settings of the flags.
    pub fn fly_options(&self) -> FlyOptions {
        FlyOptions {
            throttle: match self.throttle {
                ThrottleArg::Reference => ThrottleMode::Reference,
                ThrottleArg::Hold => ThrottleMode::Hold,
                ThrottleArg::Autothrottle => ThrottleMode::Autothrottle,
            },
            turbulence: self.turbulence_sigma_mps.map(|s| TurbulenceOptions {
                sigma_mps: s,
                scale_m: 762.0,
            }),
            ..FlyOptions::default()
        }
    }

    /// The reference: the task solved, or the `--reference` file with the task's tunnel.
    pub fn reference(&self) -> CliResult<(Reference, trajectory::Task)> {
        let task = load_task(&self.task)?;
        let radius = task
            .obstacle
            .as_ref()
            .map_or(DEFAULT_TUNNEL_RADIUS_M, |o| o.tunnel_radius_m);
        let r = match &self.reference {
            Some(p) => {
                let rows =
                    trajectory::read_trajectory_csv(p).map_err(|e| CliError::input_in(p, e))?;
                let samples = rows.iter().map(|r| r.to_sample()).collect();
                Reference::new(task.name.clone(), samples, radius)
                    .map_err(|e| CliError::input_in(p, e))?
            }
            None => {
                let sol = solve_task(&task, self.trajectory_seed)?;
                Reference::of_solution(&sol).map_err(pvs_error)?
            }
        };
        Ok((r, task))
    }

    /// The shared setup of the flags' flights.
    pub fn setup(&self) -> CliResult<FlySetup> {
        if let Some(s) = self.turbulence_sigma_mps {
            if !(s > 0.0 && s <= 30.0) {
                return Err(CliError::input(format!(
                    "--turbulence-sigma-mps = {s}: must be 0 < sigma <= 30 m/s"
                )));
            }
        }
        let (reference, task) = self.reference()?;
        let cfg = load_aircraft(self.aircraft.as_deref())?;
        let name = self
            .aircraft
            .as_ref()
            .map_or("transport4 (embedded)".to_string(), |p| {
                p.display().to_string()
            });
        let opts = ModelOptions {
            mass_kg: Some(task.aircraft.mass_kg),
            ..ModelOptions::default()
        };
        let airframe = Airframe::new(&cfg, opts.n_modes, opts.damping_ratio)
            .map_err(|e| model_error(&name, e))?;
        let fcs = match &self.fcs {
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|e| CliError::input_in(p, e))?;
                FcsConfig::from_toml_str(&text, &p.display().to_string())
                    .map_err(|e| model_error(&p.display().to_string(), e))?
            }
            None => FcsConfig::default_file(),
        };
        FlySetup::new(
            &airframe,
            opts,
            fcs,
            ActuatorsFile::default_file(),
            reference,
            self.fly_options(),
        )
        .map_err(pvs_error)
    }
}
