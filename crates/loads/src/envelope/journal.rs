//! The journal of finished cases: one JSON line per case, appended and flushed to disk
//! (`sync_data`) as each case finishes, so a run that stops loses at most the cases in flight;
//! a re-run reads it and skips the cases it holds. Each line carries the fingerprint of the
//! settings and flight point it was computed with; lines of other settings are ignored.

use super::error::EnvelopeError;
use super::result::CaseResult;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One line.
#[derive(Debug, Serialize, Deserialize)]
pub struct JournalLine {
    /// Fingerprint of the settings, aircraft and point (hex).
    pub fingerprint: String,
    /// The result.
    pub result: CaseResult,
}

/// An open journal.
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

/// Read the finished cases of `paths` (missing files are empty; a torn last line is ignored):
/// id → result, for lines whose fingerprint is `fingerprints[id]`.
pub fn read_finished(
    paths: &[&Path],
    fingerprints: &HashMap<String, String>,
) -> HashMap<String, CaseResult> {
    let mut out = HashMap::new();
    for p in paths {
        let Ok(text) = std::fs::read_to_string(p) else {
            continue;
        };
        for line in text.lines() {
            if let Ok(l) = serde_json::from_str::<JournalLine>(line) {
                if fingerprints.get(&l.result.id) == Some(&l.fingerprint) {
                    out.insert(l.result.id.clone(), l.result);
                }
            }
        }
    }
    out
}

impl Journal {
    /// Open `path` for appending (created if missing). A torn last line (a run stopped while
    /// writing it) is closed with a newline first, so the next case starts a line of its own.
    pub fn open(path: &Path) -> Result<Self, EnvelopeError> {
        let err = |e: std::io::Error| EnvelopeError::Journal {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let torn = std::fs::read(path)
            .ok()
            .is_some_and(|b| b.last().is_some_and(|&c| c != b'\n'));
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(err)?;
        if torn {
            file.write_all(b"\n").map_err(err)?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            file: Mutex::new(file),
        })
    }

    /// Append one finished case and flush it to disk.
    pub fn append(&self, fingerprint: &str, r: &CaseResult) -> Result<(), EnvelopeError> {
        let err = |e: String| EnvelopeError::Journal {
            path: self.path.display().to_string(),
            message: e,
        };
        let mut line = serde_json::to_string(&JournalLine {
            fingerprint: fingerprint.into(),
            result: r.clone(),
        })
        .map_err(|e| err(e.to_string()))?;
        line.push('\n');
        let mut f = self.file.lock().map_err(|_| err("poisoned lock".into()))?;
        f.write_all(line.as_bytes())
            .map_err(|e| err(e.to_string()))?;
        f.sync_data().map_err(|e| err(e.to_string()))
    }
}
