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
    /// body angular velocity at `v[3..6]`), with the noise and the constant biases of `params`.
    pub fn of(q: &DVector<f64>, v: &DVector<f64>, params: &SensingParams, noise: &mut Noise) -> Self {
        let truth = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
        let s = params.attitude_noise_rad;
        let tilt = Vector3::new(noise.gaussian(s), noise.gaussian(s), noise.gaussian(s))
            + Vector3::from(params.attitude_bias_rad);
        let g = params.gyro_noise_rad_s;
        let gyro = Vector3::new(noise.gaussian(g), noise.gaussian(g), noise.gaussian(g))
            + Vector3::from(params.gyro_bias_rad_s);
        Self {
            orientation: truth * UnitQuaternion::from_scaled_axis(tilt),
            rate: Vector3::new(v[3], v[4], v[5]) + gyro,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn biases_offset_the_reading_by_exactly_their_value() {
        // Torso rolled 0.1 rad about x, turning at (0.3, −0.2, 0.1) rad/s.
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.0, 0.0));
        let mut q = DVector::zeros(7);
        (q[3], q[4], q[5], q[6]) = (r.i, r.j, r.k, r.w);
        let mut v = DVector::zeros(6);
        (v[3], v[4], v[5]) = (0.3, -0.2, 0.1);
        let params = SensingParams {
            attitude_bias_rad: [0.0, 0.02, 0.0],
            gyro_bias_rad_s: [0.01, 0.0, -0.03],
            ..Default::default()
        };
        let reading = ImuReading::of(&q, &v, &params, &mut Noise::new(3));
        let pitched = r * UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.02, 0.0));
        assert!(reading.orientation.angle_to(&pitched) < 1e-15);
        assert!((reading.rate - Vector3::new(0.31, -0.2, 0.07)).norm() < 1e-15);
        let unbiased = ImuReading::of(&q, &v, &SensingParams::default(), &mut Noise::new(3));
        assert!(unbiased.orientation.angle_to(&r) < 1e-15);
    }
}
