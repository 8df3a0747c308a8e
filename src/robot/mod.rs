//! What is specific to a robot, found from its model: the feet and their soles (this module),
//! from which the rest of a robot map (legs, arms, sizes) grows.
//!
//! Nothing here knows a robot by name: the shipped biped's `l_foot` and `r_foot` are found
//! the way a Unitree G1's ankle links are, from the tree at the zero pose.

mod error;
mod feet;

pub use error::RobotError;
pub use feet::{find_feet, lowest_point, Foot, Sole};
