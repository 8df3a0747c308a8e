use nalgebra::{DVector, Vector3, Vector6};

use super::kinematics::{check_external_forces, parent, update_placements, update_velocities};
use crate::model::{Data, Model};
use crate::spatial::{symmetric_congruence, ArticulatedInertia, Force, Motion};

/// Forward dynamics by Featherstone's articulated-body algorithm: the accelerations `v̇`
/// solving `M v̇ + b + D v = τ + Σ Jᵢᵀ fᵢ` — the paper's eqs. 9–11 (eq. 10's F̂ = R⁻¹τ is the τ part) without ever forming
/// `R(q)⁻¹`. `tau` has length `nv` (its 6 base entries are a wrench applied to the base,
/// normally zero); `f_ext` is world-frame about the world origin, one per link, or `&[]`.
/// Stored in `data.ddq`; does not allocate.
///
/// It works in one frame for all links, as Pinocchio 3's `aba` does (`Convention::WORLD`):
/// world-aligned axes, with the origin at the base's current position (the same inertial
/// frame up to a shift, kept near the robot so that inertias about its origin stay well
/// scaled however far the robot walks). Each link's inertia and joint axis are expressed in it
/// once, and the articulated inertias add up in the parent by plain addition, with no
/// link-to-parent congruence per joint. The base's result is converted back to its body frame.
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
    // Not needed by ABA itself, which forms the twists in its own frame; the link-frame twists
    // are kept current for `point_velocity` as after every algorithm that takes `v`.
    update_velocities(model, data, Some(v));
    aba_after_kinematics(model, data, v, tau, f_ext)
}

/// [`aba`] for a `data` that already holds the kinematics of `(q, v)`, from
/// [`super::forward_kinematics_velocity`]: a simulator that needs the link poses and twists
/// for its contacts anyway saves the second kinematic pass. (Only the world placements are
/// read; the twists are formed in ABA's frame here.)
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
    let floating = model.is_floating_base();
    // ABA's frame: world axes, origin at the root's position (a welded root sits at the world
    // origin with the world's axes).
    let origin = data.oxi[0].translation;
    let r0 = data.oxi[0].rotation;

    // Pass 1 (root to leaves): twists `v`, joint motion subspaces `S`, velocity-product
    // accelerations `c = v_parent ×ₘ S q̇`, rigid-body inertias and bias forces
    // `p = v ×* I v − f_ext`, all in the one frame.
    data.ov[0] = if floating {
        Motion::new(r0 * Vector3::new(v[0], v[1], v[2]), r0 * Vector3::new(v[3], v[4], v[5]))
    } else {
        Motion::zero()
    };
    data.oc[0] = Motion::zero();
    for i in 0..model.nlinks() {
        let x = &data.oxi[i];
        let t = x.translation - origin;
        if i > 0 {
            let j = i - 1;
            let axis = match model.frames[j].sparse {
                Some(axis) => x.rotation.column(axis.index()).into_owned(),
                None => x.rotation * model.joints[j].axis.into_inner(),
            };
            let s = Motion::new(t.cross(&axis), axis);
            let vp = data.ov[parent(model, i)];
            let s_qd = s * v[base_nv + j];
            data.oc[i] = vp.cross(&s_qd);
            data.ov[i] = vp + s_qd;
            data.os[j] = s;
        }
        let body = &model.links[i].inertia;
        let com = x.rotation * body.com + t;
        let rotational = symmetric_congruence(&x.rotation, &body.rotational);
        let ia = ArticulatedInertia::rigid(body.mass, &com, &rotational);
        let vi = &data.ov[i];
        // Momentum from the compact form: m (v + ω × c), I_c ω + c × h.
        let linear = (vi.linear + vi.angular.cross(&com)) * body.mass;
        let momentum = Force::new(linear, rotational * vi.angular + com.cross(&linear));
        let mut p = vi.cross_force(&momentum);
        if let Some(f) = f_ext.get(i) {
            if *f != Force::zero() {
                // About the frame's origin rather than the world's.
                p -= Force::new(f.linear, f.angular - origin.cross(&f.linear));
            }
        }
        data.f[i] = p;
        data.ia[i] = ia;
    }
    // Pass 2 (leaves to root): project across each joint and accumulate in the parent, by
    // plain addition (one frame).
    for i in (1..model.nlinks()).rev() {
        let j = i - 1;
        let joint = &model.joints[j];
        let k = base_nv + j;
        let s = &data.os[j];
        let mut ia = data.ia[i];
        let u = ia.mul_motion(s);
        let d = s.dot(&u) + joint.armature;
        let uu = tau[k] - joint.damping * v[k] - s.dot(&data.f[i]);
        let inv_d = 1.0 / d;
        ia.subtract_outer(&u, inv_d);
        let bias =
            data.f[i] + ia.mul_motion(&data.oc[i]) + Force::new(u.linear * (uu * inv_d), u.angular * (uu * inv_d));
        let p = parent(model, i);
        data.ia[p] += ia;
        data.f[p] += bias;
        data.u[j] = u;
        data.d[j] = d;
        data.uu[j] = uu;
    }
    // Root: solve the base's 6×6 articulated system, or the welded root's known motion; both
    // offset by gravity's acceleration (a' = a − a_g) as in RNEA.
    if floating {
        let wrench = Force::new(r0 * Vector3::new(tau[0], tau[1], tau[2]), r0 * Vector3::new(tau[3], tau[4], tau[5]));
        let rhs = (wrench - data.f[0]).to_vector();
        let a0 = match data.ia[0].to_matrix().cholesky() {
            Some(chol) => chol.solve(&rhs),
            None => Vector6::repeat(f64::NAN),
        };
        data.a[0] = Motion::from_vector(&a0);
        // The base's body-frame acceleration: its origin is the frame's, so only a rotation.
        let linear = r0.tr_mul(&(data.a[0].linear + model.gravity));
        let angular = r0.tr_mul(&data.a[0].angular);
        data.ddq.fixed_rows_mut::<6>(0).copy_from(&Motion::new(linear, angular).to_vector());
    } else {
        data.a[0] = Motion::new(-model.gravity, Vector3::zeros());
    }
    // Pass 3 (root to leaves): joint accelerations.
    for i in 1..model.nlinks() {
        let j = i - 1;
        let a = data.a[parent(model, i)] + data.oc[i];
        let qdd = (data.uu[j] - data.u[j].linear.dot(&a.linear) - data.u[j].angular.dot(&a.angular)) / data.d[j];
        data.a[i] = a + data.os[j] * qdd;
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
