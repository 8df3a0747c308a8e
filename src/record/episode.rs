//! Recording of one episode (one controller root): poses, balance, joints, markers, metrics.
//!
//! The simulation thread only appends to a [`Batch`]; every `flush_every` seconds the batch is
//! handed whole to the recorder's sending thread ([`super::outbox`]), which turns it into one
//! column chunk per entity and hands the emptied batch back for reuse.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use nalgebra::{Isometry3, Vector3};
use rerun::{
    Arrows3D, LineStrips3D, Points2D, Points3D, Quaternion, SeriesLines, TextDocument, TimeColumn, Transform3D,
};

use super::chunks::send_static;
use super::error::{RecordError, Result};
use super::outbox::{Emitter, Outbox};
use super::paths;
use super::series::{send_rows, sim_time, TimedSeries, SIM_TIME};
use super::shapes::{log_shape, quat, vec3, LinkShape};
use super::style::{color_of, label_of, lighter};

/// Per joint: entity name and the lines it holds, in the order of [`EpisodeRecorder::joints`]'s
/// arguments. Joint angles are not logged: the 3D view shows the pose, the error its distance
/// from the plan, and 18 more entities per flush put recording over its 10 % budget.
const JOINT_SERIES: [(&str, &[&str]); 2] = [("error", &["error"]), ("torque", &["torque"])];
/// The ZMP scalars of Fig. 16 per axis: measured position, the support polygon's bounds and
/// the planned position.
const ZMP_SERIES: [(&str, &[&str]); 2] =
    [("x", &["x", "x_min", "x_max", "x_planned"]), ("y", &["y", "y_min", "y_max", "y_planned"])];

/// Length of the push arrow per newton of force: a 1.5 N·s push over 0.1 s (15 N) is 0.15 m,
/// about the torso's height.
pub const PUSH_ARROW_M_PER_N: f64 = 0.01;

/// Simulated seconds before an episode's planned end (see [`EpisodeRecorder::ends_at`]) at
/// which its buffers are sent once more, whatever the flush interval.
///
/// What is still buffered when the episode ends is encoded while the caller waits (~50 µs per
/// chunk plus ~0.16 ms per simulated second of data, on top of the file's index); sent 2 s
/// early, most of it is encoded while the simulation runs those 2 s (≈ 9 ms of a PID walk).
const FINAL_LEAD: f64 = 2.0;

/// Entity paths of one episode, shared with the sending thread.
struct EntityPaths {
    root: String,
    links: Vec<String>,
    /// `zmp/<axis>` with its number of lines, in [`ZMP_SERIES`] order.
    zmp: Vec<(String, usize)>,
    /// `joints/<joint>/<kind>` with its number of lines, joint-major, [`JOINT_SERIES`] order
    /// within a joint.
    joints: Vec<(String, usize)>,
}

/// Samples buffered between two sends. Per-frame values are stored frame-major in flat
/// vectors (one push per value, no allocation per frame).
#[derive(Default)]
struct Batch {
    frame_t: Vec<f64>,
    /// Per frame, one entry per link.
    translations: Vec<[f32; 3]>,
    rotations: Vec<Quaternion>,
    com: Vec<[f32; 3]>,
    zmp_measured: Vec<Option<[f32; 3]>>,
    zmp_planned: Vec<[f32; 3]>,
    /// Closed support polygons, concatenated; `polygon_lengths[i]` points belong to frame `i`.
    polygon_points: Vec<[f32; 3]>,
    polygon_lengths: Vec<usize>,
    /// Frames with a measured ZMP and their [`ZMP_SERIES`] values (frame-major).
    zmp_t: Vec<f64>,
    zmp_values: Vec<f64>,
    /// Joint-signal times and values in [`EntityPaths::joints`] order (frame-major).
    joint_t: Vec<f64>,
    joint_values: Vec<f64>,
    /// Series of [`EpisodeRecorder::scalars`], by path below the root.
    extra: BTreeMap<String, TimedSeries>,
    /// Touchdown times, and how many markers had accumulated at each (a prefix of `markers`).
    marker_t: Vec<f64>,
    marker_counts: Vec<usize>,
    /// Every marker so far, filled in when the batch is handed over.
    markers: Vec<[f32; 3]>,
}

/// Batches the sending thread has emptied, for the simulation thread to fill again.
///
/// A new batch for every send grew its vectors from nothing each time (reallocations, copies
/// and the kernel zeroing fresh pages: about half of the simulation thread's recording cost);
/// a reused one has the capacity and the mapped pages of the last.
type Spare = Arc<Mutex<Vec<Batch>>>;

