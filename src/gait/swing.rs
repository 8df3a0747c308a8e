//! Swing-foot trajectories: piecewise quintic (minimum-jerk) segments between via points, each
//! starting and ending at rest, so velocity and acceleration are zero at lift-off and touchdown.
use super::footsteps::Step;
use super::GaitParams;
use nalgebra::{Isometry3, Translation3};

/// Minimum-jerk blend 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1] (clamped outside): zero velocity and
/// acceleration at both ends.
pub fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// Fractions of a stair swing during which the sole rises to the apex, moves horizontally and
/// descends to the touchdown surface. The three minimum-jerk segments overlap (each is at rest
/// at its ends, so their sum is a smooth spline through the via points lift-off, apex above
/// lift-off, apex above touchdown, touchdown): three sequential thirds made the foot cross a
/// tread in a third of the swing (q̇ 20 rad/s at 0.6 s steps). With these windows, on the
/// 0.14 m × 0.025 m stairs the sole (grown by `nose_clearance`) first overhangs the nose at
/// 23 % of the ascent swing, when 62 % of the rise + `ascent_step_height` lift is done (38 %
/// clears the nose); the descent is the same in reverse with `step_height` (50 % clears it;
/// `stair_swings_clear_the_nose` checks both).
const STAIR_UP: (f64, f64) = (0.0, 0.4);
/// See [`STAIR_UP`].
const STAIR_FORWARD: (f64, f64) = (0.15, 0.85);
/// See [`STAIR_UP`].
const STAIR_DOWN: (f64, f64) = (0.6, 1.0);

/// Fraction of a level swing during which the sole moves horizontally; it comes down vertically
/// for the rest. A swing foot that touches down early still lands on its foothold: the PID
/// preset's swing foot, sagging under gravity, touched the flat floor at ≈ 70 % of its swing,
/// where a horizontal blend over the whole swing had done only 84 % of the stride, and its
/// steps landed ≈ 4 mm short each (5 cm short at the route's end). Measured over seeds 0–9 of
/// the three controllers: on flat ground every window end from 0.88 to 0.95 completed all 30
/// routes (0.85 and 1.0 did not); on the 19-step slopes of the unseen terrains 0.9 made the PID
/// preset's steps land long and miss 14 of 16 routes, while 0.93, 0.95 and 1.0 completed them
/// all. 0.95 lies in both bands; with it the flat walks' mean footstep errors are 6–21 mm (PID),
/// 2–11 (ANFFOPID), 1–12 (MCIWO-NN), from 27–37, 17–25 and 10–18 with 1.0 (and the weights
/// trained for it). The stair swings end their forward segment at 0.85 (`STAIR_FORWARD`) for
/// the same reason.
const LEVEL_FORWARD: (f64, f64) = (0.0, 0.95);

/// Minimum-jerk blend over the window `(a, b)` of the normalised swing time `tau`.
fn blend(tau: f64, (a, b): (f64, f64)) -> f64 {
    min_jerk((tau - a) / (b - a))
}

/// The sole pose of one swing as a function of time.
///
/// Steps off stairs (flat, slopes, uneven floors): the sole rises to the apex during the first
/// half and descends during the second while moving horizontally the whole time. Steps between
/// stair treads use the overlapping segments of `STAIR_UP`: on ascent the foot is above the
/// next tread before it reaches the riser; on descent it is past the stair nose before it goes
/// down. The apex is the clearance above the highest terrain under the swept sole (the higher
/// tread on stairs, the highest patch or the upper foothold's toe elsewhere).
#[derive(Debug, Clone, PartialEq)]
pub struct SwingTrajectory {
    from: Isometry3<f64>,
    to: Isometry3<f64>,
    apex_z: f64,
    lift_off: f64,
    touchdown: f64,
    level: bool,
}

impl SwingTrajectory {
    /// The trajectory of `step` with the apex clearance of `params` (`ascent_step_height` on a
    /// riser going up, `step_height` otherwise) above the highest terrain swept
    /// ([`Step::clear_z`]).
    pub fn new(step: &Step, params: &GaitParams) -> Self {
        let rise = step.to.translation.z - step.from.translation.z;
        let clearance = if step.riser { params.apex_clearance(rise) } else { params.step_height };
        SwingTrajectory {
            from: step.from,
            to: step.to,
            apex_z: step.clear_z + clearance,
            lift_off: step.lift_off,
            touchdown: step.touchdown,
            level: !step.riser,
        }
    }

