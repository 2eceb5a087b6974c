//! Pilot-vehicle system (docs/pipeline.md §Layout, floor 3): what joins the trajectory generator,
//! the pilot models and the aircraft. So far the flight director, which turns a reference
//! trajectory into the attitude demands the pilot tracks ([`flight_director`]).

pub mod flight_director;
pub mod robust;

pub use flight_director::{FlightDirector, FlightDirectorError, TrajectoryPoint};