/// Buffers one controller's episode and sends it in column chunks every `flush_every` seconds
/// of simulated time (and on [`finish`](Self::finish) or drop).
pub struct EpisodeRecorder {
    out: Outbox,
    paths: Arc<EntityPaths>,
    flush_every: f64,
    /// Time of the last send; the first sample starts the clock, so the first batch is a
    /// full interval rather than one row per entity.
    last_flush: Option<f64>,
    /// Planned end of the episode, if known ([`Self::ends_at`]).
    planned_end: Option<f64>,
    batch: Batch,
    spare: Spare,
    /// Width of each series declared by [`Self::scalars`], by path below the root.
    declared: BTreeMap<String, usize>,
    markers: Vec<[f32; 3]>,
}

impl EpisodeRecorder {
    /// Logs the static parts (link shapes, styles) and returns an empty buffer.
    pub(crate) fn new(
        out: Outbox,
        root: &str,
        link_names: &[&str],
        shapes: &[Vec<LinkShape>],
        joint_names: &[&str],
        flush_every: f64,
    ) -> Result<Self> {
        check_len("link shapes", link_names.len(), shapes.len())?;
        let color = color_of(root);
        let label = label_of(root);
        for (link, link_shapes) in link_names.iter().zip(shapes) {
            for (i, shape) in link_shapes.iter().enumerate() {
                log_shape(&out, &paths::link_shape(root, link, i), shape, color)?;
            }
        }
        let point_style = |radius: f32, c| Points3D::update_fields().with_radii([radius]).with_colors([c]);
        send_static(&out, &format!("{root}/com"), &point_style(0.012, color))?;
        send_static(&out, &format!("{root}/zmp/measured"), &point_style(0.010, [220, 20, 60, 255]))?;
        send_static(&out, &format!("{root}/zmp/planned"), &point_style(0.008, lighter(color)))?;
        send_static(&out, &format!("{root}/feet/markers"), &point_style(0.008, color))?;
        send_static(&out, &paths::top_feet(root), &Points2D::update_fields().with_radii([0.006]).with_colors([color]))?;
        send_static(
            &out,
            &format!("{root}/support_polygon"),
            &LineStrips3D::update_fields().with_colors([lighter(color)]),
        )?;
        // Lines of one entity: the first in the root's colour, the others (bounds) lighter.
        let declare = |path: &str, label_prefix: &str, lines: &[&str]| -> Result<(String, usize)> {
            let names: Vec<String> = lines.iter().map(|l| format!("{label} {label_prefix}{l}")).collect();
            let colors: Vec<_> = (0..lines.len()).map(|i| if i == 0 { color } else { lighter(color) }).collect();
            let style = SeriesLines::new().with_names(names).with_colors(colors).with_widths([1.5]);
            send_static(&out, path, &style)?;
            Ok((path.to_owned(), lines.len()))
        };
        let zmp = ZMP_SERIES
            .iter()
            .map(|(axis, lines)| declare(&format!("{root}/zmp/{axis}"), "zmp ", lines))
            .collect::<Result<_>>()?;
        let mut joints = Vec::new();
        for joint in joint_names {
            for (kind, lines) in JOINT_SERIES {
                joints.push(declare(&paths::joint(root, joint, kind), &format!("{joint} "), lines)?);
            }
        }
        let links = link_names.iter().map(|l| paths::link(root, l)).collect();
        Ok(Self {
            out,
            paths: Arc::new(EntityPaths { root: root.to_owned(), links, zmp, joints }),
            flush_every,
            last_flush: None,
            planned_end: None,
            batch: Batch::default(),
            spare: Spare::default(),
            declared: BTreeMap::new(),
            markers: Vec::new(),
        })
    }

    /// Logs each link's collision shapes (statically, below the link's transform) under
    /// `collision/`, which the 3D views leave out: a user adds them to a view to check what
    /// collides. For robots drawn by their URDF visuals.
    pub fn collision(&self, link_names: &[&str], shapes: &[Vec<LinkShape>]) -> Result<()> {
        check_len("collision shapes", link_names.len(), shapes.len())?;
        let color = lighter(color_of(&self.paths.root));
        for (link, link_shapes) in link_names.iter().zip(shapes) {
            for (i, shape) in link_shapes.iter().enumerate() {
                log_shape(&self.out, &paths::link_collision(&self.paths.root, link, i), shape, color)?;
            }
        }
        Ok(())
    }

