//! Recording of one episode (one controller root): poses, balance, joints, markers, metrics.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Vector3};
use rerun::{LineStrips3D, Points2D, Points3D, Quaternion, RecordingStream, TextDocument, TimeColumn, Transform3D};

use super::chunks::send_static;
use super::error::{RecordError, Result};
use super::paths;
use super::series::{Series, TimedSeries, SIM_TIME};
use super::shapes::{log_shape, quat, vec3, LinkShape};
use super::style::{color_of, label_of, lighter};

/// The four per-joint series, in the order of [`EpisodeRecorder::joints`]'s arguments.
const JOINT_KINDS: [&str; 4] = ["error", "torque", "q", "q_des"];
/// The ZMP scalars of Fig. 16: position and the support polygon's bounding box.
const ZMP_KINDS: [&str; 6] = ["x", "y", "x_min", "x_max", "y_min", "y_max"];

/// Buffers one controller's episode and sends it in column chunks every `flush_every` seconds
/// of simulated time (and on [`finish`](Self::finish) or drop).
pub struct EpisodeRecorder {
    rec: RecordingStream,
    root: String,
    link_paths: Vec<String>,
    flush_every: f64,
    last_flush: f64,
    frame_t: Vec<f64>,
    translations: Vec<Vec<[f32; 3]>>,
    rotations: Vec<Vec<Quaternion>>,
    com: Vec<[f32; 3]>,
    zmp_measured: Vec<Option<[f32; 3]>>,
    zmp_planned: Vec<[f32; 3]>,
    polygons: Vec<Vec<[f32; 3]>>,
    zmp_t: Vec<f64>,
    zmp_series: Vec<Series>,
    joint_t: Vec<f64>,
    joint_series: Vec<Series>,
    extra: BTreeMap<String, TimedSeries>,
    markers: Vec<[f32; 3]>,
}

