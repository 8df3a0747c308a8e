//! Joint encoders: angles in whole counts, rates estimated from the counts.
//!
//! The XM430 reports its position in counts of 2π/4096 and its velocity in units of 0.229 rev/min
//! (the e-manual's "Present Velocity"). ROBOTIS does not publish its velocity estimator; gaitlab
//! uses the plain one a servo can run from its encoder alone: the count difference over a window
//! of [`RATE_WINDOW`] control periods, reported in whole velocity units. At 1 ms periods one
//! count over 8 ms is 0.19 rad/s, the rate resolution the D terms then see.

/// Default rate window (control periods), for the XM430's encoder ([`window_for`]).
pub const RATE_WINDOW: usize = 8;

/// One count of the XM430's encoder (2π/4096 rad), the encoder [`RATE_WINDOW`] is sized for.
pub const XM430_COUNT_RAD: f64 = std::f64::consts::TAU / 4096.0;

/// The rate window (control periods) encoders of `resolution` rad a count (the coarsest joint's)
/// use when `window` is sized for the XM430's: `window` for its counts or coarser; finer ones
/// reach the same rate resolution (one count over the window) in proportionally fewer periods,
/// and take those, at least one. The D terms then see rates as fine as the XM430's with less
/// lag: 65 536 counts a turn take one period. The lag matters on robots heavier than the biped:
/// with 8 periods (4 ms of lag, on top of the bus's 1 ms) the G1's flat walks fell at leg gains
/// the stairs need (see [`crate::robot::Walker`]).
pub fn window_for(window: usize, resolution: f64) -> usize {
    let periods = (window as f64 * resolution / XM430_COUNT_RAD - 1e-9).ceil();
    if periods.is_nan() {
        return window;
    }
    (periods as usize).clamp(1, window.max(1))
}

/// The XM430's velocity unit, 0.229 rev/min, in rad/s.
pub const VELOCITY_UNIT_RAD_S: f64 = 0.229 * std::f64::consts::TAU / 60.0;

/// Count differences over the window (±) whose rates [`Encoders`] looks up instead of dividing:
/// 128 counts of 2π/4096 over 8 ms is 24.5 rad/s, more than any joint of a walk reaches; a
/// larger difference is computed as it comes.
const RATE_TABLE: i64 = 128;

/// The encoders of all joints, with the count history the rate estimate needs.
pub struct Encoders {
    resolution: Vec<f64>,
    /// The rate window in seconds (window × period).
    span: f64,
    window: usize,
    /// Ring of the last `window` readings' counts (`window × joints`, oldest at `next`).
    history: Vec<i64>,
    next: usize,
    started: bool,
    /// [`rate`] of the count differences −[`RATE_TABLE`]..=[`RATE_TABLE`], one row per distinct
    /// resolution: the same numbers bit for bit, without the two divisions a joint a period
    /// (the encoders' share of a walking step halved).
    rates: Vec<f64>,
    /// Each joint's row in `rates` (its first entry's index).
    rate_row: Vec<usize>,
}

impl Encoders {
    /// Encoders of `resolution` rad per count (per joint), read every `period` s, rates over
    /// `window` readings.
    pub fn new(resolution: Vec<f64>, period: f64, window: usize) -> Self {
        let window = window.max(1);
        let span = window as f64 * period;
        let history = vec![0; window * resolution.len()];
        let (mut rates, mut rate_row) = (Vec::new(), Vec::with_capacity(resolution.len()));
        for (j, &r) in resolution.iter().enumerate() {
            let row = match resolution[..j].iter().position(|p| p.to_bits() == r.to_bits()) {
                Some(same) => rate_row[same],
                None => {
                    rates.extend((-RATE_TABLE..=RATE_TABLE).map(|d| rate(d, r, span)));
                    rates.len() - (2 * RATE_TABLE + 1) as usize
                }
            };
            rate_row.push(row);
        }
        Self { resolution, span, window, history, next: 0, started: false, rates, rate_row }
    }

    /// Reads the angles `q` (true angle plus any noise), writing the sensed angles and rates.
    /// The first reading fills the history, so rates start at 0.
    pub fn read(&mut self, q: impl Iterator<Item = f64>, q_out: &mut [f64], v_out: &mut [f64]) {
        let n = self.resolution.len();
        let row = self.next * n;
        for (j, (x, &r)) in q.zip(&self.resolution).enumerate() {
            let c = round_to_count(x / r);
            if !self.started {
                for k in 0..self.window {
                    self.history[k * n + j] = c;
                }
            }
            let oldest = std::mem::replace(&mut self.history[row + j], c);
            q_out[j] = c as f64 * r;
            let d = c - oldest;
            // d + RATE_TABLE as an index, any d outside the table wrapping past its end.
            let k = d.wrapping_add(RATE_TABLE) as u64;
            v_out[j] = if k <= 2 * RATE_TABLE as u64 {
                self.rates[self.rate_row[j] + k as usize]
            } else {
                rate(d, r, self.span)
            };
        }
        self.started = true;
        self.next = (self.next + 1) % self.window;
    }
}

