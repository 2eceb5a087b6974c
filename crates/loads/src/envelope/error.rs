//! Errors of the loads envelope.

use thiserror::Error;

/// What can go wrong building or running an envelope. Points that cannot be flown (outside the
/// atmosphere or the FCS schedule, no trim) are not errors: they are skipped and counted
/// ([`super::point::Skipped`]).
#[derive(Debug, Error)]
pub enum EnvelopeError {
    /// A grid file cannot be read or has a bad field.
    #[error("{file}: {message}")]
    Grid {
        /// The file (or `default grid`).
        file: String,
        /// What is wrong, naming the row and field.
        message: String,
    },
    /// An option is outside its allowed range.
    #[error("{field} = {value}: {allowed}")]
    Range {
        /// The option's name.
        field: String,
        /// Its value as text.
        value: String,
        /// The allowed range in words.
        allowed: String,
    },
    /// The aircraft model failed (building the shared airframe, a recovery).
    #[error(transparent)]
    Aircraft(#[from] aircraft::AircraftError),
    /// The atmosphere model refused an input.
    #[error(transparent)]
    Atmos(#[from] atmos::AtmosError),
    /// The journal of finished cases cannot be written or read.
    #[error("journal {path}: {message}")]
    Journal {
        /// Its path.
        path: String,
        /// The I/O or format error.
        message: String,
    },
}

impl EnvelopeError {
    /// A range error.
    pub fn range(field: &str, value: impl ToString, allowed: &str) -> Self {
        Self::Range {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
