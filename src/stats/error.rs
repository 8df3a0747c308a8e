//! Errors of the statistics.

use thiserror::Error;

/// Why a statistic cannot be computed from the given sample.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum StatsError {
    /// No values (or no trials).
    #[error("empty sample")]
    Empty,
    /// A value is NaN or infinite.
    #[error("sample holds a non-finite value")]
    NonFinite,
    /// Paired samples of different lengths.
    #[error("paired samples differ in length ({0} vs {1})")]
    Unpaired(usize, usize),
    /// More successes than trials.
    #[error("{successes} successes out of {trials} trials")]
    Impossible {
        /// Successes.
        successes: u64,
        /// Trials.
        trials: u64,
    },
    /// A confidence level outside (0, 1).
    #[error("confidence level {0} is not in (0, 1)")]
    Level(f64),
    /// A p-value outside [0, 1].
    #[error("p-value {0} is not in [0, 1]")]
    PValue(f64),
}

pub(super) fn check_level(level: f64) -> Result<(), StatsError> {
    if level > 0.0 && level < 1.0 {
        Ok(())
    } else {
        Err(StatsError::Level(level))
    }
}

pub(super) fn check_finite(values: &[f64]) -> Result<(), StatsError> {
    if values.is_empty() {
        Err(StatsError::Empty)
    } else if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(StatsError::NonFinite)
    }
}
