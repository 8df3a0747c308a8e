//! Numeric inverse kinematics of any six-joint leg: damped least squares on the model's own
//! chain from the base to the sole.
//!
//! The closed form of [`super::ik`] needs the three hip axes to meet at one point and the two
//! ankle axes at another; real legs often break that (the G1's hip axes are centimetres apart,
//! the iCub's ankle is offset). This solver needs nothing of the chain but six revolute joints:
//! it iterates Δq = (JᵀJ + λ²I)⁻¹ Jᵀ e on the sole's 6-D pose error e (position, and the
//! rotation vector of R* Rᵀ), with the Levenberg–Marquardt rule for λ (÷10 after a step that
//! lowers |e|, ×10 and retry after one that does not), so it is robust far from the solution
//! and converges quadratically near it (to |e| < 1e-12, far inside the 1e-9 the tests ask).
//! Warm-started from the last solution, as a gait asks for one pose a millisecond, it takes one
//! to three iterations.
//!
//! The answer keeps the warm start's branch (a knee bent forward stays bent forward); the
//! refusals are today's: a target beyond the chain's reach ([`IkError::OutOfReach`]), a
//! solution outside a joint's position limits ([`IkError::JointLimit`] naming it), and, which
//! the closed form cannot meet, a target the iteration does not reach ([`IkError::NoSolution`]).

use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};

use super::IkError;
use crate::model::Model;
use crate::robot::{Leg, LegRole};

/// Iterations before a target counts as unreachable.
const MAX_ITERATIONS: usize = 200;
/// Pose error (m, rad) at which the solver stops.
const TOLERANCE: f64 = 1e-12;
/// A knee this close to straight (rad) when the iteration stops short means out of reach.
const STRAIGHT_KNEE_RAD: f64 = 1e-2;

/// One leg's chain, taken from the model (an immutable model: build once, solve often).
#[derive(Clone, Debug, PartialEq)]
pub struct LegChain {
    /// Each joint's placement in its parent's frame and its axis, base first.
    joints: [(Isometry3<f64>, Vector3<f64>); 6],
    /// The sole frame in the foot link's frame: at the sole centre, oriented as the base at the
    /// zero pose, so a flat foot under an upright base has the base's rotation.
    sole: Isometry3<f64>,
    /// For each role ([`crate::robot::LegRole::ALL`] order), the joint's place in the chain.
    chain_of_role: [usize; 6],
    /// Names and position limits, in chain order.
    names: [String; 6],
    limits: [(f64, f64); 6],
    /// Upper bound on the first joint's distance to the sole: the sum of the chain's segments.
    reach: f64,
}

impl LegChain {
    /// The chain of `leg` (a leg of [`crate::robot::RobotMap::find`] on `model`).
    pub fn new(model: &Model, leg: &Leg) -> LegChain {
        let chain = crate::robot::map::chain(model, leg.foot.link);
        let joint = |k: usize| {
            let j = chain[k];
            (model.links[j + 1].placement.to_isometry(), model.joints[j].axis.into_inner())
        };
        let joints: [(Isometry3<f64>, Vector3<f64>); 6] = std::array::from_fn(joint);
        let chain_of_role = leg.joints.map(|m| chain.iter().position(|&j| j == m.joint).unwrap_or(0));
        let names = std::array::from_fn(|k| model.joints[chain[k]].name.clone());
        let limits =
            std::array::from_fn(|k| (model.joints[chain[k]].limits.lower, model.joints[chain[k]].limits.upper));
        // At the zero pose with the base at the origin, the foot link's rotation is the chain's
        // fixed rotations; the sole frame undoes it.
        let mut pose = Isometry3::identity();
        let mut origins = Vec::with_capacity(7);
        for (placement, _) in &joints {
            pose *= placement;
            origins.push(pose.translation.vector);
        }
        let center = Translation3::from(leg.foot.sole.center.coords);
        let sole = Isometry3::from_parts(center, pose.rotation.inverse());
        origins.push((pose * leg.foot.sole.center).coords);
        let reach = origins.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        LegChain { joints, sole, chain_of_role, names, limits, reach }
    }

    /// World pose of the sole for base pose `base` and leg angles `q` (role order).
    pub fn sole_pose(&self, base: &Isometry3<f64>, q: &[f64; 6]) -> Isometry3<f64> {
        self.forward(base, &self.to_chain(q)).0
    }

