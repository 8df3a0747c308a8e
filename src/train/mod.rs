//! Training controllers with the optimisers, and the paper's optimiser comparison.

pub mod comparison;
pub mod cost;
pub mod fingerprint;

pub use comparison::{compare_optimizers, optimizer_run, summarise, ComparisonReport, OptimizerSummary, RunOutcome};
pub use cost::{cost_of, CostError, TrainingCost, COST_WEIGHTS};
pub use fingerprint::{Fingerprint, FingerprintError, TrainingSetting};
