use nalgebra::{DMatrix, DVector, Isometry3};

use super::Model;
use crate::spatial::{ArticulatedInertia, Force, Motion, OriginInertia, Se3};

/// Mutable workspace and results of the algorithms for one [`Model`]; allocate once with
/// [`Data::new`] and reuse (no algorithm allocates after that).
///
/// Per-link quantities are in the link frame unless the name starts with `o` (world frame).
#[derive(Clone, Debug)]
pub struct Data {
    /// World placement of every link, written by
    /// [`forward_kinematics`](crate::algorithm::forward_kinematics).
    pub omi: Vec<Isometry3<f64>>,
    /// Joint torques (and base wrench) from [`rnea`](crate::algorithm::rnea), length `nv`.
    pub tau: DVector<f64>,
    /// Accelerations from [`aba`](crate::algorithm::aba), length `nv`.
    pub ddq: DVector<f64>,
    /// Joint-space mass matrix from [`crba`](crate::algorithm::crba), `nv × nv`.
    pub mass_matrix: DMatrix<f64>,
    /// World placement of every link in rotation-matrix form (hot-path twin of `omi`).
    pub(crate) oxi: Vec<Se3>,
    /// Placement of each link in its parent at the current `q` (root: in the world).
    pub(crate) limi: Vec<Se3>,
    /// Link twists.
    pub(crate) v: Vec<Motion>,
    /// Link spatial accelerations minus gravity's (`a − a_g`): link frame (RNEA), or ABA's
    /// frame (world axes, origin at the root: see [`aba`](crate::algorithm::aba)).
    pub(crate) a: Vec<Motion>,
    /// Link forces (RNEA) or articulated bias forces (ABA, in its frame).
    pub(crate) f: Vec<Force>,
    /// Articulated-body inertias (ABA, in its frame).
    pub(crate) ia: Vec<ArticulatedInertia>,
    /// Link twists in ABA's frame.
    pub(crate) ov: Vec<Motion>,
    /// Velocity-product accelerations `v_parent ×ₘ S q̇` in ABA's frame.
    pub(crate) oc: Vec<Motion>,
    /// Joint motion subspaces `S` in ABA's frame, per joint.
    pub(crate) os: Vec<Motion>,
    /// `Iᴬ S` per joint (ABA, in its frame).
    pub(crate) u: Vec<Force>,
    /// `Sᵀ Iᴬ S + armature` per joint (ABA).
    pub(crate) d: Vec<f64>,
    /// `τ − damping·q̇ − Sᵀ pᴬ` per joint (ABA).
    pub(crate) uu: Vec<f64>,
    /// Composite rigid-body inertias about each link's origin, link frame (CRBA).
    pub(crate) ic: Vec<OriginInertia>,
}

impl Data {
    /// Allocates a workspace sized for `model`.
    pub fn new(model: &Model) -> Data {
        let nl = model.nlinks();
        let nj = model.njoints();
        let nv = model.nv();
        Data {
            omi: vec![Isometry3::identity(); nl],
            tau: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            oxi: vec![Se3::identity(); nl],
            limi: vec![Se3::identity(); nl],
            v: vec![Motion::zero(); nl],
            a: vec![Motion::zero(); nl],
            f: vec![Force::zero(); nl],
            ia: vec![ArticulatedInertia::default(); nl],
            ov: vec![Motion::zero(); nl],
            oc: vec![Motion::zero(); nl],
            os: vec![Motion::zero(); nj],
            u: vec![Force::zero(); nj],
            d: vec![0.0; nj],
            uu: vec![0.0; nj],
            ic: vec![OriginInertia::default(); nl],
        }
    }
}
