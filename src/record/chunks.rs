//! Sending whole chunks: the only way data leaves the recorder.
//!
//! `RecordingStream::log`/`log_static` go through the SDK's micro-batcher, which groups rows by
//! wall-clock ticks and so makes the chunk layout (and the file bytes) timing-dependent. Whole
//! chunks are forwarded unchanged and in call order, which [`super::stable_ids`] relies on.

use rerun::log::Chunk;
use rerun::{AsComponents, TimePoint};

use super::error::{RecordError, Result};
use super::outbox::Outbox;

/// Logs `archetype` statically (on every timeline) at `path` as one chunk.
pub(crate) fn send_static(out: &Outbox, path: &str, archetype: &dyn AsComponents) -> Result<()> {
    let chunk = Chunk::builder(path)
        .with_archetype_auto_row(TimePoint::default(), archetype)
        .build()
        .map_err(RecordError::rerun)?;
    out.send_chunk(chunk)
}
