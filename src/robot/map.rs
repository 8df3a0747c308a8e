//! The robot map: which joints are the paper's 12 leg joints and 6 arm joints, with their
//! roles, signs and the leg's sizes, found from the tree at the zero pose.
//!
//! Each leg is the chain from the base to a foot ([`find_feet`]); its six actuated joints get
//! their roles from their axes in the robot's frame (forward, left, up: the forward direction
//! from the knees, see [`find_feet`]), whatever their order, names and axis signs: the yaw
//! joint (axis nearest up) and the roll joint (nearest forward) above the knee are the hip's,
//! the three pitch joints (nearest left) are the hip pitch, the knee and the ankle pitch in
//! chain order, and the roll joint below the knee is the ankle roll. A joint's sign says
//! whether its axis points along (+1) or against (−1) the robot's axis of its role, so a
//! positive angle means the same motion on every robot.
//!
//! In each arm (the joints off the legs on one side, above the hips, along the chain to the
//! deepest of them) the shoulder is the joints within 30 % of the arm's reach from its first
//! joint: its pitch and roll joints are the shoulder pitch and roll, and the first pitch joint
//! past it is the elbow. An arm without them (Talos's shoulder turns about up and forward
//! only, at its zero pose) leaves the robot without mapped arms: every arm joint is then held,
//! as on a robot without arms. Every other actuated joint (waist, head, wrists, shoulder yaw,
//! grippers) is held at its posture.

use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

use super::feet::{find_feet, Foot};
use super::RobotError;
use crate::algorithm::forward_kinematics;
use crate::gait::Side;
use crate::model::{Data, Model};

/// The role of a leg joint, in the paper's order within a leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LegRole {
    /// Hip yaw (about up).
    HipYaw,
    /// Hip roll (about forward).
    HipRoll,
    /// Hip pitch (about left).
    HipPitch,
    /// Knee (about left).
    Knee,
    /// Ankle pitch (about left).
    AnklePitch,
    /// Ankle roll (about forward).
    AnkleRoll,
}

impl LegRole {
    /// The six roles in the paper's order.
    pub const ALL: [LegRole; 6] =
        [LegRole::HipYaw, LegRole::HipRoll, LegRole::HipPitch, LegRole::Knee, LegRole::AnklePitch, LegRole::AnkleRoll];
}

/// The role of an arm joint, in the paper's order within an arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmRole {
    /// Shoulder pitch (about left).
    ShoulderPitch,
    /// Shoulder roll (about forward).
    ShoulderRoll,
    /// Elbow (about left).
    Elbow,
}

impl ArmRole {
    /// The three roles in the paper's order.
    pub const ALL: [ArmRole; 3] = [ArmRole::ShoulderPitch, ArmRole::ShoulderRoll, ArmRole::Elbow];
}

/// The robot's axis a joint turns about, from its axis at the zero pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Turn {
    Yaw,
    Roll,
    Pitch,
}

/// One mapped joint: its index in the model and its sign.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mapped {
    /// Index of the actuated joint.
    pub joint: usize,
    /// +1 when the joint's axis points along the robot's axis of its role, else −1.
    pub sign: f64,
}

/// A leg.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// Which leg.
    pub side: Side,
    /// The joints in [`LegRole::ALL`] order.
    pub joints: [Mapped; 6],
    /// Its foot.
    pub foot: Foot,
    /// Hip-pitch axis to knee axis (m).
    pub thigh: f64,
    /// Knee axis to ankle-pitch axis (m).
    pub shank: f64,
    /// Ankle-pitch axis to the sole, along up (m).
    pub sole_depth: f64,
    /// Hip-pitch axis to the sole, along up, at the zero pose (m).
    pub length: f64,
    /// Hip-pitch joint position in the base frame at the zero pose (m).
    pub hip: Vector3<f64>,
}

/// An arm.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// Which arm.
    pub side: Side,
    /// The joints in [`ArmRole::ALL`] order.
    pub joints: [Mapped; 3],
}

