//! What is specific to a robot, found from its model: the feet and their soles, and the
//! robot map built on them (legs with joint roles and signs, arms, held joints, sizes).
//!
//! Nothing here knows a robot by name: the shipped biped's `l_foot` and `r_foot` are found
//! the way a Unitree G1's ankle links are, from the tree at the zero pose.

mod error;
mod feet;
pub mod layout;
pub mod map;
pub mod walker;

pub use error::RobotError;
pub use feet::{find_feet, lowest_point, Foot, Sole, SOLE_PLATE_M};
pub use layout::JointLayout;
pub use map::{Arm, ArmRole, ArmRoles, JointMapFile, Leg, LegRole, LegRoles, Mapped, RobotMap, Sides};
pub use walker::{BodyScale, Walker, MIN_SHRINK};