    /// Leg angles (role order) that put the sole at `sole` with the base at `base` (world
    /// poses), iterating from `warm` (role order; the last solution, or a bent-knee posture).
    ///
    /// # Errors
    /// [`IkError::OutOfReach`] if the sole is beyond the chain's reach (or the iteration stops
    /// short of it with the knee straight), [`IkError::NoSolution`]
    /// if the iteration does not reach the target, [`IkError::JointLimit`] naming the first
    /// joint of the solution outside its limits.
    pub fn solve(&self, base: &Isometry3<f64>, sole: &Isometry3<f64>, warm: &[f64; 6]) -> Result<[f64; 6], IkError> {
        let q = self.iterate(base, sole, warm)?;
        for (k, (&value, &(lo, hi))) in q.iter().zip(&self.limits).enumerate() {
            if !(lo..=hi).contains(&value) {
                return Err(IkError::JointLimit { joint: self.names[k].clone(), value, lo, hi });
            }
        }
        Ok(self.chain_of_role.map(|k| q[k]))
    }

    /// [`Self::solve`] without the joint limits: what a planner asks to see how far past a limit
    /// a pose would take a joint.
    pub fn solve_unlimited(
        &self,
        base: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        warm: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        let q = self.iterate(base, sole, warm)?;
        Ok(self.chain_of_role.map(|k| q[k]))
    }

    /// The Levenberg–Marquardt iteration: chain angles with the sole at `sole`, or why not.
    fn iterate(&self, base: &Isometry3<f64>, sole: &Isometry3<f64>, warm: &[f64; 6]) -> Result<[f64; 6], IkError> {
        let first = base * nalgebra::Point3::from(self.joints[0].0.translation.vector);
        let distance = (sole.translation.vector - first.coords).norm();
        if distance > self.reach {
            return Err(IkError::OutOfReach { distance, max: self.reach });
        }
        let mut q = self.to_chain(warm);
        let (pose, mut jacobian) = self.forward(base, &q);
        let mut e = pose_error(sole, &pose);
        let mut lambda = 1e-3;
        for _ in 0..MAX_ITERATIONS {
            if e.norm() < TOLERANCE {
                break;
            }
            let jt = jacobian.transpose();
            let normal = jt * jacobian + Matrix6::identity() * (lambda * lambda);
            let Some(step) = normal.lu().solve(&(jt * e)) else { break };
            let trial: [f64; 6] = std::array::from_fn(|k| q[k] + step[k]);
            let (trial_pose, trial_jacobian) = self.forward(base, &trial);
            let trial_e = pose_error(sole, &trial_pose);
            if trial_e.norm() < e.norm() {
                (q, jacobian, e) = (trial, trial_jacobian, trial_e);
                lambda = (lambda * 0.1).max(1e-12);
            } else if step.norm() < TOLERANCE {
                break;
            } else {
                lambda *= 10.0;
            }
        }
        let residual = e.norm();
        if residual.is_nan() || residual >= 1e-9 {
            // Stopped with the knee straight: the target is past the leg's reach in its
            // direction (the segments' sum above is only a bound), so say that.
            if q[self.chain_of_role[LegRole::Knee as usize]].abs() < STRAIGHT_KNEE_RAD {
                let max = (self.forward(base, &q).0.translation.vector - first.coords).norm();
                return Err(IkError::OutOfReach { distance, max });
            }
            return Err(IkError::NoSolution { residual });
        }
        Ok(q)
    }

    fn to_chain(&self, q: &[f64; 6]) -> [f64; 6] {
        let mut c = [0.0; 6];
        for (role, &k) in self.chain_of_role.iter().enumerate() {
            c[k] = q[role];
        }
        c
    }

    /// Sole pose and the 6 × 6 Jacobian (linear rows first, world frame) at chain angles `q`.
    fn forward(&self, base: &Isometry3<f64>, q: &[f64; 6]) -> (Isometry3<f64>, Matrix6<f64>) {
        let mut pose = *base;
        let mut axes = [(Vector3::zeros(), Vector3::zeros()); 6];
        for (k, ((placement, axis), &angle)) in self.joints.iter().zip(q).enumerate() {
            pose *= placement;
            let world_axis = pose.rotation * axis;
            axes[k] = (world_axis, pose.translation.vector);
            pose *= turn(axis, angle);
        }
        let sole = pose * self.sole;
        let p = sole.translation.vector;
        let mut jacobian = Matrix6::zeros();
        for (k, (w, o)) in axes.iter().enumerate() {
            jacobian.fixed_view_mut::<3, 1>(0, k).copy_from(&w.cross(&(p - o)));
            jacobian.fixed_view_mut::<3, 1>(3, k).copy_from(w);
        }
        (sole, jacobian)
    }
}

