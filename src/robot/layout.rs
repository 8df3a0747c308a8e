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
//! [`LegRole::ALL`]: super::LegRole::ALL
//! [`ArmRole::ALL`]: super::ArmRole::ALL

use super::{Mapped, RobotError, RobotMap};
use crate::control::NUM_JOINTS;
use crate::model::Model;

/// The paper's 18 joints on a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLayout {
    /// For each paper joint, the model joint and its sign.
    pub paper: [Mapped; NUM_JOINTS],
    /// Actuated joints outside the 18 (waist, head, wrists …), held at their posture.
    pub held: Vec<usize>,
    identity: bool,
}

impl JointLayout {
    /// The layout of `map` on `model`; a robot whose arms the map did not find has no paper
    /// layout yet (the controllers drive six arm joints).
    pub fn of(model: &Model, map: &RobotMap) -> Result<JointLayout, RobotError> {
        let order = map.paper_order();
        let signs = map
            .legs
            .iter()
            .flat_map(|l| l.joints.map(|m| m.sign))
            .chain(map.arms.iter().flatten().flat_map(|a| a.joints.map(|m| m.sign)));
        let mapped: Vec<Mapped> = order.iter().zip(signs).map(|(&joint, sign)| Mapped { joint, sign }).collect();
        let paper: [Mapped; NUM_JOINTS] = mapped.try_into().map_err(|_| RobotError::NoArms {
            robot: model.name.clone(),
            problem: "its arms (shoulder pitch, shoulder roll, elbow) were not found; name them with a joint map"
                .to_owned(),
        })?;
        let identity =
            model.njoints() == NUM_JOINTS && paper.iter().enumerate().all(|(k, m)| m.joint == k && m.sign == 1.0);
        Ok(JointLayout { paper, held: map.held.clone(), identity })
    }

    /// The layout of `model`'s found map.
    pub fn find(model: &Model) -> Result<JointLayout, RobotError> {
        JointLayout::of(model, &RobotMap::find(model)?)
    }

    /// Whether the model's joints are the paper's, in order, with the paper's signs.
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// The effort limits (N·m) of the paper's joints, in its order: what the controllers
    /// saturate at.
    pub fn efforts(&self, model: &Model) -> Vec<f64> {
        self.paper.iter().map(|m| model.joints[m.joint].limits.effort).collect()
    }

    /// The paper's joint values of the model's `joints` (joint order) into `paper`.
    pub fn to_paper(&self, joints: &[f64], paper: &mut [f64]) {
        for (p, m) in paper.iter_mut().zip(&self.paper) {
            *p = m.sign * joints[m.joint];
        }
    }

    /// The model's joint values of the paper's `paper` into `joints` (held joints untouched).
    pub fn to_model(&self, paper: &[f64], joints: &mut [f64]) {
        for (p, m) in paper.iter().zip(&self.paper) {
            joints[m.joint] = m.sign * p;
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

/// The names of the paper's joints in its order (what an episode's joint signals are in); a
/// robot without that layout gets its joints' in joint order.
pub fn paper_joint_names(model: &Model) -> Vec<&str> {
    match JointLayout::find(model) {
        Ok(layout) => layout.paper.iter().map(|m| model.joints[m.joint].name.as_str()).collect(),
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
        assert_eq!(layout.paper[3], Mapped { joint: 3, sign: -1.0 });
        let mut paper = [0.0; NUM_JOINTS];
        let joints: Vec<f64> = (0..18).map(|j| j as f64).collect();
        layout.to_paper(&joints, &mut paper);
        assert_eq!(paper[3], -3.0);
        let mut back = vec![0.0; 18];
        layout.to_model(&paper, &mut back);
        assert_eq!(back, joints);
    }
}
