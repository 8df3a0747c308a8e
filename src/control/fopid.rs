//! FOPID law of eq. 13 on the scaled error: u = Kp·ė + Ki·D^(−λ)ė + Kd·D^(μ)ė.
//!
//! The three signals are produced by two GL operators ([`super::fractional`]). The derivative
//! acts on ė(t) − ė(t_0), t_0 being the first step after a reset: this is the Caputo derivative
//! for μ ≤ 1 (and for μ ∈ (1, 2) when the robot starts at rest), so a non-zero initial error
//! gives no derivative kick of size ė·h^(−μ) at the first step. The integral acts on ė itself.

use super::fractional::{GlMemory, GlOperator, History};
use super::ControlError;

/// A (P, D, I) gain triple, in the column order of eq. 23.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain (N·m/rad).
    pub kp: f64,
    /// Derivative gain (N·m·s^μ/rad).
    pub kd: f64,
    /// Integral gain (N·m/(rad·s^λ)).
    pub ki: f64,
}

/// The three signals a (FO)PID multiplies by its gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    /// Proportional signal ė (rad).
    pub p: f64,
    /// Derivative signal D^μ ė (rad/s^μ).
    pub d: f64,
    /// Integral signal D^(−λ) ė (rad·s^λ).
    pub i: f64,
}

impl PidGains {
    /// Eq. 13: Kp·p + Kd·d + Ki·i (N·m).
    pub fn torque(&self, terms: &Terms) -> f64 {
        self.kp * terms.p + self.kd * terms.d + self.ki * terms.i
    }
}

/// The fractional operators of eq. 13 (immutable; shared by all leg joints).
#[derive(Debug, Clone, PartialEq)]
pub struct Fopid {
    derivative: GlOperator,
    integral: GlOperator,
}

/// Per-joint memory of eq. 13 (mutable).
#[derive(Debug, Clone, PartialEq)]
pub struct FopidState {
    derivative: History,
    integral: History,
    /// ė(t_0), the Caputo offset; None until the first step.
    initial: Option<f64>,
}

impl Fopid {
    /// Integral order λ and derivative order μ, both in (0, 2), with the given GL memory.
    pub fn new(lambda: f64, mu: f64, memory: GlMemory) -> Result<Self, ControlError> {
        for (name, value) in [("lambda", lambda), ("mu", mu)] {
            if !(value > 0.0 && value < 2.0) {
                return Err(ControlError::FopidOrder { name, value });
            }
        }
        Ok(Fopid { derivative: GlOperator::new(mu, memory)?, integral: GlOperator::new(-lambda, memory)? })
    }

    /// A fresh (zero-memory) state for one joint.
    pub fn state(&self) -> FopidState {
        FopidState { derivative: self.derivative.history(), integral: self.integral.history(), initial: None }
    }

    /// (h^(−μ), h^λ): the GL scales for step h, computed once per control step.
    pub fn scales(&self, h: f64) -> (f64, f64) {
        (h.powf(-self.derivative.order()), h.powf(-self.integral.order()))
    }

    /// Pushes the newest scaled error ė and returns (ė, D^μ ė, D^(−λ) ė), given [`Self::scales`].
    pub fn terms(&self, state: &mut FopidState, scaled_error: f64, scales: (f64, f64)) -> Terms {
        let initial = *state.initial.get_or_insert(scaled_error);
        self.derivative.push(&mut state.derivative, scaled_error - initial);
        self.integral.push(&mut state.integral, scaled_error);
        Terms {
            p: scaled_error,
            d: scales.0 * self.derivative.sum(&state.derivative),
            i: scales.1 * self.integral.sum(&state.integral),
        }
    }
}

impl FopidState {
    /// Forgets all memory, including the Caputo offset.
    pub fn clear(&mut self) {
        self.derivative.clear();
        self.integral.clear();
        self.initial = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq13_integer_orders_on_a_ramp() {
        // ė = 0.1 + 2t sampled at h: D^1 = 2 exactly (backward difference of the offset ramp),
        // D^-1 = h·Σ ė (rectangle rule), P = ė.
        let h = 1e-3;
        let fopid = Fopid::new(1.0, 1.0, GlMemory::samples(64)).unwrap();
        let mut s = fopid.state();
        let scales = fopid.scales(h);
        let mut sum = 0.0;
        let mut last = None;
        for n in 0..10 {
            let x = 0.1 + 2.0 * n as f64 * h;
            sum += x;
            last = Some(fopid.terms(&mut s, x, scales));
        }
        let t = last.unwrap();
        assert!((t.p - 0.118).abs() < 1e-15);
        assert!((t.d - 2.0).abs() < 1e-9);
        assert!((t.i - h * sum).abs() < 1e-15);
        let g = PidGains { kp: 10.0, kd: 0.5, ki: 3.0 };
        assert!((g.torque(&t) - (1.18 + 1.0 + 3.0 * h * sum)).abs() < 1e-12);
    }

    #[test]
    fn constant_initial_error_gives_no_derivative_kick() {
        let fopid = Fopid::new(0.8, 0.6, GlMemory::samples(32)).unwrap();
        let mut s = fopid.state();
        let t = fopid.terms(&mut s, 0.05, fopid.scales(1e-3));
        assert_eq!(t.d, 0.0);
        assert!((t.i - 0.05 * 1e-3f64.powf(0.8)).abs() < 1e-18);
        s.clear();
        assert_eq!(s, fopid.state());
    }

    #[test]
    fn orders_outside_zero_two_are_rejected() {
        assert_eq!(
            Fopid::new(0.0, 1.0, GlMemory::default()),
            Err(ControlError::FopidOrder { name: "lambda", value: 0.0 })
        );
        assert_eq!(Fopid::new(1.0, 2.0, GlMemory::default()), Err(ControlError::FopidOrder { name: "mu", value: 2.0 }));
    }
}
