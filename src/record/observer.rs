//! Glue between the episode loop ([`crate::sim::Observer`]) and an [`EpisodeRecorder`].

use std::sync::Arc;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::episode::EpisodeRecorder;
use super::error::Result;
use super::paths;
use super::recorder::Recorder;
use super::shapes::{rgba, LinkShape, ViewerMesh};
use crate::control::group::JointGroup;
use crate::control::NUM_LEG_JOINTS;
use crate::gait::Side;
use crate::model::{Model, Shape, VisualGeometry};
use crate::sim::{Frame, Observer};

/// Logs an episode at a reduced rate into a recording under `root`.
///
/// Poses, balance and joint signals are logged every `every` steps (20 = 50 Hz at the 1 ms
/// step): enough to see a 0.6 s step cycle, and it keeps recording under 10 % of the
/// simulation's cost. Recording errors are kept and returned by [`EpisodeObserver::finish`], so
/// an I/O failure midway does not abort the simulation.
pub struct EpisodeObserver {
    rec: EpisodeRecorder,
    every: u64,
    error: Option<super::RecordError>,
    err_buf: Vec<f64>,
    support: Vec<Vector3<f64>>,
    /// Rule k = 3j + m of [`crate::control::fuzzy`]: leg joint j, term m.
    rule_names: Vec<String>,
    /// Whether the last frame showed a push arrow (to take it away when the push ends).
    pushing: bool,
}

/// What each link looks like in the recording: its URDF visuals (meshes in their material
/// colours, primitives), or, for a robot whose URDF has no visuals (the shipped biped), its
/// collision shapes.
pub fn link_shapes(model: &Model) -> Vec<Vec<LinkShape>> {
    if !model.links.iter().any(|l| !l.visuals.is_empty()) {
        return collision_shapes(model);
    }
    let mut meshes = MeshCache::default();
    model
        .links
        .iter()
        .map(|l| {
            l.visuals
                .iter()
                .map(|v| match &v.geometry {
                    VisualGeometry::Primitive(shape) => {
                        primitive(shape, &v.placement).unwrap_or_else(|| hull_shape(shape, &v.placement, &mut meshes))
                    }
                    VisualGeometry::Mesh(mesh) => LinkShape::Mesh {
                        local: v.placement,
                        mesh: meshes
                            .get(Arc::as_ptr(mesh) as usize, || ViewerMesh::new(&mesh.vertices, &mesh.triangles)),
                        color: v.color.map(rgba),
                    },
                })
                .collect()
        })
        .collect()
}

/// The model's collision shapes as recording shapes, per link (hulls as meshes).
pub fn collision_shapes(model: &Model) -> Vec<Vec<LinkShape>> {
    let mut meshes = MeshCache::default();
    model
        .links
        .iter()
        .map(|l| {
            l.shapes
                .iter()
                .map(|s| {
                    primitive(&s.shape, &s.placement).unwrap_or_else(|| hull_shape(&s.shape, &s.placement, &mut meshes))
                })
                .collect()
        })
        .collect()
}

/// Viewer meshes by the address of the model's shared mesh: a file used by several links, or
/// by visual and collision alike, is converted once.
#[derive(Default)]
struct MeshCache(std::collections::HashMap<usize, Arc<ViewerMesh>>);

impl MeshCache {
    fn get(&mut self, key: usize, make: impl FnOnce() -> ViewerMesh) -> Arc<ViewerMesh> {
        self.0.entry(key).or_insert_with(|| Arc::new(make())).clone()
    }
}

/// A box, cylinder or sphere as a recording shape; `None` for a hull.
fn primitive(shape: &Shape, placement: &Isometry3<f64>) -> Option<LinkShape> {
    // Rerun's cylinders lie along their z axis, the model's (parry's) along y.
    let y_from_z = Isometry3::from_parts(
        nalgebra::Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2),
    );
    match *shape {
        Shape::Cuboid { half_extents } => Some(LinkShape::Cuboid { local: *placement, half_extents }),
        Shape::Cylinder { half_height, radius } => {
            Some(LinkShape::Cylinder { local: placement * y_from_z, radius, half_length: half_height })
        }
        Shape::Sphere { radius } => Some(LinkShape::Sphere { local: *placement, radius }),
        Shape::ConvexHull { .. } => None,
    }
}

/// A hull as a recording mesh (a primitive gives an empty mesh: callers try [`primitive`] first).
fn hull_shape(shape: &Shape, placement: &Isometry3<f64>, meshes: &mut MeshCache) -> LinkShape {
    let mesh = match shape {
        Shape::ConvexHull { hull } => {
            meshes.get(Arc::as_ptr(hull) as usize, || ViewerMesh::new(&hull.vertices, &hull.triangles))
        }
        _ => Arc::new(ViewerMesh::new(&[], &[])),
    };
    LinkShape::Mesh { local: *placement, mesh, color: None }
}