/// The robot map.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotMap {
    /// Left leg, right leg.
    pub legs: [Leg; 2],
    /// Left arm, right arm; `None` for a robot without arms the map can find.
    pub arms: Option<[Arm; 2]>,
    /// Every other actuated joint, held at its posture.
    pub held: Vec<usize>,
    /// Whether the robot faces +x of its base frame (else −x).
    pub faces_plus_x: bool,
    /// Distance between the hip-pitch joints (m).
    pub hip_width: f64,
}

impl RobotMap {
    /// The map of `model`: found from its tree (see the module docs), with the roles of its
    /// joint map in place of the found ones when it has one ([`Model::joint_map`]).
    pub fn find(model: &Model) -> Result<RobotMap, RobotError> {
        match &model.joint_map {
            Some(file) => RobotMap::with_overrides(model, file),
            None => RobotMap::from_tree(model),
        }
    }

    /// The map found from `model`'s tree alone.
    fn from_tree(model: &Model) -> Result<RobotMap, RobotError> {
        let (feet, faces_plus_x) = find_feet(model)?;
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &model.neutral_configuration());
        let poses = &data.omi;
        let forward = Vector3::x() * if faces_plus_x { 1.0 } else { -1.0 };
        let frame = Frame { forward, left: Vector3::z().cross(&forward), up: Vector3::z() };
        let [lf, rf] = feet;
        let legs = [leg(model, poses, &frame, lf)?, leg(model, poses, &frame, rf)?];
        let in_legs: Vec<usize> = legs.iter().flat_map(|l| l.joints.iter().map(|m| m.joint)).collect();
        let hip_width = (legs[0].hip - legs[1].hip).norm();
        let hip_z = legs[0].hip.z.max(legs[1].hip.z);
        let arms = [Side::Left, Side::Right].map(|side| arm(model, poses, &frame, side, &in_legs, hip_z, hip_width));
        let arms = match arms {
            [Some(l), Some(r)] => Some([l, r]),
            _ => None,
        };
        let mapped: Vec<usize> = in_legs
            .iter()
            .copied()
            .chain(arms.iter().flatten().flat_map(|a| a.joints.iter().map(|m| m.joint)))
            .collect();
        let held = (0..model.njoints()).filter(|j| !mapped.contains(j)).collect();
        Ok(RobotMap { legs, arms, held, faces_plus_x, hip_width })
    }

    /// The actuated joints in the paper's order: left leg, right leg (each in
    /// [`LegRole::ALL`] order), then left arm, right arm ([`ArmRole::ALL`]) when there are arms.
    pub fn paper_order(&self) -> Vec<usize> {
        let legs = self.legs.iter().flat_map(|l| l.joints.iter().map(|m| m.joint));
        let arms = self.arms.iter().flatten().flat_map(|a| a.joints.iter().map(|m| m.joint));
        legs.chain(arms).collect()
    }
}

/// The robot's axes in the world at the zero pose.
struct Frame {
    forward: Vector3<f64>,
    left: Vector3<f64>,
    up: Vector3<f64>,
}

impl Frame {
    /// The role class and sign of a world axis: the robot axis it is nearest.
    fn turn(&self, axis: &Vector3<f64>) -> (Turn, f64) {
        let parts = [
            (Turn::Yaw, axis.dot(&self.up)),
            (Turn::Roll, axis.dot(&self.forward)),
            (Turn::Pitch, axis.dot(&self.left)),
        ];
        let (turn, c) = parts.into_iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap_or((Turn::Pitch, 1.0));
        (turn, c.signum())
    }
}

/// The chain of actuated joints from the base to `link`, base first.
pub(crate) fn chain(model: &Model, link: usize) -> Vec<usize> {
    let mut joints = Vec::new();
    let mut l = link;
    while let Some(parent) = model.links[l].parent {
        joints.push(l - 1);
        l = parent;
    }
    joints.reverse();
    joints
}

/// A joint's world axis and position at the zero pose.
fn axis_at(model: &Model, poses: &[Isometry3<f64>], joint: usize) -> (Vector3<f64>, Vector3<f64>) {
    let pose = &poses[joint + 1];
    (pose.rotation * model.joints[joint].axis.into_inner(), pose.translation.vector)
}

