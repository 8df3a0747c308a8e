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
    /// A foot link does not carry exactly one collision box (its sole).
    #[error("link `{foot}` needs exactly one collision box (its sole), it has {shapes} collision shape(s) of which {boxes} box(es)")]
    FootShape {
        /// The foot link.
        foot: String,
        /// How many collision shapes it has.
        shapes: usize,
        /// How many of them are boxes.
        boxes: usize,
    },
    /// The contact geometry refused the bodies.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// An episode setting outside its domain.
    #[error("invalid episode setting: {0}")]
    Config(String),
}
