use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::ops::Mul;

use super::{Force, Motion};

/// A rigid transform `ᴬX_B` (placement of frame B in frame A) stored as a rotation matrix and a
/// translation, so that a point maps as `p_A = R p_B + t`.
///
/// A rotation matrix rather than a quaternion because every algorithm applies each transform to
/// several vectors and 3×3 inertia blocks, where a matrix product is cheaper than a quaternion
/// rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation `ᴬR_B` (columns are B's axes in A).
    pub rotation: Matrix3<f64>,
    /// Position of B's origin in A.
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// Builds a transform from a rotation matrix (assumed orthonormal) and a translation.
    #[inline]
    pub const fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self { rotation, translation }
    }

    /// The identity transform.
    #[inline]
    pub fn identity() -> Self {
        Self::new(Matrix3::identity(), Vector3::zeros())
    }

    /// Converts from a nalgebra isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Self::new(*iso.rotation.to_rotation_matrix().matrix(), iso.translation.vector)
    }

    /// Converts to a nalgebra isometry (re-orthonormalising through the quaternion).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let rotation = Rotation3::from_matrix_unchecked(self.rotation);
        Isometry3::from_parts(Translation3::from(self.translation), UnitQuaternion::from_rotation_matrix(&rotation))
    }

    /// The inverse transform `ᴮX_A`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self::new(rt, -(rt * self.translation))
    }

    /// Maps a point from B to A coordinates.
    #[inline]
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Expresses in A a motion given in B: `ω_A = R ω_B`, `v_A = R v_B + t × ω_A`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rotation * m.angular;
        Motion::new(self.rotation * m.linear + self.translation.cross(&angular), angular)
    }

    /// Expresses in B a motion given in A (inverse of [`Se3::act_motion`]).
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let linear = m.linear - self.translation.cross(&m.angular);
        Motion::new(self.rotation.tr_mul(&linear), self.rotation.tr_mul(&m.angular))
    }

    /// Expresses in A (about A's origin) a force given in B: `f_A = R f_B`,
    /// `n_A = R n_B + t × f_A`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let linear = self.rotation * f.linear;
        Force::new(linear, self.rotation * f.angular + self.translation.cross(&linear))
    }

    /// Expresses in B a force given in A (inverse of [`Se3::act_force`]).
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let angular = f.angular - self.translation.cross(&f.linear);
        Force::new(self.rotation.tr_mul(&f.linear), self.rotation.tr_mul(&angular))
    }
}

impl Mul for Se3 {
    type Output = Se3;
    /// Composition `ᴬX_B · ᴮX_C = ᴬX_C`.
    #[inline]
    fn mul(self, rhs: Se3) -> Se3 {
        Se3::new(self.rotation * rhs.rotation, self.rotation * rhs.translation + self.translation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Se3 {
        let rot = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        Se3::new(*rot.matrix(), Vector3::new(0.2, -0.5, 0.9))
    }

    #[test]
    fn actions_invert_and_preserve_power() {
        let x = sample();
        let m = Motion::new(Vector3::new(1.0, 2.0, -0.5), Vector3::new(-0.3, 0.4, 2.0));
        let f = Force::new(Vector3::new(0.7, -1.2, 0.1), Vector3::new(0.5, 0.5, -2.0));
        let back = x.act_inv_motion(&x.act_motion(&m));
        assert!((back.to_vector() - m.to_vector()).norm() < 1e-14);
        let back = x.act_inv_force(&x.act_force(&f));
        assert!((back.to_vector() - f.to_vector()).norm() < 1e-14);
        // Power is frame independent.
        let p_b = m.dot(&f);
        let p_a = x.act_motion(&m).dot(&x.act_force(&f));
        assert!((p_a - p_b).abs() < 1e-13);
    }

    #[test]
    fn pure_rotation_about_point_moves_origin() {
        // Frame B sits at (1, 0, 0) in A; B spins at 1 rad/s about its z axis with its origin
        // fixed. Seen at A's origin the same rigid motion has linear velocity t × ω = (0,-1,0).
        let x = Se3::new(Matrix3::identity(), Vector3::new(1.0, 0.0, 0.0));
        let m = x.act_motion(&Motion::new(Vector3::zeros(), Vector3::z()));
        assert_eq!(m.linear, Vector3::new(0.0, -1.0, 0.0));
    }

    #[test]
    fn composition_matches_isometry() {
        let a = sample();
        let b = Se3::new(*Rotation3::from_euler_angles(-1.0, 0.2, 0.4).matrix(), Vector3::new(-0.1, 0.3, 0.0));
        let iso = a.to_isometry() * b.to_isometry();
        let p = Vector3::new(0.3, 0.1, -0.8);
        let d = (a * b).transform_point(&p) - iso.transform_point(&p.into()).coords;
        assert!(d.norm() < 1e-14);
        let p2 = (a * a.inverse()).transform_point(&p) - p;
        assert!(p2.norm() < 1e-14);
    }
}
