//! The simulation runtime: a fixed-step time loop over a [`Simulation`] with a controller hook
//! at a fixed frame rate, sensor readings from the evaluation each step already makes, and
//! recorders that a caller composes (JSBSim's executive in miniature: the aircraft model, the
//! controller and the output writers are separate objects that one loop steps).
//!
//! One integration step `n` of [`run`] is
//!
//! ```text
//! at a frame (t_n = k·T):  u ← controller(t_n, x_n, sensors of the last evaluation)
//! evaluate               f_n = f(t_n, x_n, u)             (the step's only model evaluation)
//! record                 every recorder sees (t_n, x_n, u, f_n, strip loads)
//! advance                x_{n+1} from f_n                 (AB4: no further evaluation)
//! ```
//!
//! with one evaluation before the first step (the first frame's sensors) and one at the end
//! time (the final record). The controller's outputs are
//! held between frames (zero-order hold, as a digital flight control computer's), and the
//! multistep method restarts only where the controller says its output jumps. Recorders
//! never change the step: a time history at any rate is sampled by linear interpolation between
//! the two evaluations around each sample time (or taken as is where an evaluation falls on it).
//!
//! * [`controller`] — the [`Controller`] trait, [`Frame`], [`FnController`];
//! * [`recorder`] — the [`Recorder`] trait, [`Snapshot`], the [`TimeHistory`] and
//!   [`LoadExtremes`] recorders;
//! * [`time_table`] — the CSV time tables both input files are read with ([`TimeTable`]);
//! * [`control_history`] — the control-history CSV format and its controller
//!   [`ControlHistory`] (tabulated control increments, the command line's `--inputs` file);
//! * [`validity`] — the aerodynamic model's validity envelope and the [`ValidityMonitor`]
//!   recorder that notes where a run leaves it.

pub mod control_history;
pub mod controller;
pub mod recorder;
pub mod time_table;
pub mod validity;

pub use control_history::ControlHistory;
pub use controller::{Controller, FnController, Frame};
pub use recorder::{LoadAxes, LoadExtremes, Recorder, Snapshot, TimeHistory};
pub use time_table::TimeTable;
pub use validity::{Departure, Envelope, ValidityMonitor};

use crate::dynamics::gust::GustField;
use crate::error::AircraftError;
use crate::model::Controls;
use crate::simulation::{Simulation, MAX_STEP_S};

/// Largest factor by which [`frame_step`] lengthens the model's default step so that a whole
/// number of steps fits one controller frame. The exponential Adams method integrates the lags
/// that set the default step exactly, and is linearly stable to 1.75× it (README), so 5 % longer
/// steps cost no accuracy that matters; it keeps a 100 Hz frame at two 5 ms steps where the
/// default is 4.9 ms, instead of three 3.3 ms steps.
pub const FRAME_STEP_GRACE: f64 = 1.05;

/// The integration step for a controller frame of `frame_s` seconds and a model default step
/// `dt_default`: `frame_s / k`, `k = ⌈frame_s / (1.05 dt_default)⌉`, never above
/// [`MAX_STEP_S`]. Without a frame (`None`: the controller runs every step) the default step.
pub fn frame_step(frame_s: Option<f64>, dt_default: f64) -> f64 {
    match frame_s {
        None => dt_default,
        Some(t) => {
            let longest = (FRAME_STEP_GRACE * dt_default).min(MAX_STEP_S);
            let k = (t / longest * (1.0 - 1e-12)).ceil().max(1.0);
            t / k
        }
    }
}

/// The integration step for output samples every `period_s` seconds and a model default step
/// `dt_default`: `period_s / k` where a whole number `k` of steps between the default and
/// [`FRAME_STEP_GRACE`] times it (never above [`MAX_STEP_S`]) fits one period, so every sample
/// falls on an evaluation and is taken as is; otherwise the default step (samples interpolated
/// between evaluations). Never shorter than the default: the output rate does not make the
/// flight dearer (50 Hz at a 4.91 ms default: 5 ms; 60 Hz: the default).
pub fn sample_step(period_s: f64, dt_default: f64) -> f64 {
    let aligned = frame_step(Some(period_s), dt_default);
    if aligned >= dt_default {
        aligned
    } else {
        dt_default
    }
}

/// Counts of a finished [`run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunStats {
    /// Integration steps taken.
    pub steps: usize,
    /// Controller frames.
    pub frames: usize,
    /// Right-hand-side evaluations of the model (one per step with the Adams method after its
    /// start, four with RK4, plus the final evaluation).
    pub evaluations: u64,
    /// Restarts of the multistep method (control jumps, speed changes).
    pub restarts: u64,
}

/// Fly `sim` for `steps` integration steps in the gust field `gust` from the controls `u0`:
/// `controller` is called every `frame_steps` steps (from step 0) and its controls held in
/// between; every recorder sees every step's evaluation (see the module docs). An evaluation at
/// the start with `u0` gives the first frame its sensor outputs (one evaluation per run beyond
/// the steps' and the final one). Stops at the first error (a diverged state, a controller or
/// recorder error) with the time and cause.
#[allow(clippy::too_many_arguments)]
pub fn run<G: GustField + ?Sized>(
    sim: &mut Simulation,
    gust: &G,
    controller: &mut dyn Controller,
    u0: &Controls,
    frame_steps: usize,
    steps: usize,
    recorders: &mut [&mut dyn Recorder],
) -> Result<RunStats, AircraftError> {
    let frame_steps = frame_steps.max(1);
    let (ev0, rs0) = (sim.evaluations(), sim.restarts());
    let mut u = *u0;
    let t_end = sim.t() + steps as f64 * sim.dt();
    for r in recorders.iter_mut() {
        r.start(t_end, sim.dt(), steps);
    }
    sim.evaluate(&u, gust);
    let mut frames = 0;
    for n in 0..=steps {
        let more = n < steps;
        if more && n % frame_steps == 0 {
            controller.update(&Frame::new(sim, n), &mut u)?;
            frames += 1;
            sim.declare_jump(controller.jumped());
        } else {
            sim.declare_jump(false);
        }
        sim.evaluate(&u, gust);
        let snap = Snapshot::new(sim, n, more);
        for r in recorders.iter_mut() {
            r.record(&snap)?;
        }
        if more {
            sim.advance(gust)?;
        }
    }
    for r in recorders.iter_mut() {
        r.finish()?;
    }
    Ok(RunStats {
        steps,
        frames,
        evaluations: sim.evaluations() - ev0,
        restarts: sim.restarts() - rs0,
    })
}
