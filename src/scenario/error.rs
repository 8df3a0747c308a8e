//! Errors of scenario files.

use std::path::PathBuf;

/// Why a scenario description was rejected (one-line messages naming the file or the field).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The TOML text is malformed or has unknown or missing keys.
    #[error("scenario TOML: {0}")]
    Parse(String),
    /// A field has an invalid value.
    #[error("scenario field `{field}`: {reason}")]
    Invalid {
        /// Dotted field name.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// Not one family table.
    #[error("a scenario names exactly one family table ([nominal], [push], [payload], [model_error], [friction], [sensing] or [terrain]); found {0}")]
    Families(usize),
    /// An error inside a named file.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// The error.
        error: Box<ScenarioError>,
    },
    /// Neither a file nor a shipped scenario.
    #[error("unknown scenario `{0}` (shipped: nominal, push, payload, model-error, friction, sensing, terrain; or a TOML file)")]
    Unknown(String),
}

impl ScenarioError {
    pub(super) fn invalid(field: &str, reason: impl Into<String>) -> Self {
        ScenarioError::Invalid { field: field.into(), reason: reason.into() }
    }
}
