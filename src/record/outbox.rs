//! The recorder's sending thread: Arrow columns are built and handed to the SDK off the
//! simulation thread.
//!
//! Building a chunk and passing it to the SDK costs ~15 µs (row ids, Arrow arrays, a wake-up
//! of the SDK's thread); an episode sends ~80 chunks per flush. On the simulation thread that
//! was half of the recording's cost. The simulation thread now only moves its buffers into a
//! [`Job`]; one worker runs the jobs in the order they were posted, so the file's chunk order
//! (and with [`super::stable_ids`] its ids) stays a function of what was logged. For files the
//! worker also encodes and writes its chunks ([`super::file`]), so one thread beside the
//! simulation does the recording's work.

use std::sync::mpsc::{self, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use rerun::external::re_types_core::{SerializedComponentBatch, SerializedComponentColumn};
use rerun::log::{Chunk, ChunkComponents};
use rerun::{RecordingStream, StoreId, TimeColumn, TimePoint};

use super::error::{RecordError, Result};
use super::file::RrdFile;
use super::stable_ids::Ids;

/// Work for the sending thread.
pub(crate) type Job = Box<dyn FnOnce(&mut Emitter) -> Result<()> + Send>;

/// What a [`Job`] sends through: the stream and the id source, both owned by the worker.
pub(crate) struct Emitter {
    rec: RecordingStream,
    ids: Ids,
    /// For files: where chunks go directly, under the recording's store id, bypassing the
    /// stream's batcher and forwarding threads (the stream still carries the SDK's own
    /// messages to the same file).
    file: Option<(RrdFile, StoreId)>,
}

impl Emitter {
    /// Writes `chunk` to the file, or sends it down the stream (live viewers).
    fn send_chunk(&mut self, chunk: Chunk) -> Result<()> {
        match &self.file {
            Some((file, store_id)) => file.append_chunk(store_id, &chunk),
            None => {
                self.rec.send_chunk(chunk);
                Ok(())
            }
        }
    }

    /// Flushes the stream (and so its sink) and, for files, writes out the file's buffer.
    fn flush(&self) -> Result<()> {
        self.rec.flush_blocking().map_err(RecordError::rerun)?;
        self.file.as_ref().map_or(Ok(()), |(file, _)| file.flush())
    }

    /// The stream, for what is not a chunk (the blueprint).
    pub(crate) fn rec(&self) -> &RecordingStream {
        &self.rec
    }

    /// Sends the columns as one chunk (`RecordingStream::send_columns` with our ids).
    pub(crate) fn send_columns(
        &mut self,
        path: &str,
        indexes: impl IntoIterator<Item = TimeColumn>,
        columns: impl IntoIterator<Item = SerializedComponentColumn>,
    ) -> Result<()> {
        let indexes: rerun::external::nohash_hasher::IntMap<_, _> =
            indexes.into_iter().map(|col| (*col.timeline().name(), col)).collect();
        let components: ChunkComponents = columns.into_iter().map(|c| (c.descriptor, c.list_array)).collect();
        let rows = indexes.values().next().map_or(0, |col| col.num_rows());
        let (chunk_id, row_ids) = self.ids.chunk(rows);
        let chunk = Chunk::from_native_row_ids(chunk_id, path.into(), Some(true), &row_ids, indexes, components)
            .map_err(RecordError::rerun)?;
        self.send_chunk(chunk)
    }

    /// Sends one static row.
    pub(crate) fn send_static(&mut self, path: &str, batches: Vec<SerializedComponentBatch>) -> Result<()> {
        let (chunk_id, row_ids) = self.ids.chunk(1);
        let chunk = Chunk::builder_with_id(chunk_id, path)
            .with_serialized_batches(row_ids[0], TimePoint::default(), batches)
            .build()
            .map_err(RecordError::rerun)?;
        self.send_chunk(chunk)
    }
}

/// Jobs in flight before `post` blocks: opening an episode posts ~100 static rows, so a slow sink slows the
/// simulation instead of growing memory without bound.
const QUEUE: usize = 1024;

enum Message {
    Run(Job),
    /// Flush the stream and report the outcome (and the first error of any job) back.
    Flush(SyncSender<Result<()>>),
    /// End the thread; later posts fail.
    Stop,
}

/// Cheap handle for posting jobs; clones share one worker.
#[derive(Clone)]
pub(crate) struct Outbox {
    tx: SyncSender<Message>,
    /// The first job error's text, so that posters learn of it before the next flush.
    failed: Arc<Mutex<Option<String>>>,
}

/// The worker thread that owns the [`RecordingStream`]; joining it disconnects the stream.
pub(crate) struct Worker {
    outbox: Option<Outbox>,
    handle: Option<JoinHandle<Emitter>>,
}

impl Worker {
    /// Moves `rec` to a new thread and returns the thread with an [`Outbox`] for it. With a
    /// `file` (the one `rec`'s sink writes to) chunks are written to it directly, and they and
    /// their rows are numbered from a counter (see [`super::stable_ids`]).
    pub(crate) fn spawn(rec: RecordingStream, file: Option<RrdFile>) -> Result<(Self, Outbox)> {
        let file = match file {
            Some(file) => {
                let info =
                    rec.store_info().ok_or_else(|| RecordError::Rerun("the recording stream is disabled".into()))?;
                Some((file, info.store_id))
            }
            None => None,
        };
        let ids = Ids::new(file.is_some());
        let (tx, rx) = mpsc::sync_channel(QUEUE);
        let failed = Arc::new(Mutex::new(None));
        let worker_failed = Arc::clone(&failed);
        let handle = std::thread::Builder::new()
            .name("gaitlab-recorder".into())
            .spawn(move || run(Emitter { rec, ids, file }, rx, &worker_failed))
            .map_err(|err| RecordError::Rerun(format!("cannot start the recording thread: {err}")))?;
        let outbox = Outbox { tx, failed };
        Ok((Self { outbox: Some(outbox.clone()), handle: Some(handle) }, outbox))
    }

    /// Runs every posted job, flushes, and stops the thread; the stream is disconnected and a
    /// file gets its footer. Returns the first error of any job, of the flush or of the footer.
    pub(crate) fn close(&mut self) -> Result<()> {
        let flushed = match &self.outbox {
            Some(outbox) => outbox.flush(),
            None => Ok(()),
        };
        // An explicit stop, not the last sender's drop: a handle kept past its recorder (an
        // `EpisodeRecorder`) must not keep the thread, and so this join, waiting.
        if let Some(outbox) = self.outbox.take() {
            outbox.tx.send(Message::Stop).ok();
        }
        let mut closed = Ok(());
        if let Some(handle) = self.handle.take() {
            let emitter = handle.join().map_err(|_| RecordError::Rerun("the recording thread panicked".into()))?;
            // Disconnecting first: the stream's own messages must all be in before the footer.
            emitter.rec.disconnect();
            if let Some((file, _)) = &emitter.file {
                closed = file.finish();
            }
        }
        flushed.and(closed)
    }
}

impl Drop for Worker {
    /// A recorder dropped on an error path still writes what it has.
    fn drop(&mut self) {
        if let Err(err) = self.close() {
            eprintln!("gaitlab: recording: {err}");
        }
    }
}

impl Outbox {
    /// Queues `job`; fails at once if an earlier job failed, so callers stop early.
    pub(crate) fn post(&self, job: Job) -> Result<()> {
        if let Some(message) = self.failed.lock().ok().and_then(|e| e.clone()) {
            return Err(RecordError::Rerun(message));
        }
        self.tx.send(Message::Run(job)).map_err(|_| closed())
    }

    /// Queues one static row at `path`.
    pub(crate) fn send_static(&self, path: &str, batches: Vec<SerializedComponentBatch>) -> Result<()> {
        let path = path.to_owned();
        self.post(Box::new(move |e| e.send_static(&path, batches)))
    }

    /// Waits until every job posted so far ran and the sink has written it.
    pub(crate) fn flush(&self) -> Result<()> {
        let (tx, rx) = mpsc::sync_channel(1);
        self.tx.send(Message::Flush(tx)).map_err(|_| closed())?;
        rx.recv().map_err(|_| closed())?
    }
}

fn run(mut e: Emitter, rx: Receiver<Message>, failed: &Mutex<Option<String>>) -> Emitter {
    let mut first_error: Option<RecordError> = None;
    for message in rx {
        match message {
            Message::Run(job) => {
                if let Err(err) = job(&mut e) {
                    if first_error.is_none() {
                        if let Ok(mut slot) = failed.lock() {
                            *slot = Some(err.to_string());
                        }
                        first_error = Some(err);
                    }
                }
            }
            Message::Flush(reply) => {
                let flushed = e.flush();
                let outcome = match first_error.take() {
                    Some(err) => Err(err),
                    None => flushed,
                };
                // The poster may have given up waiting; nothing to report to then.
                reply.send(outcome).ok();
            }
            Message::Stop => break,
        }
    }
    e
}

fn closed() -> RecordError {
    RecordError::Rerun("the recording was already finished".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn worker() -> (Worker, Outbox) {
        let (rec, _storage) = rerun::RecordingStreamBuilder::new("outbox_test").memory().unwrap();
        Worker::spawn(rec, None).unwrap()
    }

    #[test]
    fn jobs_run_in_posting_order() {
        let (mut w, out) = worker();
        let seen = Arc::new(Mutex::new(Vec::new()));
        for i in 0..50 {
            let seen = Arc::clone(&seen);
            out.post(Box::new(move |_| {
                seen.lock().unwrap().push(i);
                Ok(())
            }))
            .unwrap();
        }
        out.flush().unwrap();
        assert_eq!(*seen.lock().unwrap(), (0..50).collect::<Vec<_>>());
        w.close().unwrap();
    }

    #[test]
    fn a_failed_job_is_reported_to_later_posts_and_to_the_flush() {
        let (mut w, out) = worker();
        out.post(Box::new(|_| Err(RecordError::Rerun("boom".into())))).unwrap();
        let flushed = out.flush().unwrap_err().to_string();
        assert!(flushed.contains("boom"), "{flushed}");
        let posted = out.post(Box::new(|_| Ok(()))).unwrap_err().to_string();
        assert!(posted.contains("boom"), "{posted}");
        w.close().unwrap();
        // After close, posts fail instead of queueing forever.
        let late = out.post(Box::new(|_| Ok(()))).unwrap_err().to_string();
        assert!(late.contains("boom") || late.contains("already finished"), "{late}");
    }
}
