//! Numbers in messages: a value a user typed is shown as Rust prints it, unless that would be a
//! wall of digits (`1e300` prints as 301 of them), which is then shown as `1e300`.

use std::fmt;

/// Displays an `f64` like `{}` for magnitudes in [1e-6, 1e15) and for 0, ±∞ and NaN, like
/// `{:e}` otherwise. Both forms read back as the same number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shown(pub f64);

/// [`Shown`] of a field, for `#[error(...)]` attributes, which pass fields by reference.
pub fn shown(x: &f64) -> Shown {
    Shown(*x)
}

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-6..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Shown;

    #[test]
    fn everyday_numbers_as_typed_extreme_ones_in_scientific_notation() {
        let s = |x: f64| Shown(x).to_string();
        assert_eq!(
            [s(2.5), s(0.001), s(-40.0), s(0.0), s(f64::NAN), s(f64::NEG_INFINITY)],
            ["2.5", "0.001", "-40", "0", "NaN", "-inf"]
        );
        assert_eq!([s(1e300), s(-3e20), s(1e-9), s(f64::MAX)], ["1e300", "-3e20", "1e-9", "1.7976931348623157e308"]);
        for x in [1e300, -3e20, 1e-9, 2.5] {
            assert_eq!(s(x).parse::<f64>().unwrap(), x);
        }
    }
}
