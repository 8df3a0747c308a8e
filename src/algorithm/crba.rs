use nalgebra::{DMatrix, DVector};

use super::kinematics::{
    force_to_parent, inertia_to_parent, joint_motion, joint_projection, parent, update_placements_in_parents,
};
use crate::model::{Data, Model};
use crate::spatial::OriginInertia;

/// The joint-space mass matrix `M(q)` by the composite rigid-body algorithm: the paper's
/// inertia term `R(q)` (eq. 6), plus the armature on the actuated-joint diagonal. Both
/// triangles are filled. Stored in `data.mass_matrix`.
///
/// Featherstone's formulation (RBDA §6.2) in link frames: from the leaves to the root, link
/// i's composite inertia `I^c_i` (about its origin, [`OriginInertia`]) is complete once its
/// children are added, its joint's force set `F = I^c_i S_i` is a column selection for a joint
/// about a coordinate axis, and carrying F to the root along the path gives the column's
/// entries `M_ki = S_kᵀ F` at every ancestor k (a component of F) and the base rows (F in the
/// base frame); then `I^c_i` moves into its parent. The transforms are the joints' sparse ones
/// (as in ABA), and no quantity is expressed in the world, so the world placements, inertia
/// rotations into the world and the base rotation back are not needed. Bench: 2.4 µs for
/// this in dense form, then 2.0 µs world-frame (Pinocchio's convention), now 1.0 µs.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a DMatrix<f64> {
    update_placements_in_parents(model, data, q);
    for (ic, link) in data.ic.iter_mut().zip(&model.links) {
        *ic = OriginInertia::from_inertia(&link.inertia);
    }
    let base_nv = model.base_nv();
    let m = &mut data.mass_matrix;
    // As a slice: DMatrix::fill walks the entries one by one (40 % of this function).
    m.as_mut_slice().fill(0.0);
    for i in (1..model.nlinks()).rev() {
        let j = i - 1;
        let col = base_nv + j;
        let mut f = data.ic[i].mul_motion(&joint_motion(model, j, 1.0));
        m[(col, col)] = joint_projection(model, j, &f) + model.joints[j].armature;
        // f is in link k's frame; carry it to the parent's until the root.
        let mut k = i;
        loop {
            let p = parent(model, k);
            if p == 0 && !model.is_floating_base() {
                break;
            }
            f = force_to_parent(model, &data.limi, k - 1, &f);
            if p == 0 {
                for (r, value) in f.linear.iter().chain(f.angular.iter()).enumerate() {
                    m[(r, col)] = *value;
                    m[(col, r)] = *value;
                }
                break;
            }
            let row = base_nv + p - 1;
            let mkj = joint_projection(model, p - 1, &f);
            m[(row, col)] = mkj;
            m[(col, row)] = mkj;
            k = p;
        }
        let moved = inertia_to_parent(model, &data.limi, j, &data.ic[i]);
        data.ic[parent(model, i)] += moved;
    }
    if model.is_floating_base() {
        // Mirror the upper triangle: rounding in R I Rᵀ leaves I_o asymmetric in the last
        // bit, and M must be exactly symmetric.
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
    fn coordinate_axis_products_give_the_general_path_results() {
        // The biped with and without the sparse forms: ABA and RNEA bit for bit (the sparse
        // products leave out exact zeros only), the CRBA to rounding.
        let model = crate::app::inputs::load_model(None).unwrap();
        assert!(model.frames.iter().all(|f| f.sparse.is_some()));
        let mut general = model.clone();
        general.frames.iter_mut().for_each(|f| f.sparse = None);
        let (mut a, mut b) = (Data::new(&model), Data::new(&general));
        let mut q = model.neutral_configuration();
        q.as_mut_slice()[7..].iter_mut().enumerate().for_each(|(i, x)| *x = (i as f64 * 0.7).sin());
        let v = nalgebra::DVector::from_fn(model.nv(), |i, _| (i as f64 * 1.3).cos());
        let tau = nalgebra::DVector::from_fn(model.nv(), |i, _| (i as f64 * 0.9).sin());
        let f = vec![crate::spatial::Force::new(nalgebra::Vector3::new(1.0, -2.0, 3.0), nalgebra::Vector3::x()); 19];
        use crate::algorithm::{aba, rnea};
        assert_eq!(aba(&model, &mut a, &q, &v, &tau, &f), aba(&general, &mut b, &q, &v, &tau, &f));
        assert_eq!(rnea(&model, &mut a, &q, &v, &tau), rnea(&general, &mut b, &q, &v, &tau));
        let (ma, mb) = (crba(&model, &mut a, &q).clone(), crba(&general, &mut b, &q).clone());
        assert!((&ma - &mb).amax() < 1e-15 * ma.amax(), "{}", (&ma - &mb).amax());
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