fn leg(model: &Model, poses: &[Isometry3<f64>], frame: &Frame, foot: Foot) -> Result<Leg, RobotError> {
    let joints = chain(model, foot.link);
    let side = foot.side;
    let describe = |joints: &[usize]| -> String {
        joints
            .iter()
            .map(|&j| {
                let (turn, _) = frame.turn(&axis_at(model, poses, j).0);
                format!("{} ({turn:?})", model.joints[j].name)
                    .to_lowercase()
                    .replace("(yaw)", "(yaw axis)")
                    .replace("(roll)", "(roll axis)")
                    .replace("(pitch)", "(pitch axis)")
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let refuse = |problem: String| RobotError::Leg { robot: model.name.clone(), side, problem };
    if joints.len() != 6 {
        return Err(refuse(format!(
            "{} actuated joint(s) from the base to foot `{}` ({}); a leg needs six (hip yaw, roll, pitch, knee, ankle pitch, roll)",
            joints.len(),
            model.links[foot.link].name,
            describe(&joints)
        )));
    }
    let turns: Vec<(Turn, f64)> = joints.iter().map(|&j| frame.turn(&axis_at(model, poses, j).0)).collect();
    let of = |t: Turn| -> Vec<usize> { (0..6).filter(|&i| turns[i].0 == t).collect() };
    let (yaw, roll, pitch) = (of(Turn::Yaw), of(Turn::Roll), of(Turn::Pitch));
    let wrong = || {
        refuse(format!(
            "its joints {} are not one yaw, two roll and three pitch axes with the knee between the hip and the ankle",
            describe(&joints)
        ))
    };
    let ([y], [r1, r2], [p1, k, p3]) = (&yaw[..], &roll[..], &pitch[..]) else { return Err(wrong()) };
    if !(*y < *k && *r1 < *k && *k < *r2 && *p1 < *k) {
        return Err(wrong());
    }
    let mapped = |i: usize| Mapped { joint: joints[i], sign: turns[i].1 };
    let at = |i: usize| axis_at(model, poses, joints[i]).1;
    let (hip, knee, ankle) = (at(*p1), at(*k), at(*p3));
    let sole = poses[foot.link] * foot.sole.center;
    Ok(Leg {
        side,
        joints: [mapped(*y), mapped(*r1), mapped(*p1), mapped(*k), mapped(*p3), mapped(*r2)],
        thigh: (knee - hip).norm(),
        shank: (ankle - knee).norm(),
        sole_depth: (ankle - sole.coords).dot(&frame.up),
        length: (hip - sole.coords).dot(&frame.up),
        hip,
        foot,
    })
}

/// The arm of `side`: the joints off the legs whose subtree lies on that side above the hips.
fn arm(
    model: &Model,
    poses: &[Isometry3<f64>],
    frame: &Frame,
    side: Side,
    in_legs: &[usize],
    hip_z: f64,
    hip_width: f64,
) -> Option<Arm> {
    let lateral = |j: usize| axis_at(model, poses, j).1.dot(&frame.left) * side.sign();
    let candidates: Vec<usize> = (0..model.njoints())
        .filter(|j| !in_legs.contains(j))
        .filter(|&j| lateral(j) > 0.5 * hip_width && axis_at(model, poses, j).1.z > hip_z)
        .collect();
    // The arm's chain: from its topmost candidate to its deepest one (the hand's side).
    let deepest = *candidates.iter().max_by_key(|&&j| chain(model, j + 1).len())?;
    let arm_chain: Vec<usize> = chain(model, deepest + 1).into_iter().filter(|j| candidates.contains(j)).collect();
    let turn = |j: usize| frame.turn(&axis_at(model, poses, j).0);
    let at = |j: usize| axis_at(model, poses, j).1;
    // The shoulder: the chain's joints within 30 % of the arm's reach from its first joint.
    let (first, last) = (*arm_chain.first()?, *arm_chain.last()?);
    let reach = (at(last) - at(first)).norm();
    let near = |j: usize| (at(j) - at(first)).norm() <= 0.3 * reach;
    let shoulder = |t: Turn| arm_chain.iter().copied().take_while(|&j| near(j)).find(|&j| turn(j).0 == t);
    let (pitch, roll) = (shoulder(Turn::Pitch)?, shoulder(Turn::Roll)?);
    let elbow = arm_chain.iter().copied().find(|&j| !near(j) && turn(j).0 == Turn::Pitch)?;
    let mapped = |j: usize| Mapped { joint: j, sign: turn(j).1 };
    Some(Arm { side, joints: [mapped(pitch), mapped(roll), mapped(elbow)] })
}

/// A joint map file (`--joint-map FILE.toml`): any role of any leg or arm named by joint; the
/// roles not named are the ones found. `gaitlab model --write-joint-map FILE` writes the
/// found map in this format, every role filled, for editing:
///
/// ```toml
/// [legs.left]
/// hip_yaw = "l_hip_yaw"
/// knee = "l_knee"
/// [arms.right]
/// elbow = "r_elbow"
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointMapFile {
    /// Leg roles by side.
    #[serde(default)]
    pub legs: Sides<LegRoles>,
    /// Arm roles by side.
    #[serde(default)]
    pub arms: Sides<ArmRoles>,
}

/// Something per side.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sides<T> {
    /// The left one.
    pub left: Option<T>,
    /// The right one.
    pub right: Option<T>,
}

/// A leg's joints by role (names).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegRoles {
    /// Hip yaw.
    pub hip_yaw: Option<String>,
    /// Hip roll.
    pub hip_roll: Option<String>,
    /// Hip pitch.
    pub hip_pitch: Option<String>,
    /// Knee.
    pub knee: Option<String>,
    /// Ankle pitch.
    pub ankle_pitch: Option<String>,
    /// Ankle roll.
    pub ankle_roll: Option<String>,
}

/// An arm's joints by role (names).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmRoles {
    /// Shoulder pitch.
    pub shoulder_pitch: Option<String>,
    /// Shoulder roll.
    pub shoulder_roll: Option<String>,
    /// Elbow.
    pub elbow: Option<String>,
}

