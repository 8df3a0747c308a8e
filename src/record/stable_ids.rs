//! Counter-based chunk and row ids, so that files are reproducible.
//!
//! Rerun stamps every chunk, row and store-info message with a TUID (wall-clock nanoseconds plus
//! a random per-thread increment). Two runs with the same inputs would therefore never produce the
//! same bytes. For files, the recorder's sending thread numbers its chunks and rows from a counter
//! ([`Ids`]) in the order the jobs were posted, which depends only on what was logged. The few
//! messages the SDK makes itself for the recording (store info, recording properties) are
//! renumbered by [`StableIdSink`] in a second id range, in the order they reach the file. The
//! blueprint is not: its view and container ids are random UUIDs of the SDK, so the blueprint
//! part of a file differs between runs whatever its chunk ids. Ids stay unique and
//! increasing per range (the store relies on row order for "latest wins" within an entity, and no
//! entity has chunks from both ranges).
//!
//! Live viewers keep the SDK's TUIDs: a viewer that receives the same recording twice (a rerun of
//! a command) must not take the second run's rows for duplicates of the first's.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use rerun::external::re_log_types::{ArrowMsg, LogMsg};
use rerun::log::{Chunk, ChunkId, RowId};
use rerun::sink::{LogSink, SinkFlushError};
use rerun::StoreKind;

use super::file::RrdFile;

/// Fixed "time" half of the recorder's ids: 2020-01-01T00:00:00Z in nanoseconds.
///
/// Only its constancy matters; a plausible date keeps the ids readable in `rerun rrd print`.
const EPOCH_NANOS: u64 = 1_577_836_800_000_000_000;
/// "Time" half of the ids [`StableIdSink`] gives the SDK's own messages: one nanosecond later,
/// so the two ranges never meet.
const SDK_EPOCH_NANOS: u64 = EPOCH_NANOS + 1;

fn id(epoch: u64, n: u64) -> u128 {
    ((epoch as u128) << 64) | n as u128
}

/// Id source of the sending thread: a counter for files, fresh TUIDs for live viewers.
pub(crate) struct Ids {
    next: Option<u64>,
}

impl Ids {
    /// Counter ids (`stable`) or the SDK's TUIDs.
    pub(crate) fn new(stable: bool) -> Self {
        Self { next: stable.then_some(1) }
    }

    /// Ids for one chunk of `rows` rows.
    pub(crate) fn chunk(&mut self, rows: usize) -> (ChunkId, Vec<RowId>) {
        match &mut self.next {
            Some(next) => {
                let first = *next;
                *next += rows as u64 + 1;
                let rows = (1..=rows as u64).map(|i| RowId::from_u128(id(EPOCH_NANOS, first + i))).collect();
                (ChunkId::from_u128(id(EPOCH_NANOS, first)), rows)
            }
            None => (ChunkId::new(), (0..rows).map(|_| RowId::new()).collect()),
        }
    }
}

/// The stream's sink for files: renumbers the SDK's own chunks and store-info messages and
/// writes them to the [`RrdFile`] on the calling (the SDK's forwarding) thread. The recorder's
/// chunks, already counter-numbered, do not come this way: its thread writes them itself (see
/// [`super::file`]); any that did would pass through untouched.
pub(crate) struct StableIdSink {
    inner: RrdFile,
    next: AtomicU64,
}

impl StableIdSink {
    /// Writes to an already created file.
    pub(crate) fn new(inner: RrdFile) -> Self {
        Self { inner, next: AtomicU64::new(1) }
    }

    /// Reserves `n` consecutive ids of the SDK range and returns the first.
    fn reserve(&self, n: u64) -> u128 {
        id(SDK_EPOCH_NANOS, self.next.fetch_add(n, Ordering::Relaxed))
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
            // The blueprint is left alone: the SDK gives its views and containers random ids,
            // so it cannot be reproducible, and renumbering its ~140 chunks only costs time.
            LogMsg::ArrowMsg(store_id, arrow)
                if store_id.kind() != StoreKind::Blueprint
                    && (arrow.chunk_id.as_u128() >> 64) as u64 != EPOCH_NANOS =>
            {
                let arrow = self.renumber(&arrow).unwrap_or(arrow);
                LogMsg::ArrowMsg(store_id, arrow)
            }
            other => other,
        };
        self.inner.append_or_keep_error(&msg);
        // The SDK sends a blueprint's activation after all of its chunks: the blueprint store
        // is complete, and its index can be built while the simulation runs.
        if let LogMsg::BlueprintActivationCommand(activation) = &msg {
            self.inner.seal(&activation.blueprint_id);
        }
    }

    /// Writes are synchronous; this only writes out the file's buffer (no timeout to honour).
    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        self.inner.flush().map_err(|err| SinkFlushError::Failed { message: err.to_string() })
    }

    /// The footer is written when the recorder closes the [`RrdFile`] (or when its last handle
    /// is dropped), not when the stream lets go of this sink.
    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counter_ids_number_chunks_and_rows_in_order() {
        let mut ids = Ids::new(true);
        let (c1, r1) = ids.chunk(2);
        let (c2, r2) = ids.chunk(1);
        let n = |x: u128| x as u64;
        assert_eq!((n(c1.as_u128()), r1.iter().map(|r| n(r.as_u128())).collect::<Vec<_>>()), (1, vec![2, 3]));
        assert_eq!((n(c2.as_u128()), n(r2[0].as_u128())), (4, 5));
    }
}
