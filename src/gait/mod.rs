//! Gait planning: footsteps, swing trajectories, ZMP preview control and leg IK.
pub mod chain_ik;
mod error;
pub mod footsteps;
mod geometry;
pub mod ik;
mod legs;
mod params;
mod plan;
mod planned_ik;
pub mod polygon;
pub mod preview;
pub mod swing;
mod timeline;

pub use chain_ik::LegChain;
pub use error::{GaitError, IkError};
pub use geometry::{LegGeometry, Side, LEG_JOINT_NAMES};
pub use legs::{Legs, CROUCH};
pub use params::{GaitParams, DESCENT_DIP};
pub use plan::{plan, plan_with_body, BodyMasses, Footstep, GaitPlan, GaitSample};
pub use planned_ik::{planned_leg, PlannedIk};
pub use timeline::Support;
