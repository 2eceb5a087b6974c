//! Linear time-invariant systems toolkit (docs/models.md §LTI toolkit).
//!
//! The linear-systems core that the pilot models, the aircraft linearisation and the robust
//! analysis build on. Everything is continuous time unless a type says otherwise, in SI units,
//! with `f64` coefficients and [`nalgebra`] dynamic matrices underneath (its LU, Schur, SVD and
//! matrix exponential do the numerical work).
//!
//! * [`StateSpace`] — MIMO `ẋ = A x + B u`, `y = C x + D u` with named inputs, outputs and states.
//! * [`TransferFunction`] — SISO `num(s)/den(s)` (coefficients in descending powers of `s`),
//!   [`TransferFunction::to_ss`] and [`StateSpace::to_tf`] convert both ways.
//! * [`connect`] — [`series`], [`parallel`], [`feedback`], [`append`] and [`interconnect`]
//!   (signals connected by name, like python-control's `interconnect`), [`summing_junction`].
//! * [`pade`] — Padé approximants of `e^(−τs)` of any order, and the exact delay for frequency
//!   responses ([`exact_delay`]).
//! * [`freq`] — frequency responses on a grid, magnitude/phase, singular values.
//! * [`hessenberg`] — the shifted upper-Hessenberg solve of O(n²) frequency responses.
//! * [`analysis`] — poles, zeros, stability, gain and phase margins.
//! * [`discrete`] — zero-order-hold discretisation and time simulation of sampled inputs.

pub mod analysis;
pub mod connect;
pub mod discrete;
pub mod error;
pub mod freq;
pub mod hessenberg;
pub mod pade;
pub mod poly;
pub mod ss;
pub mod tf;

pub use analysis::{margins, Margins};
pub use connect::{append, feedback, interconnect, parallel, series, summing_junction};
pub use discrete::{DiscreteStateSpace, Stepper};
pub use error::LtiError;
pub use freq::{logspace, unwrap_phase, FreqResponse};
pub use pade::{exact_delay, pade, pade_ss};
pub use ss::StateSpace;
pub use tf::TransferFunction;

/// Complex number type used for frequency responses.
pub type Complex = num_complex::Complex64;

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, LtiError>;
