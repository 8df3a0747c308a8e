//! Gamma function by the Lanczos approximation (g = 7, 9 coefficients), used for the closed forms
//! of fractional derivatives and the short-memory error bound.

use std::f64::consts::PI;

const G: f64 = 7.0;
/// The published Lanczos coefficients, kept digit for digit.
#[allow(clippy::excessive_precision)]
const COEFFS: [f64; 9] = [
    0.999_999_999_999_809_93,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_13,
    -176.615_029_162_140_59,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_571_6e-6,
    1.505_632_735_149_311_6e-7,
];

/// Γ(x) for real x (relative error ~1e-15 for moderate x); the reflection formula
/// Γ(x)Γ(1−x) = π/sin(πx) covers x < 1/2. Returns ±inf or NaN at the poles x = 0, −1, −2, ….
pub fn gamma(x: f64) -> f64 {
    if x < 0.5 {
        PI / ((PI * x).sin() * gamma(1.0 - x))
    } else {
        let x = x - 1.0;
        let a = COEFFS[1..].iter().enumerate().fold(COEFFS[0], |acc, (i, c)| acc + c / (x + i as f64 + 1.0));
        let t = x + G + 0.5;
        (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_known_values() {
        let sqrt_pi = PI.sqrt();
        let cases = [
            (1.0, 1.0),
            (2.0, 1.0),
            (5.0, 24.0),
            (10.0, 362_880.0),
            (0.5, sqrt_pi),
            (1.5, 0.5 * sqrt_pi),
            (2.5, 0.75 * sqrt_pi),
            (-0.5, -2.0 * sqrt_pi),
            (-1.5, 4.0 / 3.0 * sqrt_pi),
            (0.1, 9.513_507_698_668_732),
            (1.0 / 3.0, 2.678_938_534_707_747_6),
        ];
        for (x, want) in cases {
            let got = gamma(x);
            assert!(((got - want) / want).abs() < 1e-13, "Γ({x}) = {got}, want {want}");
        }
    }
}
