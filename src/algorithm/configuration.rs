use nalgebra::{DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};

use super::kinematics::base_placement;
use crate::model::Model;
use crate::spatial::{skew, Se3};

/// Integrates a constant velocity `v` over `dt` from `q` on the configuration manifold:
/// the base moves by the SE(3) exponential of its body twist, `M' = M · exp(v_base dt)`
/// (exact for a constant body twist; position `p' = p + R V(ω dt) v_lin dt`, quaternion
/// `q' = q ⊗ exp(ω dt / 2)` renormalised), and joints by `θ' = θ + θ̇ dt`.
///
/// # Panics
/// If `q` or `v` have the wrong length.
pub fn integrate(model: &Model, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> DVector<f64> {
    let mut out = q.clone();
    integrate_in_place(model, &mut out, v, dt);
    out
}

/// [`integrate`] overwriting `q` with the result (a simulator's step allocates nothing).
///
/// # Panics
/// If `q` or `v` have the wrong length.
pub fn integrate_in_place(model: &Model, q: &mut DVector<f64>, v: &DVector<f64>, dt: f64) {
    assert_eq!(q.len(), model.nq(), "q has length {}, model nq is {}", q.len(), model.nq());
    assert_eq!(v.len(), model.nv(), "v has length {}, model nv is {}", v.len(), model.nv());
    let (bq, bv) = (model.base_nq(), model.base_nv());
    for (qi, vi) in q.as_mut_slice()[bq..].iter_mut().zip(&v.as_slice()[bv..]) {
        *qi += vi * dt;
    }
    if model.is_floating_base() {
        // Only the joint entries are written yet: the base is read as it was.
        let omega = Vector3::new(v[3], v[4], v[5]) * dt;
        let linear = Vector3::new(v[0], v[1], v[2]) * dt;
        let base = base_placement(q);
        let p = base.translation + base.rotation * (left_jacobian(&omega) * linear);
        let quat = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5])) * exp_rotation(&omega);
        let quat = UnitQuaternion::new_normalize(quat.into_inner());
        q.fixed_rows_mut::<3>(0).copy_from(&p);
        q.fixed_rows_mut::<4>(3).copy_from(&quat.coords); // nalgebra stores (x, y, z, w)
    }
}

/// The velocity that [`integrate`] must apply for unit time to go from `q0` to `q1`
/// (the SE(3) logarithm of the base displacement in the base frame, joint differences).
///
/// # Panics
/// If `q0` or `q1` have the wrong length.
pub fn difference(model: &Model, q0: &DVector<f64>, q1: &DVector<f64>) -> DVector<f64> {
    assert_eq!(q0.len(), model.nq(), "q0 has length {}, model nq is {}", q0.len(), model.nq());
    assert_eq!(q1.len(), model.nq(), "q1 has length {}, model nq is {}", q1.len(), model.nq());
    let mut v = DVector::zeros(model.nv());
    let (bq, bv) = (model.base_nq(), model.base_nv());
    for ((vi, a), b) in v.as_mut_slice()[bv..].iter_mut().zip(&q0.as_slice()[bq..]).zip(&q1.as_slice()[bq..]) {
        *vi = b - a;
    }
    if model.is_floating_base() {
        let delta: Se3 = base_placement(q0).inverse() * base_placement(q1);
        let rotation = nalgebra::Rotation3::from_matrix_unchecked(delta.rotation);
        let omega = rotation.scaled_axis();
        let linear = left_jacobian(&omega).try_inverse().unwrap_or_else(Matrix3::identity) * delta.translation;
        v.fixed_rows_mut::<3>(0).copy_from(&linear);
        v.fixed_rows_mut::<3>(3).copy_from(&omega);
    }
    v
}

/// The unit quaternion of the rotation vector `omega` (`exp`), as nalgebra's
/// `from_scaled_axis` but with `libm`'s sincos (glibc's saves and restores the rounding mode at
/// every call; this runs every step).
fn exp_rotation(omega: &Vector3<f64>) -> UnitQuaternion<f64> {
    let theta = omega.norm();
    if theta == 0.0 {
        return UnitQuaternion::identity();
    }
    let (s, c) = libm::sincos(0.5 * theta);
    let v = omega * (s / theta);
    UnitQuaternion::new_unchecked(Quaternion::new(c, v.x, v.y, v.z))
}

/// The SO(3) left Jacobian `V(φ) = 1 + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²`, which
/// maps a body twist's linear part to the translation of its SE(3) exponential. Taylor
/// series below θ = 1e-4 where the closed form loses precision.
fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = phi.norm_squared();
    let (a, b) = if theta2 < 1e-8 {
        (0.5 - theta2 / 24.0, 1.0 / 6.0 - theta2 / 120.0)
    } else {
        let theta = theta2.sqrt();
        let (sin, cos) = libm::sincos(theta);
        ((1.0 - cos) / theta2, (theta - sin) / (theta2 * theta))
    };
    let k = skew(phi);
    Matrix3::identity() + k * a + k * k * b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_jacobian_of_quarter_turn_about_z() {
        // Twist (v = x̂, ω = π/2 ẑ) for unit time: the origin moves on a quarter circle of
        // radius 2/π from (0,0,0) to (2/π, 2/π, 0).
        let v = left_jacobian(&(Vector3::z() * std::f64::consts::FRAC_PI_2)) * Vector3::x();
        let r = 2.0 / std::f64::consts::PI;
        assert!((v - Vector3::new(r, r, 0.0)).norm() < 1e-15, "{v}");
        let small = left_jacobian(&Vector3::new(1e-5, -2e-5, 3e-5));
        let exact = {
            let phi = Vector3::new(1e-5, -2e-5, 3e-5);
            let t: f64 = phi.norm();
            let k = skew(&phi);
            Matrix3::identity() + k * ((1.0 - t.cos()) / (t * t)) + k * k * ((t - t.sin()) / t.powi(3))
        };
        assert!((small - exact).norm() < 1e-9);
    }
}