/// The turn by `angle` about the unit `axis`, from one `libm` sincos of the half angle (the
/// stabiliser solves two legs every control period; nalgebra's `from_scaled_axis` takes a norm
/// and glibc's sincos, which saves and restores the rounding mode).
#[inline]
fn turn(axis: &Vector3<f64>, angle: f64) -> UnitQuaternion<f64> {
    let (s, c) = libm::sincos(0.5 * angle);
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, axis.x * s, axis.y * s, axis.z * s))
}

/// The 6-D error from `pose` to `target`: position difference, then the rotation vector of
/// R_target R_poseᵀ (both in the world frame, as the Jacobian's columns).
fn pose_error(target: &Isometry3<f64>, pose: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - pose.translation.vector;
    let dr = rotation_vector(&(target.rotation * pose.rotation.inverse()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// The rotation vector of `q` by atan2, exact to rounding at small angles (the acos of
/// nalgebra's `scaled_axis` loses half the digits there: errors below 1e-8 rad read as noise).
pub(crate) fn rotation_vector(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = if q.w < 0.0 { (-q.w, -q.imag()) } else { (q.w, q.imag()) };
    let n = v.norm();
    if n == 0.0 {
        return Vector3::zeros();
    }
    v * (2.0 * n.atan2(w) / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::ik::{leg_fk, leg_ik};
    use crate::gait::{LegGeometry, Side};
    use crate::model::ModelOptions;
    use crate::robot::RobotMap;

    fn biped() -> (Model, RobotMap) {
        let model =
            Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/biped.urdf"), &ModelOptions::default())
                .unwrap();
        let map = RobotMap::find(&model).unwrap();
        (model, map)
    }

    #[test]
    fn on_the_biped_it_gives_the_closed_forms_angles() {
        let (model, map) = biped();
        let geom = LegGeometry::default();
        let torso = Isometry3::translation(0.01, -0.02, 0.26);
        for (leg, side) in map.legs.iter().zip([Side::Left, Side::Right]) {
            let chain = LegChain::new(&model, leg);
            let q = [0.1, -0.05, -0.5, 0.9, -0.35, 0.04];
            let sole = leg_fk(&geom, side, &torso, &q);
            // The model's sole frame is the closed form's, with the base where the torso is
            // (the biped's base is its torso).
            let ours = chain.sole_pose(&torso, &q);
            assert!((ours.translation.vector - sole.translation.vector).norm() < 1e-12, "{side:?}: {ours} vs {sole}");
            assert!(rotation_vector(&(ours.rotation * sole.rotation.inverse())).norm() < 1e-12);
            let closed = leg_ik(&geom, side, &torso, &sole).unwrap();
            let numeric = chain.solve(&torso, &sole, &[0.0, 0.0, -0.3, 0.6, -0.3, 0.0]).unwrap();
            for (a, b) in closed.iter().zip(&numeric) {
                assert!((a - b).abs() < 1e-9, "{side:?}: {closed:?} vs {numeric:?}");
            }
        }
    }

    #[test]
    fn refusals_name_the_reach_and_the_joint() {
        let (model, map) = biped();
        let chain = LegChain::new(&model, &map.legs[0]);
        let far = Isometry3::translation(0.0, 0.05, -1.0);
        assert!(matches!(chain.solve(&Isometry3::identity(), &far, &[0.0; 6]), Err(IkError::OutOfReach { .. })));
        // A knee bent backwards is outside the knee's limits [0, 2.3].
        let q = [0.0, 0.0, 0.5, -0.8, 0.3, 0.0];
        let sole = chain.sole_pose(&Isometry3::identity(), &q);
        match chain.solve(&Isometry3::identity(), &sole, &q.map(|x| x * 0.9)) {
            Err(IkError::JointLimit { joint, .. }) => assert_eq!(joint, "l_knee"),
            other => panic!("{other:?}"),
        }
    }
}
