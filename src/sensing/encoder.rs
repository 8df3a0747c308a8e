//! Joint encoders: angles in whole counts, rates estimated from the counts.
//!
//! The XM430 reports its position in counts of 2π/4096 and its velocity in units of 0.229 rev/min
//! (the e-manual's "Present Velocity"). ROBOTIS does not publish its velocity estimator; gaitlab
//! uses the plain one a servo can run from its encoder alone: the count difference over a window
//! of [`RATE_WINDOW`] control periods, reported in whole velocity units. At 1 ms periods one
//! count over 8 ms is 0.19 rad/s, the rate resolution the D terms then see.

/// Default rate window (control periods).
pub const RATE_WINDOW: usize = 8;

/// The XM430's velocity unit, 0.229 rev/min, in rad/s.
pub const VELOCITY_UNIT_RAD_S: f64 = 0.229 * std::f64::consts::TAU / 60.0;

/// The encoders of all joints, with the count history the rate estimate needs.
pub struct Encoders {
    resolution: Vec<f64>,
    period: f64,
    window: usize,
    /// Ring of the last `window` readings' counts (`window × joints`, oldest at `next`).
    history: Vec<i64>,
    next: usize,
    started: bool,
}

impl Encoders {
    /// Encoders of `resolution` rad per count (per joint), read every `period` s, rates over
    /// `window` readings.
    pub fn new(resolution: Vec<f64>, period: f64, window: usize) -> Self {
        let window = window.max(1);
        let history = vec![0; window * resolution.len()];
        Self { resolution, period, window, history, next: 0, started: false }
    }

    /// Reads the angles `q` (true angle plus any noise), writing the sensed angles and rates.
    /// The first reading fills the history, so rates start at 0.
    pub fn read(&mut self, q: impl Iterator<Item = f64>, q_out: &mut [f64], v_out: &mut [f64]) {
        let n = self.resolution.len();
        let span = self.window as f64 * self.period;
        let row = self.next * n;
        for (j, (x, &r)) in q.zip(&self.resolution).enumerate() {
            let c = round(x / r) as i64;
            if !self.started {
                for k in 0..self.window {
                    self.history[k * n + j] = c;
                }
            }
            let oldest = std::mem::replace(&mut self.history[row + j], c);
            q_out[j] = c as f64 * r;
            let rate = (c - oldest) as f64 * r / span;
            v_out[j] = round(rate / VELOCITY_UNIT_RAD_S) * VELOCITY_UNIT_RAD_S;
        }
        self.started = true;
        self.next = (self.next + 1) % self.window;
    }
}

/// `x.round()` (halves away from zero, the sign of a zero kept), bit for bit, without the libm
/// call that `f64::round` is on the x86-64 baseline (no SSE4.1 `roundsd`): the encoders round
/// 36 times a control period, and the calls were 1 % of a walking step.
#[inline]
fn round(x: f64) -> f64 {
    // 2^52: from there on every f64 is a whole number.
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x.round();
    }
    let t = (x as i64) as f64; // towards zero, exact below 2^52
    let frac = x - t; // exact: the bits of x below the units place
    let r = if frac >= 0.5 {
        t + 1.0
    } else if frac <= -0.5 {
        t - 1.0
    } else {
        t
    };
    r.copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_is_f64_round_bit_for_bit() {
        let halfway_below = 0.5 - f64::EPSILON / 4.0; // 0.49999999999999994
        let mut xs =
            vec![0.0, -0.0, 0.3, -0.3, 0.5, -0.5, 1.5, -2.5, 2.5000000000000004, halfway_below, -halfway_below];
        xs.extend([4_503_599_627_370_495.5, -4_503_599_627_370_495.5, 4_503_599_627_370_496.0, 1e300, -1e300]);
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::MIN_POSITIVE, 12_345.678_9, -98_765.432_1]);
        xs.extend((0..2000).map(|k| (k as f64 - 1000.0) * 0.2501));
        for x in xs {
            assert_eq!(round(x).to_bits(), x.round().to_bits(), "{x}");
        }
        assert!(round(f64::NAN).is_nan());
    }
    use std::f64::consts::TAU;

    #[test]
    fn angles_are_whole_counts_of_two_pi_over_4096() {
        let res = TAU / 4096.0;
        let mut enc = Encoders::new(vec![res; 3], 1e-3, 8);
        let truth = [0.1234567, -1.0, 3.0 * res + 0.49 * res];
        let (mut q, mut v) = ([0.0; 3], [0.0; 3]);
        enc.read(truth.iter().copied(), &mut q, &mut v);
        for (s, t) in q.iter().zip(&truth) {
            let counts = s / res;
            assert!((counts - counts.round()).abs() < 1e-9, "{s} is not a whole count");
            assert!((s - t).abs() <= 0.5 * res + 1e-15, "{s} vs {t}");
        }
        assert_eq!(q[2], 3.0 * res);
        assert_eq!(v, [0.0; 3]);
        // Two angles a hair either side of a half count read one count apart: the step is
        // exactly 2π/4096.
        enc.read([0.5001 * res, 0.4999 * res, 0.0].into_iter(), &mut q, &mut v);
        assert_eq!(q[0] - q[1], TAU / 4096.0);
    }

    #[test]
    fn rate_is_the_count_difference_over_the_window() {
        let res = TAU / 4096.0;
        let (period, window) = (1e-3, 8);
        let mut enc = Encoders::new(vec![res], period, window);
        let (mut q, mut v) = ([0.0], [0.0]);
        let speed = 2.0; // rad/s
        for k in 0..40 {
            enc.read(std::iter::once(speed * k as f64 * period), &mut q, &mut v);
        }
        // After the window has filled, the estimate is within one count over the window (and one
        // velocity unit) of the truth.
        let tol = res / (window as f64 * period) + VELOCITY_UNIT_RAD_S;
        assert!((v[0] - speed).abs() <= tol, "{} vs {speed}", v[0]);
        let units = v[0] / VELOCITY_UNIT_RAD_S;
        assert!((units - units.round()).abs() < 1e-9, "whole velocity units: {units}");
    }
}
