//! Held-out evaluation: every controller on every terrain under every scenario, on episode
//! seeds the training never saw, summarised with interval estimates and paired tests.
//!
//! Data flow: [`EvalSpec`] (controllers × terrains × scenarios × episodes) → [`run`] (episodes
//! in parallel, returned in a fixed order, so results do not depend on the thread count) →
//! [`EpisodeRow`]s → [`summarise`] per cell and [`compare`] between controllers on the same
//! seeds (Wilcoxon signed-rank for metrics, exact McNemar for falls, Holm across the family).

mod compare;
mod error;
mod push;
mod run;
mod summary;

pub use compare::{across_runs, compare, pooled_falls, AcrossRuns, Claim, ClaimTest, PooledFalls, ALPHA};
pub use error::EvalError;
pub use push::{push_recovery, PushCurve, PushPoint, SURVIVAL};
pub use run::{in_row_order, run, run_block, Block, Contestant, EpisodeRow, EvalSpec, ScenarioRun};
pub use summary::{summarise, CellSummary, Metric, METRICS};
