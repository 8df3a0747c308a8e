//! The error type of the contact layer.

/// Why a [`super::ContactGeometry`] cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ContactError {
    /// A foot's collision shape is not convex (parry's manifolds need convex shapes).
    #[error("the foot body on link {link} is not convex")]
    FootNotConvex {
        /// Index of the link carrying the shape.
        link: usize,
    },
}
