//! Time-indexed views of a footstep plan: planted/swinging feet, support phase, the reference
//! ZMP and the support surface height the CoM rides on.
use super::footsteps::FootstepPlan;
use super::geometry::Side;
use super::swing::{min_jerk, SwingTrajectory};
use super::GaitParams;
use nalgebra::{Isometry3, Vector2};

/// Which feet carry the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// Both feet planted.
    Double,
    /// Only the left foot planted.
    Left,
    /// Only the right foot planted.
    Right,
}

/// Support phase at `t` given the swing windows `(lift_off, touchdown, swinging side)` in time
/// order.
pub(crate) fn support_at(swings: &[(f64, f64, Side)], t: f64) -> Support {
    let k = swings.partition_point(|s| s.1 <= t);
    match swings.get(k) {
        Some(&(lift_off, _, Side::Left)) if t >= lift_off => Support::Right,
        Some(&(lift_off, _, Side::Right)) if t >= lift_off => Support::Left,
        _ => Support::Double,
    }
}

/// A footstep plan with its swing trajectories, queried by time.
pub(crate) struct Timeline<'a> {
    plan: &'a FootstepPlan,
    swings: Vec<SwingTrajectory>,
    double_support: f64,
    /// [`GaitParams::descent_dip`].
    dip: f64,
    /// ZMP key points: start midpoint, the stance-foot centre of every step, final midpoint.
    keys: Vec<Vector2<f64>>,
}

fn slot(side: Side) -> usize {
    (side == Side::Right) as usize
}

fn xy(pose: &Isometry3<f64>) -> Vector2<f64> {
    pose.translation.vector.xy()
}

impl<'a> Timeline<'a> {
    pub(crate) fn new(plan: &'a FootstepPlan, params: &GaitParams) -> Self {
        let swings = plan.steps.iter().map(|s| SwingTrajectory::new(s, params)).collect();
        let mut tl =
            Timeline { plan, swings, double_support: plan.double_support, dip: params.descent_dip, keys: Vec::new() };
        let mid = |f: [Isometry3<f64>; 2]| 0.5 * (xy(&f[0]) + xy(&f[1]));
        let mut keys = vec![mid(plan.start)];
        keys.extend(plan.steps.iter().map(|s| xy(&tl.feet(s.lift_off)[slot(s.side.other())])));
        keys.push(mid(tl.feet(plan.duration)));
        tl.keys = keys;
        tl
    }

    /// The step whose double support or swing contains `t` (its window is
    /// [lift_off − double support, touchdown)).
    fn step_at(&self, t: f64) -> Option<usize> {
        let k = self.plan.steps.partition_point(|s| s.touchdown <= t);
        (k < self.plan.steps.len() && t >= self.plan.steps[k].lift_off - self.double_support).then_some(k)
    }

    /// Sole poses `[left, right]` at `t`.
    pub(crate) fn feet(&self, t: f64) -> [Isometry3<f64>; 2] {
        let mut feet = self.plan.start;
        for (step, swing) in self.plan.steps.iter().zip(&self.swings) {
            if step.lift_off > t {
                break;
            }
            feet[slot(step.side)] = if t < step.touchdown { swing.pose(t) } else { step.to };
        }
        feet
    }

    /// Reference ZMP: on the stance-foot centre in single support, moving linearly between
    /// consecutive key points during each double support (and the final weight shift back to
    /// the middle of the feet).
    pub(crate) fn zmp_ref(&self, t: f64) -> Vector2<f64> {
        let n = self.plan.steps.len();
        let (from, to, start) = match self.step_at(t) {
            Some(k) => (k, k + 1, self.plan.steps[k].lift_off - self.double_support),
            None if n > 0 && t >= self.plan.steps[n - 1].touchdown => (n, n + 1, self.plan.steps[n - 1].touchdown),
            None => return self.keys[0],
        };
        let alpha = ((t - start) / self.double_support).clamp(0.0, 1.0);
        self.keys[from].lerp(&self.keys[to], alpha)
    }

