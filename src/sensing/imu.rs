//! The torso IMU: orientation and body-frame angular rate of the base.

use nalgebra::{DVector, Quaternion, UnitQuaternion, Vector3};

use super::{Noise, SensingParams};

/// One IMU reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuReading {
    /// Torso orientation in the world.
    pub orientation: UnitQuaternion<f64>,
    /// Angular rate in the torso frame (rad/s), as a gyro measures it.
    pub rate: Vector3<f64>,
}

impl Default for ImuReading {
    fn default() -> Self {
        Self { orientation: UnitQuaternion::identity(), rate: Vector3::zeros() }
    }
}

impl ImuReading {
    /// The reading at the floating-base state `q`, `v` (quaternion x, y, z, w at `q[3..7]`,
    /// body angular velocity at `v[3..6]`), with the noise of `params`.
    pub fn of(q: &DVector<f64>, v: &DVector<f64>, params: &SensingParams, noise: &mut Noise) -> Self {
        let truth = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
        let s = params.attitude_noise_rad;
        let tilt = Vector3::new(noise.gaussian(s), noise.gaussian(s), noise.gaussian(s));
        let g = params.gyro_noise_rad_s;
        let gyro = Vector3::new(noise.gaussian(g), noise.gaussian(g), noise.gaussian(g));
        Self {
            orientation: truth * UnitQuaternion::from_scaled_axis(tilt),
            rate: Vector3::new(v[3], v[4], v[5]) + gyro,
        }
    }
}
