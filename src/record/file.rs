//! The `.rrd` file of a recording, written by the thread that hands it a message.
//!
//! The SDK's `FileSink` encodes on a thread of its own, behind two more (the chunk batcher and
//! the stream's forwarding thread), so every chunk the recorder sends crossed three threads
//! before it was compressed and written. Together with the recorder's thread that made four
//! threads taking turns at each flush; on two cores, a burst of them runnable at once took the
//! core from the simulation. [`RrdFile`] holds the SDK's own [`Encoder`] (same encoding and
//! compression as `FileSink`) behind a lock instead: the recorder's thread encodes and writes
//! its chunks itself, and the few messages the SDK makes (store info, recording properties,
//! the blueprint) are written by the stream's sink ([`super::stable_ids`]) as they arrive.
//!
//! The footer (one chunk index, an "RRD manifest", per store; `rerun rrd verify` requires it)
//! is built here with the SDK's [`RrdManifestBuilder`] from the same inputs as the encoder's
//! own footer, and framed as the encoder frames it. Each manifest's cost is mostly fixed, per
//! column of its store (~30 M instructions, ≈ 8 ms, for a 60 s episode's file whether it has
//! 247 or 400 chunks), and a store's manifest can be built and encoded as soon as the store is
//! complete: the blueprint's (~40 % of the footer) is done right after the blueprint is sent,
//! while the simulation runs, instead of while closing. The recorder's chunks are indexed from
//! the Arrow batch they were encoded from; the encoder parses every written batch back.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::Path;
use std::sync::{Arc, Mutex, MutexGuard};

use rerun::external::re_log_encoding::{
    CrateVersion, Encodable, Encoder, EncodingOptions, MessageHeader, MessageKind, RrdFooter, RrdManifestBuilder,
    StreamFooter, StreamHeader, ToTransport,
};
use rerun::external::re_log_types::{ArrowMsg, LogMsg};
use rerun::log::Chunk;
use rerun::StoreId;

use super::error::{RecordError, Result};

/// Write buffer: a 60 s episode's file is ~5.5 MB in ~400 messages of 1–70 kB; 256 kB turns
/// them into ~20 writes.
const BUFFER_BYTES: usize = 256 * 1024;

/// What `FileSink` uses: files are always compressed.
const ENCODING: EncodingOptions = EncodingOptions::PROTOBUF_COMPRESSED;

/// Cheap handle to one open `.rrd` file; clones share it.
#[derive(Clone)]
pub(crate) struct RrdFile {
    state: Arc<Mutex<State>>,
}

/// What [`State::write`] writes.
enum Message<'a> {
    /// One of the recorder's chunks.
    Chunk(&'a Chunk),
    /// A message the SDK made (store info, its chunks, a blueprint activation).
    Sdk(&'a LogMsg),
}

struct State {
    /// `None` once finished.
    encoder: Option<Encoder<BufWriter<File>>>,
    /// Chunk index of each store still being written.
    open: HashMap<StoreId, RrdManifestBuilder>,
    /// Stores whose chunk index is complete ([`RrdFile::seal`]) …
    sealed: Vec<StoreId>,
    /// … and those indexes, encoded as a footer payload. The payload is a protobuf message
    /// whose only field is the repeated manifest, so payloads concatenate into one footer.
    sealed_payload: Vec<u8>,
    /// Bytes written so far (where the footer's frame starts).
    written: u64,
    /// The first error of a write that had nobody to report to (the SDK's sink), kept for the
    /// next flush or the close.
    error: Option<String>,
}

impl RrdFile {
    /// Creates (truncates) the file and writes the stream header, as `FileSink` does.
    pub(crate) fn create(path: &Path) -> Result<Self> {
        let file = File::create(path).map_err(|source| RecordError::NotWritable { path: path.to_owned(), source })?;
        let mut encoder =
            Encoder::new_eager(CrateVersion::LOCAL, ENCODING, BufWriter::with_capacity(BUFFER_BYTES, file))
                .map_err(RecordError::rerun)?;
        // The footer is ours (see the module docs).
        encoder.do_not_emit_footer();
        let state = State {
            encoder: Some(encoder),
            open: HashMap::new(),
            sealed: Vec::new(),
            sealed_payload: Vec::new(),
            written: StreamHeader::ENCODED_SIZE_BYTES as u64,
            error: None,
        };
        Ok(Self { state: Arc::new(Mutex::new(state)) })
    }

    /// Encodes and writes one chunk of `store` (and indexes it for the footer).
    pub(crate) fn append_chunk(&self, store: &StoreId, chunk: &Chunk) -> Result<()> {
        self.lock()?.write(store, Message::Chunk(chunk))
    }

    /// Encodes and writes one message of the SDK's (and indexes it, if it is a chunk).
    pub(crate) fn append(&self, msg: &LogMsg) -> Result<()> {
        self.lock()?.write(msg.store_id(), Message::Sdk(msg))
    }

    /// [`Self::append`] for callers that cannot return an error: the first one is kept and
    /// reported by the next [`Self::flush`] or [`Self::finish`].
    pub(crate) fn append_or_keep_error(&self, msg: &LogMsg) {
        if let Err(err) = self.append(msg) {
            self.keep(err);
        }
    }

    /// Builds and encodes the chunk index of `store` now: nothing more of it will be written
    /// (a blueprint once sent). A later chunk of it is an error, reported like a failed write.
    pub(crate) fn seal(&self, store: &StoreId) {
        let sealed = self.lock().and_then(|mut state| {
            if let Some(builder) = state.open.remove(store) {
                let payload = footer_payload([(store.clone(), builder)])?;
                state.sealed_payload.extend(payload);
                state.sealed.push(store.clone());
            }
            Ok(())
        });
        if let Err(err) = sealed {
            self.keep(err);
        }
    }

    /// Writes out what is buffered; fails with the first kept error, if any.
    pub(crate) fn flush(&self) -> Result<()> {
        let mut state = self.lock()?;
        if let Some(err) = state.error.take() {
            return Err(RecordError::Rerun(err));
        }
        match state.encoder.as_mut() {
            Some(encoder) => encoder.flush_blocking().map_err(RecordError::rerun),
            None => Ok(()),
        }
    }

    /// Writes the footer and closes the file. Later appends fail; a second call does nothing.
    pub(crate) fn finish(&self) -> Result<()> {
        let mut state = self.lock()?;
        let kept = state.error.take();
        let finished = state.finish();
        match kept {
            Some(err) => Err(RecordError::Rerun(err)),
            None => finished,
        }
    }

    fn keep(&self, err: RecordError) {
        if let Ok(mut state) = self.state.lock() {
            state.error.get_or_insert_with(|| err.to_string());
        }
    }

    fn lock(&self) -> Result<MutexGuard<'_, State>> {
        self.state.lock().map_err(|_| RecordError::Rerun("a thread writing the recording panicked".into()))
    }
}

