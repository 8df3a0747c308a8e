use nalgebra::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use super::Force;

/// A spatial motion vector: a twist (velocity) or a spatial acceleration.
///
/// `linear` is the velocity of the point at the frame origin, `angular` the angular velocity,
/// both expressed in the same frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Linear part (m/s or m/s²).
    pub linear: Vector3<f64>,
    /// Angular part (rad/s or rad/s²).
    pub angular: Vector3<f64>,
}

impl Motion {
    /// Builds a motion from its linear and angular parts.
    #[inline]
    pub const fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// Reads `[linear; angular]` from a 6-vector.
    #[inline]
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }

    /// Flattens to `[linear; angular]`.
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.linear.x, self.linear.y, self.linear.z, self.angular.x, self.angular.y, self.angular.z)
    }

    /// Motion cross product `self ×ₘ other` (rate of change of `other` seen from a frame moving
    /// with twist `self`).
    #[inline]
    pub fn cross(&self, other: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&other.linear) + self.linear.cross(&other.angular),
            self.angular.cross(&other.angular),
        )
    }

    /// Force cross product `self ×* f` (the dual of [`Motion::cross`]); `v ×* (I v)` is the
    /// gyroscopic/Coriolis force of a body with twist `v`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(self.angular.cross(&f.linear), self.angular.cross(&f.angular) + self.linear.cross(&f.linear))
    }

    /// Power `self · f` of a force acting on this motion.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, rhs: Motion) -> Motion {
        Motion::new(self.linear + rhs.linear, self.angular + rhs.angular)
    }
}

impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, rhs: Motion) {
        self.linear += rhs.linear;
        self.angular += rhs.angular;
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, rhs: Motion) -> Motion {
        Motion::new(self.linear - rhs.linear, self.angular - rhs.angular)
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion::new(-self.linear, -self.angular)
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion::new(self.linear * s, self.angular * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_force_is_dual_of_cross() {
        // (v ×ₘ m) · f = −m · (v ×* f) for all v, m, f: the defining duality.
        let v = Motion::new(Vector3::new(0.3, -1.0, 2.0), Vector3::new(1.5, 0.2, -0.7));
        let m = Motion::new(Vector3::new(-0.4, 0.9, 0.1), Vector3::new(0.6, -1.1, 0.8));
        let f = Force::new(Vector3::new(2.0, 0.5, -1.0), Vector3::new(-0.3, 0.7, 1.2));
        let lhs = v.cross(&m).dot(&f);
        let rhs = -m.dot(&v.cross_force(&f));
        assert!((lhs - rhs).abs() < 1e-12, "{lhs} vs {rhs}");
        assert!(lhs.abs() > 1e-3, "test vectors must not be degenerate");
    }

    #[test]
    fn vector_round_trip_keeps_linear_first() {
        let m = Motion::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0));
        let v = m.to_vector();
        assert_eq!(v[0], 1.0);
        assert_eq!(v[3], 4.0);
        assert_eq!(Motion::from_vector(&v), m);
    }
}
