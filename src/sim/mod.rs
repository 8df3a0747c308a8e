//! The episode: plant, controller and gait plan stepped together, with metrics and falls.

mod error;
pub mod fall;
pub mod metrics;
pub mod plant;
pub mod push;

pub use error::SimError;
pub use fall::{FallCriteria, FallReason};
pub use metrics::{EpisodeMetrics, MetricsAccumulator};
pub use plant::{Plant, SimState};
pub use push::Push;
pub mod episode;
pub use episode::{run_episode, EpisodeConfig, Frame, Observer};
