//! Loads analysis (docs/pipeline.md §Layout): what the pilot-flown manoeuvres and the
//! certification-style book cases do to the airframe — Monte Carlo pilot-in-the-loop campaigns
//! and the loads envelope.

pub mod campaign;
pub mod envelope;
