//! A file sink that replaces Rerun's time-based ids by a counter, so files are reproducible.
//!
//! Rerun stamps every chunk, row and store-info message with a TUID (wall-clock nanoseconds plus
//! a random per-thread increment). Two runs with the same inputs would therefore never produce the
//! same bytes. This sink renumbers them in message order before they reach the [`FileSink`]:
//! ids stay unique and increasing (the store relies on row order for "latest wins"), and the
//! file depends only on what was logged. The SDK's send order is deterministic because the
//! recorder only sends whole chunks (`send_columns`/`send_chunk`), which the batcher forwards
//! unchanged and in order.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use rerun::external::re_log_types::{ArrowMsg, LogMsg};
use rerun::log::{Chunk, ChunkId, RowId};
use rerun::sink::{FileSink, LogSink, SinkFlushError};

/// Fixed "time" half of every id: 2020-01-01T00:00:00Z in nanoseconds.
///
/// Only its constancy matters; a plausible date keeps the ids readable in `rerun rrd print`.
const EPOCH_NANOS: u64 = 1_577_836_800_000_000_000;

/// [`FileSink`] wrapper that renumbers chunk, row and store-info ids.
pub(crate) struct StableIdSink {
    inner: FileSink,
    next: AtomicU64,
}

impl StableIdSink {
    /// Wraps an already opened file sink.
    pub(crate) fn new(inner: FileSink) -> Self {
        Self { inner, next: AtomicU64::new(1) }
    }

    /// Reserves `n` consecutive ids and returns the first.
    fn reserve(&self, n: u64) -> u128 {
        let first = self.next.fetch_add(n, Ordering::Relaxed);
        ((EPOCH_NANOS as u128) << 64) | first as u128
    }

    /// Rewrites one chunk's ids; a chunk that cannot be decoded is passed on untouched
    /// (it is still valid, just not reproducible).
    fn renumber(&self, msg: &ArrowMsg) -> Option<ArrowMsg> {
        let chunk = Chunk::from_arrow_msg(msg).ok()?;
        let first = self.reserve(chunk.num_rows() as u64 + 1);
        let row_ids: Vec<RowId> = (1..=chunk.num_rows() as u128).map(|i| RowId::from_u128(first + i)).collect();
        let renumbered = Chunk::from_native_row_ids(
            ChunkId::from_u128(first),
            chunk.entity_path().clone(),
            Some(true), // the new ids increase in row order
            &row_ids,
            chunk.timelines().clone(),
            chunk.components().clone(),
        )
        .ok()?;
        renumbered.to_arrow_msg().ok()
    }
}

impl LogSink for StableIdSink {
    fn send(&self, msg: LogMsg) {
        let msg = match msg {
            LogMsg::SetStoreInfo(mut info) => {
                info.row_id = *RowId::from_u128(self.reserve(1));
                LogMsg::SetStoreInfo(info)
            }
            LogMsg::ArrowMsg(store_id, arrow) => {
                let arrow = self.renumber(&arrow).unwrap_or(arrow);
                LogMsg::ArrowMsg(store_id, arrow)
            }
            other @ LogMsg::BlueprintActivationCommand(_) => other,
        };
        self.inner.send(msg);
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        LogSink::flush_blocking(&self.inner, timeout)
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}
