//! Touchdowns: when a foot lands (with hysteresis) and which planned footstep it was.

use nalgebra::{Point3, Vector2, Vector3};

use crate::contact::ContactPoint;
use crate::gait::{GaitPlan, Side};

/// Load (N) above which a foot counts as landed; below [`LIFT_N`] it counts as in the air.
const LAND_N: f64 = 8.0;
const LIFT_N: f64 = 1.0;
/// A touchdown needs this much time in the air first (s), so that the settling of the initial
/// pose and brief unloadings while standing are not counted as steps.
const MIN_SWING_S: f64 = 0.1;

/// A touchdown is the planned footstep of its foot whose planned time is nearest, if that is
/// within this many seconds (a quarter of the 2.4 s between one foot's stair touchdowns and
/// below half the 1.2 s on flat ground) and not matched yet. Matching by time, not by order,
/// keeps one extra touch (a heel that bounces, a re-landing) from shifting every later match by
/// a stride.
const MATCH_WINDOW_S: f64 = 0.5;

/// A detected touchdown.
pub struct Touchdown {
    /// The foot.
    pub side: Side,
    /// Its sole centre (world).
    pub position: Vector3<f64>,
    /// (lateral deviation from the route, distance) to the matched planned footstep, if any.
    pub error: Option<(f64, f64)>,
}

/// Per-foot touchdown detection and matching against the plan.
pub struct Touchdowns {
    planned: [Vec<(Vector3<f64>, f64)>; 2],
    matched: [Vec<bool>; 2],
    airborne_since: [Option<f64>; 2],
    route_normal: Vector2<f64>,
}

impl Touchdowns {
    /// Detection for `plan`'s footsteps; lateral deviations are measured along `route_normal`.
    pub fn new(plan: &GaitPlan, route_normal: Vector2<f64>) -> Self {
        let planned: [Vec<(Vector3<f64>, f64)>; 2] = [Side::Left, Side::Right].map(|side| {
            plan.footsteps().iter().filter(|s| s.side == side).map(|s| (s.pose.translation.vector, s.time)).collect()
        });
        let matched = [vec![false; planned[0].len()], vec![false; planned[1].len()]];
        Self { planned, matched, airborne_since: [None; 2], route_normal }
    }

    /// The touchdowns at time `t` given the step's contacts and the soles' centres.
    pub fn update(&mut self, t: f64, contacts: &[ContactPoint], soles: &[Point3<f64>; 2]) -> Vec<Touchdown> {
        let mut out = Vec::new();
        for (side_idx, sole) in soles.iter().enumerate() {
            let load: f64 = contacts.iter().filter(|c| c.foot == side_idx).map(|c| c.force.z).sum();
            let since = &mut self.airborne_since[side_idx];
            if load < LIFT_N {
                since.get_or_insert(t);
            } else if load > LAND_N && since.take().is_some_and(|t0| t - t0 >= MIN_SWING_S) {
                let pos = sole.coords;
                let matched = &mut self.matched[side_idx];
                let nearest = self.planned[side_idx]
                    .iter()
                    .enumerate()
                    .filter(|(k, (_, tp))| !matched[*k] && (tp - t).abs() < MATCH_WINDOW_S)
                    .min_by(|a, b| (a.1 .1 - t).abs().total_cmp(&(b.1 .1 - t).abs()));
                let error = nearest.map(|(k, &(target, _))| {
                    matched[k] = true;
                    ((pos - target).xy().dot(&self.route_normal).abs(), (pos - target).xy().norm())
                });
                let side = if side_idx == 0 { Side::Left } else { Side::Right };
                out.push(Touchdown { side, position: pos, error });
            }
        }
        out
    }
}
