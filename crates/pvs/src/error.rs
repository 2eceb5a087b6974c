//! Errors of the pilot-vehicle system.

use crate::flight_director::FlightDirectorError;

/// What a pilot-in-the-loop flight cannot work with, or where it stopped.
#[derive(Debug, thiserror::Error)]
pub enum PvsError {
    /// A reference trajectory that cannot be flown (too short, times not increasing, …).
    #[error("reference trajectory: {0}")]
    Reference(String),
    /// A setting out of its range.
    #[error("{field} = {value}: {allowed}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The flight director's settings or samples.
    #[error(transparent)]
    FlightDirector(#[from] FlightDirectorError),
    /// The aircraft, its trim, its FCS or the flight (a diverged state names time and state).
    #[error(transparent)]
    Aircraft(#[from] aircraft::AircraftError),
    /// The pilot model's parameters.
    #[error(transparent)]
    Pilot(#[from] pilot::PilotError),
    /// The turbulence of the flight.
    #[error("turbulence: {0}")]
    Atmos(#[from] atmos::AtmosError),
}
