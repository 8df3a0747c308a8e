//! Reading a recording back with Rerun's own decoder (for tests and metric cross-checks).

use std::collections::{BTreeMap, BTreeSet};
use std::io::BufReader;
use std::path::Path;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::LogMsg;
use rerun::log::Chunk;
use rerun::{Scalars, StoreKind};

use super::error::{RecordError, Result};

/// What a `.rrd` file holds, as seen through the decoder.
#[derive(Debug, Default)]
pub struct ReadBack {
    /// Entity paths of the recording store (not the blueprint), without the leading `/`.
    pub entity_paths: BTreeSet<String>,
    /// Whether a blueprint store is present.
    pub has_blueprint: bool,
    /// Whether the blueprint came before any temporal data (so a file cut short is laid out).
    pub blueprint_before_data: bool,
    /// Scalar rows per entity: `(time in the chunk's first timeline, in ns or steps, values of
    /// the instances)`.
    scalars: BTreeMap<String, Vec<(i64, Vec<f64>)>>,
}

impl ReadBack {
    /// The scalar samples logged at `entity` (e.g. `anffopid/joints/l_knee/torque`), sorted by
    /// time; the first instance of multi-instance rows; empty if the entity has none.
    pub fn scalars(&self, entity: &str) -> Vec<(i64, f64)> {
        self.scalar_rows(entity).into_iter().map(|(t, v)| (t, v.first().copied().unwrap_or(f64::NAN))).collect()
    }

    /// All instances of the scalar rows at `entity` (e.g. the 36 of `anffopid/schedule/firing`),
    /// sorted by time.
    pub fn scalar_rows(&self, entity: &str) -> Vec<(i64, Vec<f64>)> {
        self.scalars.get(entity).cloned().unwrap_or_default()
    }
}

/// Decodes `path` and collects entity paths and scalar series.
pub fn read_back(path: &Path) -> Result<ReadBack> {
    let unreadable = |message: String| RecordError::NotReadable { path: path.to_owned(), message };
    let file = std::fs::File::open(path).map_err(|err| unreadable(err.to_string()))?;
    let messages = DecoderApp::decode_eager(BufReader::new(file)).map_err(|err| unreadable(err.to_string()))?;
    let scalar_component = Scalars::descriptor_scalars().component;
    let mut out = ReadBack::default();
    let mut seen_temporal = false;
    for msg in messages {
        let LogMsg::ArrowMsg(store_id, arrow) = msg.map_err(|err| unreadable(err.to_string()))? else {
            continue;
        };
        if store_id.kind() == StoreKind::Blueprint {
            out.blueprint_before_data |= !out.has_blueprint && !seen_temporal;
            out.has_blueprint = true;
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|err| unreadable(err.to_string()))?;
        seen_temporal |= !chunk.is_static();
        let entity = chunk.entity_path().to_string().trim_start_matches('/').to_owned();
        if let Some(timeline) = chunk.timelines().keys().min().copied() {
            let times = chunk.iter_component_indices(timeline, scalar_component).map(|(t, _)| t.as_i64());
            let values = chunk.iter_slices::<f64>(scalar_component).map(|v| v.to_vec());
            let samples: Vec<(i64, Vec<f64>)> = times.zip(values).collect();
            if !samples.is_empty() {
                out.scalars.entry(entity.clone()).or_default().extend(samples);
            }
        }
        out.entity_paths.insert(entity);
    }
    for samples in out.scalars.values_mut() {
        samples.sort_by_key(|(t, _)| *t);
    }
    Ok(out)
}
