use nalgebra::{DMatrix, DVector};

use super::kinematics::{joint_motion, joint_projection, parent, update_placements};
use crate::model::{Data, Model};

/// The joint-space mass matrix `M(q)` by the composite rigid-body algorithm: the paper's
/// inertia term `R(q)` (eq. 6), plus the armature on the actuated-joint diagonal. Both
/// triangles are filled. Stored in `data.mass_matrix`.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a DMatrix<f64> {
    update_placements(model, data, q);
    for (ic, link) in data.ic.iter_mut().zip(&model.links) {
        *ic = link.inertia;
    }
    for i in (1..model.nlinks()).rev() {
        let in_parent = data.ic[i].transformed(&data.limi[i]);
        let p = parent(model, i);
        data.ic[p] = data.ic[p] + in_parent;
    }
    let base_nv = model.base_nv();
    let m = &mut data.mass_matrix;
    m.fill(0.0);
    for i in 1..model.nlinks() {
        let j = i - 1;
        let col = base_nv + j;
        // F = Ic S: the force needed to accelerate the subtree at unit joint rate, carried up
        // to every ancestor and projected on its joint.
        let mut f = data.ic[i].mul_motion(&joint_motion(model, j, 1.0));
        m[(col, col)] = joint_projection(model, j, &f) + model.joints[j].armature;
        let mut k = i;
        while k != 0 {
            f = data.limi[k].act_force(&f);
            k = parent(model, k);
            if k > 0 {
                let row = base_nv + k - 1;
                m[(row, col)] = joint_projection(model, k - 1, &f);
                m[(col, row)] = m[(row, col)];
            } else if model.is_floating_base() {
                let fv = f.to_vector();
                m.view_mut((0, col), (6, 1)).copy_from(&fv);
                m.view_mut((col, 0), (1, 6)).copy_from(&fv.transpose());
            }
        }
    }
    if model.is_floating_base() {
        // Mirror the upper triangle: rounding in R I Rᵀ leaves the dense block asymmetric
        // in the last bit, and M must be exactly symmetric.
        let base = data.ic[0].to_matrix();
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