impl State {
    /// Writes one message of `store`, and indexes it if it is a chunk.
    fn write(&mut self, store: &StoreId, message: Message<'_>) -> Result<()> {
        let encoder =
            self.encoder.as_mut().ok_or_else(|| RecordError::Rerun("the recording file was already closed".into()))?;
        let mut put = |msg: &LogMsg| {
            let transport = msg.to_transport(ENCODING.compression).map_err(RecordError::rerun)?;
            // SAFETY: the message was encoded with the encoder's own compression (`ENCODING`),
            // which is all this call requires; it also turns the encoder's footer off, which
            // `create` did already.
            unsafe { encoder.append_transport_without_footer(&transport) }.map_err(RecordError::rerun)
        };
        let (batch, (span, uncompressed)) = match message {
            Message::Chunk(chunk) => {
                // The batch the chunk is written as is also the one it is indexed from.
                let batch = chunk.to_chunk_batch().map_err(RecordError::rerun)?;
                let arrow = ArrowMsg { chunk_id: chunk.id().as_tuid(), batch: batch.clone().into(), on_release: None };
                let written = put(&LogMsg::ArrowMsg(store.clone(), arrow))?;
                (batch, written)
            }
            Message::Sdk(msg @ LogMsg::ArrowMsg(_, arrow)) => {
                // Parsed back as the encoder's own footer does (with the SDK's migrations).
                let batch = TryFrom::try_from(&arrow.batch).map_err(RecordError::rerun)?;
                (batch, put(msg)?)
            }
            Message::Sdk(msg) => return put(msg).map(drop),
        };
        self.written = span.start + span.len;
        if self.sealed.contains(store) {
            return Err(RecordError::Rerun(format!("a chunk of {store:?} after its index was built")));
        }
        let builder = self.open.entry(store.clone()).or_default();
        builder.append(&batch, span, uncompressed).map_err(RecordError::rerun)
    }

    /// Builds the open stores' indexes and writes the footer with them and the sealed ones,
    /// framed as the encoder frames its own (end-of-stream header, payload, stream footer with
    /// the payload's offset and checksum); closes the file.
    fn finish(&mut self) -> Result<()> {
        let Some(encoder) = self.encoder.take() else { return Ok(()) };
        let mut payload = std::mem::take(&mut self.sealed_payload);
        payload.extend(footer_payload(self.open.drain())?);
        let mut frame = Vec::new();
        MessageHeader { kind: MessageKind::End, len: payload.len() as u64 }
            .to_rrd_bytes(&mut frame)
            .map_err(RecordError::rerun)?;
        let payload_offset = self.written + frame.len() as u64;
        frame.extend_from_slice(&payload);
        StreamFooter::from_rrd_footer_bytes(payload_offset, &payload)
            .to_rrd_bytes(&mut frame)
            .map_err(RecordError::rerun)?;
        // Taking the writer out leaves the encoder nothing to finish when dropped; dropping the
        // `BufWriter` afterwards closes the file.
        let mut file = encoder.into_inner().map_err(RecordError::rerun)?;
        file.write_all(&frame).and_then(|()| file.flush()).map_err(RecordError::rerun)
    }
}

