//! Errors raised when building a controller from user-supplied numbers.

use thiserror::Error;

use crate::shown::shown;

/// Why a controller (or one of its operators) could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// The effort-limit slice does not hold one limit per actuated joint.
    #[error("expected 18 effort limits (one per actuated joint), got {0}")]
    EffortLimitCount(usize),
    /// An effort limit is not a positive finite torque.
    #[error("effort limit of joint {joint} must be positive and finite, got {}", shown(.value))]
    EffortLimit {
        /// Joint index (joint order).
        joint: usize,
        /// Offending value (N·m).
        value: f64,
    },
    /// A parameter vector has the wrong length for its controller.
    #[error("{controller} expects {expected} parameters, got {found}")]
    ParamCount {
        /// Controller name.
        controller: &'static str,
        /// Required length.
        expected: usize,
        /// Supplied length.
        found: usize,
    },
    /// A parameter is NaN or infinite.
    #[error("{controller} parameter {index} is not finite ({})", shown(.value))]
    NonFiniteParam {
        /// Controller name.
        controller: &'static str,
        /// Index in the flat vector.
        index: usize,
        /// Offending value.
        value: f64,
    },
    /// A Grünwald–Letnikov order outside the supported open interval (-2, 2).
    #[error("fractional order must be finite and in (-2, 2), got {0}")]
    FractionalOrder(f64),
    /// A controller name that is not one of "anffopid", "mciwo-nn", "pid".
    #[error("unknown controller `{0}` (expected anffopid, mciwo-nn or pid)")]
    UnknownController(String),
    /// A FOPID order (λ or μ) outside (0, 2).
    #[error("FOPID order {name} must be finite and in (0, 2), got {}", shown(.value))]
    FopidOrder {
        /// "lambda" or "mu".
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A fractional operator needs at least one sample of memory.
    #[error("fractional memory length must be at least 1 sample")]
    ZeroMemory,
}
