//! The episode: plant, control loop and gait plan stepped together, with metrics and falls.
//!
//! One concept a module: [`plant`] (dynamics, contacts, servo envelopes), [`limits`] (joint
//! stops), [`latency`] (control period and bus latency), [`control_loop`] (sensors →
//! stabiliser → joint controller → bus), [`touchdown`], [`fall`], [`metrics`], [`observer`] and
//! [`episode`], which steps them together.

pub mod control_loop;
pub mod episode;
mod error;
pub mod fall;
pub mod latency;
pub mod limits;
pub mod metrics;
pub mod observer;
mod paper_view;
pub mod plant;
pub mod realism;
pub mod stand;
pub mod touchdown;

pub use episode::{Episode, EpisodeConfig, Push};
pub use error::SimError;
pub use fall::{FallCriteria, FallReason};
pub use metrics::{EpisodeMetrics, MetricsAccumulator, StairsWalked};
pub use observer::{Frame, Observer};
pub use plant::{Plant, SimState};
pub use realism::{PlantConfig, PlantKind};