/// The footer payload (an encoded `RrdFooter`) indexing `stores`, built with the SDK's builder.
fn footer_payload(stores: impl IntoIterator<Item = (StoreId, RrdManifestBuilder)>) -> Result<Vec<u8>> {
    let manifests = stores
        .into_iter()
        .map(|(store, builder)| builder.build(store.clone()).map(|manifest| (store, manifest)))
        .collect::<std::result::Result<_, _>>()
        .map_err(RecordError::rerun)?;
    let footer = RrdFooter { manifests }.to_transport(()).map_err(RecordError::rerun)?;
    let mut payload = Vec::new();
    footer.to_rrd_bytes(&mut payload).map_err(RecordError::rerun)?;
    Ok(payload)
}

impl Drop for State {
    /// A file dropped without [`RrdFile::finish`] (an error path) still gets its footer.
    fn drop(&mut self) {
        if let Err(err) = self.finish() {
            eprintln!("gaitlab: recording: {err}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rerun::external::re_log_types::{SetStoreInfo, StoreInfo};
    use rerun::log::RowId;
    use rerun::{Points3D, TimePoint};

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("gaitlab-rrdfile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    /// A static and two temporal chunks of one store.
    fn chunks() -> Vec<Chunk> {
        let point = |x: f32| Points3D::new([[x, 0.0, 1.0]]);
        let at = |s: f64| {
            TimePoint::default()
                .with(rerun::Timeline::new_duration("sim_time"), rerun::TimeCell::from_duration_nanos((s * 1e9) as i64))
        };
        vec![
            Chunk::builder("shape").with_archetype(RowId::new(), TimePoint::default(), &point(0.0)).build().unwrap(),
            Chunk::builder("com")
                .with_archetype(RowId::new(), at(0.0), &point(1.0))
                .with_archetype(RowId::new(), at(0.02), &point(2.0))
                .build()
                .unwrap(),
            Chunk::builder("com").with_archetype(RowId::new(), at(0.04), &point(3.0)).build().unwrap(),
        ]
    }

    /// The file equals, byte for byte, what the SDK's encoder (as `FileSink` drives it) writes
    /// for the same messages up to the footer, and the footer has the same size: its bytes
    /// vary between runs even in the SDK's own encoding (the order of the schema's field
    /// metadata); `rerun rrd verify` reads it in the recording tests.
    #[test]
    fn the_file_is_the_sdks_encoding() {
        let info = StoreInfo::testing();
        let store = info.store_id.clone();
        let set_info = LogMsg::SetStoreInfo(SetStoreInfo { row_id: *RowId::new(), info });
        let chunks = chunks();

        let path = temp("same.rrd");
        let file = RrdFile::create(&path).unwrap();
        file.append(&set_info).unwrap();
        for chunk in &chunks {
            file.append_chunk(&store, chunk).unwrap();
        }
        file.finish().unwrap();
        let ours = std::fs::read(&path).unwrap();

        let sdk = |footer: bool| {
            let mut sdk = Encoder::new_eager(CrateVersion::LOCAL, ENCODING, Vec::new()).unwrap();
            if !footer {
                sdk.do_not_emit_footer();
            }
            sdk.append(&set_info).unwrap();
            for chunk in &chunks {
                sdk.append(&LogMsg::ArrowMsg(store.clone(), chunk.to_arrow_msg().unwrap())).unwrap();
            }
            sdk.finish().unwrap();
            sdk.into_inner().unwrap()
        };
        let (with_footer, messages) = (sdk(true), sdk(false));
        assert!(ours.starts_with(&messages), "the messages differ");
        assert!(ours.len() == with_footer.len() && ours.len() > messages.len(), "the footers differ in size");
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn a_sealed_store_takes_no_more_chunks_and_a_finished_file_no_more_writes() {
        let info = StoreInfo::testing();
        let store = info.store_id.clone();
        let path = temp("sealed.rrd");
        let file = RrdFile::create(&path).unwrap();
        file.append(&LogMsg::SetStoreInfo(SetStoreInfo { row_id: *RowId::new(), info })).unwrap();
        let chunks = chunks();
        file.append_chunk(&store, &chunks[0]).unwrap();
        file.seal(&store);
        assert!(file.append_chunk(&store, &chunks[1]).is_err());
        file.flush().unwrap();
        file.finish().unwrap();
        file.finish().unwrap();
        assert!(file.append_chunk(&store, &chunks[2]).is_err());
        std::fs::remove_file(&path).ok();
    }
}
