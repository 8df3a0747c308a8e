//! Control period and sensing-to-actuation latency: the servo bus between controller and joints.
//!
//! Default bus: Dynamixel protocol 2.0 at 4.5 Mbit/s (the XM430's fastest rate) with the
//! servos' return delay set to 0. One control cycle is a Sync Read of 18 servos' position and
//! velocity (a 32-byte instruction, then 18 status packets of 19 bytes) and a Sync Write of 18
//! goal currents (68 bytes): 442 bytes of 10 bits, ≈ 0.98 ms on the wire. So the controller can
//! run at 1 kHz, and the torque computed from one cycle's readings reaches the servos one period
//! later: period 1 ms, latency 1 period. (The OP3's own framework runs position control at
//! 8 ms; the paper's controllers compute torques, which need the faster loop.)

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::shown::shown;

/// Default control period (s).
pub const CONTROL_PERIOD_S: f64 = 1e-3;
/// Default sensing-to-actuation latency (s).
pub const LATENCY_S: f64 = 1e-3;
/// Longest latency accepted (s): a thousand default periods. A walking robot falls long before
/// its commands are that late, and the delay line holds one command per period of it, so a
/// typo like `--latency 1e9` must be refused, not allocated.
pub const MAX_LATENCY_S: f64 = 1.0;

/// The control loop's timing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlTiming {
    /// Control period (s): sensors are read and torques computed once a period and held.
    pub period_s: f64,
    /// From reading the sensors to the servos applying the torque computed from them (s).
    pub latency_s: f64,
}

impl Default for ControlTiming {
    fn default() -> Self {
        Self { period_s: CONTROL_PERIOD_S, latency_s: LATENCY_S }
    }
}

/// Invalid control timing.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum TimingError {
    /// The period is not a whole positive number of simulation steps.
    #[error("control period {period_s} s must be a whole number (≥ 1) of {dt} s simulation steps")]
    Period {
        /// The period (s).
        period_s: f64,
        /// The simulation step (s).
        dt: f64,
    },
    /// The latency exceeds [`MAX_LATENCY_S`].
    #[error("latency {} s is more than the {max} s accepted", shown(.latency_s))]
    TooLate {
        /// The latency (s).
        latency_s: f64,
        /// [`MAX_LATENCY_S`].
        max: f64,
    },
    /// The latency is negative, not finite, or not a whole number of control periods.
    #[error("latency {} s must be ≥ 0 and a whole number of {period_s} s control periods", shown(.latency_s))]
    Latency {
        /// The latency (s).
        latency_s: f64,
        /// The period (s).
        period_s: f64,
    },
}

impl ControlTiming {
    /// (steps per control period, latency in control periods) for simulation step `dt`.
    pub fn in_steps(&self, dt: f64) -> Result<(u64, usize), TimingError> {
        let whole = |x: f64| x.is_finite() && x >= 0.0 && (x - x.round()).abs() < 1e-6;
        let steps = self.period_s / dt;
        if !(whole(steps) && steps.round() >= 1.0) {
            return Err(TimingError::Period { period_s: self.period_s, dt });
        }
        if self.latency_s > MAX_LATENCY_S {
            return Err(TimingError::TooLate { latency_s: self.latency_s, max: MAX_LATENCY_S });
        }
        let periods = self.latency_s / self.period_s;
        if !whole(periods) {
            return Err(TimingError::Latency { latency_s: self.latency_s, period_s: self.period_s });
        }
        Ok((steps.round() as u64, periods.round() as usize))
    }
}

/// Holds each period's torques back by a fixed number of periods; zero torque before the first
/// command arrives.
pub struct TorqueDelay {
    queue: VecDeque<Vec<f64>>,
}

impl TorqueDelay {
    /// A delay of `periods` control periods for `n` joints.
    pub fn new(periods: usize, n: usize) -> Self {
        Self { queue: std::iter::repeat_n(vec![0.0; n], periods).collect() }
    }

    /// Sends this period's command; returns the torques the servos apply this period.
    pub fn send(&mut self, command: &[f64], out: &mut [f64]) {
        if self.queue.is_empty() {
            out.copy_from_slice(command);
            return;
        }
        let mut slot = self.queue.pop_front().expect("non-empty");
        out.copy_from_slice(&slot);
        slot.copy_from_slice(command);
        self.queue.push_back(slot);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latency_delays_the_torque_by_exactly_the_set_periods() {
        for periods in [0, 1, 3] {
            let mut delay = TorqueDelay::new(periods, 2);
            let mut out = [0.0; 2];
            for k in 0..10 {
                delay.send(&[k as f64, -(k as f64)], &mut out);
                let expect = if k >= periods { (k - periods) as f64 } else { 0.0 };
                assert_eq!(out, [expect, -expect], "period {k}, latency {periods}");
            }
        }
    }

    #[test]
    fn timing_is_checked_against_the_step() {
        assert_eq!(ControlTiming::default().in_steps(1e-3), Ok((1, 1)));
        assert_eq!(ControlTiming { period_s: 2e-3, latency_s: 4e-3 }.in_steps(1e-3), Ok((2, 2)));
        assert_eq!(ControlTiming { period_s: 2e-3, latency_s: 0.0 }.in_steps(1e-3), Ok((2, 0)));
        let neg = ControlTiming { period_s: 1e-3, latency_s: -1e-3 };
        assert_eq!(
            neg.in_steps(1e-3).unwrap_err().to_string(),
            "latency -0.001 s must be ≥ 0 and a whole number of 0.001 s control periods"
        );
        assert!(ControlTiming { period_s: 1.5e-3, latency_s: 0.0 }.in_steps(1e-3).is_err());
        assert!(ControlTiming { period_s: 0.0, latency_s: 0.0 }.in_steps(1e-3).is_err());
        assert!(ControlTiming { period_s: 1e-3, latency_s: f64::NAN }.in_steps(1e-3).is_err());
        assert_eq!(ControlTiming { period_s: 1e-3, latency_s: 1.0 }.in_steps(1e-3), Ok((1, 1000)));
        let late = ControlTiming { period_s: 1e-3, latency_s: 1e9 }.in_steps(1e-3).unwrap_err();
        assert_eq!(late.to_string(), "latency 1000000000 s is more than the 1 s accepted");
    }
}
