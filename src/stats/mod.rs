//! Statistics of held-out evaluations: interval estimates of one cell and paired tests between
//! controllers run on the same scenario seeds.
//!
//! - [`wilson_interval`]: fall rates (a binomial proportion) with the Wilson score interval,
//!   which keeps its coverage at 0 or n falls where the Wald interval collapses to a point.
//! - [`bootstrap_median_ci`]: percentile bootstrap of a median, seeded, so a report is
//!   reproducible bit for bit.
//! - [`signed_rank_test`], [`rank_biserial`]: Wilcoxon's signed-rank test and its effect size for
//!   a metric measured on the same episodes under two controllers.
//! - [`mcnemar_exact`]: the exact (binomial) McNemar test for paired falls.
//! - [`holm_adjust`]: Holm's step-down correction across a family of claims.
//!
//! Distribution functions come from `statrs`; only the tests' combinatorics are written here.

mod bootstrap;
mod error;
mod multiple;
mod paired;
mod proportion;

pub use bootstrap::{bootstrap_median_ci, Interval};
pub use error::StatsError;
pub use multiple::holm_adjust;
pub use paired::{mcnemar_exact, rank_biserial, signed_rank_test, SignedRank};
pub use proportion::wilson_interval;
