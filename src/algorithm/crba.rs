use nalgebra::{DMatrix, DVector};

use super::kinematics::{joint_motion, parent, update_placements};
use crate::model::{Data, Model};
use crate::spatial::{OriginInertia, Se3};

/// The joint-space mass matrix `M(q)` by the composite rigid-body algorithm: the paper's
/// inertia term `R(q)` (eq. 6), plus the armature on the actuated-joint diagonal. Both
/// triangles are filled. Stored in `data.mass_matrix`.
///
/// Pinocchio's formulation: every quantity is expressed in one frame (the world's axes, about
/// the base origin so that coordinates stay small), with inertias about that origin
/// ([`OriginInertia`]). Composite inertias then add entry by entry, and for each ancestor k of
/// joint j, `M_kj = S_kᵀ·(I^c_j S_j)` is a 6-vector dot product, where the link-frame version
/// carried each column's force up the tree through one transform per ancestor (bench: 2.4 →
/// 2.0 µs). The base rows are rotated back into the base frame at the end.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a DMatrix<f64> {
    update_placements(model, data, q);
    let origin = data.oxi[0].translation;
    for (i, (ic, link)) in data.ic.iter_mut().zip(&model.links).enumerate() {
        let x = &data.oxi[i];
        let x = Se3::new(x.rotation, x.translation - origin);
        *ic = OriginInertia::from_placed(&link.inertia, &x);
        if i > 0 {
            data.js[i - 1] = x.act_motion(&joint_motion(model, i - 1, 1.0));
        }
    }
    for i in (1..model.nlinks()).rev() {
        let child = data.ic[i];
        data.ic[parent(model, i)] += child;
    }
    let base_nv = model.base_nv();
    let base_rotation = data.oxi[0].rotation;
    let m = &mut data.mass_matrix;
    m.fill(0.0);
    for j in 0..model.njoints() {
        let i = j + 1;
        let col = base_nv + j;
        // F = Ic S: the force needed to accelerate the subtree at unit joint rate, projected on
        // the joint's own axis and on every ancestor's.
        let f = data.ic[i].mul_motion(&data.js[j]);
        m[(col, col)] = data.js[j].dot(&f) + model.joints[j].armature;
        let mut k = parent(model, i);
        while k != 0 {
            let row = base_nv + k - 1;
            let mkj = data.js[k - 1].dot(&f);
            m[(row, col)] = mkj;
            m[(col, row)] = mkj;
            k = parent(model, k);
        }
        if model.is_floating_base() {
            let linear = base_rotation.tr_mul(&f.linear);
            let angular = base_rotation.tr_mul(&f.angular);
            for (r, value) in linear.iter().chain(angular.iter()).enumerate() {
                m[(r, col)] = *value;
                m[(col, r)] = *value;
            }
        }
    }
    if model.is_floating_base() {
        // Mirror the upper triangle: rounding in R I Rᵀ leaves the dense block asymmetric
        // in the last bit, and M must be exactly symmetric.
        let base = data.ic[0].rotated(&base_rotation.transpose()).to_matrix();
        for r in 0..6 {
            for c in r..6 {
                m[(r, c)] = base[(r, c)];
                m[(c, r)] = base[(r, c)];
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::test_models::*;
    use nalgebra::dvector;

    #[test]
    fn mass_matrix_of_two_link_arm_matches_eq_6() {
        let model = two_link_arm();
        let mut data = Data::new(&model);
        for q2 in [0.0, 0.9, -2.4] {
            let m = crba(&model, &mut data, &dvector![0.37, q2]).clone();
            let c2 = q2.cos();
            let m11 = I1 + I2 + M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2);
            let m12 = I2 + M2 * (LC2 * LC2 + L1 * LC2 * c2);
            let m22 = I2 + M2 * LC2 * LC2;
            assert!((m[(0, 0)] - (m11 + ARMATURE)).abs() < 1e-14);
            assert!((m[(0, 1)] - m12).abs() < 1e-14);
            assert_eq!(m[(0, 1)], m[(1, 0)]);
            assert!((m[(1, 1)] - (m22 + ARMATURE)).abs() < 1e-14);
        }
    }

    #[test]
    fn base_block_of_free_box_is_its_spatial_inertia() {
        let model = free_box();
        let mut data = Data::new(&model);
        let mut q = model.neutral_configuration();
        q[0] = 5.0; // the base block is in the base frame: translation must not matter
        let m = crba(&model, &mut data, &q);
        let expected = model.links[0].inertia.to_matrix();
        assert!((m - nalgebra::DMatrix::from_column_slice(6, 6, expected.as_slice())).norm() < 1e-15);
        assert_eq!(m[(0, 0)], 3.0);
    }
}
