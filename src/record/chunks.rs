//! Sending static rows: the only data that does not come in column batches.
//!
//! `RecordingStream::log`/`log_static` go through the SDK's micro-batcher, which groups rows by
//! wall-clock ticks and so makes the chunk layout (and the file bytes) timing-dependent. The
//! recorder sends whole chunks instead, built on its sending thread in call order, which
//! [`super::stable_ids`] relies on.

use rerun::AsComponents;

use super::error::Result;
use super::outbox::Outbox;

/// Logs `archetype` statically (on every timeline) at `path` as one chunk.
pub(crate) fn send_static(out: &Outbox, path: &str, archetype: &dyn AsComponents) -> Result<()> {
    out.send_static(path, archetype.as_serialized_batches())
}
