//! What the controllers and the stabiliser see: joint encoders, a torso IMU and foot force
//! sensors, never the true state.
//!
//! - [`encoder`]: angles quantised to one count (2π/4096 for the XM430), rates estimated from
//!   the counts over a window, as a servo does.
//! - [`imu`]: torso orientation and body-frame angular rate.
//! - [`feet`]: each foot's net force and centre of pressure.
//!
//! Noise levels are parameters ([`SensingParams`]), 0 by default; noise is Gaussian, drawn from
//! a generator seeded by the episode seed, so a run is reproducible bit for bit.

pub mod encoder;
pub mod feet;
pub mod imu;
mod noise;

pub use encoder::Encoders;
pub use feet::{FootReading, FEET_COUNT};
pub use imu::ImuReading;
pub use noise::Noise;

use nalgebra::{DVector, Isometry3};
use serde::{Deserialize, Serialize};

use crate::contact::ContactPoint;
use crate::shown::shown;

/// Sensor noise (standard deviations, 0 = none), the IMU's constant biases, and the rate
/// estimator's window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensingParams {
    /// Joint angle noise before quantisation (rad).
    pub encoder_noise_rad: f64,
    /// IMU attitude noise, per axis (rad).
    pub attitude_noise_rad: f64,
    /// IMU rate (gyro) noise, per axis (rad/s).
    pub gyro_noise_rad_s: f64,
    /// IMU attitude bias: a constant rotation (scaled axis, torso frame, rad) between the true
    /// and the reported orientation, what an uncalibrated accelerometer offset leaves.
    pub attitude_bias_rad: [f64; 3],
    /// IMU gyro bias, per axis (rad/s): the zero-rate offset left after calibration.
    pub gyro_bias_rad_s: [f64; 3],
    /// Foot force noise, per axis and foot (N).
    pub force_noise_n: f64,
    /// Joint rates are the encoder difference over this many control periods.
    pub rate_window: usize,
}

impl Default for SensingParams {
    fn default() -> Self {
        Self {
            encoder_noise_rad: 0.0,
            attitude_noise_rad: 0.0,
            gyro_noise_rad_s: 0.0,
            attitude_bias_rad: [0.0; 3],
            gyro_bias_rad_s: [0.0; 3],
            force_noise_n: 0.0,
            rate_window: encoder::RATE_WINDOW,
        }
    }
}

impl SensingParams {
    /// Checks every field: noise finite and ≥ 0, biases finite, a window of at least one period.
    pub fn validate(&self) -> Result<(), SensingError> {
        let fields = [
            ("encoder_noise_rad", self.encoder_noise_rad),
            ("attitude_noise_rad", self.attitude_noise_rad),
            ("gyro_noise_rad_s", self.gyro_noise_rad_s),
            ("force_noise_n", self.force_noise_n),
        ];
        if let Some((field, value)) = fields.into_iter().find(|(_, v)| !(v.is_finite() && *v >= 0.0)) {
            return Err(SensingError::Noise { field, value });
        }
        let biases = [("attitude_bias_rad", self.attitude_bias_rad), ("gyro_bias_rad_s", self.gyro_bias_rad_s)];
        if let Some((field, b)) = biases.into_iter().find(|(_, b)| b.iter().any(|x| !x.is_finite())) {
            let value = b.into_iter().find(|x| !x.is_finite()).unwrap_or(f64::NAN);
            return Err(SensingError::Bias { field, value });
        }
        if self.rate_window == 0 {
            return Err(SensingError::RateWindow);
        }
        Ok(())
    }
}

/// Invalid sensing parameters.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SensingError {
    /// A noise level is negative or not finite.
    #[error("sensing: `{field}` must be a finite number ≥ 0, got {}", shown(.value))]
    Noise {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A bias is not finite.
    #[error("sensing: `{field}` must be finite, got {}", shown(.value))]
    Bias {
        /// The field.
        field: &'static str,
        /// The offending component.
        value: f64,
    },
    /// The rate window is zero.
    #[error("sensing: `rate_window` must be at least 1 control period")]
    RateWindow,
}

/// One control period's sensor readings.
#[derive(Clone, Debug, PartialEq)]
pub struct Readings {
    /// Joint angles (rad).
    pub q: Vec<f64>,
    /// Joint rates (rad/s).
    pub v: Vec<f64>,
    /// Torso IMU.
    pub imu: ImuReading,
    /// Left and right foot force sensors.
    pub feet: [FootReading; FEET_COUNT],
}

impl Readings {
    /// Zeroed readings for `n` joints.
    pub fn new(n: usize) -> Self {
        Self { q: vec![0.0; n], v: vec![0.0; n], imu: ImuReading::default(), feet: Default::default() }
    }
}

/// The sensors of one robot: exact (the idealised plant) or real (quantised, estimated, noisy).
pub struct Sensors {
    encoders: Option<Encoders>,
    params: SensingParams,
    noise: Noise,
}

impl Sensors {
    /// Sensors that read the true state exactly (the paper's idealised plant).
    pub fn exact() -> Self {
        Self { encoders: None, params: SensingParams::default(), noise: Noise::new(0) }
    }

    /// Real sensors: encoders of `resolution` (rad per count, per joint) read every `period` s.
    pub fn real(resolution: Vec<f64>, period: f64, params: SensingParams, seed: u64) -> Self {
        Self { encoders: Some(Encoders::new(resolution, period, params.rate_window)), params, noise: Noise::new(seed) }
    }

    /// Reads the sensors into `out` at the floating-base state `q`, `v` (joints last), with the
    /// contacts of the last step and the feet's sole poses `soles` (left, right).
    pub fn read(
        &mut self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        contacts: &[ContactPoint],
        soles: &[Isometry3<f64>; FEET_COUNT],
        out: &mut Readings,
    ) {
        let nj = out.q.len();
        let (jq, jv) = (&q.as_slice()[q.len() - nj..], &v.as_slice()[v.len() - nj..]);
        match &mut self.encoders {
            None => {
                out.q.copy_from_slice(jq);
                out.v.copy_from_slice(jv);
            }
            Some(enc) => {
                let sigma = self.params.encoder_noise_rad;
                let noise = &mut self.noise;
                enc.read(jq.iter().map(|&x| x + noise.gaussian(sigma)), &mut out.q, &mut out.v);
            }
        }
        out.imu = ImuReading::of(q, v, &self.params, &mut self.noise);
        for (side, (reading, sole)) in out.feet.iter_mut().zip(soles).enumerate() {
            *reading = FootReading::of(contacts, side, sole, self.params.force_noise_n, &mut self.noise);
        }
    }
}
