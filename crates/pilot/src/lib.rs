//! Pilot models, forcing functions and manual-control task simulation (docs/models.md
//! §Manual-control tasks, §Pilot model; paper Secs. III–V).
//!
//! * [`params`] — the 15 parameters per axis (Eq. 23), the remnant and the dual-channel set,
//!   read from TOML/JSON with one-line errors that name the field.
//! * [`blocks`] — Yp (Eq. 17), Yf (Eq. 21), Gnm (Eq. 19) and the 2nd-order Padé delay, each as
//!   transfer function, state space and closed-form complex evaluation.
//! * [`model`] — the combined 9-state model per axis (Eq. 23) and the 18-state dual pilot.
//! * [`filter`] — the axis model discretised (ZOH) in fixed-size matrices: an allocation-free
//!   filter pass from measured `r, e, ė` to the model stick (for identification).
//! * [`remnant`] — seeded filtered white noise with a prescribed variance.
//! * [`forcing`] — sum-of-sines forcing functions (default TU Delft 10 + 10 set).
//! * [`element`] — the controlled element (LTI aircraft + CSAS from a file) and stick gearing.
//! * [`loop_analysis`] — the linear closed loop by signal names, stability, crossover/margins.
//! * [`stepper`] — the pilot stepped one sample at a time (display delay, model, remnant,
//!   stick travel): the loop of every closed loop with a pilot model.
//! * [`task`] — the dual-axis compensatory / tracking task simulation.
//! * [`run_csv`] — the `run.csv` format (writers and reader).
//! * [`seed`] — the seed and stream registry: which random stream draws what, SplitMix64.
//!
//! The crate takes attitude-demand histories as plain time series; it does not depend on the
//! trajectory crate (docs/pipeline.md §Layout).

pub mod blocks;
pub mod element;
mod element_step;
pub mod error;
pub mod filter;
pub mod forcing;
pub mod identify;
pub mod loop_analysis;
pub mod model;
pub mod panel;
pub mod params;
pub mod population;
pub mod remnant;
pub mod run_csv;
pub mod seed;
pub mod stepper;
pub mod task;

pub use element::{ControlledElement, Gearing};
pub use error::{PilotError, Result};
pub use filter::{DiscreteAxis, DualAxisStep};
pub use forcing::{ForcingConfig, Sine, SumOfSines};
pub use loop_analysis::{axis_margins, check_stability, closed_loop, Axis, LoopMargins};
pub use model::{axis_ss, dual_ss};
pub use params::{AxisParams, PilotParams, RemnantParams};
pub use remnant::Remnant;
pub use stepper::{Displayed, PilotStepper, StickSample};
pub use task::{
    simulate, simulate_unchecked, simulate_unchecked_into, summarize, AxisSummary, TaskRun,
    TaskSpec,
};
