use nalgebra::{DVector, Vector6};

use super::kinematics::{
    check_external_forces, force_to_parent, inertia_times_motion_subspace, joint_motion, joint_projection,
    local_external_force, motion_to_child, parent, root_gravity, update_placements, update_velocities,
};
use crate::model::{Data, Model};
use crate::spatial::{Force, Motion};

/// Forward dynamics by Featherstone's articulated-body algorithm: the accelerations `v̇`
/// solving `M v̇ + b + D v = τ + Σ Jᵢᵀ fᵢ` — the paper's eqs. 9–11 (eq. 10's F̂ = R⁻¹τ is the τ part) without ever forming
/// `R(q)⁻¹`. `tau` has length `nv` (its 6 base entries are a wrench applied to the base,
/// normally zero); `f_ext` is world-frame about the world origin, one per link, or `&[]`.
/// Stored in `data.ddq`; does not allocate.
///
/// If the base articulated inertia is not positive definite (only possible for hand-edited
/// models with non-physical inertias) the base accelerations are NaN.
///
/// # Panics
/// If `q`, `v`, `tau` do not have lengths `nq`, `nv`, `nv`, or `f_ext` is neither empty nor
/// one entry per link.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    f_ext: &[Force],
) -> &'a DVector<f64> {
    update_placements(model, data, q);
    update_velocities(model, data, Some(v));
    aba_after_kinematics(model, data, v, tau, f_ext)
}

