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
}
