//! Pilot-vehicle system (docs/pipeline.md §Layout): what joins the trajectory generator, the pilot
//! models and the aircraft.
//!
//! * [`flight_director`] — the attitude demands of a reference trajectory for the
//!   manual-control tasks;
//! * [`reference`] — a reference trajectory with its tunnel, as a flight follows it;
//! * [`guidance`] — the flight director in the loop: demands for the aircraft's own lift curve,
//!   and path corrections;
//! * [`closed_loop`] — the pilot model as the flight control system's pilot input;
//! * [`tunnel`] — the flown path's deviation from the reference path and its tunnel;
//! * [`fly`] — one pilot-in-the-loop flight of the nonlinear flexible aircraft, with its loads;
//! * [`robust`] — the linear pilot-vehicle loop under pilot-parameter uncertainty: closed-loop
//!   singular-value bounds and stability over the population's quartile box.

pub mod closed_loop;
pub mod error;
pub mod flight_director;
pub mod fly;
pub mod guidance;
pub mod reference;
pub mod robust;
pub mod tunnel;

pub use closed_loop::{FrameRecord, PilotInLoop, ThrottleMode};
pub use error::PvsError;
pub use flight_director::{FlightDirector, FlightDirectorError, TrajectoryPoint};
pub use fly::{fly, Flight, FlightSummary, FlyOptions, FlySetup, StationInfo, TurbulenceOptions};
pub use guidance::{DemandSchedule, GuidanceGains, LiftCurve};
pub use reference::Reference;