    /// Height of the surface the CoM height is measured from: the surface of the rear foot
    /// (along the swing direction; side-by-side feet stand on one tread), blended (minimum jerk)
    /// from its lift-off to its touchdown surface from lift-off to the end of the following
    /// double support. So the CoM changes height only while the rear foot swings up to (or
    /// down to) the lead foot's tread. Why the rear foot: it is the leg that spans a tread with
    /// the hip ahead of it, the pose that needs the most leg length (stairs up) and, when it
    /// stands on the higher tread (stairs down), the most ankle dorsiflexion. Following the
    /// lower foot instead lowered the CoM while the rear foot was still on the higher tread
    /// and drove its ankle pitch past −1.2 rad.
    ///
    /// Off stairs (slopes, uneven floors) the surface is the mean of the two feet's, blended
    /// over the same window: the CoM then rides the incline midway between the feet. Measured
    /// with the PID baseline walking 1 m down a 5° incline with no edges (footholds 8.7 mm
    /// apart in height), seeds 0–2: the rear-foot rule ended 1 of 3 runs more than 5 cm off the
    /// route end, the mean none (mean footstep error 15–22 mm against 18–31 mm).
    ///
    /// With a [`GaitParams::descent_dip`] d, a lead foot stepping down a rise r ahead of the
    /// stance foot lowers the surface by d·r over its swing (minimum jerk) and raises it back
    /// over the double support after its touchdown: the lead leg reaches further down while the
    /// rear foot, still on the upper tread, carries the body, and the rear ankle is back at its
    /// usual dorsiflexion by the time the CoM moves over the lead foot.
    pub(crate) fn base_z(&self, t: f64) -> f64 {
        let mut z = self.plan.start[0].translation.z.min(self.plan.start[1].translation.z);
        for s in &self.plan.steps {
            let stance = self.feet(s.lift_off)[slot(s.side.other())];
            let dir = xy(&s.to) - xy(&s.from);
            let ahead = |a: &Isometry3<f64>, b: &Isometry3<f64>| (xy(a) - xy(b)).dot(&dir) > 1e-9;
            let (before, after) = if s.riser {
                (
                    if ahead(&stance, &s.from) { s.from.translation.z } else { stance.translation.z },
                    if ahead(&s.to, &stance) { stance.translation.z } else { s.to.translation.z },
                )
            } else {
                (0.5 * (stance.translation.z + s.from.translation.z), 0.5 * (stance.translation.z + s.to.translation.z))
            };
            z += (after - before) * min_jerk((t - s.lift_off) / (s.touchdown + self.double_support - s.lift_off));
            let drop = stance.translation.z - s.to.translation.z;
            if self.dip > 0.0 && s.riser && drop > 0.0 && ahead(&s.to, &stance) {
                let down = min_jerk((t - s.lift_off) / (s.touchdown - s.lift_off));
                let up = min_jerk((t - s.touchdown) / self.double_support);
                z -= self.dip * drop * (down - up);
            }
        }
        z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::footsteps::plan_footsteps;
    use crate::gait::LegGeometry;
    use crate::terrain::Terrain;

    fn stairs_down() -> FootstepPlan {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("terrains/stairs-down.toml");
        let terrain = Terrain::from_toml_file(&path).unwrap();
        plan_footsteps(&terrain, &GaitParams::default(), &LegGeometry::default()).unwrap()
    }

    /// The descent dip by hand: over the first lead step down, the surface is the upper tread's
    /// less d·r·(min_jerk of the swing − min_jerk of the double support after it), so d·r lower
    /// at touchdown and back at the upper tread at the double support's end; between, the
    /// undipped timeline's value less that amount at every instant.
    #[test]
    fn a_descent_dip_lowers_the_surface_over_the_lead_swing_and_back() {
        let plan = stairs_down();
        let d = 0.3;
        let dipped = Timeline::new(&plan, &GaitParams { descent_dip: d, ..GaitParams::default() });
        let undipped = Timeline::new(&plan, &GaitParams::default());
        let lead = plan.steps.iter().find(|s| s.riser && s.to.translation.z < s.from.translation.z).unwrap();
        let upper = lead.from.translation.z;
        let r = upper - lead.to.translation.z;
        assert!((r - 0.025).abs() < 1e-12, "rise {r}");
        let ds = plan.double_support;
        assert!((undipped.base_z(lead.touchdown) - upper).abs() < 1e-12, "the undipped CoM waits for the rear foot");
        assert!((dipped.base_z(lead.touchdown) - (upper - d * r)).abs() < 1e-12);
        assert!((dipped.base_z(lead.touchdown + ds) - upper).abs() < 1e-12);
        for i in 0..=20 {
            let t = lead.lift_off + (lead.touchdown + ds - lead.lift_off) * i as f64 / 20.0;
            let expected = d
                * r
                * (min_jerk((t - lead.lift_off) / (lead.touchdown - lead.lift_off))
                    - min_jerk((t - lead.touchdown) / ds));
            assert!((undipped.base_z(t) - dipped.base_z(t) - expected).abs() < 1e-12, "t = {t}");
        }
        // The trailing foot stepping down beside the lead one does not dip.
        let trail = plan.steps.iter().find(|s| s.lift_off > lead.touchdown && s.riser).unwrap();
        let mid = 0.5 * (trail.lift_off + trail.touchdown);
        assert_eq!(undipped.base_z(mid), dipped.base_z(mid));
    }

    /// Without a dip every instant is the timeline's as it was (the shipped biped's plan).
    #[test]
    fn no_dip_no_change_going_up_or_down() {
        for name in ["stairs-up", "stairs-down"] {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("terrains/{name}.toml"));
            let terrain = Terrain::from_toml_file(&path).unwrap();
            let plan = plan_footsteps(&terrain, &GaitParams::default(), &LegGeometry::default()).unwrap();
            let dipped = Timeline::new(&plan, &GaitParams { descent_dip: 0.3, ..GaitParams::default() });
            let undipped = Timeline::new(&plan, &GaitParams::default());
            let changed =
                (0..2000).map(|i| plan.duration * i as f64 / 2000.0).any(|t| dipped.base_z(t) != undipped.base_z(t));
            assert_eq!(changed, name == "stairs-down", "{name}");
        }
    }
}
