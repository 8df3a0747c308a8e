//! An episode's time series for the figures, collected by a [`crate::sim::Observer`].

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::PlotError;
use crate::gait::Side;
use crate::model::Model;
use crate::sim::{Frame, Observer};

/// The paper's 12 inputs are the leg joints, indices 0..12 in joint order.
pub const LEG_JOINTS: usize = 12;

/// Axis-aligned bounds (m) of the support polygon in the ground plane (Fig. 16).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SupportBounds {
    /// Smallest x of a polygon vertex.
    pub x_min: f64,
    /// Largest x of a polygon vertex.
    pub x_max: f64,
    /// Smallest y of a polygon vertex.
    pub y_min: f64,
    /// Largest y of a polygon vertex.
    pub y_max: f64,
}

impl SupportBounds {
    /// The bounds of `polygon`, `None` when it is empty (flight).
    pub fn of(polygon: &[Vector2<f64>]) -> Option<Self> {
        let first = polygon.first()?;
        let init = Self { x_min: first.x, x_max: first.x, y_min: first.y, y_max: first.y };
        Some(polygon.iter().fold(init, |b, p| Self {
            x_min: b.x_min.min(p.x),
            x_max: b.x_max.max(p.x),
            y_min: b.y_min.min(p.y),
            y_max: b.y_max.max(p.y),
        }))
    }
}

/// Time series of one episode, sampled every `every` steps (frame `k` is at `t[k]`).
///
/// Sampling at a reduced rate keeps the episode loop fast: only every `every`-th step pays for
/// a copy, and 100 Hz still resolves a 0.6 s step cycle in the figures.
///
/// A trace is serialisable (vectors as arrays), so that a batch unit can store the walk it
/// simulated and a merge can draw the figures from it.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(from = "TraceRecord", into = "TraceRecord")]
pub struct Trace {
    every: u64,
    /// Link indices of the torso and the left and right feet.
    links: [usize; 3],
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Leg joint errors q_des − q (rad), joint order.
    pub error: Vec<[f64; LEG_JOINTS]>,
    /// Leg joint torques (N·m), joint order.
    pub torque: Vec<[f64; LEG_JOINTS]>,
    /// Torso (base link) origin, world (m).
    pub torso: Vec<Vector3<f64>>,
    /// Left and right foot link origins (the ankle), world (m).
    pub feet: [Vec<Vector3<f64>>; 2],
    /// Measured ZMP in the ground plane (m); `None` in flight.
    pub zmp: Vec<Option<Vector2<f64>>>,
    /// Support polygon bounds; `None` in flight.
    pub support: Vec<Option<SupportBounds>>,
    /// Every touchdown: time (s), foot and sole centre (world, m), at full rate.
    pub touchdowns: Vec<(f64, Side, Vector3<f64>)>,
}

impl Trace {
    /// An empty trace of `model`'s torso and feet, sampled every `every` steps.
    pub fn new(model: &Model, every: u64) -> Result<Self, PlotError> {
        // The base (the torso of a walking robot) and the feet as the robot map finds them.
        let (feet, _) = crate::robot::find_feet(model).map_err(|e| PlotError::NoFeet(e.to_string()))?;
        Ok(Self {
            every: every.max(1),
            links: [0, feet[0].link, feet[1].link],
            t: Vec::new(),
            error: Vec::new(),
            torque: Vec::new(),
            torso: Vec::new(),
            feet: [Vec::new(), Vec::new()],
            zmp: Vec::new(),
            support: Vec::new(),
            touchdowns: Vec::new(),
        })
    }

    /// `(t, f(k))` for every sample `k`: one plottable series.
    pub fn series(&self, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
        self.t.iter().enumerate().map(|(k, &t)| (t, f(k))).collect()
    }
}

/// [`Trace`] on disk: nalgebra's vectors as arrays (nalgebra is built without serde).
#[derive(Serialize, Deserialize)]
struct TraceRecord {
    every: u64,
    links: [usize; 3],
    t: Vec<f64>,
    error: Vec<[f64; LEG_JOINTS]>,
    torque: Vec<[f64; LEG_JOINTS]>,
    torso: Vec<[f64; 3]>,
    feet: [Vec<[f64; 3]>; 2],
    zmp: Vec<Option<[f64; 2]>>,
    support: Vec<Option<SupportBounds>>,
    touchdowns: Vec<(f64, Side, [f64; 3])>,
}

impl From<Trace> for TraceRecord {
    fn from(tr: Trace) -> Self {
        let points = |v: Vec<Vector3<f64>>| v.into_iter().map(|p| p.into()).collect();
        let [left, right] = tr.feet;
        TraceRecord {
            every: tr.every,
            links: tr.links,
            t: tr.t,
            error: tr.error,
            torque: tr.torque,
            torso: points(tr.torso),
            feet: [points(left), points(right)],
            zmp: tr.zmp.into_iter().map(|z| z.map(Into::into)).collect(),
            support: tr.support,
            touchdowns: tr.touchdowns.into_iter().map(|(t, side, p)| (t, side, p.into())).collect(),
        }
    }
}

impl From<TraceRecord> for Trace {
    fn from(r: TraceRecord) -> Self {
        let points = |v: Vec<[f64; 3]>| v.into_iter().map(Vector3::from).collect();
        let [left, right] = r.feet;
        Trace {
            every: r.every.max(1),
            links: r.links,
            t: r.t,
            error: r.error,
            torque: r.torque,
            torso: points(r.torso),
            feet: [points(left), points(right)],
            zmp: r.zmp.into_iter().map(|z| z.map(Vector2::from)).collect(),
            support: r.support,
            touchdowns: r.touchdowns.into_iter().map(|(t, side, p)| (t, side, Vector3::from(p))).collect(),
        }
    }
}

impl Observer for Trace {
    fn wants_frame(&self, step: u64) -> bool {
        step.is_multiple_of(self.every)
    }

    fn frame(&mut self, f: &Frame) {
        let nb = f.q.len() - f.tau.len();
        let q = &f.q.as_slice()[nb..];
        self.t.push(f.t);
        self.error.push(std::array::from_fn(|j| f.q_ref[j] - q[j]));
        self.torque.push(std::array::from_fn(|j| f.tau[j]));
        let [torso, left, right] = self.links.map(|l| f.link_poses[l].translation.vector);
        self.torso.push(torso);
        self.feet[0].push(left);
        self.feet[1].push(right);
        self.zmp.push(f.balance.zmp.map(|p| p.xy()));
        self.support.push(SupportBounds::of(&f.balance.polygon));
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        self.touchdowns.push((t, side, position));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_of_a_polygon_are_its_extreme_vertices() {
        let p = [Vector2::new(0.1, -0.2), Vector2::new(0.3, 0.05), Vector2::new(-0.1, 0.0)];
        let b = SupportBounds::of(&p).unwrap();
        assert_eq!((b.x_min, b.x_max, b.y_min, b.y_max), (-0.1, 0.3, -0.2, 0.05));
        assert!(SupportBounds::of(&[]).is_none());
    }
}