    /// Records one visual frame at simulated time `t`: world poses of the links (in the order
    /// given to [`crate::record::Recorder::episode`]), CoM, measured ZMP (`None` in flight),
    /// planned ZMP and the support polygon (counter-clockwise vertices, closed here). Also feeds
    /// the Fig. 16 series `zmp/{x,y}`: the measured ZMP with the polygon's bounds on that axis
    /// and the planned ZMP.
    pub fn frame(
        &mut self,
        t: f64,
        link_poses: &[Isometry3<f64>],
        com: &Vector3<f64>,
        zmp_measured: Option<&Vector3<f64>>,
        zmp_planned: &Vector3<f64>,
        support_polygon: &[Vector3<f64>],
    ) -> Result<()> {
        check_len("link poses", self.paths.links.len(), link_poses.len())?;
        let b = &mut self.batch;
        b.frame_t.push(t);
        for pose in link_poses {
            b.translations.push(vec3(&pose.translation.vector));
            b.rotations.push(quat(pose));
        }
        b.com.push(vec3(com));
        b.zmp_measured.push(zmp_measured.map(vec3));
        b.zmp_planned.push(vec3(zmp_planned));
        b.polygon_points.extend(support_polygon.iter().chain(support_polygon.first()).map(vec3));
        b.polygon_lengths.push(if support_polygon.is_empty() { 0 } else { support_polygon.len() + 1 });
        if let (Some(zmp), Some(first)) = (zmp_measured, support_polygon.first()) {
            let (lo, hi) = support_polygon.iter().fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
            b.zmp_t.push(t);
            let p = zmp_planned;
            b.zmp_values.extend([zmp.x, lo.x, hi.x, p.x, zmp.y, lo.y, hi.y, p.y]);
        }
        self.maybe_flush(t)
    }

    /// Records the joint-space signals at `t`: tracking error (q_des − q) and torque, one value
    /// per joint in the order given to the episode.
    pub fn joints(&mut self, t: f64, error: &[f64], tau: &[f64]) -> Result<()> {
        let n = self.paths.joints.len() / JOINT_SERIES.len();
        check_len("joint errors", n, error.len())?;
        check_len("joint torques", n, tau.len())?;
        self.batch.joint_t.push(t);
        for (e, t) in error.iter().zip(tau) {
            self.batch.joint_values.extend([e, t]);
        }
        self.maybe_flush(t)
    }

    /// Records a row of scalars at `<root>/<path_suffix>`, one plotted line per instance
    /// (e.g. `schedule/firing`, 36 rules). `names` label the lines; they are declared on the
    /// first call and every later row must have as many values.
    pub fn scalars(&mut self, t: f64, path_suffix: &str, names: &[impl AsRef<str>], values: &[f64]) -> Result<()> {
        let width = match self.declared.get(path_suffix) {
            Some(&width) => width,
            None => {
                check_len("scalar names", values.len(), names.len())?;
                let label = label_of(&self.paths.root);
                let names: Vec<String> = names.iter().map(|n| format!("{label} {}", n.as_ref())).collect();
                let style = SeriesLines::new().with_names(names).with_widths([1.5]);
                send_static(&self.out, &format!("{}/{path_suffix}", self.paths.root), &style)?;
                self.declared.insert(path_suffix.to_owned(), values.len());
                values.len()
            }
        };
        check_len("scalars", width, values.len())?;
        let series = match self.batch.extra.get_mut(path_suffix) {
            Some(series) => series,
            None => self.batch.extra.entry(path_suffix.to_owned()).or_insert_with(|| TimedSeries::new(width)),
        };
        series.push(t, values);
        self.maybe_flush(t)
    }

    /// Adds a touchdown position to the foot markers (3D and top view; markers accumulate: the
    /// row at `t` holds every marker so far). Buffered like the frames: one chunk per view and
    /// flush rather than two per touchdown.
    pub fn foot_marker(&mut self, t: f64, position: &Vector3<f64>) -> Result<()> {
        self.markers.push(vec3(position));
        self.batch.marker_t.push(t);
        self.batch.marker_counts.push(self.markers.len());
        Ok(())
    }

    /// Shows the push acting at `t` as an arrow at `<root>/push` whose tip is the point pushed
    /// (`at`), [`PUSH_ARROW_M_PER_N`] long per newton; `None` takes the arrow away.
    pub fn push_arrow(&mut self, t: f64, at: &Vector3<f64>, force: Option<&Vector3<f64>>) -> Result<()> {
        let arrow = force.map(|f| {
            let v = f * PUSH_ARROW_M_PER_N;
            (vec3(&(at - v)), vec3(&v))
        });
        let root = self.paths.root.clone();
        self.out.post(Box::new(move |e| {
            let (origins, vectors): (Vec<_>, Vec<_>) = arrow.into_iter().unzip();
            let n = origins.len();
            // Styled per row rather than once statically, so that an episode without a push has
            // no push entity at all.
            let columns = Arrows3D::update_fields()
                .with_origins(origins)
                .with_vectors(vectors)
                .with_colors(vec![[255, 140, 0, 255]; n])
                .with_radii(vec![0.006; n])
                .columns([n]);
            let time = [TimeColumn::new_duration_secs(SIM_TIME, [t])];
            e.send_columns(&format!("{root}/push"), time, columns.map_err(RecordError::rerun)?)
        }))
    }

