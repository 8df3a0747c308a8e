//! The recording stream of one run: sink setup, static scene, optimiser results.

use std::sync::OnceLock;

use nalgebra::Vector3;
use rerun::{
    BarChart, Boxes3D, FillMode, LineStrips2D, LineStrips3D, RecordingStreamBuilder, TimeColumn, ViewCoordinates,
};

use super::chunks::send_static;
use super::episode::EpisodeRecorder;
use super::error::{RecordError, Result};
use super::file::RrdFile;
use super::outbox::{Outbox, Worker};
use super::paths;
use super::series::{send_rows, series_style, ITERATION};
use super::shapes::{quat, vec3, LinkShape};
use super::sink::Sink;
use super::stable_ids::StableIdSink;
use super::style::{color_of, label_of, REFERENCE, TERRAIN};
use crate::terrain::TerrainBox;

/// Seconds of simulated time between two bulk sends of an episode's buffers.
///
/// Each flush costs one Rerun chunk per entity (~53 for a PID episode), and the SDK's work is
/// per chunk, whatever its length: ~50 µs of CPU each over its threads (the schema is encoded
/// into every chunk and parsed back for the file's chunk index), against ~3 µs per 50 Hz frame
/// of data. 0.5 s cost 115 % of a walk's simulation time. At 5 s a 60 s PID episode was 781
/// chunks and all recording threads together took +26 % of the simulation's CPU time; at 15 s
/// it is 373 chunks and +20 % (interleaved best of 5, `gaitlab bench`'s episode), which on a
/// shared machine is wall time. Longer gains little more (+19 % at 20 s) and grows the last
/// batch, which is encoded after the simulation ends (~0.16 ms per simulated second of data).
/// Ctrl-C and errors still flush everything (see `EpisodeRecorder`'s `Drop`); a hard kill
/// loses the last interval, here ≤ 15 s of simulated time (0.1–0.2 s of computing).
pub const DEFAULT_FLUSH_INTERVAL: f64 = 15.0;

/// Bins of the torque histograms, over the range of every optimiser's values together.
///
/// A fixed width does not fit: the per-run mean |τ| of the best controllers spans a few
/// hundredths of a N·m around 0.4, so 0.1 N·m bins put every run in one bar. Twelve bins
/// resolve 30 runs and stay comparable because all optimisers share them.
pub const TORQUE_BINS: usize = 12;

/// One recording (one `.rrd` file or one viewer stream) with the layout of [`super`].
pub struct Recorder {
    /// Owns the stream; everything is sent through it, in call order.
    worker: Worker,
    pub(crate) out: Outbox,
    pub(crate) optimizers: Vec<String>,
    /// Entities the 3D views leave out (the collision shapes of robots drawn by their visuals).
    pub(crate) hidden: Vec<String>,
    /// The reference line's first point, once logged: where the 3D views' eyes start.
    pub(crate) route_start: OnceLock<Vector3<f64>>,
    /// The robot's size relative to the shipped biped's, for the eyes' distance.
    pub(crate) scale: f64,
    flush_every: f64,
}

/// The shipped biped's base (torso origin) height above its soles at the zero pose (m).
const BIPED_BASE_HEIGHT_M: f64 = 0.25;