/// [`aba`] for a `data` that already holds the kinematics of `(q, v)`, from
/// [`super::forward_kinematics_velocity`]: a simulator that needs the link poses and twists
/// for its contacts anyway saves the second kinematic pass (a fifth of ABA's time).
///
/// # Panics
/// As [`aba`], for `v`, `tau` and `f_ext`.
pub fn aba_after_kinematics<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    f_ext: &[Force],
) -> &'a DVector<f64> {
    let nv = model.nv();
    assert_eq!(tau.len(), nv, "tau has length {}, model nv is {nv}", tau.len());
    assert_eq!(v.len(), nv, "v has length {}, model nv is {nv}", v.len());
    check_external_forces(model, f_ext);
    let base_nv = model.base_nv();

    // Pass 1: rigid-body inertias and bias forces p = v ×* I v − f_ext. The inertias in one
    // copy: one by one they were a `memcpy` call each.
    data.ia.copy_from_slice(&data.ia_body);
    for i in 0..model.nlinks() {
        let inertia = &model.links[i].inertia;
        data.f[i] = data.v[i].cross_force(&inertia.mul_motion(&data.v[i])) - local_external_force(data, f_ext, i);
    }
    // Pass 2 (leaves to root): project across each joint and accumulate in the parent.
    for i in (1..model.nlinks()).rev() {
        let j = i - 1;
        let joint = &model.joints[j];
        let k = base_nv + j;
        let u = inertia_times_motion_subspace(model, j, &data.ia[i]);
        let d = joint_projection(model, j, &u) + joint.armature;
        let uu = tau[k] - joint.damping * v[k] - joint_projection(model, j, &data.f[i]);
        let inv_d = 1.0 / d;
        let mut ia = data.ia[i];
        ia.subtract_outer(&u, inv_d);
        let bias =
            data.f[i] + ia.mul_motion(&data.c[i]) + Force::new(u.linear * (uu * inv_d), u.angular * (uu * inv_d));
        let p = parent(model, i);
        let frame = &model.frames[j];
        data.ia[p] += match frame.sparse {
            Some(axis) => ia.transformed_about(&data.limi[i], axis, frame.at_origin),
            None => ia.transformed(&data.limi[i]),
        };
        let bias = force_to_parent(model, &data.limi, j, &bias);
        data.f[p] += bias;
        data.u[j] = u;
        data.d[j] = d;
        data.uu[j] = uu;
    }
    // Root: solve the base's 6×6 articulated system, or the welded root's known motion; both
    // offset by gravity's acceleration (a' = a − a_g) as in RNEA.
    let gravity = root_gravity(model, data);
    if model.is_floating_base() {
        let rhs = -data.f[0].to_vector() + tau.fixed_rows::<6>(0);
        let a0 = match data.ia[0].to_matrix().cholesky() {
            Some(chol) => chol.solve(&rhs),
            None => Vector6::repeat(f64::NAN),
        };
        data.a[0] = Motion::from_vector(&a0);
        data.ddq.fixed_rows_mut::<6>(0).copy_from(&(data.a[0] + gravity).to_vector());
    } else {
        data.a[0] = -gravity;
    }
    // Pass 3 (root to leaves): joint accelerations.
    for i in 1..model.nlinks() {
        let j = i - 1;
        let a = motion_to_child(model, &data.limi, j, &data.a[parent(model, i)]) + data.c[i];
        let qdd = (data.uu[j] - data.u[j].linear.dot(&a.linear) - data.u[j].angular.dot(&a.angular)) / data.d[j];
        data.a[i] = a + joint_motion(model, j, qdd);
        data.ddq[base_nv + j] = qdd;
    }
    &data.ddq
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::test_models::*;
    use nalgebra::{dvector, Matrix2, Vector2, Vector3};

    #[test]
    fn two_link_arm_accelerations_match_eq_9() {
        // q̈ = R⁻¹ (τ − U q̇q̇ − V − D q̇) with the closed forms of eqs. 6–8.
        let model = two_link_arm();
        let mut data = Data::new(&model);
        let (q, v, tau) = (dvector![0.4, -0.9], dvector![1.3, -0.6], dvector![0.5, -0.2]);
        let qdd = aba(&model, &mut data, &q, &v, &tau, &[]).clone();
        let (g, c2, s2) = (9.81, q[1].cos(), q[1].sin());
        let m = Matrix2::new(
            I1 + I2 + M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + ARMATURE,
            I2 + M2 * (LC2 * LC2 + L1 * LC2 * c2),
            I2 + M2 * (LC2 * LC2 + L1 * LC2 * c2),
            I2 + M2 * LC2 * LC2 + ARMATURE,
        );
        let k = M2 * L1 * LC2 * s2;
        let c12 = (q[0] + q[1]).cos();
        let grav2 = -M2 * g * LC2 * c12;
        let bias = Vector2::new(
            -k * (2.0 * v[0] * v[1] + v[1] * v[1]) - g * (M1 * LC1 + M2 * L1) * q[0].cos() + grav2,
            k * v[0] * v[0] + grav2,
        ) + Vector2::new(v[0], v[1]) * DAMPING;
        let expected = m.try_inverse().unwrap() * (Vector2::new(tau[0], tau[1]) - bias);
        assert!((qdd[0] - expected[0]).abs() < 1e-12, "{} vs {}", qdd[0], expected[0]);
        assert!((qdd[1] - expected[1]).abs() < 1e-12, "{} vs {}", qdd[1], expected[1]);
    }

    #[test]
    fn world_force_on_free_box_gives_newton_euler_accelerations() {
        // Box at rest, rotated 90° about z and displaced; 6 N along world +z applied at the
        // world point 1 m along the box's own x axis (which points along world +y).
        let model = free_box().with_gravity(Vector3::zeros());
        let mut data = Data::new(&model);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let q = dvector![0.5, -1.0, 2.0, 0.0, 0.0, s, s];
        let (v, tau) = (nalgebra::DVector::zeros(6), nalgebra::DVector::zeros(6));
        let point = Vector3::new(0.5, 0.0, 2.0);
        let f = [Force::at_point(&point, &Vector3::new(0.0, 0.0, 6.0))];
        let a = aba(&model, &mut data, &q, &v, &tau, &f).clone();
        // Body frame: force (0, 0, 6) at body point (1, 0, 0) → torque (0, −6, 0).
        let iyy = 3.0 * (4.0 + 0.25) / 12.0;
        let expected = [0.0, 0.0, 2.0, 0.0, -6.0 / iyy, 0.0];
        for (k, e) in expected.iter().enumerate() {
            assert!((a[k] - e).abs() < 1e-12, "component {k}: {} vs {e}", a[k]);
        }
    }

    #[test]
    fn free_box_falls_with_gravity_in_base_frame() {
        // Tilted box: v̇_lin (base frame) = Rᵀ g, no rotation.
        let model = free_box();
        let mut data = Data::new(&model);
        let (s, c) = (0.3f64.sin(), 0.3f64.cos());
        let q = dvector![0.0, 0.0, 1.0, s, 0.0, 0.0, c]; // rotation 0.6 rad about x
        let zero = nalgebra::DVector::zeros(6);
        let a = aba(&model, &mut data, &q, &zero, &zero, &[]).clone();
        let expected = Vector3::new(0.0, -9.81 * 0.6f64.sin(), -9.81 * 0.6f64.cos());
        assert!((a.fixed_rows::<3>(0) - expected).norm() < 1e-13, "{a}");
        assert!(a.fixed_rows::<3>(3).norm() < 1e-13);
    }
}