impl EpisodeRecorder {
    /// Logs the static parts (link shapes, styles) and returns an empty buffer.
    pub(crate) fn new(
        rec: RecordingStream,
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
                log_shape(&rec, &paths::link_shape(root, link, i), shape, color)?;
            }
        }
        let point_style = |radius: f32, c| Points3D::update_fields().with_radii([radius]).with_colors([c]);
        send_static(&rec, &format!("{root}/com"), &point_style(0.012, color))?;
        send_static(&rec, &format!("{root}/zmp/measured"), &point_style(0.010, [220, 20, 60, 255]))?;
        send_static(&rec, &format!("{root}/zmp/planned"), &point_style(0.008, lighter(color)))?;
        send_static(&rec, &format!("{root}/feet/markers"), &point_style(0.008, color))?;
        send_static(&rec, &paths::top_feet(root), &Points2D::update_fields().with_radii([0.006]).with_colors([color]))?;
        send_static(
            &rec,
            &format!("{root}/support_polygon"),
            &LineStrips3D::update_fields().with_colors([lighter(color)]),
        )?;
        let zmp_series = ZMP_KINDS
            .iter()
            .map(|kind| {
                let shade = if kind.len() == 1 { color } else { lighter(color) };
                Series::new(&rec, format!("{root}/zmp/{kind}"), &format!("{label} zmp {kind}"), shade)
            })
            .collect::<Result<_>>()?;
        let joint_series = joint_names
            .iter()
            .flat_map(|joint| JOINT_KINDS.iter().map(move |kind| (joint, kind)))
            .map(|(joint, kind)| {
                let shade = if *kind == "q_des" { lighter(color) } else { color };
                Series::new(&rec, paths::joint(root, joint, kind), &format!("{label} {joint} {kind}"), shade)
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            rec,
            root: root.to_owned(),
            link_paths: link_names.iter().map(|l| paths::link(root, l)).collect(),
            flush_every,
            last_flush: f64::NEG_INFINITY,
            frame_t: Vec::new(),
            translations: vec![Vec::new(); link_names.len()],
            rotations: vec![Vec::new(); link_names.len()],
            com: Vec::new(),
            zmp_measured: Vec::new(),
            zmp_planned: Vec::new(),
            polygons: Vec::new(),
            zmp_t: Vec::new(),
            zmp_series,
            joint_t: Vec::new(),
            joint_series,
            extra: BTreeMap::new(),
            markers: Vec::new(),
        })
    }

    /// Records one visual frame at simulated time `t`: world poses of the links (in the order
    /// given to [`crate::record::Recorder::episode`]), CoM, measured ZMP (`None` in flight),
    /// planned ZMP and the support polygon (counter-clockwise vertices, closed here). Also feeds
    /// the Fig. 16 scalars `zmp/{x,y}` and the polygon's bounds `zmp/{x,y}_{min,max}`.
    pub fn frame(
        &mut self,
        t: f64,
        link_poses: &[Isometry3<f64>],
        com: &Vector3<f64>,
        zmp_measured: Option<&Vector3<f64>>,
        zmp_planned: &Vector3<f64>,
        support_polygon: &[Vector3<f64>],
    ) -> Result<()> {
        check_len("link poses", self.link_paths.len(), link_poses.len())?;
        self.frame_t.push(t);
        for ((tr, rot), pose) in self.translations.iter_mut().zip(&mut self.rotations).zip(link_poses) {
            tr.push(vec3(&pose.translation.vector));
            rot.push(quat(pose));
        }
        self.com.push(vec3(com));
        self.zmp_measured.push(zmp_measured.map(vec3));
        self.zmp_planned.push(vec3(zmp_planned));
        let mut strip: Vec<[f32; 3]> = support_polygon.iter().map(vec3).collect();
        if let Some(&first) = strip.first() {
            strip.push(first);
        }
        self.polygons.push(strip);
        if let (Some(zmp), Some(first)) = (zmp_measured, support_polygon.first()) {
            let (lo, hi) = support_polygon.iter().fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
            self.zmp_t.push(t);
            for (series, v) in self.zmp_series.iter_mut().zip([zmp.x, zmp.y, lo.x, hi.x, lo.y, hi.y]) {
                series.push(v);
            }
        }
        self.maybe_flush(t)
    }

    /// Records the joint-space signals at `t`: tracking error, torque, angle and desired angle,
    /// one value per joint in the order given to the episode.
    pub fn joints(&mut self, t: f64, error: &[f64], tau: &[f64], q: &[f64], q_des: &[f64]) -> Result<()> {
        let n = self.joint_series.len() / JOINT_KINDS.len();
        for (what, values) in [("joint errors", error), ("joint torques", tau), ("q", q), ("q_des", q_des)] {
            check_len(what, n, values.len())?;
        }
        self.joint_t.push(t);
        for (j, group) in self.joint_series.chunks_exact_mut(JOINT_KINDS.len()).enumerate() {
            for (series, values) in group.iter_mut().zip([error, tau, q, q_des]) {
                series.push(values[j]);
            }
        }
        self.maybe_flush(t)
    }

    /// Records any other scalar at `<root>/<path_suffix>` (e.g. `anffopid/firing/3`,
    /// `anffopid/gains/kp/knee`).
    pub fn scalar(&mut self, t: f64, path_suffix: &str, value: f64) -> Result<()> {
        if !self.extra.contains_key(path_suffix) {
            let path = format!("{}/{path_suffix}", self.root);
            let name = format!("{} {path_suffix}", label_of(&self.root));
            let series = TimedSeries::new(&self.rec, path, &name, color_of(&self.root))?;
            self.extra.insert(path_suffix.to_owned(), series);
        }
        if let Some(series) = self.extra.get_mut(path_suffix) {
            series.push(t, value);
        }
        self.maybe_flush(t)
    }

    /// Adds a touchdown position to the foot markers (3D and top view; markers accumulate).
    pub fn foot_marker(&mut self, t: f64, position: &Vector3<f64>) -> Result<()> {
        self.markers.push(vec3(position));
        let time = || [TimeColumn::new_duration_secs(SIM_TIME, [t])];
        let columns = Points3D::update_fields().with_positions(self.markers.clone()).columns([self.markers.len()]);
        self.rec
            .send_columns(format!("{}/feet/markers", self.root), time(), columns.map_err(RecordError::rerun)?)
            .map_err(RecordError::rerun)?;
        let top: Vec<[f32; 2]> = self.markers.iter().map(|p| [p[0], -p[1]]).collect();
        let columns = Points2D::update_fields().with_positions(top).columns([self.markers.len()]);
        self.rec
            .send_columns(paths::top_feet(&self.root), time(), columns.map_err(RecordError::rerun)?)
            .map_err(RecordError::rerun)
    }

    /// Logs the episode's metrics as a markdown document at `<root>/metrics`.
    pub fn metrics_markdown(&self, markdown: &str) -> Result<()> {
        send_static(&self.rec, &format!("{}/metrics", self.root), &TextDocument::from_markdown(markdown))
    }

    /// Sends everything still buffered.
    pub fn finish(mut self) -> Result<()> {
        self.send_buffers()
    }

    fn maybe_flush(&mut self, t: f64) -> Result<()> {
        if t - self.last_flush >= self.flush_every {
            self.send_buffers()?;
            self.last_flush = t;
        }
        Ok(())
    }

    fn send_buffers(&mut self) -> Result<()> {
        let rec = &self.rec;
        if !self.frame_t.is_empty() {
            let time = || [TimeColumn::new_duration_secs(SIM_TIME, self.frame_t.iter().copied())];
            for ((path, tr), rot) in self.link_paths.iter().zip(&mut self.translations).zip(&mut self.rotations) {
                let columns = Transform3D::update_fields()
                    .with_many_translation(tr.drain(..))
                    .with_many_quaternion(rot.drain(..))
                    .columns_of_unit_batches()
                    .map_err(RecordError::rerun)?;
                rec.send_columns(path.as_str(), time(), columns).map_err(RecordError::rerun)?;
            }
            let send_points = |path: String, points: Vec<[f32; 3]>, lengths: Vec<usize>| -> Result<()> {
                let columns =
                    Points3D::update_fields().with_positions(points).columns(lengths).map_err(RecordError::rerun)?;
                rec.send_columns(path, time(), columns).map_err(RecordError::rerun)
            };
            let ones = vec![1; self.frame_t.len()];
            send_points(format!("{}/com", self.root), self.com.drain(..).collect(), ones.clone())?;
            send_points(format!("{}/zmp/planned", self.root), self.zmp_planned.drain(..).collect(), ones)?;
            let lengths: Vec<usize> = self.zmp_measured.iter().map(|p| p.is_some() as usize).collect();
            send_points(
                format!("{}/zmp/measured", self.root),
                self.zmp_measured.drain(..).flatten().collect(),
                lengths,
            )?;
            let lengths: Vec<usize> = self.polygons.iter().map(|p| !p.is_empty() as usize).collect();
            let strips: Vec<Vec<[f32; 3]>> = self.polygons.drain(..).filter(|p| !p.is_empty()).collect();
            let columns =
                LineStrips3D::update_fields().with_strips(strips).columns(lengths).map_err(RecordError::rerun)?;
            rec.send_columns(format!("{}/support_polygon", self.root), time(), columns).map_err(RecordError::rerun)?;
            self.frame_t.clear();
        }
        for series in &mut self.zmp_series {
            series.send(rec, &self.zmp_t)?;
        }
        self.zmp_t.clear();
        for series in &mut self.joint_series {
            series.send(rec, &self.joint_t)?;
        }
        self.joint_t.clear();
        for series in self.extra.values_mut() {
            series.send(rec)?;
        }
        Ok(())
    }
}

impl Drop for EpisodeRecorder {
    /// An episode that ends early (error, interrupt) still keeps its buffered samples.
    fn drop(&mut self) {
        if let Err(err) = self.send_buffers() {
            eprintln!("gaitlab: episode {}: {err}", self.root);
        }
    }
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(RecordError::LengthMismatch { what, expected, got })
    }
}
