//! The error type of the simulation layer.

use crate::contact::ContactError;

/// Why a plant or an episode cannot be set up. These are systemic (the model, the terrain or
/// the feet named), never caused by a controller's parameters, so a training run that meets
/// one stops instead of scoring every candidate +∞.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A link named as a foot is not in the model.
    #[error("the model has no link `{foot}` (named as a foot)")]
    MissingFoot {
        /// The name that was given.
        foot: String,
    },
    /// A foot link carries no collision geometry to stand on.
    #[error("foot link `{foot}` has no collision geometry: a foot needs one to stand on")]
    FootShape {
        /// The foot link.
        foot: String,
    },
    /// The robot's feet could not be found.
    #[error(transparent)]
    Feet(#[from] crate::robot::RobotError),
    /// The contact geometry refused the bodies.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// An episode setting outside its domain.
    #[error("invalid episode setting: {0}")]
    Config(String),
    /// The control period or latency does not fit the time step.
    #[error(transparent)]
    Timing(#[from] super::latency::TimingError),
    /// A sensing parameter outside its domain.
    #[error(transparent)]
    Sensing(#[from] crate::sensing::SensingError),
    /// The servo table does not fit the model.
    #[error(transparent)]
    Servo(#[from] crate::servo::ServoError),
}
