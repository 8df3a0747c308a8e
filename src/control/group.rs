//! The four leg joint groups that share one (P, D, I) gain triple in eq. 23.
//!
//! Eq. 23 has exactly 12 gain columns = 4 groups × (KP, KD, KI). Joints that play the same
//! mechanical role in both legs share gains (left/right symmetry), and the three sagittal joints
//! that carry the body weight and drive the step get their own groups because their loads differ
//! most (paper Fig. 10: joint 3 carries most torque). The frontal-plane (hip roll, ankle roll)
//! and yaw joints mostly hold near-zero angles against small disturbances, so they share one
//! group.

use super::fopid::PidGains;
use super::NUM_LEG_JOINTS;

/// A group of leg joints sharing one gain triple (eq. 23 columns 3g, 3g+1, 3g+2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointGroup {
    /// Hip pitch (joints 2, 8).
    HipPitch,
    /// Knee (joints 3, 9).
    Knee,
    /// Ankle pitch (joints 4, 10).
    AnklePitch,
    /// Frontal-plane and yaw joints: hip yaw, hip roll, ankle roll (0, 1, 5, 6, 7, 11).
    FrontalYaw,
}

/// Number of joint groups (eq. 23 has 4 gain triples).
pub const NUM_GROUPS: usize = 4;

/// The largest gains any trainable controller can reach (KP N·m/rad, KD N·m·s/rad, KI
/// N·m/(rad·s)). One range for PID, ANFFOPID and MCIWO-NN, so that no controller of the
/// comparison is given more authority than another; 80 N·m/rad saturates the 4.1 N·m servos at
/// 0.05 rad of error, about twice the stiffest preset.
pub const GAIN_MAX: PidGains = PidGains { kp: 80.0, kd: 2.0, ki: 80.0 };

/// Group of each leg joint 0..11 in joint order (yaw, roll, pitch, knee, ankle pitch, ankle roll
/// for the left leg, then the same for the right leg).
pub const LEG_GROUPS: [JointGroup; NUM_LEG_JOINTS] = {
    use JointGroup::*;
    [
        FrontalYaw, FrontalYaw, HipPitch, Knee, AnklePitch, FrontalYaw, // left leg
        FrontalYaw, FrontalYaw, HipPitch, Knee, AnklePitch, FrontalYaw, // right leg
    ]
};

impl JointGroup {
    /// All groups in column order of eq. 23 (group g owns columns 3g..3g+2 of w1).
    pub const ALL: [JointGroup; NUM_GROUPS] =
        [JointGroup::HipPitch, JointGroup::Knee, JointGroup::AnklePitch, JointGroup::FrontalYaw];

    /// Position g of the group in eq. 23 (its gains are columns 3g, 3g+1, 3g+2 of w1).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Stable snake_case name, used in recordings and metric files.
    pub fn name(self) -> &'static str {
        match self {
            JointGroup::HipPitch => "hip_pitch",
            JointGroup::Knee => "knee",
            JointGroup::AnklePitch => "ankle_pitch",
            JointGroup::FrontalYaw => "frontal_yaw",
        }
    }

    /// Hand-set gains of a sensible joint PD with a weak integral, used by all presets.
    ///
    /// The robot is ~3.1 kg with 0.011 kg·m² reflected rotor inertia per joint; a leg joint sees
    /// about 0.013–0.02 kg·m² when swinging, so KP = 35–55 N·m/rad gives a 40–65 rad/s
    /// bandwidth. KI (N·m/(rad·s^λ)) is small: it only removes the gravity-induced offset.
    ///
    /// The knee is stiffer (KP 55, was 45) because in single support it carries the whole
    /// weight with a ≈ 0.08 m moment arm (hip 0.15 m above the ankle), ≈ 2.6–3.2 N·m while it
    /// extends to lift the body onto the next stair: at KP 45 the stance knee sagged 0.05 rad,
    /// pitching the torso back 0.1 rad and leaving the trailing swing toe ≈ 20 mm below the
    /// plan, into the stair nose (falls on stairs-up with seeds 1, 3, 4). KP 60–80 also climbs
    /// but loses ZMP margin on the flat and made stairs-down fall with seed 5; its KD 1.2
    /// (was 0.8) keeps the damping ratio of the stiffer loop.
    pub fn preset_gains(self) -> PidGains {
        match self {
            JointGroup::HipPitch => PidGains { kp: 40.0, kd: 0.8, ki: 20.0 },
            JointGroup::Knee => PidGains { kp: 55.0, kd: 1.2, ki: 20.0 },
            JointGroup::AnklePitch => PidGains { kp: 35.0, kd: 0.6, ki: 10.0 },
            JointGroup::FrontalYaw => PidGains { kp: 45.0, kd: 0.8, ki: 20.0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_are_left_right_symmetric_and_cover_all_four() {
        for j in 0..6 {
            assert_eq!(LEG_GROUPS[j], LEG_GROUPS[j + 6]);
        }
        assert_eq!(LEG_GROUPS[2], JointGroup::HipPitch);
        assert_eq!(LEG_GROUPS[3], JointGroup::Knee);
        assert_eq!(LEG_GROUPS[10], JointGroup::AnklePitch);
        for (g, group) in JointGroup::ALL.iter().enumerate() {
            assert_eq!(group.index(), g);
            assert!(LEG_GROUPS.contains(group));
        }
    }
}