impl LegRoles {
    fn slots(&self) -> [(&'static str, &Option<String>); 6] {
        [
            ("hip_yaw", &self.hip_yaw),
            ("hip_roll", &self.hip_roll),
            ("hip_pitch", &self.hip_pitch),
            ("knee", &self.knee),
            ("ankle_pitch", &self.ankle_pitch),
            ("ankle_roll", &self.ankle_roll),
        ]
    }
}

impl ArmRoles {
    fn slots(&self) -> [(&'static str, &Option<String>); 3] {
        [("shoulder_pitch", &self.shoulder_pitch), ("shoulder_roll", &self.shoulder_roll), ("elbow", &self.elbow)]
    }
}

/// The robot axis of each leg role ([`LegRole::ALL`] order) and arm role ([`ArmRole::ALL`]).
const LEG_TURNS: [Turn; 6] = [Turn::Yaw, Turn::Roll, Turn::Pitch, Turn::Pitch, Turn::Pitch, Turn::Roll];
const ARM_TURNS: [Turn; 3] = [Turn::Pitch, Turn::Roll, Turn::Pitch];

impl RobotMap {
    /// The map of `model` with the roles `file` names in place of the found ones. A robot
    /// whose arms were not found gets them when `file` names all three roles of both.
    ///
    /// # Errors
    /// What [`RobotMap::find`] refuses, a joint the model does not have, or a joint given
    /// two roles.
    pub fn with_overrides(model: &Model, file: &JointMapFile) -> Result<RobotMap, RobotError> {
        let mut map = RobotMap::from_tree(model)?;
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &model.neutral_configuration());
        let forward = Vector3::x() * if map.faces_plus_x { 1.0 } else { -1.0 };
        let frame = Frame { forward, left: Vector3::z().cross(&forward), up: Vector3::z() };
        let bad = |problem: String| RobotError::JointMap { robot: model.name.clone(), problem };
        let mapped = |name: &str, turn: Turn| -> Result<Mapped, RobotError> {
            let joint = model.joint_index(name).ok_or_else(|| bad(format!("no joint `{name}` in the model")))?;
            let axis = axis_at(model, &data.omi, joint).0;
            let along = match turn {
                Turn::Yaw => frame.up,
                Turn::Roll => frame.forward,
                Turn::Pitch => frame.left,
            };
            Ok(Mapped { joint, sign: if axis.dot(&along) < 0.0 { -1.0 } else { 1.0 } })
        };
        for (leg, roles) in map.legs.iter_mut().zip([&file.legs.left, &file.legs.right]) {
            for (i, (_, name)) in roles.iter().flat_map(LegRoles::slots).enumerate() {
                if let Some(name) = name {
                    leg.joints[i] = mapped(name, LEG_TURNS[i])?;
                }
            }
        }
        let arm_files = [&file.arms.left, &file.arms.right];
        let complete = arm_files.iter().all(|a| a.as_ref().is_some_and(|r| r.slots().iter().all(|(_, n)| n.is_some())));
        if map.arms.is_none() && complete {
            let placeholder = Mapped { joint: 0, sign: 1.0 };
            map.arms = Some([Side::Left, Side::Right].map(|side| Arm { side, joints: [placeholder; 3] }));
        }
        if let Some(arms) = map.arms.as_mut() {
            for (arm, roles) in arms.iter_mut().zip(arm_files) {
                for (i, (_, name)) in roles.iter().flat_map(ArmRoles::slots).enumerate() {
                    if let Some(name) = name {
                        arm.joints[i] = mapped(name, ARM_TURNS[i])?;
                    }
                }
            }
        } else if arm_files.iter().any(|a| a.is_some()) {
            return Err(bad(
                "the robot's arms were not found: a joint map must name all three roles of both arms".to_owned()
            ));
        }
        // One role a joint.
        let mut seen: Vec<(usize, String)> = Vec::new();
        let legs = map.legs.iter().flat_map(|l| {
            LegRole::ALL.iter().zip(&l.joints).map(move |(r, m)| (format!("{:?} {r:?}", l.side), m.joint))
        });
        let arms = map.arms.iter().flatten().flat_map(|a| {
            ArmRole::ALL.iter().zip(&a.joints).map(move |(r, m)| (format!("{:?} {r:?}", a.side), m.joint))
        });
        for (role, joint) in legs.chain(arms) {
            if let Some((_, first)) = seen.iter().find(|(j, _)| *j == joint) {
                return Err(bad(format!(
                    "joint `{}` is given two roles: {first} and {role}",
                    model.joints[joint].name
                )));
            }
            seen.push((joint, role));
        }
        map.held = (0..model.njoints()).filter(|j| !seen.iter().any(|(s, _)| s == j)).collect();
        Ok(map)
    }

    /// This map as a joint map file, every role named.
    pub fn to_file(&self, model: &Model) -> JointMapFile {
        let name = |m: &Mapped| Some(model.joints[m.joint].name.clone());
        let leg = |l: &Leg| LegRoles {
            hip_yaw: name(&l.joints[0]),
            hip_roll: name(&l.joints[1]),
            hip_pitch: name(&l.joints[2]),
            knee: name(&l.joints[3]),
            ankle_pitch: name(&l.joints[4]),
            ankle_roll: name(&l.joints[5]),
        };
        let arm = |a: &Arm| ArmRoles {
            shoulder_pitch: name(&a.joints[0]),
            shoulder_roll: name(&a.joints[1]),
            elbow: name(&a.joints[2]),
        };
        JointMapFile {
            legs: Sides { left: Some(leg(&self.legs[0])), right: Some(leg(&self.legs[1])) },
            arms: match &self.arms {
                Some([l, r]) => Sides { left: Some(arm(l)), right: Some(arm(r)) },
                None => Sides::default(),
            },
        }
    }
}
