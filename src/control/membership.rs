//! S-shaped membership functions exactly as MATLAB's Fuzzy Logic Toolbox defines them
//! (scikit-fuzzy's `smf`, `zmf`, `pimf` agree for a < b ≤ c < d).

/// S-shaped membership smf(x, [a b]): 0 below a, 2((x−a)/(b−a))² up to (a+b)/2,
/// 1 − 2((x−b)/(b−a))² up to b, 1 above. For a ≥ b, MATLAB's step at (a+b)/2.
pub fn smf(x: f64, a: f64, b: f64) -> f64 {
    if a >= b {
        return if x >= 0.5 * (a + b) { 1.0 } else { 0.0 };
    }
    if x <= a {
        0.0
    } else if x <= 0.5 * (a + b) {
        2.0 * ((x - a) / (b - a)).powi(2)
    } else if x <= b {
        1.0 - 2.0 * ((x - b) / (b - a)).powi(2)
    } else {
        1.0
    }
}

/// Z-shaped membership zmf(x, [a b]) = 1 − smf(x, [a b]) (MATLAB evaluates the mirrored
/// polynomial pieces, identical up to rounding). For a ≥ b, MATLAB's step at (a+b)/2.
pub fn zmf(x: f64, a: f64, b: f64) -> f64 {
    if a >= b {
        return if x <= 0.5 * (a + b) { 1.0 } else { 0.0 };
    }
    if x <= a {
        1.0
    } else if x <= 0.5 * (a + b) {
        1.0 - 2.0 * ((x - a) / (b - a)).powi(2)
    } else if x <= b {
        2.0 * ((x - b) / (b - a)).powi(2)
    } else {
        0.0
    }
}

/// Π-shaped membership pimf(x, [a b c d]) = smf(x, [a b])·zmf(x, [c d]) (MATLAB's definition).
pub fn pimf(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    smf(x, a, b) * zmf(x, c, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smf_matlab_values() {
        // smf(x, [1 8]) (MATLAB doc example range)
        assert_eq!(smf(0.0, 1.0, 8.0), 0.0);
        assert_eq!(smf(1.0, 1.0, 8.0), 0.0);
        assert!((smf(3.0, 1.0, 8.0) - 8.0 / 49.0).abs() < 1e-15);
        assert_eq!(smf(4.5, 1.0, 8.0), 0.5);
        assert!((smf(6.0, 1.0, 8.0) - 41.0 / 49.0).abs() < 1e-15);
        assert_eq!(smf(8.0, 1.0, 8.0), 1.0);
        assert_eq!(smf(9.0, 1.0, 8.0), 1.0);
    }

    #[test]
    fn zmf_matlab_values() {
        assert_eq!(zmf(1.0, 3.0, 7.0), 1.0);
        assert!((zmf(4.0, 3.0, 7.0) - 0.875).abs() < 1e-15);
        assert_eq!(zmf(5.0, 3.0, 7.0), 0.5);
        assert!((zmf(6.0, 3.0, 7.0) - 0.125).abs() < 1e-15);
        assert_eq!(zmf(7.5, 3.0, 7.0), 0.0);
    }

    #[test]
    fn pimf_matlab_values() {
        // pimf(x, [1 4 5 10]) (MATLAB doc example)
        let p = |x| pimf(x, 1.0, 4.0, 5.0, 10.0);
        assert_eq!(p(0.5), 0.0);
        assert!((p(2.0) - 2.0 / 9.0).abs() < 1e-15);
        assert!((p(3.0) - (1.0 - 2.0 / 9.0)).abs() < 1e-15);
        assert_eq!(p(4.5), 1.0);
        assert!((p(7.0) - 0.68).abs() < 1e-15);
        assert_eq!(p(7.5), 0.5);
        assert_eq!(p(10.5), 0.0);
    }

    #[test]
    fn degenerate_parameters_are_steps() {
        assert_eq!(smf(1.9, 2.0, 2.0), 0.0);
        assert_eq!(smf(2.0, 2.0, 2.0), 1.0);
        assert_eq!(zmf(2.1, 2.0, 2.0), 0.0);
    }
}
