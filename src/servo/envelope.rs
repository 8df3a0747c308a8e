//! The servo's torque–speed envelope (the DC-motor model) and its encoder resolution.
//!
//! A DC motor's torque falls linearly with speed, from the stall torque τ_s at rest to zero at
//! the no-load speed ω_0, because the back-EMF eats the supply voltage. So while the servo
//! drives (τ·ω > 0) it can deliver at most τ_s·(1 − |ω|/ω_0) (nothing beyond ω_0), and while it
//! brakes (τ·ω < 0) the back-EMF adds to the current and the limit is the stall torque τ_s (the
//! driver's current limit). The envelope acts on the true joint speed.

use super::ServoSpec;

/// One joint's servo: what the plant needs of its [`ServoSpec`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Stall torque τ_s (N·m).
    pub stall_torque: f64,
    /// No-load speed ω_0 (rad/s).
    pub no_load_speed: f64,
    /// One encoder count (rad): 2π / counts per revolution.
    pub encoder_resolution: f64,
}

/// Tolerance (N·m) of [`Servo::exceeds`]: far below any torque that matters, far above rounding.
const ENVELOPE_TOL_NM: f64 = 1e-9;

impl Servo {
    /// The servo of a table entry (rpm → rad/s, counts → rad).
    pub fn from_spec(s: &ServoSpec) -> Self {
        Self {
            stall_torque: s.stall_torque_nm,
            no_load_speed: s.no_load_speed_rpm * std::f64::consts::TAU / 60.0,
            encoder_resolution: std::f64::consts::TAU / f64::from(s.encoder_counts_per_rev),
        }
    }

    /// The torque range `(min, max)` (N·m) the servo can deliver at joint speed `omega`
    /// (rad/s): the driving side shrinks with speed, the braking side is τ_s.
    pub fn torque_range(&self, omega: f64) -> (f64, f64) {
        let drive = self.stall_torque * (1.0 - omega.abs() / self.no_load_speed).max(0.0);
        if omega >= 0.0 {
            (-self.stall_torque, drive)
        } else {
            (-drive, self.stall_torque)
        }
    }

    /// `tau` clamped into the envelope at `omega`.
    pub fn apply(&self, tau: f64, omega: f64) -> f64 {
        let (lo, hi) = self.torque_range(omega);
        tau.clamp(lo, hi)
    }

    /// Whether `tau` lies outside the envelope at `omega` (the metrics' independent check).
    pub fn exceeds(&self, tau: f64, omega: f64) -> bool {
        let (lo, hi) = self.torque_range(omega);
        tau < lo - ENVELOPE_TOL_NM || tau > hi + ENVELOPE_TOL_NM
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XM430: Servo = Servo { stall_torque: 4.1, no_load_speed: 4.817, encoder_resolution: 1e-3 };

    #[test]
    fn at_no_load_speed_no_driving_torque_and_full_braking_torque() {
        let w0 = XM430.no_load_speed;
        assert_eq!(XM430.apply(3.0, w0), 0.0, "driving at +ω0");
        assert_eq!(XM430.apply(-10.0, w0), -4.1, "braking at +ω0");
        assert_eq!(XM430.apply(-3.0, -w0), 0.0, "driving at −ω0");
        assert_eq!(XM430.apply(10.0, -w0), 4.1, "braking at −ω0");
        assert_eq!(XM430.apply(3.0, 2.0 * w0), 0.0, "beyond ω0");
    }

    #[test]
    fn driving_torque_falls_linearly_from_stall() {
        assert_eq!(XM430.apply(10.0, 0.0), 4.1);
        assert_eq!(XM430.apply(-10.0, 0.0), -4.1);
        assert!((XM430.apply(10.0, 0.5 * XM430.no_load_speed) - 2.05).abs() < 1e-12);
        assert!((XM430.apply(-10.0, -0.25 * XM430.no_load_speed) + 3.075).abs() < 1e-12);
        assert_eq!(XM430.apply(1.0, 0.5 * XM430.no_load_speed), 1.0, "inside: unchanged");
    }

    #[test]
    fn exceeds_flags_only_torques_outside_the_envelope() {
        for &w in &[-6.0, -2.0, 0.0, 1.0, 4.817, 7.0] {
            for &t in &[-9.0, -4.1, -1.0, 0.0, 2.0, 4.1, 9.0] {
                assert!(!XM430.exceeds(XM430.apply(t, w), w), "clamped τ {t} at ω {w}");
            }
        }
        assert!(XM430.exceeds(2.1, 0.5 * XM430.no_load_speed));
        assert!(XM430.exceeds(-4.2, 1.0));
    }
}
