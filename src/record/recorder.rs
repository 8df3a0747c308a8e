//! The recording stream of one run: sink setup, static scene, optimiser results.

use std::fs::OpenOptions;
use std::path::Path;

use nalgebra::Vector3;
use rerun::{
    BarChart, Boxes3D, FillMode, LineStrips2D, LineStrips3D, RecordingStreamBuilder, TimeColumn, ViewCoordinates,
};

use super::chunks::send_static;
use super::episode::EpisodeRecorder;
use super::error::{RecordError, Result};
use super::outbox::{Outbox, Worker};
use super::paths;
use super::series::{send_scalars, series_style, ITERATION};
use super::shapes::{vec3, LinkShape};
use super::sink::Sink;
use super::stable_ids::StableIdSink;
use super::style::{color_of, REFERENCE, TERRAIN};

/// Seconds of simulated time between two bulk sends of an episode's buffers.
///
/// Each flush costs one Rerun chunk per entity (~100 entities, ~15 µs each, on the
/// recorder's own thread), so the interval sets the recording's overhead: 0.5 s cost 115 % of
/// a walk's simulation time when the chunks were built on the simulation thread. Ctrl-C and errors still flush everything (see `EpisodeRecorder`'s `Drop`);
/// only a hard kill can lose the last ≤ 5 s of simulation.
pub const DEFAULT_FLUSH_INTERVAL: f64 = 5.0;

/// Bin width of the torque histograms (N·m): 1/41 of the 4.1 N·m effort limit would be
/// too fine for 30 runs, 0.1 N·m gives ~40 bins over the actuator range.
pub const TORQUE_BIN: f64 = 0.1;

/// One recording (one `.rrd` file or one viewer stream) with the layout of [`super`].
pub struct Recorder {
    /// Owns the stream; everything is sent through it, in call order.
    worker: Worker,
    pub(crate) out: Outbox,
    pub(crate) joint_names: Vec<String>,
    pub(crate) optimizers: Vec<String>,
    flush_every: f64,
}

impl Recorder {
    /// Opens the sink and logs the world's coordinate convention (z up).
    ///
    /// `application_id` may contain letters, digits, `_`, `-`, space, `[]`, `:`. A fixed
    /// `recording_id` lets separate files of one experiment merge in the viewer. Files get no
    /// wall-clock data (no `log_time`, fixed start time) and renumbered ids, so they are
    /// byte-reproducible.
    pub fn new(sink: Sink, application_id: &str, recording_id: &str) -> Result<Self> {
        let app_id = rerun::ApplicationId::try_from(application_id.to_owned())
            .map_err(|err| RecordError::Rerun(format!("invalid application id {application_id:?}: {err}")))?;
        let builder = RecordingStreamBuilder::new(app_id)
            .recording_id(recording_id)
            // `.recording_id` turns the properties chunk off; it carries the name shown in the viewer.
            .send_properties(true)
            .recording_name(recording_id)
            .recording_started(0i64);
        let stable_ids = matches!(sink, Sink::File(_));
        let rec = match sink {
            Sink::File(path) => {
                let file = rerun::sink::FileSink::new(path.clone()).map_err(|err| not_writable(&path, err))?;
                let rec = builder.buffered().map_err(RecordError::rerun)?;
                rec.set_sink(Box::new(StableIdSink::new(file)));
                rec
            }
            Sink::Spawn => builder.spawn().map_err(RecordError::rerun)?,
            Sink::Connect(None) => builder.connect_grpc().map_err(RecordError::rerun)?,
            Sink::Connect(Some(url)) => builder.connect_grpc_opts(url).map_err(RecordError::rerun)?,
        };
        rec.set_log_time_enabled(false);
        let worker = Worker::spawn(rec, stable_ids)?;
        let out = worker.outbox().clone();
        send_static(&out, "/", &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        Ok(Self { worker, out, joint_names: Vec::new(), optimizers: Vec::new(), flush_every: DEFAULT_FLUSH_INTERVAL })
    }

    /// Checks that `path` can be created and written, without leaving a file behind if it
    /// did not exist. Call it before a long run that records only at the end.
    pub fn check_writable(path: &Path) -> Result<()> {
        let existed = path.exists();
        OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|err| RecordError::NotWritable { path: path.to_owned(), source: err })?;
        if !existed {
            std::fs::remove_file(path)
                .map_err(|err| RecordError::NotWritable { path: path.to_owned(), source: err })?;
        }
        Ok(())
    }

    /// Changes how often (simulated seconds) episodes opened afterwards send their buffers.
    pub fn with_flush_interval(mut self, seconds: f64) -> Self {
        self.flush_every = seconds;
        self
    }

    /// Starts recording one controller's episode under `root` (e.g. `anffopid`): logs the
    /// links' shapes (`shapes[i]` belongs to `link_names[i]`, in the link frame) and declares
    /// the joints whose signals [`EpisodeRecorder::joints`] will receive.
    pub fn episode(
        &mut self,
        root: &str,
        link_names: &[&str],
        shapes: &[Vec<LinkShape>],
        joint_names: &[&str],
    ) -> Result<EpisodeRecorder> {
        for joint in joint_names {
            if !self.joint_names.iter().any(|j| j == joint) {
                self.joint_names.push((*joint).to_owned());
            }
        }
        EpisodeRecorder::new(self.out.clone(), root, link_names, shapes, joint_names, self.flush_every)
    }