impl Recorder {
    /// Opens the sink and logs the world's coordinate convention (z up).
    ///
    /// `application_id` may contain letters, digits, `_`, `-`, space, `[]`, `:`. A fixed
    /// `recording_id` lets separate files of one experiment merge in the viewer. Files get no
    /// wall-clock data (no `log_time`, fixed start time) and renumbered ids, so the same inputs
    /// give the same content (`rerun rrd compare`); the bytes still differ where the SDK's
    /// blueprint ids and footer index order do.
    pub fn new(sink: Sink, application_id: &str, recording_id: &str) -> Result<Self> {
        let app_id = rerun::ApplicationId::try_from(application_id.to_owned())
            .map_err(|err| RecordError::Rerun(format!("invalid application id {application_id:?}: {err}")))?;
        let builder = RecordingStreamBuilder::new(app_id)
            .recording_id(recording_id)
            // `.recording_id` turns the properties chunk off; it carries the name shown in the viewer.
            .send_properties(true)
            .recording_name(recording_id)
            .recording_started(0i64);
        let mut file = None;
        let rec = match sink {
            Sink::File(path) => {
                let rrd = RrdFile::create(&path)?;
                let rec = builder.buffered().map_err(RecordError::rerun)?;
                rec.set_sink(Box::new(StableIdSink::new(rrd.clone())));
                // The store info and the properties reach the file through the stream's thread;
                // the recorder's chunks, written directly, must come after them.
                rec.flush_blocking().map_err(RecordError::rerun)?;
                file = Some(rrd);
                rec
            }
            Sink::Spawn => builder.spawn().map_err(RecordError::rerun)?,
            Sink::Connect(None) => builder.connect_grpc().map_err(RecordError::rerun)?,
            Sink::Connect(Some(url)) => builder.connect_grpc_opts(url).map_err(RecordError::rerun)?,
        };
        rec.set_log_time_enabled(false);
        let (worker, out) = Worker::spawn(rec, file)?;
        send_static(&out, "/", &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        Ok(Self {
            worker,
            out,
            optimizers: Vec::new(),
            hidden: Vec::new(),
            route_start: OnceLock::new(),
            scale: 1.0,
            flush_every: DEFAULT_FLUSH_INTERVAL,
        })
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
        EpisodeRecorder::new(self.out.clone(), root, link_names, shapes, joint_names, self.flush_every)
    }

    /// Fits the next blueprint to `model`: its collision shapes are left out of the 3D views
    /// when the robot is drawn by its URDF visuals (they are logged all the same), and the
    /// views' eyes keep their distance in proportion to the robot's height (the base's height
    /// above its lowest collision point at the zero pose; the shipped biped's is 1).
    pub fn hide_collision(&mut self, roots: &[&str], model: &crate::model::Model) {
        let mut data = crate::model::Data::new(model);
        crate::algorithm::forward_kinematics(model, &mut data, &model.neutral_configuration());
        let low = (0..model.nlinks())
            .map(|l| crate::robot::lowest_point(model, l, &data.omi[l]))
            .fold(f64::INFINITY, f64::min);
        if low.is_finite() && low < 0.0 {
            self.scale = -low / BIPED_BASE_HEIGHT_M;
        }
        if model.links.iter().any(|l| !l.visuals.is_empty()) {
            for root in roots {
                let links = model.links.iter().filter(|l| !l.shapes.is_empty());
                self.hidden.extend(links.map(|l| format!("- {}/collision/**", super::paths::link(root, &l.name))));
            }
        }
    }

    /// Logs the terrain's boxes statically (tilted ones with their rotation), in 3D and as
    /// outlines of their top faces in the top view.
    pub fn terrain(&self, boxes: &[TerrainBox]) -> Result<()> {
        let solid = Boxes3D::from_centers_and_half_sizes(
            boxes.iter().map(|b| vec3(&b.center)),
            boxes.iter().map(|b| vec3(&b.half_extents)),
        )
        .with_quaternions(boxes.iter().map(|b| quat(&nalgebra::Isometry3::from_parts(b.center.into(), b.rotation))))
        .with_colors([TERRAIN])
        .with_fill_mode(FillMode::Solid);
        send_static(&self.out, paths::TERRAIN, &solid)?;
        let outlines = boxes.iter().map(|b| {
            let c = b.top_corners();
            [c[0], c[1], c[2], c[3], c[0]].iter().map(top_xy).collect::<Vec<_>>()
        });
        send_static(&self.out, paths::TOP_TERRAIN, &LineStrips2D::new(outlines).with_colors([[120, 120, 120, 255]]))
    }

    /// Logs the reference line (the route the robot should follow), cyan, in 3D and top view.
    pub fn reference_line(&self, points: &[Vector3<f64>]) -> Result<()> {
        if let Some(start) = points.first() {
            // The first line logged is the course's; a second one would not move the eyes.
            let _ = self.route_start.set(*start);
        }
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
        send_static(&self.out, &path, &series_style(&label_of(name), color_of(name), 2.0))?;
        let values = mean_best_cost.to_vec();
        self.out.post(Box::new(move |e| {
            let time = TimeColumn::new_sequence(ITERATION, 0..values.len() as i64);
            send_rows(e, &path, time, &values, 1)
        }))
    }

    /// Logs the distribution of required joint torques per optimiser (Fig. 8) as histograms of
    /// |τ| at `optimizers/<name>/torque`, all on the same [`TORQUE_BINS`] bins spanning every
    /// optimiser's values, so that the bars compare. `runs` pairs a name with its values.
    ///
    /// Rerun 0.36 has no box-plot view; histograms on shared bins show the same spread (and
    /// the shape, which a box plot hides). The abscissa is the bin centre in mN·m: the 0.36
    /// viewer labels a bar chart's x axis at whole numbers only (and at powers of ten far
    /// enough apart), so in N·m the 0.4–1.6 N·m of a comparison got one label, "1".
    pub fn torque_distributions(&mut self, runs: &[(&str, &[f64])]) -> Result<()> {
        let bins = Bins::spanning(runs.iter().flat_map(|(_, v)| v.iter().map(|x| x.abs())), TORQUE_BINS);
        for (name, torques) in runs {
            self.note_optimizer(name);
            // The SDK's default bar width is 1 x-unit, which would pile every bar on the others.
            let (centers, widths) = bins.axis(MILLI);
            let chart = BarChart::new(bins.counts(torques))
                .with_abscissa(centers)
                .with_widths(widths)
                .with_color(color_of(name));
            send_static(&self.out, &paths::torque(name), &chart)?;
        }
        Ok(())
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

/// mN·m per N·m: the torque histograms' abscissa unit.
const MILLI: f64 = 1000.0;

/// Equal-width histogram bins `[lo + i·width, lo + (i+1)·width)`, the last one closed.
#[derive(Debug, PartialEq)]
struct Bins {
    lo: f64,
    width: f64,
    n: usize,
}

impl Bins {
    /// `n` bins from the smallest to the largest finite value (a degenerate range gets a
    /// width of 1 % of the value, or 1 if it is 0, so a single value still has a bar).
    fn spanning(values: impl Iterator<Item = f64>, n: usize) -> Self {
        let (lo, hi) =
            values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        if lo > hi {
            return Self { lo: 0.0, width: 1.0, n };
        }
        let span = if hi > lo {
            hi - lo
        } else if lo != 0.0 {
            0.01 * lo.abs() * n as f64
        } else {
            n as f64
        };
        Self { lo, width: span / n as f64, n }
    }

    /// Counts of |value| per bin; non-finite values are skipped.
    fn counts(&self, values: &[f64]) -> Vec<f64> {
        let mut counts = vec![0.0; self.n];
        for v in values.iter().map(|v| v.abs()).filter(|v| v.is_finite()) {
            let bin = (((v - self.lo) / self.width).max(0.0) as usize).min(self.n - 1);
            counts[bin] += 1.0;
        }
        counts
    }

    fn centers(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.lo + (i as f64 + 0.5) * self.width).collect()
    }

    /// The bar chart's abscissa (the bins' centres) and bar widths, in units of `1/scale`.
    fn axis(&self, scale: f64) -> (Vec<f64>, Vec<f32>) {
        (self.centers().into_iter().map(|c| c * scale).collect(), vec![(self.width * scale) as f32; self.n])
    }
}

#[cfg(test)]
mod tests {
    use super::Bins;

    #[test]
    fn bins_span_the_magnitudes_and_count_each_once() {
        let values = [0.4, -0.425, 0.5, f64::NAN, 0.45];
        let bins = Bins::spanning(values.iter().map(|v| v.abs()), 5);
        assert_eq!(bins.n, 5);
        assert!((bins.lo - 0.4).abs() < 1e-15 && (bins.width - 0.02).abs() < 1e-15);
        // 0.4 and 0.425 in bins 0 and 1, 0.45 in bin 2, the maximum 0.5 in the last bin.
        assert_eq!(bins.counts(&values), vec![1.0, 1.0, 1.0, 0.0, 1.0]);
        let c = bins.centers();
        assert!((c[0] - 0.41).abs() < 1e-12 && (c[4] - 0.49).abs() < 1e-12);
    }

    /// The viewer labels a bar chart's x axis at whole numbers only: the abscissa must span
    /// many of them for the bins' values to be read off it, so it is in mN·m.
    #[test]
    fn the_histogram_axis_spans_many_whole_numbers() {
        let torques = [0.395, 0.42, 0.447, 0.584, 0.997];
        let bins = Bins::spanning(torques.into_iter(), super::TORQUE_BINS);
        let (centers, widths) = bins.axis(super::MILLI);
        let whole_numbers = centers[centers.len() - 1].floor() - centers[0].ceil();
        assert!(whole_numbers >= 100.0, "the abscissa spans {whole_numbers} whole numbers");
        assert!((centers[0] - 1000.0 * (0.395 + bins.width / 2.0)).abs() < 1e-9);
        assert!(widths.iter().all(|&w| (f64::from(w) - 1000.0 * bins.width).abs() < 1e-3));
    }

    #[test]
    fn a_single_value_still_gets_a_bar() {
        let bins = Bins::spanning([2.0].into_iter(), 4);
        assert_eq!(bins.counts(&[2.0]).iter().sum::<f64>(), 1.0);
        assert!(bins.width > 0.0);
        assert!(Bins::spanning(std::iter::empty(), 3).width > 0.0);
    }
}
