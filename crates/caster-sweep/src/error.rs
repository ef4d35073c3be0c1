//! What can stop a sweep, a shard or a merge, by whose fault: the input
//! (the sweep file, a journal or shard folders that do not belong
//! together) or the disk and ourselves. The command line maps the first to
//! exit code 2 and the second to 3.

use caster_registry::SceneError;

/// A sweep that cannot run, or shards that cannot be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The sweep file cannot be read or used.
    #[error(transparent)]
    File(#[from] SceneError),
    /// What was given does not fit: a journal of another sweep, a malformed
    /// points file, shards missing, doubled or of another sweep.
    #[error("{0}")]
    Input(String),
    /// A file or folder the sweep manages could not be read, written or created.
    #[error("{path}: {action}: {reason}")]
    Io {
        /// The file or folder.
        path: String,
        /// What was being done (`cannot write the journal`, …).
        action: &'static str,
        /// The operating system's reason.
        reason: String,
    },
    /// A failure of our own (a value that cannot be serialized).
    #[error("{0}")]
    Internal(String),
}

impl SweepError {
    /// An I/O failure on `path`.
    #[must_use]
    pub fn io(path: &std::path::Path, action: &'static str, e: &std::io::Error) -> Self {
        Self::Io {
            path: path.display().to_string(),
            action,
            reason: e.to_string(),
        }
    }

    /// Whether the user's input is at fault (the file, the journal, the
    /// shards given), rather than the disk or the program.
    #[must_use]
    pub fn is_input(&self) -> bool {
        matches!(self, Self::File(_) | Self::Input(_))
    }
}

/// A line of a points file or journal that is not a row.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct RowError(pub String);
