//! Errors of terrain loading and validation.
use std::path::PathBuf;

/// Why a terrain description was rejected (one-line messages naming the file or the field).
#[derive(Debug, thiserror::Error)]
pub enum TerrainError {
    /// The file could not be read.
    #[error("cannot read terrain file {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// The TOML text is malformed or has unknown/missing keys.
    #[error("terrain TOML: {0}")]
    Parse(String),
    /// A field has an invalid value.
    #[error("terrain field `{field}`: {reason}")]
    Invalid { field: String, reason: String },
    /// An error inside a named file (wraps the two above).
    #[error("{}: {error}", path.display())]
    InFile { path: PathBuf, error: Box<TerrainError> },
}

impl TerrainError {
    /// Shorthand for [`TerrainError::Invalid`].
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        TerrainError::Invalid { field: field.into(), reason: reason.into() }
    }
}
