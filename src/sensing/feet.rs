//! Foot force sensing: each foot's net contact force and centre of pressure.

use nalgebra::{Isometry3, Point3, Vector2, Vector3};

use super::Noise;
use crate::balance::zmp::LOADED_FORCE_N;
use crate::contact::ContactPoint;

/// Number of feet.
pub const FEET_COUNT: usize = 2;

/// One foot's force sensor reading (world frame).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FootReading {
    /// Net contact force on the foot (N).
    pub force: Vector3<f64>,
    /// Centre of pressure on the sole (m, world), if the foot carries more than
    /// [`LOADED_FORCE_N`].
    pub cop: Option<Vector3<f64>>,
    /// The same centre of pressure in the sole frame (x forward, y left, m): what a force
    /// sensor in the foot measures.
    pub cop_sole: Option<Vector2<f64>>,
}

impl FootReading {
    /// The reading of foot `side`, whose sole centre is at `sole`, from the contact points of
    /// the last step, with force noise σ.
    pub fn of(contacts: &[ContactPoint], side: usize, sole: &Isometry3<f64>, sigma: f64, noise: &mut Noise) -> Self {
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for c in contacts.iter().filter(|c| c.foot == side) {
            force += c.force;
            moment += c.position * c.force.z;
        }
        let cop = (force.z > LOADED_FORCE_N).then(|| moment / force.z);
        let cop_sole = cop.map(|p| sole.inverse_transform_point(&Point3::from(p)).coords.xy());
        let n = Vector3::new(noise.gaussian(sigma), noise.gaussian(sigma), noise.gaussian(sigma));
        Self { force: force + n, cop, cop_sole }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cp(foot: usize, x: f64, y: f64, fz: f64) -> ContactPoint {
        let position = Vector3::new(x, y, 0.0);
        ContactPoint { link: 0, foot, position, normal: Vector3::z(), depth: 1e-3, force: Vector3::new(0.0, 0.0, fz) }
    }

    #[test]
    fn each_foot_reads_its_own_force_and_centre_of_pressure() {
        let c = [cp(0, 0.0, 0.1, 10.0), cp(0, 0.1, 0.1, 30.0), cp(1, 0.0, -0.1, 20.0), cp(1, 0.05, -0.1, 20.0)];
        let mut noise = Noise::new(1);
        let sole = Isometry3::translation(0.05, 0.1, 0.0);
        let feet = [FootReading::of(&c, 0, &sole, 0.0, &mut noise), FootReading::of(&c, 1, &sole, 0.0, &mut noise)];
        assert!((feet[0].cop.unwrap() - Vector3::new(0.075, 0.1, 0.0)).norm() < 1e-15);
        assert!((feet[0].cop_sole.unwrap() - Vector2::new(0.025, 0.0)).norm() < 1e-15);
        assert_eq!(feet[1].force, Vector3::new(0.0, 0.0, 40.0));
        assert!((feet[1].cop.unwrap() - Vector3::new(0.025, -0.1, 0.0)).norm() < 1e-15);
        let none = FootReading::of(&c, 5, &sole, 0.0, &mut noise);
        assert!(none.cop.is_none() && none.force == Vector3::zeros());
    }
}
