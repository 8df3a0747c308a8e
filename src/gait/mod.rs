//! Gait planning: footsteps, swing trajectories, ZMP preview control and leg IK.
pub mod chain_ik;
mod error;
pub mod footsteps;
mod geometry;
pub mod ik;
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
pub use params::GaitParams;
pub use plan::{plan, Footstep, GaitPlan, GaitSample};
pub use planned_ik::PlannedIk;
pub use timeline::Support;
