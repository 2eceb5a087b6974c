//! Robust analysis of the pilot-vehicle loop (docs/DESIGN §4.5, paper Sec. V, Figs. 12–13):
//! closed-loop singular-value bounds of the pilot ⊗ aircraft+FCS loop when the pilot's
//! parameters range over the quartile box of an identified population.
//!
//! * [`param_box`] — the parameter box of a task from a population (`q1 … median … q3` per
//!   parameter, normalised piecewise to `δ ∈ [−1, 1]`), with validation that names the
//!   parameter and its values.
//! * [`plant`] — the aircraft + FCS closed loop (100 Hz) from the pilot's sticks to attitude,
//!   rates and the pilot-station load factor, and its fast MIMO frequency response.
//! * [`linear_loop`] — the pilot (Eq. 23 per axis, ZOH at the FCS frame) joined to the plant:
//!   the full interconnection by signal names, and the per-frequency algebra the bounds use.
//! * [`stability`] — the Nyquist (winding-number) test of the loop and its return-difference
//!   margin.
//! * [`bounds`] — dense seeded sampling of the box refined by a local search at each frequency.
//! * [`analysis`] — both tasks and both outputs, the report that `flightloads robust` writes.
//!
//! # Choices (stated once)
//!
//! Everything is in **discrete time at the FCS frame** `T = 0.01 s`: the aircraft + FCS is the
//! sampled linear model of [`aircraft::fcs::linear::closed_loop`]; the pilot's 9-state model is
//! discretised with a zero-order hold at `T` ([`pilot::DiscreteAxis`], exactly as
//! [`pilot::task`] steps it); the 13 ms display delay is the fractional delay line of
//! [`pilot::task::DelayLine`], `(1 − f) z^{−n} + f z^{−n−1}` with `n + f = 0.013/T`. Frequency
//! responses are evaluated at `z = e^{jωT}`, `0.01 ≤ ω ≤ 100 rad/s` (below the Nyquist
//! frequency π/T = 314 rad/s). The pilot's delay is the 2nd-order Padé of Eq. 23 (the model
//! whose stability is assessed is the one whose response is plotted).
//!
//! The input is the **perceived attitude error** `w = [w_θ, w_φ]` (rad) added where the pilot
//! reads the error: `e = w − θ`, `ė = ẇ − q` (pitch), `e = w − φ`, `ė = ẇ − p` (roll), with
//! `ẇ = jω w` for a sinusoid (the rate the sum-of-sines samplers of [`pilot::task`] compute
//! analytically). The demand `r` is zero in this transfer, so the feed-forward parameters of
//! Eq. 21 do not enter it (they are in the box but move nothing; the refinement skips them).

pub mod analysis;
pub mod bounds;
pub mod linear_loop;
pub mod param_box;
pub mod plant;
pub mod stability;

pub use analysis::{analyse, RobustConfig, RobustReport, TaskReport};
pub use bounds::{compute_bounds, Bounds, BoundsConfig, Evaluator};
pub use linear_loop::PilotVehicleLoop;
pub use param_box::ParamBox;
pub use plant::Plant;
pub use stability::{LoopStability, StabilityGrid};

use thiserror::Error;

/// What can go wrong in the robust analysis.
#[derive(Debug, Error)]
pub enum RobustError {
    /// The population file or the parameter box is unusable (missing parameter, `q1 > q3`, a
    /// box that contains an invalid or unstable pilot model). The message names the task,
    /// axis, parameter and values.
    #[error("{0}")]
    Input(String),
    /// Building the aircraft + FCS model failed.
    #[error("aircraft model: {0}")]
    Aircraft(#[from] aircraft::AircraftError),
    /// A linear-systems operation failed.
    #[error("linear model: {0}")]
    Lti(#[from] lti::LtiError),
    /// The analysis produced something unusable (non-finite values, an unstable plant).
    #[error("{0}")]
    Failure(String),
}

/// Result type of the robust analysis.
pub type Result<T> = std::result::Result<T, RobustError>;
