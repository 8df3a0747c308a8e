//! Where a recording goes.

use std::path::PathBuf;

/// Destination of a [`crate::record::Recorder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sink {
    /// A `.rrd` file, created eagerly (so an unwritable path fails before anything runs) and
    /// written with deterministic ids (same inputs → same bytes).
    File(PathBuf),
    /// Spawn a Rerun viewer from `PATH` and stream to it.
    Spawn,
    /// Stream to a running viewer; `None` uses the default `rerun+http://127.0.0.1:9876/proxy`.
    Connect(Option<String>),
}
