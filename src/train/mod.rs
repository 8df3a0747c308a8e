//! Training controllers with the optimisers, and the paper's optimiser comparison.

pub mod comparison;
pub mod cost;

pub use comparison::{compare_optimizers, ComparisonReport, OptimizerSummary};
pub use cost::{cost_of, CostError, TrainingCost, COST_WEIGHTS};
