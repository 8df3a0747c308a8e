//! The legs a gait is planned for: their sizes ([`LegGeometry`]) and their kinematics, the
//! closed form of [`super::ik`] for the shipped biped (its hip axes and its ankle axes meet) or
//! the model's own chains ([`LegChain`]) for any other robot.
//!
//! Everything here is in the paper's convention: joint angles in [`crate::robot::LegRole::ALL`]
//! order with the paper's signs (joint k of a leg is `sign_k · q[joint_k]`, as
//! [`crate::robot::JointLayout`] converts the plant's state), and the torso frame facing the
//! walking direction (x forward, z up). A robot whose base frame faces −x has its base a half
//! turn about z from that torso frame; [`Legs::base_pose`] says where the base is.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::chain_ik::LegChain;
use super::geometry::{LegGeometry, Side};
use super::ik::{leg_fk, leg_ik, leg_ik_unlimited};
use super::IkError;
use crate::model::Model;
use crate::robot::RobotMap;

/// A robot's legs for planning and balance (immutable; the plan shares it with its episodes).
#[derive(Clone, Debug, PartialEq)]
pub struct Legs {
    geometry: LegGeometry,
    chains: Option<Box<Chains>>,
}

/// The model's leg chains with the paper's signs.
#[derive(Clone, Debug, PartialEq)]
struct Chains {
    /// Left, right.
    legs: [LegChain; 2],
    /// Per leg and role: paper angle = sign · model angle.
    signs: [[f64; 6]; 2],
    /// The base's rotation in the torso frame: identity, or a half turn about z.
    turn: UnitQuaternion<f64>,
}

/// A crouched leg (paper convention) to start the numeric IK from when nothing better is known.
pub const CROUCH: [f64; 6] = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];

impl Legs {
    /// The shipped biped's legs: [`LegGeometry::default`] and the closed-form IK.
    pub fn biped() -> Legs {
        Legs { geometry: LegGeometry::default(), chains: None }
    }

    /// Legs of geometry `geometry` solved in closed form (axes meeting as on the biped).
    pub fn closed(geometry: LegGeometry) -> Legs {
        Legs { geometry, chains: None }
    }

    /// The legs of `map` on `model`: the model's chains, and the sizes measured on them (hip
    /// width, thigh, shank, ankle above the sole and the sole of the left leg, whose mirror the
    /// right is; the whole body's CoM at the zero pose in the torso frame; per role the joint
    /// range both legs allow).
    pub fn of(model: &Model, map: &RobotMap) -> Legs {
        let [l, r] = &map.legs;
        let turn = if map.faces_plus_x {
            UnitQuaternion::identity()
        } else {
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        };
        let signs = map.legs.each_ref().map(|leg| leg.joints.map(|m| m.sign));
        let limits = std::array::from_fn(|k| {
            let range = |leg: &crate::robot::Leg| {
                let m = leg.joints[k];
                let lim = &model.joints[m.joint].limits;
                if m.sign > 0.0 {
                    (lim.lower, lim.upper)
                } else {
                    (-lim.upper, -lim.lower)
                }
            };
            let (a, b) = (range(l), range(r));
            (a.0.max(b.0), a.1.min(b.1))
        });
        let com = crate::algorithm::center_of_mass(
            model,
            &mut crate::model::Data::new(model),
            &model.neutral_configuration(),
        );
        let geometry = LegGeometry {
            hip_offset_y: 0.5 * map.hip_width,
            hip_height: turn.inverse_transform_vector(&l.hip).z,
            thigh: l.thigh,
            shank: l.shank,
            sole_depth: l.sole_depth,
            foot_length: l.foot.sole.length.min(r.foot.sole.length),
            foot_width: l.foot.sole.width.min(r.foot.sole.width),
            com_offset: turn.inverse_transform_vector(&com),
            leg_limits: limits,
        };
        let legs = [LegChain::new(model, l), LegChain::new(model, r)];
        Legs { geometry, chains: Some(Box::new(Chains { legs, signs, turn })) }
    }

    /// The same legs with the whole body's CoM at `com_offset` in the torso frame (the
    /// planner puts the torso at CoM − R·com_offset).
    pub fn with_com_offset(mut self, com_offset: Vector3<f64>) -> Legs {
        self.geometry.com_offset = com_offset;
        self
    }

    /// The legs' sizes.
    pub fn geometry(&self) -> &LegGeometry {
        &self.geometry
    }

