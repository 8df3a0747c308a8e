//! The error type of the robot map.

/// Why a robot's feet (or, later, its legs and arms) could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotError {
    /// Fewer than two links in separate branches carry collision geometry near the ground.
    #[error("robot `{robot}`: {problem}")]
    NoFeet {
        /// The robot's name.
        robot: String,
        /// What was found instead.
        problem: String,
    },
    /// A joint map file that does not fit the robot (the caller names the file: "joint map
    /// `F`: robot `X`: …").
    #[error("robot `{robot}`: {problem}")]
    JointMap {
        /// The robot's name.
        robot: String,
        /// What is wrong.
        problem: String,
    },
    /// A leg that is not six actuated joints of the expected axes.
    #[error("robot `{robot}`, {side:?} leg: {problem}")]
    Leg {
        /// The robot's name.
        robot: String,
        /// Which leg.
        side: crate::gait::Side,
        /// What is wrong, naming its joints.
        problem: String,
    },
}