impl EpisodeObserver {
    /// Starts logging `model` under `root` of `recorder`, every `every` steps.
    pub fn new(recorder: &mut Recorder, root: &str, model: &Model, every: u64) -> Result<Self> {
        let links: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
        // The frames' joint signals are the paper's joints', in its order.
        let joints = crate::robot::layout::paper_joint_names(model);
        // Joint signals of the legs only (Figs. 9–10 are the legs'): every controller drives
        // the arms with the same PD, and each series costs a chunk per flush.
        let logged = NUM_LEG_JOINTS.min(joints.len());
        let rec = recorder.episode(root, &links, &link_shapes(model), &joints[..logged])?;
        if model.links.iter().any(|l| !l.visuals.is_empty()) {
            rec.collision(&links, &collision_shapes(model))?;
        }
        let rule_names = joints
            .iter()
            .take(NUM_LEG_JOINTS)
            .flat_map(|j| ["small", "medium", "large"].map(|term| format!("{j} {term}")))
            .collect();
        Ok(Self {
            rec,
            every: every.max(1),
            error: None,
            err_buf: vec![0.0; logged],
            support: Vec::new(),
            rule_names,
            pushing: false,
        })
    }

    /// The episode's planned end in simulated seconds (see [`EpisodeRecorder::ends_at`]).
    pub fn ending_at(mut self, t_end: f64) -> Self {
        self.rec.ends_at(t_end);
        self
    }

    /// Writes the metrics table and flushes; returns the first recording error, if any.
    pub fn finish(self, metrics_markdown: &str) -> Result<()> {
        if let Some(e) = self.error {
            return Err(e);
        }
        self.rec.metrics_markdown(metrics_markdown)?;
        self.rec.finish()
    }

    fn log(&mut self, f: &Frame) -> Result<()> {
        let z = f.balance.zmp.map_or(f.sample.left_foot.translation.z.min(f.sample.right_foot.translation.z), |p| p.z);
        self.support.clear();
        self.support.extend(f.balance.polygon.iter().map(|p| Vector3::new(p.x, p.y, z)));
        let planned = Vector3::new(f.sample.zmp.x, f.sample.zmp.y, z);
        self.rec.frame(f.t, f.link_poses, &f.com, f.balance.zmp.as_ref(), &planned, &self.support)?;
        if f.push.is_some() || self.pushing {
            // The force acts on the torso origin (`sim::Push`).
            self.rec.push_arrow(f.t, &f.link_poses[0].translation.vector, f.push.as_ref())?;
            self.pushing = f.push.is_some();
        }
        let nb = f.q.len() - f.tau.len();
        let q = &f.q.as_slice()[nb..];
        for ((e, qd), qi) in self.err_buf.iter_mut().zip(f.q_ref).zip(q) {
            *e = qd - qi;
        }
        self.rec.joints(f.t, &self.err_buf, &f.tau[..self.err_buf.len()])?;
        if let Some(c) = f.correction {
            self.rec.scalars(f.t, paths::STABILIZER_TORSO, &["torso Δx", "torso Δy"], &[c.torso.x, c.torso.y])?;
            if let Some(p) = c.zmp {
                self.rec.scalars(f.t, paths::STABILIZER_ZMP, &["stabiliser ZMP x", "stabiliser ZMP y"], &[p.x, p.y])?;
            }
        }
        if let Some(s) = &f.schedule {
            if let Some(firing) = &s.firing {
                self.rec.scalars(f.t, "schedule/firing", &self.rule_names, firing)?;
            }
            let groups = JointGroup::ALL.map(JointGroup::name);
            for (path, pick) in [("schedule/gains/kp", 0), ("schedule/gains/ki", 1), ("schedule/gains/kd", 2)] {
                let values = s.gains.map(|g| [g.kp, g.ki, g.kd][pick]);
                self.rec.scalars(f.t, path, &groups, &values)?;
            }
        }
        Ok(())
    }
}

impl Observer for EpisodeObserver {
    fn wants_frame(&self, step: u64) -> bool {
        self.error.is_none() && step.is_multiple_of(self.every)
    }

    fn frame(&mut self, f: &Frame) {
        if let Err(e) = self.log(f) {
            self.error = Some(e);
        }
    }

    fn touchdown(&mut self, t: f64, _side: Side, position: Vector3<f64>) {
        if self.error.is_none() {
            if let Err(e) = self.rec.foot_marker(t, &position) {
                self.error = Some(e);
            }
        }
    }
}