    /// Whether these are the closed-form legs (the shipped biped's kind).
    pub fn is_closed_form(&self) -> bool {
        self.chains.is_none()
    }

    /// The base link's pose for torso pose `torso`.
    pub fn base_pose(&self, torso: &Isometry3<f64>) -> Isometry3<f64> {
        match &self.chains {
            Some(c) => torso * c.turn,
            None => *torso,
        }
    }

    /// The base's rotation in the torso frame (identity unless the robot faces −x).
    pub fn turn(&self) -> UnitQuaternion<f64> {
        self.chains.as_ref().map_or(UnitQuaternion::identity(), |c| c.turn)
    }

    /// Leg angles of `side` that put its sole at `sole` with the torso at `torso` (world
    /// poses), within the joint limits; the numeric IK starts from `warm` (the closed form
    /// ignores it).
    ///
    /// # Errors
    /// Out of reach, past a joint limit, or (numeric IK only) no convergence.
    pub fn ik(
        &self,
        side: Side,
        torso: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        warm: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        self.solve(side, torso, sole, warm, true)
    }

    /// [`Self::ik`] without the joint limits.
    pub fn ik_unlimited(
        &self,
        side: Side,
        torso: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        warm: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        self.solve(side, torso, sole, warm, false)
    }

    fn solve(
        &self,
        side: Side,
        torso: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        warm: &[f64; 6],
        limited: bool,
    ) -> Result<[f64; 6], IkError> {
        match &self.chains {
            None if limited => leg_ik(&self.geometry, side, torso, sole),
            None => leg_ik_unlimited(&self.geometry, torso, sole, side),
            Some(c) => c.solve(side, torso, sole, warm, limited),
        }
    }

    /// World pose of the sole of `side` for leg angles `q` and torso pose `torso`.
    pub fn fk(&self, side: Side, torso: &Isometry3<f64>, q: &[f64; 6]) -> Isometry3<f64> {
        match &self.chains {
            None => leg_fk(&self.geometry, side, torso, q),
            Some(c) => {
                let k = side_index(side);
                let model_q: [f64; 6] = std::array::from_fn(|i| c.signs[k][i] * q[i]);
                c.legs[k].sole_pose(&(torso * c.turn), &model_q) * c.turn.inverse()
            }
        }
    }
}

impl Chains {
    /// The chain's frames are the base's: its sole frame is oriented as the base at the zero
    /// pose, so the torso's sole target turns with the base.
    fn solve(
        &self,
        side: Side,
        torso: &Isometry3<f64>,
        sole: &Isometry3<f64>,
        warm: &[f64; 6],
        limited: bool,
    ) -> Result<[f64; 6], IkError> {
        let k = side_index(side);
        let signs = &self.signs[k];
        let warm: [f64; 6] = std::array::from_fn(|i| signs[i] * warm[i]);
        let (base, target) = (torso * self.turn, sole * self.turn);
        let chain = &self.legs[k];
        let q =
            if limited { chain.solve(&base, &target, &warm)? } else { chain.solve_unlimited(&base, &target, &warm)? };
        Ok(std::array::from_fn(|i| signs[i] * q[i]))
    }
}

fn side_index(side: Side) -> usize {
    usize::from(side == Side::Right)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelOptions;

    #[test]
    fn the_bipeds_chains_agree_with_its_closed_form() {
        let model = Model::from_urdf_str(crate::app::inputs::BIPED_URDF, &ModelOptions::default()).unwrap();
        let chains = Legs::of(&model, &RobotMap::find(&model).unwrap());
        let closed = Legs::biped();
        let g = chains.geometry();
        let d = closed.geometry();
        assert_eq!((g.thigh, g.shank, g.hip_offset_y, g.hip_height), (d.thigh, d.shank, d.hip_offset_y, 0.0));
        assert!((g.sole_depth - d.sole_depth).abs() < 1e-12);
        let torso = Isometry3::translation(0.02, 0.01, 0.2);
        for side in [Side::Left, Side::Right] {
            let q = [0.05, 0.03, -0.45, 0.85, -0.4, -0.03];
            let sole = closed.fk(side, &torso, &q);
            assert!((chains.fk(side, &torso, &q).translation.vector - sole.translation.vector).norm() < 1e-12);
            let numeric = chains.ik(side, &torso, &sole, &CROUCH).unwrap();
            assert!(numeric.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9), "{numeric:?}");
        }
    }
}