/// The rate a count difference `d` over a window of `span` s reads at resolution `r`: d·r/span,
/// in whole velocity units.
fn rate(d: i64, r: f64, span: f64) -> f64 {
    round(d as f64 * r / span / VELOCITY_UNIT_RAD_S) * VELOCITY_UNIT_RAD_S
}

/// `x.round() as i64` (halves away from zero, saturating, NaN to 0), bit for bit, without a
/// branch on the fraction: a branch there goes either way at random (a reading's fraction of a
/// count is noise), and the mispredictions, each waiting again on the division before it, made
/// the encoders 8 % of a walking step's time for 3 % of its instructions.
#[inline]
fn round_to_count(x: f64) -> i64 {
    // Towards zero, saturating, NaN to 0.
    let t = x as i64;
    // Exact: below 2^52 the bits of x below the units place; above, 0 (x is whole) until the
    // saturation, where the fraction's sign still points the right way.
    let frac = x - t as f64;
    t.saturating_add(i64::from(frac >= 0.5)).saturating_sub(i64::from(frac <= -0.5))
}

/// `x.round()` (halves away from zero, the sign of a zero kept), bit for bit, without the libm
/// call that `f64::round` is on the x86-64 baseline (no SSE4.1 `roundsd`) and, for the
/// encoders' readings, without a branch on the fraction ([`round_to_count`]).
#[inline]
fn round(x: f64) -> f64 {
    // 2^52: from there on every f64 is a whole number. A branch that always goes one way.
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x.round();
    }
    (round_to_count(x) as f64).copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finer_encoders_take_proportionally_fewer_periods_for_the_same_rate_resolution() {
        let counts = |n: f64| std::f64::consts::TAU / n;
        // 8 × (2π/n) / (2π/4096) periods, rounded up, between 1 and the window.
        assert_eq!(window_for(8, counts(4096.0)), 8);
        assert_eq!(window_for(8, counts(8192.0)), 4);
        assert_eq!(window_for(8, counts(16384.0)), 2);
        assert_eq!(window_for(8, counts(65536.0)), 1);
        assert_eq!(window_for(8, counts(10000.0)), 4); // 3.28 periods
        assert_eq!(window_for(8, counts(1024.0)), 8); // coarser: never longer than asked
        assert_eq!(window_for(3, counts(65536.0)), 1);
        assert_eq!(window_for(8, f64::NAN), 8);
    }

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
            assert_eq!(round_to_count(x), x.round() as i64, "{x}");
        }
        assert!(round(f64::NAN).is_nan());
        assert_eq!(round_to_count(f64::NAN), 0);
        for x in [9.3e18, -9.3e18, 9_223_372_036_854_775_807.0, -9_223_372_036_854_775_808.0] {
            assert_eq!(round_to_count(x), x.round() as i64, "{x}");
        }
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
    fn tabulated_rates_are_the_computed_ones_inside_and_outside_the_table() {
        // Two resolutions (two table rows), window 1: each reading's rate is its difference from
        // the one before, d counts over one period.
        let (res, period) = ([TAU / 4096.0, TAU / 1000.0], 1e-3);
        let mut enc = Encoders::new(vec![res[0], res[1], res[0]], period, 1);
        let (mut q, mut v) = ([0.0; 3], [0.0; 3]);
        enc.read([0.0; 3].into_iter(), &mut q, &mut v);
        let mut last = 0;
        for d in (-300..=300).step_by(7).chain([RATE_TABLE, -RATE_TABLE, RATE_TABLE + 1, -RATE_TABLE - 1]) {
            let counts = last + d;
            enc.read([0, 1, 0].map(|j| counts as f64 * res[j % 2] * (1.0 + 1e-9)).into_iter(), &mut q, &mut v);
            for (j, &r) in [res[0], res[1], res[0]].iter().enumerate() {
                let expected = (d as f64 * r / period / VELOCITY_UNIT_RAD_S).round() * VELOCITY_UNIT_RAD_S;
                assert_eq!(v[j].to_bits(), expected.to_bits(), "d = {d}, joint {j}");
            }
            last = counts;
        }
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
