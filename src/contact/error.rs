//! The error type of the contact layer.

/// Why a [`super::ContactGeometry`] cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ContactError {
    /// A foot's collision shape is not a box: only box–box manifolds give a sole its four
    /// corner contacts.
    #[error("the foot body on link {link} is not a box (a foot needs a box sole)")]
    FootNotABox {
        /// Index of the link carrying the shape.
        link: usize,
    },
}
