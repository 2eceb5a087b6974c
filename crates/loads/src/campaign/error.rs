//! Errors of a campaign.

/// What a campaign cannot work with. Each message names the file or field and the allowed
/// values; the caller adds the file's path.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The population (a missing task, axis or parameter; statistics out of order).
    #[error("population: {0}")]
    Population(String),
    /// A setting (sample count, shard spec, …).
    #[error("{field} = {value}: {allowed}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Its value, as given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// Results that do not belong together (merging shards of different campaigns, resuming
    /// into a folder of another campaign).
    #[error("{0}")]
    Mismatch(String),
    /// A results file that cannot be read back.
    #[error("{file}: {message}")]
    Results {
        /// The file.
        file: String,
        /// What is wrong, with the line.
        message: String,
    },
    /// The setup of the flights (reference, aircraft, FCS).
    #[error(transparent)]
    Pvs(#[from] pvs::PvsError),
    /// Reading or writing results.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
}

impl CampaignError {
    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.display().to_string(),
            source,
        }
    }
}
