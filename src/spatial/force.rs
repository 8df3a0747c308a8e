use nalgebra::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Neg, Sub, SubAssign};

/// A spatial force (wrench) or momentum: `linear` is the force, `angular` the moment about the
/// origin of the frame both are expressed in.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Linear part (N or kg·m/s).
    pub linear: Vector3<f64>,
    /// Angular part about the frame origin (N·m or kg·m²/s).
    pub angular: Vector3<f64>,
}

impl Force {
    /// Builds a force from its linear and angular parts.
    #[inline]
    pub const fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// A pure force `force` whose line of action passes through `point`, both in the frame of
    /// the result: the moment about the origin is `point × force`. This is how a contact force
    /// at a world-frame contact point becomes a world-frame spatial force.
    #[inline]
    pub fn at_point(point: &Vector3<f64>, force: &Vector3<f64>) -> Self {
        Self::new(*force, point.cross(force))
    }

    /// Flattens to `[linear; angular]`.
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.linear.x, self.linear.y, self.linear.z, self.angular.x, self.angular.y, self.angular.z)
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, rhs: Force) -> Force {
        Force::new(self.linear + rhs.linear, self.angular + rhs.angular)
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, rhs: Force) {
        self.linear += rhs.linear;
        self.angular += rhs.angular;
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, rhs: Force) -> Force {
        Force::new(self.linear - rhs.linear, self.angular - rhs.angular)
    }
}

impl SubAssign for Force {
    #[inline]
    fn sub_assign(&mut self, rhs: Force) {
        self.linear -= rhs.linear;
        self.angular -= rhs.angular;
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force::new(-self.linear, -self.angular)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_at_point_has_lever_moment() {
        // 2 N along +x applied at (0, 0, 1): moment about the origin is 2 N·m about +y.
        let f = Force::at_point(&Vector3::new(0.0, 0.0, 1.0), &Vector3::new(2.0, 0.0, 0.0));
        assert_eq!(f.linear, Vector3::new(2.0, 0.0, 0.0));
        assert_eq!(f.angular, Vector3::new(0.0, 2.0, 0.0));
    }
}
