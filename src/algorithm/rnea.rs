use nalgebra::DVector;

use super::kinematics::{
    base_motion, check_external_forces, force_to_parent, joint_motion, joint_projection, local_external_force,
    motion_to_child, parent, root_gravity, update_placements, update_velocities,
};
use crate::model::{Data, Model};
use crate::spatial::{Force, Motion};

/// Inverse dynamics by the recursive Newton–Euler algorithm: the generalised forces
/// `τ = M(q) a + b(q, v) + D v` (paper eq. 5, plus damping) that produce acceleration `a`.
/// The first 6 entries of a floating-base model are the base wrench `[force; torque]` in the
/// base frame, which is zero for a physically feasible free-flight motion. Stored in
/// `data.tau`.
///
/// # Panics
/// If `q`, `v` or `a` do not have lengths `nq`, `nv`, `nv`.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
) -> &'a DVector<f64> {
    inverse_dynamics(model, data, q, Some(v), Some(a), &[])
}

/// [`rnea`] with external link forces `f_ext` (world frame, about the world origin, one per
/// link or empty): returns `M a + b + D v − Σ Jᵢᵀ fᵢ`.
///
/// # Panics
/// As [`rnea`], and if `f_ext` is neither empty nor one entry per link.
pub fn rnea_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
    f_ext: &[Force],
) -> &'a DVector<f64> {
    inverse_dynamics(model, data, q, Some(v), Some(a), f_ext)
}

/// The velocity-dependent and gravity terms `RNEA(q, v, 0)`: the paper's `U q̇q̇ + V`
/// (eqs. 7–8, Coriolis/centrifugal plus gravity) plus the damping `D v`. Stored in
/// `data.tau`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> &'a DVector<f64> {
    inverse_dynamics(model, data, q, Some(v), None, &[])
}

/// The gravity torque `RNEA(q, 0, 0)`: the paper's `V` (eq. 8). Stored in `data.tau`.
pub fn gravity_torque<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a DVector<f64> {
    inverse_dynamics(model, data, q, None, None, &[])
}

/// RNEA with `None` standing for a zero `v` or `a` (no allocation for the zero vectors).
fn inverse_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: Option<&DVector<f64>>,
    a: Option<&DVector<f64>>,
    f_ext: &[Force],
) -> &'a DVector<f64> {
    let nv = model.nv();
    if let Some(a) = a {
        assert_eq!(a.len(), nv, "a has length {}, model nv is {nv}", a.len());
    }
    check_external_forces(model, f_ext);
    update_placements(model, data, q);
    update_velocities(model, data, v);
    let base_nv = model.base_nv();
    let accel = |k: usize| a.map_or(0.0, |a| a[k]);
    let rate = |k: usize| v.map_or(0.0, |v| v[k]);

    // Forward pass: accelerations offset by gravity's (a − a_g), so that gravity enters as
    // the fictitious upward acceleration of the root and no per-link weight is needed.
    let root_accel = if model.is_floating_base() { a.map_or(Motion::zero(), base_motion) } else { Motion::zero() };
    data.a[0] = root_accel - root_gravity(model, data);
    for i in 0..model.nlinks() {
        if i > 0 {
            let j = i - 1;
            // The velocity product v ×ₘ S q̇, formed here: the simulator's step (contacts, ABA)
            // needs the twists only.
            let c = v.map_or(Motion::zero(), |v| data.v[i].cross(&joint_motion(model, j, v[base_nv + j])));
            data.a[i] = motion_to_child(model, &data.limi, j, &data.a[parent(model, i)])
                + c
                + joint_motion(model, j, accel(base_nv + j));
        }
        let inertia = &model.links[i].inertia;
        let momentum = inertia.mul_motion(&data.v[i]);
        data.f[i] =
            inertia.mul_motion(&data.a[i]) + data.v[i].cross_force(&momentum) - local_external_force(data, f_ext, i);
    }
    // Backward pass: project each link's force on its joint, pass it to the parent.
    for i in (1..model.nlinks()).rev() {
        let j = i - 1;
        let joint = &model.joints[j];
        let k = base_nv + j;
        data.tau[k] = joint_projection(model, j, &data.f[i]) + joint.armature * accel(k) + joint.damping * rate(k);
        let to_parent = force_to_parent(model, &data.limi, j, &data.f[i]);
        data.f[parent(model, i)] += to_parent;
    }
    if model.is_floating_base() {
        data.tau.fixed_rows_mut::<6>(0).copy_from(&data.f[0].to_vector());
    }
    &data.tau
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::test_models::*;
    use nalgebra::dvector;

    #[test]
    fn gravity_torque_of_two_link_arm_matches_eq_8() {
        // V = ∂(potential)/∂q with heights −lc1 sin q1 and −(l1 sin q1 + lc2 sin(q1 + q2)).
        let model = two_link_arm();
        let mut data = Data::new(&model);
        let g = 9.81;
        for q in [dvector![0.0, 0.0], dvector![0.7, -1.2], dvector![-2.0, 0.4]] {
            let tau = gravity_torque(&model, &mut data, &q).clone();
            let c1 = q[0].cos();
            let c12 = (q[0] + q[1]).cos();
            let v2 = -M2 * g * LC2 * c12;
            let v1 = -g * (M1 * LC1 + M2 * L1) * c1 + v2;
            assert!((tau[0] - v1).abs() < 1e-12, "{} vs {v1}", tau[0]);
            assert!((tau[1] - v2).abs() < 1e-12, "{} vs {v2}", tau[1]);
        }
    }

    #[test]
    fn nonlinear_effects_of_two_link_arm_match_eqs_7_8_plus_damping() {
        let model = two_link_arm().with_gravity(nalgebra::Vector3::zeros());
        let mut data = Data::new(&model);
        let (q, v) = (dvector![0.3, 1.1], dvector![-0.8, 2.5]);
        let h = nonlinear_effects(&model, &mut data, &q, &v).clone();
        let k = M2 * L1 * LC2 * q[1].sin();
        let h1 = -k * (2.0 * v[0] * v[1] + v[1] * v[1]) + DAMPING * v[0];
        let h2 = k * v[0] * v[0] + DAMPING * v[1];
        assert!((h[0] - h1).abs() < 1e-12, "{} vs {h1}", h[0]);
        assert!((h[1] - h2).abs() < 1e-12, "{} vs {h2}", h[1]);
    }

    #[test]
    fn rnea_adds_armature_times_acceleration() {
        // At q2 = 0, v = 0, no gravity: τ = M a with M from eq. 6 (checked in crba) — here only
        // the armature share, by differencing two models.
        let model = two_link_arm().with_gravity(nalgebra::Vector3::zeros());
        let mut data = Data::new(&model);
        let (q, v, a) = (dvector![0.2, 0.5], dvector![0.0, 0.0], dvector![1.0, -2.0]);
        let with = rnea(&model, &mut data, &q, &v, &a).clone();
        let mut bare = model.clone();
        bare.joints.iter_mut().for_each(|j| j.armature = 0.0);
        let without = rnea(&bare, &mut Data::new(&bare), &q, &v, &a).clone();
        assert!(((with - without) - a * ARMATURE).norm() < 1e-14);
    }
}
