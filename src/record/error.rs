//! The error type of the recording layer.

use std::path::PathBuf;

/// Everything that can go wrong while recording or reading back a `.rrd` file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The output file cannot be created or written (checked before any simulation runs).
    #[error("cannot write recording {path}: {source}")]
    NotWritable {
        /// The offending path.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The recording file cannot be opened or decoded.
    #[error("cannot read recording {path}: {message}")]
    NotReadable {
        /// The offending path.
        path: PathBuf,
        /// What the decoder said.
        message: String,
    },
    /// A per-frame slice does not match the layout declared for the episode.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// Which argument (e.g. `link poses`).
        what: &'static str,
        /// Length declared when the episode was opened.
        expected: usize,
        /// Length that was passed.
        got: usize,
    },
    /// The live viewer of `--spawn`/`--connect` is not there.
    #[error("{0}")]
    Viewer(String),
    /// The Rerun SDK refused to create the stream or serialise a batch.
    #[error("rerun: {0}")]
    Rerun(String),
}

impl RecordError {
    /// Wraps any Rerun SDK error; the SDK has several error types and callers only need the text.
    pub(crate) fn rerun(err: impl std::fmt::Display) -> Self {
        Self::Rerun(err.to_string())
    }
}

/// Result alias of the recording layer.
pub type Result<T, E = RecordError> = std::result::Result<T, E>;