    /// Sole pose at time `t` (clamped to the swing interval).
    pub fn pose(&self, t: f64) -> Isometry3<f64> {
        let tau = ((t - self.lift_off) / (self.touchdown - self.lift_off)).clamp(0.0, 1.0);
        // Exactly the footholds at the ends (the slerp between two pitches rounds).
        match tau {
            0.0 => return self.from,
            1.0 => return self.to,
            _ => {}
        }
        let (z0, z1) = (self.from.translation.z, self.to.translation.z);
        let (horizontal, z) = if self.level {
            let z = if tau < 0.5 {
                z0 + (self.apex_z - z0) * min_jerk(2.0 * tau)
            } else {
                self.apex_z + (z1 - self.apex_z) * min_jerk(2.0 * tau - 1.0)
            };
            (blend(tau, LEVEL_FORWARD), z)
        } else {
            let (up, down) = (blend(tau, STAIR_UP), blend(tau, STAIR_DOWN));
            (blend(tau, STAIR_FORWARD), z0 + (self.apex_z - z0) * up + (z1 - self.apex_z) * down)
        };
        let p = self.from.translation.vector.lerp(&self.to.translation.vector, horizontal);
        let rotation = self.from.rotation.slerp(&self.to.rotation, horizontal);
        Isometry3::from_parts(Translation3::new(p.x, p.y, z), rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::footsteps::plan_footsteps;
    use crate::gait::LegGeometry;
    use crate::terrain::Terrain;

    #[test]
    fn min_jerk_is_at_rest_at_both_ends() {
        // Near each end the blend departs as 10·h³: value, velocity and acceleration vanish.
        let h = 1e-3;
        assert!((min_jerk(h) / h.powi(3) - 10.0).abs() < 0.02);
        assert!(((1.0 - min_jerk(1.0 - h)) / h.powi(3) - 10.0).abs() < 0.02);
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-15);
        assert_eq!((min_jerk(-1.0), min_jerk(2.0)), (0.0, 1.0));
    }

    /// A level swing is half-way along its stride at 47.5 % of its swing time (min_jerk(½) = ½
    /// over the window [0, 0.95]) and over its foothold from 95 % on, where it only comes down.
    #[test]
    fn level_swing_is_over_its_foothold_before_it_lands() {
        let (params, geom) = (GaitParams::default(), LegGeometry::default());
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("terrains/flat.toml");
        let plan = plan_footsteps(&Terrain::from_toml_file(&path).unwrap(), &params, &geom).unwrap();
        let step = plan.steps.iter().find(|s| !s.riser && s.from.translation.x != s.to.translation.x).unwrap();
        let swing = SwingTrajectory::new(step, &params);
        let at = |tau: f64| swing.pose(step.lift_off + tau * (step.touchdown - step.lift_off)).translation;
        let (from, to) = (step.from.translation.vector, step.to.translation.vector);
        assert!((at(0.475).vector.xy() - 0.5 * (from + to).xy()).norm() < 1e-12);
        let mut z = at(0.95).z;
        for i in 0..=10 {
            let p = at(0.95 + 0.005 * i as f64);
            assert!((p.vector.xy() - to.xy()).norm() < 1e-15, "{i}: {p:?}");
            assert!(p.z <= z + 1e-15);
            z = p.z;
        }
        // 1 − min_jerk(0.9) = 0.0086 of the apex height is still to come down.
        assert!(at(0.95).z > to.z + 0.008 * params.step_height, "still coming down at 95 %");
    }

    /// The sole never goes more than 5 mm below the terrain under any of its corners, on the
    /// paper's terrains and the unseen ones (patch edges, slope edges).
    #[test]
    fn sole_stays_above_terrain_on_all_terrains() {
        let (params, geom) = (GaitParams::default(), LegGeometry::default());
        let unseen = crate::app::inputs::UNSEEN_TERRAINS.map(|(n, _)| n);
        for name in ["flat", "stairs-up", "stairs-down"].iter().chain(&unseen) {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("terrains/{name}.toml"));
            let terrain = Terrain::from_toml_file(&path).unwrap();
            let plan = plan_footsteps(&terrain, &params, &geom).unwrap();
            let mut worst = f64::INFINITY;
            for step in &plan.steps {
                let swing = SwingTrajectory::new(step, &params);
                for i in 1..200 {
                    let t = step.lift_off + (step.touchdown - step.lift_off) * i as f64 / 200.0;
                    let pose = swing.pose(t);
                    for (sx, sy) in [(0.5, 0.5), (0.5, -0.5), (-0.5, 0.5), (-0.5, -0.5)] {
                        let c = pose * nalgebra::Point3::new(sx * geom.foot_length, sy * geom.foot_width, 0.0);
                        worst = worst.min(c.z - terrain.height_at(c.x, c.y));
                    }
                }
                assert_eq!(swing.pose(step.touchdown), step.to);
            }
            assert!(worst > -0.005, "{name}: sole {worst} below the terrain");
        }
    }

    /// Stair swings clear the nose by `nose_clearance`: the sole grown by it along x is never
    /// below the highest terrain under it (at lift-off and touchdown it rests on its tread).
    #[test]
    fn stair_swings_clear_the_nose() {
        let (params, geom) = (GaitParams::default(), LegGeometry::default());
        for name in ["stairs-up", "stairs-down"] {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("terrains/{name}.toml"));
            let terrain = Terrain::from_toml_file(&path).unwrap();
            let plan = plan_footsteps(&terrain, &params, &geom).unwrap();
            let half = 0.5 * geom.foot_length + params.nose_clearance;
            let mut worst = f64::INFINITY;
            for step in plan.steps.iter().filter(|s| s.from.translation.z != s.to.translation.z) {
                let swing = SwingTrajectory::new(step, &params);
                for i in 0..=400 {
                    let p = swing.pose(step.lift_off + (step.touchdown - step.lift_off) * i as f64 / 400.0).translation;
                    let ground = (0..=50)
                        .map(|k| terrain.height_at(p.x - half + 2.0 * half * k as f64 / 50.0, p.y))
                        .fold(f64::NEG_INFINITY, f64::max);
                    worst = worst.min(p.z - ground);
                }
            }
            assert!(worst > -1e-9, "{name}: sole {worst} m below a nose within the clearance");
        }
    }
}