    /// Logs the episode's metrics as a markdown document at `<root>/metrics`.
    pub fn metrics_markdown(&self, markdown: &str) -> Result<()> {
        send_static(&self.out, &format!("{}/metrics", self.paths.root), &TextDocument::from_markdown(markdown))
    }

    /// Tells the recorder when the episode will end (simulated seconds) unless it is cut short:
    /// the buffers are then also sent [`FINAL_LEAD`] before it, so that little is left to
    /// encode when it ends.
    pub fn ends_at(&mut self, t_end: f64) {
        self.planned_end = Some(t_end);
    }

    /// Sends everything still buffered.
    pub fn finish(mut self) -> Result<()> {
        self.send_buffers()
    }

    fn maybe_flush(&mut self, t: f64) -> Result<()> {
        let since = *self.last_flush.get_or_insert(t);
        if flush_due(since, t, self.flush_every, self.planned_end) {
            self.send_buffers()?;
            self.last_flush = Some(t);
        }
        Ok(())
    }

    /// Hands the batch to the sending thread and continues in an emptied one, if the thread
    /// has given one back ([`Spare`]).
    fn send_buffers(&mut self) -> Result<()> {
        if self.batch.is_empty() {
            return Ok(());
        }
        let next = self.spare.lock().ok().and_then(|mut spare| spare.pop()).unwrap_or_default();
        let mut batch = std::mem::replace(&mut self.batch, next);
        if !batch.marker_t.is_empty() {
            batch.markers.clone_from(&self.markers);
        }
        let (paths, spare) = (Arc::clone(&self.paths), Arc::clone(&self.spare));
        self.out.post(Box::new(move |e| {
            let sent = batch.send(e, &paths);
            batch.clear();
            if let Ok(mut spare) = spare.lock() {
                spare.push(batch);
            }
            sent
        }))
    }
}

impl Drop for EpisodeRecorder {
    /// An episode that ends early (error, interrupt) still keeps its buffered samples.
    fn drop(&mut self) {
        if let Err(err) = self.send_buffers() {
            eprintln!("gaitlab: episode {}: {err}", self.paths.root);
        }
    }
}

impl Batch {
    fn is_empty(&self) -> bool {
        self.frame_t.is_empty()
            && self.joint_t.is_empty()
            && self.extra.values().all(|s| s.times.is_empty())
            && self.marker_t.is_empty()
    }

    /// Empties every buffer, keeping its capacity (and the declared series). Destructured so
    /// that a new field cannot be forgotten here.
    fn clear(&mut self) {
        let Self {
            frame_t,
            translations,
            rotations,
            com,
            zmp_measured,
            zmp_planned,
            polygon_points,
            polygon_lengths,
            zmp_t,
            zmp_values,
            joint_t,
            joint_values,
            extra,
            marker_t,
            marker_counts,
            markers,
        } = self;
        [frame_t, zmp_t, zmp_values, joint_t, joint_values, marker_t].into_iter().for_each(Vec::clear);
        [com, zmp_planned, polygon_points, markers].into_iter().for_each(Vec::clear);
        translations.clear();
        rotations.clear();
        zmp_measured.clear();
        polygon_lengths.clear();
        marker_counts.clear();
        extra.values_mut().for_each(TimedSeries::clear);
    }

