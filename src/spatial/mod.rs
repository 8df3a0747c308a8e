//! Spatial (6D) algebra in the Featherstone / Pinocchio style, on nalgebra fixed-size types.
//!
//! Every 6-vector is stored as two 3-vectors, **linear part first** when flattened (the same
//! order as the base block of the generalised velocity `v`). A quantity is always expressed in
//! one frame and, for forces, taken about that frame's origin. Transforms are applied block-wise
//! ([`Se3::act_motion`] etc.) instead of forming 6×6 matrices, which is what keeps the recursive
//! algorithms in [`crate::algorithm`] fast.

mod articulated;
mod axis;
mod force;
mod inertia;
mod motion;
mod se3;

pub(crate) use articulated::symmetric_congruence;
pub use articulated::ArticulatedInertia;
pub use axis::CoordinateAxis;
pub use force::Force;
pub use inertia::{Inertia, OriginInertia};
pub use motion::Motion;
pub use se3::Se3;

use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric matrix `[a]×` with `[a]× b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}
