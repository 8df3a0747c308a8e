//! Nonlinear error gain of eq. 12 and the scaled error ė = e·K(e) fed to eq. 13.
//!
//! Eq. 12: K(e) = K0 + K1·(2/(1 + exp(−K2·e)) − 1) = K0 + K1·tanh(K2·e/2).
//!
//! Read literally ([`GainShape::Odd`]) K is odd about K0: a positive error raises the gain
//! towards K0 + K1, a negative error lowers it towards K0 − K1 (and flips its sign when
//! K1 > K0), so the controller would push harder one way than the other for the same |e|. The
//! purpose stated by the paper's ref. \[24\] (a nonlinear PID that acts harder on large errors) is a
//! schedule on the error magnitude, so the default is [`GainShape::Magnitude`]: K(|e|), which
//! rises from K0 at e = 0 to K0 + K1 for |e| → ∞ and keeps ė = e·K(|e|) odd and monotone in e.
//! Both readings agree for e ≥ 0.

/// Which reading of eq. 12 to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainShape {
    /// Literal eq. 12: K(e), ranging over (K0 − K1, K0 + K1).
    Odd,
    /// Magnitude schedule K(|e|), ranging over [K0, K0 + K1) (the default).
    Magnitude,
}

/// Parameters of the nonlinear gain of eq. 12 (fixed, not trained).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonlinearGain {
    /// Gain at zero error (dimensionless).
    pub k0: f64,
    /// Gain added for large errors (dimensionless).
    pub k1: f64,
    /// Steepness (1/rad).
    pub k2: f64,
    /// Reading of eq. 12.
    pub shape: GainShape,
}

impl Default for NonlinearGain {
    /// The values plotted in the paper's Fig. 2 (K0 = 1, K1 = 1, K2 = 2) with the magnitude
    /// reading: the scaled error equals e for small errors and approaches 2e for |e| ≫ 0.5 rad,
    /// so the joint gains below keep their physical meaning near the reference.
    fn default() -> Self {
        NonlinearGain { k0: 1.0, k1: 1.0, k2: 2.0, shape: GainShape::Magnitude }
    }
}

impl NonlinearGain {
    /// Eq. 12, K(e), in the tanh form (equal to the logistic form, without its overflow).
    pub fn gain(&self, e: f64) -> f64 {
        let x = match self.shape {
            GainShape::Odd => e,
            GainShape::Magnitude => e.abs(),
        };
        self.k0 + self.k1 * (0.5 * self.k2 * x).tanh()
    }

    /// Scaled error ė = e·K(e) of eq. 13 (rad), the paper's network input λ_j.
    pub fn scaled(&self, e: f64) -> f64 {
        e * self.gain(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn logistic_form(g: &NonlinearGain, e: f64) -> f64 {
        g.k0 + g.k1 * (2.0 / (1.0 + (-g.k2 * e).exp()) - 1.0)
    }

    #[test]
    fn eq12_at_zero_and_both_limits() {
        let odd = NonlinearGain { shape: GainShape::Odd, ..Default::default() };
        let mag = NonlinearGain::default();
        for g in [odd, mag] {
            assert_eq!(g.gain(0.0), 1.0);
            assert!((g.gain(1e3) - 2.0).abs() < 1e-15);
        }
        assert!((odd.gain(-1e3) - 0.0).abs() < 1e-15);
        assert!((mag.gain(-1e3) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn eq12_tanh_form_matches_logistic_form_and_hand_value() {
        let odd = NonlinearGain { shape: GainShape::Odd, ..Default::default() };
        for e in [-2.0, -0.3, 0.0, 0.1, 0.7, 3.0] {
            assert!((odd.gain(e) - logistic_form(&odd, e)).abs() < 1e-14);
        }
        // K(0.5) = 1 + tanh(0.5) = 1.46211715726001
        assert!((odd.gain(0.5) - 1.462_117_157_260_01).abs() < 1e-13);
        let mag = NonlinearGain::default();
        assert!((mag.gain(-0.5) - 1.462_117_157_260_01).abs() < 1e-13);
        assert!((odd.gain(-0.5) - (1.0 - 0.462_117_157_260_01)).abs() < 1e-13);
    }

    #[test]
    fn magnitude_scaled_error_is_odd_literal_is_not() {
        let mag = NonlinearGain::default();
        let odd = NonlinearGain { shape: GainShape::Odd, ..mag };
        assert_eq!(mag.scaled(-0.2), -mag.scaled(0.2));
        assert!((odd.scaled(-0.2) + odd.scaled(0.2)).abs() > 0.07);
        assert!((mag.scaled(0.2) - 0.2 * (1.0 + 0.2f64.tanh())).abs() < 1e-15);
    }
}