    /// One column chunk per entity (runs on the sending thread).
    fn send(&self, e: &mut Emitter, paths: &EntityPaths) -> Result<()> {
        let root = &paths.root;
        if !self.frame_t.is_empty() {
            let time = || [sim_time(&self.frame_t)];
            let n = paths.links.len();
            for (l, path) in paths.links.iter().enumerate() {
                let columns = Transform3D::update_fields()
                    .with_many_translation(self.translations.iter().skip(l).step_by(n).copied())
                    .with_many_quaternion(self.rotations.iter().skip(l).step_by(n).copied())
                    .columns_of_unit_batches()
                    .map_err(RecordError::rerun)?;
                e.send_columns(path, time(), columns)?;
            }
            let mut send_points = |path: String, points: &[[f32; 3]], lengths: Vec<usize>| -> Result<()> {
                let columns = Points3D::update_fields()
                    .with_positions(points.iter().copied())
                    .columns(lengths)
                    .map_err(RecordError::rerun)?;
                e.send_columns(&path, time(), columns)
            };
            let ones = vec![1; self.frame_t.len()];
            send_points(format!("{root}/com"), &self.com, ones.clone())?;
            send_points(format!("{root}/zmp/planned"), &self.zmp_planned, ones)?;
            let lengths: Vec<usize> = self.zmp_measured.iter().map(|p| p.is_some() as usize).collect();
            let measured: Vec<[f32; 3]> = self.zmp_measured.iter().flatten().copied().collect();
            send_points(format!("{root}/zmp/measured"), &measured, lengths)?;
            let mut points = self.polygon_points.iter().copied();
            let strips: Vec<Vec<[f32; 3]>> =
                self.polygon_lengths.iter().filter(|&&n| n > 0).map(|&n| points.by_ref().take(n).collect()).collect();
            let lengths: Vec<usize> = self.polygon_lengths.iter().map(|&n| (n > 0) as usize).collect();
            let columns =
                LineStrips3D::update_fields().with_strips(strips).columns(lengths).map_err(RecordError::rerun)?;
            e.send_columns(&format!("{root}/support_polygon"), time(), columns)?;
        }
        if !self.marker_t.is_empty() {
            let rows = || self.marker_counts.iter().flat_map(|&n| &self.markers[..n]);
            let columns = Points3D::update_fields()
                .with_positions(rows().copied().collect::<Vec<_>>())
                .columns(self.marker_counts.iter().copied())
                .map_err(RecordError::rerun)?;
            e.send_columns(&format!("{root}/feet/markers"), [sim_time(&self.marker_t)], columns)?;
            let columns = Points2D::update_fields()
                .with_positions(rows().map(|p| [p[0], -p[1]]).collect::<Vec<_>>())
                .columns(self.marker_counts.iter().copied())
                .map_err(RecordError::rerun)?;
            e.send_columns(&paths::top_feet(root), [sim_time(&self.marker_t)], columns)?;
        }
        send_strided(e, &paths.zmp, &self.zmp_t, &self.zmp_values)?;
        send_strided(e, &paths.joints, &self.joint_t, &self.joint_values)?;
        for (suffix, series) in &self.extra {
            series.send(e, &format!("{root}/{suffix}"))?;
        }
        Ok(())
    }
}

/// Sends frame-major `values` (per time, each path's lines in turn) as one scalar chunk per
/// path.
fn send_strided(e: &mut Emitter, paths: &[(String, usize)], times: &[f64], values: &[f64]) -> Result<()> {
    let stride: usize = paths.iter().map(|(_, width)| width).sum();
    let mut offset = 0;
    let mut column: Vec<f64> = Vec::with_capacity(times.len() * 3);
    for (path, width) in paths {
        column.clear();
        column.extend(values.chunks_exact(stride).flat_map(|row| &row[offset..offset + width]));
        send_rows(e, path, sim_time(times), &column, *width)?;
        offset += width;
    }
    Ok(())
}

/// Whether a batch started at `since` is sent at `t`: a full interval has passed, or `t` has
/// just reached [`FINAL_LEAD`] before the planned end.
fn flush_due(since: f64, t: f64, every: f64, planned_end: Option<f64>) -> bool {
    let lead = planned_end.map(|end| end - FINAL_LEAD);
    t - since >= every || lead.is_some_and(|lead| since < lead && t >= lead)
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(RecordError::LengthMismatch { what, expected, got })
    }
}

#[cfg(test)]
mod tests {
    use super::flush_due;

    /// The sends of a 60 s episode logged at 50 Hz, flushed every 15 s.
    fn sends(planned_end: Option<f64>) -> Vec<f64> {
        let mut since = 0.0;
        let mut out = Vec::new();
        for i in 1..=3000 {
            let t = i as f64 * 0.02;
            if flush_due(since, t, 15.0, planned_end) {
                out.push(t);
                since = t;
            }
        }
        out
    }

    #[test]
    fn batches_go_every_interval_and_once_more_before_the_planned_end() {
        let near = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
        let regular = sends(None);
        assert!(near(&regular, &[15.0, 30.0, 45.0, 60.0]), "{regular:?}");
        // 2 s before the end, whatever the interval; the last batch is then 58–60 s.
        let with_end = sends(Some(60.0));
        assert!(near(&with_end, &[15.0, 30.0, 45.0, 58.0]), "{with_end:?}");
        // An end sooner than the lead (or an episode started past it) adds nothing.
        assert!(near(&sends(Some(1.0)), &regular));
    }
}
