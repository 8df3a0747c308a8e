//! The paper's joint order on a robot: which model joint (and with which sign) is each of the
//! 18 joints the gait, the stabiliser, the sensing and the controllers work with (left leg,
//! right leg, left arm, right arm, each in [`LegRole::ALL`] / [`ArmRole::ALL`] order), and which
//! actuated joints are held.
//!
//! The episode converts the plant's state into this order (joint k of the paper's state is
//! `sign_k · q[joint_k]`) before the sensors read it, and the controllers' torques back
//! (`τ[joint_k] = sign_k · τ_k`), so everything between works on the paper's joints whatever
//! the robot's names, order and axis signs. On the shipped biped the layout is the identity
//! and the episode skips both conversions: its numbers are bit for bit what they were.
//!
//! A robot whose map has no arms (Talos: its shoulders turn about up and forward only) has
//! none of the six arm joints: their entries are `None`, the plan's arm references are zero
//! ([`super::Walker`]), the paper's state reads zero for them and their torques go nowhere, so
//! the controllers keep the paper's structure and see no arm error; the robot's own arm joints
//! are held at their posture with the other held joints.
//!
//! [`LegRole::ALL`]: super::LegRole::ALL
//! [`ArmRole::ALL`]: super::ArmRole::ALL

use super::{Mapped, RobotError, RobotMap};
use crate::control::{NUM_JOINTS, NUM_LEG_JOINTS};
use crate::model::Model;

/// The paper's 18 joints on a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLayout {
    /// For each paper joint, the model joint and its sign (`None`: an arm joint of a robot
    /// without mapped arms).
    pub paper: [Option<Mapped>; NUM_JOINTS],
    /// Actuated joints outside the 18 (waist, head, wrists …), held at their posture.
    pub held: Vec<usize>,
    identity: bool,
}

impl JointLayout {
    /// The layout of `map` on `model` (its arms' entries `None` when the map has no arms).
    pub fn of(model: &Model, map: &RobotMap) -> JointLayout {
        let legs = map.legs.iter().flat_map(|l| l.joints);
        let arms = map.arms.iter().flatten().flat_map(|a| a.joints);
        let mut mapped = legs.chain(arms).map(Some);
        let paper: [Option<Mapped>; NUM_JOINTS] = std::array::from_fn(|_| mapped.next().flatten());
        let identity = model.njoints() == NUM_JOINTS
            && paper.iter().enumerate().all(|(k, m)| m.is_some_and(|m| m.joint == k && m.sign == 1.0));
        JointLayout { paper, held: map.held.clone(), identity }
    }

    /// Whether the robot has the paper's six arm joints.
    pub fn has_arms(&self) -> bool {
        self.paper[NUM_LEG_JOINTS..].iter().all(Option::is_some)
    }

    /// The layout of `model`'s found map.
    pub fn find(model: &Model) -> Result<JointLayout, RobotError> {
        Ok(JointLayout::of(model, &RobotMap::find(model)?))
    }

    /// Whether the model's joints are the paper's, in order, with the paper's signs.
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// The effort limits (N·m) of the paper's joints, in its order (`None` for a joint the
    /// robot does not have).
    pub fn efforts(&self, model: &Model) -> [Option<f64>; NUM_JOINTS] {
        self.paper.map(|m| m.map(|m| model.joints[m.joint].limits.effort))
    }

    /// The paper's joint values of the model's `joints` (joint order) into `paper` (zero for a
    /// joint the robot does not have).
    pub fn to_paper(&self, joints: &[f64], paper: &mut [f64]) {
        for (p, m) in paper.iter_mut().zip(&self.paper) {
            *p = m.map_or(0.0, |m| m.sign * joints[m.joint]);
        }
    }

    /// The model's joint values of the paper's `paper` into `joints` (held joints, and the
    /// paper's joints the robot does not have, untouched).
    pub fn to_model(&self, paper: &[f64], joints: &mut [f64]) {
        for (p, m) in paper.iter().zip(&self.paper) {
            if let Some(m) = m {
                joints[m.joint] = m.sign * p;
            }
        }
    }
}

/// The effort limits the controllers saturate at: the paper's 18 joints', in its order and in
/// the controllers' torque units ([`super::Walker::controller_efforts`]: on a robot of another
/// size, the biped's); a robot that cannot walk gets its joints' in joint order.
pub fn controller_efforts(model: &Model) -> Vec<f64> {
    match super::Walker::find(model) {
        Ok(walker) => walker.controller_efforts(model),
        Err(_) => model.joints.iter().map(|j| j.limits.effort).collect(),
    }
}

/// What a paper joint the robot does not have (an arm joint of a robot without mapped arms) is
/// called in an episode's joint signals.
const ABSENT: [&str; NUM_JOINTS] = [
    "none_left_hip_yaw",
    "none_left_hip_roll",
    "none_left_hip_pitch",
    "none_left_knee",
    "none_left_ankle_pitch",
    "none_left_ankle_roll",
    "none_right_hip_yaw",
    "none_right_hip_roll",
    "none_right_hip_pitch",
    "none_right_knee",
    "none_right_ankle_pitch",
    "none_right_ankle_roll",
    "none_left_shoulder_pitch",
    "none_left_shoulder_roll",
    "none_left_elbow",
    "none_right_shoulder_pitch",
    "none_right_shoulder_roll",
    "none_right_elbow",
];

/// The names of the paper's joints in its order (what an episode's joint signals are in); a
/// robot without that layout gets its joints' in joint order.
pub fn paper_joint_names(model: &Model) -> Vec<&str> {
    match JointLayout::find(model) {
        Ok(layout) => layout
            .paper
            .iter()
            .zip(ABSENT)
            .map(|(m, role)| m.map_or(role, |m| model.joints[m.joint].name.as_str()))
            .collect(),
        Err(_) => model.joint_names(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelOptions;

    #[test]
    fn the_shipped_biped_is_the_identity_and_a_reordered_one_is_not() {
        let text = crate::app::inputs::BIPED_URDF;
        let biped = Model::from_urdf_str(text, &ModelOptions::default()).unwrap();
        let layout = JointLayout::find(&biped).unwrap();
        assert!(layout.is_identity() && layout.held.is_empty());
        // The knee axis flipped: same robot, the knee's sign is −1.
        let flipped = text.replacen(
            r#"<joint name="l_knee" type="revolute">"#,
            r#"<joint name="l_knee" type="revolute"><!-- flipped -->"#,
            1,
        );
        let start = flipped.find("<!-- flipped -->").unwrap();
        let axis = start + flipped[start..].find(r#"<axis xyz="0 1 0"/>"#).unwrap();
        let flipped = format!("{}{}{}", &flipped[..axis], r#"<axis xyz="0 -1 0"/>"#, &flipped[axis + 20..]);
        let model = Model::from_urdf_str(&flipped, &ModelOptions::default()).unwrap();
        let layout = JointLayout::find(&model).unwrap();
        assert!(!layout.is_identity());
        assert_eq!(layout.paper[3], Some(Mapped { joint: 3, sign: -1.0 }));
        let mut paper = [0.0; NUM_JOINTS];
        let joints: Vec<f64> = (0..18).map(|j| j as f64).collect();
        layout.to_paper(&joints, &mut paper);
        assert_eq!(paper[3], -3.0);
        let mut back = vec![0.0; 18];
        layout.to_model(&paper, &mut back);
        assert_eq!(back, joints);
    }
}
