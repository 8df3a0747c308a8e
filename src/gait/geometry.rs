//! Leg geometry of the OP3-class biped (the numbers of `assets/biped.urdf`) used by the IK and the planner.
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which leg (or foot, or arm).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// +y side.
    Left,
    /// −y side.
    Right,
}

impl Side {
    /// +1 for left, −1 for right: the sign of the side's y offsets.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// Index of this leg's first joint in the joint order (0 left, 6 right).
    pub fn leg_offset(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 6,
        }
    }
}

/// Names of the six leg joints in joint order, per side.
pub const LEG_JOINT_NAMES: [[&str; 6]; 2] = [
    ["l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll"],
    ["r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee", "r_ankle_pitch", "r_ankle_roll"],
];

/// Kinematic numbers of the legs and feet (immutable model for IK and planning).
#[derive(Debug, Clone, PartialEq)]
pub struct LegGeometry {
    /// |y| of the hip joint centre in the torso frame (m).
    pub hip_offset_y: f64,
    /// Height (m) of the hip-pitch joints in the torso frame (0 on the biped: its hips are at
    /// the torso's origin; −0.10 m on the G1, whose hips hang below the pelvis frame).
    pub hip_height: f64,
    /// Hip-pitch to knee length (m), the paper's B4/B10.
    pub thigh: f64,
    /// Knee to ankle length (m), the paper's B3/B9.
    pub shank: f64,
    /// Ankle axes to sole distance (m).
    pub sole_depth: f64,
    /// Sole length along the foot x axis (m).
    pub foot_length: f64,
    /// Sole width along the foot y axis (m).
    pub foot_width: f64,
    /// Whole-body CoM in the torso frame at the standing pose (m); the planner places the
    /// torso at CoM − R·com_offset.
    pub com_offset: Vector3<f64>,
    /// Position limits (rad) of hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll;
    /// the same for both legs (the roll limits are symmetric).
    pub leg_limits: [(f64, f64); 6],
}

impl Default for LegGeometry {
    /// The numbers of `assets/biped.urdf`; `com_offset` (0, 0, 0.03) until the lead computes it from the model.
    fn default() -> Self {
        LegGeometry {
            hip_offset_y: 0.05,
            hip_height: 0.0,
            thigh: 0.11,
            shank: 0.11,
            sole_depth: 0.030,
            foot_length: 0.127,
            foot_width: 0.080,
            com_offset: Vector3::new(0.0, 0.0, 0.03),
            leg_limits: [(-0.8, 0.8), (-0.6, 0.6), (-1.8, 0.6), (0.0, 2.3), (-1.2, 1.2), (-0.6, 0.6)],
        }
    }
}

impl LegGeometry {
    /// Hip joint centre of `side` in the torso frame.
    pub fn hip_in_torso(&self, side: Side) -> Vector3<f64> {
        Vector3::new(0.0, side.sign() * self.hip_offset_y, 0.0)
    }

    /// Longest hip-to-ankle distance (straight knee).
    pub fn max_leg_length(&self) -> f64 {
        self.thigh + self.shank
    }

    /// Shortest hip-to-ankle distance the knee limit allows (law of cosines at the largest
    /// knee flexion).
    pub fn min_leg_length(&self) -> f64 {
        let k = self.leg_limits[3].1;
        (self.thigh.powi(2) + self.shank.powi(2) + 2.0 * self.thigh * self.shank * k.cos()).sqrt()
    }
}