    /// Logs the terrain's boxes `(center, half_extents)` statically, in 3D and as outlines in
    /// the top view.
    pub fn terrain(&self, boxes: &[(Vector3<f64>, Vector3<f64>)]) -> Result<()> {
        let solid = Boxes3D::from_centers_and_half_sizes(
            boxes.iter().map(|(c, _)| vec3(c)),
            boxes.iter().map(|(_, h)| vec3(h)),
        )
        .with_colors([TERRAIN])
        .with_fill_mode(FillMode::Solid);
        send_static(&self.out, paths::TERRAIN, &solid)?;
        let outlines = boxes.iter().map(|(c, h)| {
            let corner = |sx: f64, sy: f64| top_xy(&Vector3::new(c.x + sx * h.x, c.y + sy * h.y, 0.0));
            vec![corner(-1., -1.), corner(1., -1.), corner(1., 1.), corner(-1., 1.), corner(-1., -1.)]
        });
        send_static(&self.out, paths::TOP_TERRAIN, &LineStrips2D::new(outlines).with_colors([[120, 120, 120, 255]]))
    }

    /// Logs the reference line (the route the robot should follow), cyan, in 3D and top view.
    pub fn reference_line(&self, points: &[Vector3<f64>]) -> Result<()> {
        send_static(
            &self.out,
            paths::REFERENCE_LINE,
            &LineStrips3D::new([points.iter().map(vec3).collect::<Vec<_>>()])
                .with_colors([REFERENCE])
                .with_radii([0.003]),
        )?;
        let top: Vec<[f32; 2]> = points.iter().map(top_xy).collect();
        send_static(&self.out, paths::TOP_REFERENCE_LINE, &LineStrips2D::new([top]).with_colors([REFERENCE]))
    }

    /// Logs an optimiser's mean best-so-far cost per iteration (Fig. 7) on the `iteration`
    /// timeline, at `optimizers/<name>/best_cost`.
    pub fn optimizer_curve(&mut self, name: &str, mean_best_cost: &[f64]) -> Result<()> {
        self.note_optimizer(name);
        let path = paths::best_cost(name);
        send_static(&self.out, &path, &series_style(&name.to_uppercase(), color_of(name), 2.0))?;
        let values = mean_best_cost.to_vec();
        self.out.post(Box::new(move |e| {
            let time = TimeColumn::new_sequence(ITERATION, 0..values.len() as i64);
            send_scalars(e, &path, time, &values)
        }))
    }

    /// Logs the distribution of required joint torques of an optimiser (Fig. 8) as a histogram
    /// of |τ| with [`TORQUE_BIN`]-wide bins from 0, at `optimizers/<name>/torque`.
    ///
    /// Rerun 0.36 has no box-plot view; a histogram with a shared bin width shows the same
    /// spread (and the shape, which a box plot hides). The abscissa is the bin centre in N·m.
    pub fn torque_distribution(&mut self, name: &str, torques: &[f64]) -> Result<()> {
        self.note_optimizer(name);
        let counts = histogram(torques, TORQUE_BIN);
        let centers: Vec<f64> = (0..counts.len()).map(|i| (i as f64 + 0.5) * TORQUE_BIN).collect();
        let chart = BarChart::new(counts).with_abscissa(centers).with_color(color_of(name));
        send_static(&self.out, &paths::torque(name), &chart)
    }

    /// Sends everything logged so far to the sink (the file is valid up to this point).
    pub fn flush(&self) -> Result<()> {
        self.out.flush()
    }

    /// Flushes and closes the sink; for files this writes the footer (chunk index).
    pub fn finish(mut self) -> Result<()> {
        self.worker.close()
    }

    fn note_optimizer(&mut self, name: &str) {
        if !self.optimizers.iter().any(|n| n == name) {
            self.optimizers.push(name.to_owned());
        }
    }
}

/// Top-view coordinates: x forward to the right, y (left) drawn upwards, since 2D views have y down.
fn top_xy(p: &Vector3<f64>) -> [f32; 2] {
    [p.x as f32, -p.y as f32]
}

/// Counts of |value| per bin `[i·width, (i+1)·width)`; non-finite values are skipped.
fn histogram(values: &[f64], width: f64) -> Vec<f64> {
    let mut counts: Vec<f64> = Vec::new();
    for v in values.iter().map(|v| v.abs()).filter(|v| v.is_finite()) {
        let bin = (v / width) as usize;
        if counts.len() <= bin {
            counts.resize(bin + 1, 0.0);
        }
        counts[bin] += 1.0;
    }
    counts
}

fn not_writable(path: &Path, err: rerun::sink::FileSinkError) -> RecordError {
    let source = match err {
        rerun::sink::FileSinkError::CreateFile { source, .. } => source,
        other => std::io::Error::other(other.to_string()),
    };
    RecordError::NotWritable { path: path.to_owned(), source }
}

#[cfg(test)]
mod tests {
    use super::histogram;

    #[test]
    fn histogram_counts_magnitudes_per_bin() {
        assert_eq!(histogram(&[0.05, -0.05, 0.25, f64::NAN], 0.1), vec![2.0, 0.0, 1.0]);
    }
}
