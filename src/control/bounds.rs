//! Box bounds of a flat parameter vector and the check every controller runs on its input.
//! Below both the controllers and the factory ([`super::params`]), which import it.

use super::ControlError;

/// Box bounds of a flat parameter vector (what the optimisers search).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamBounds {
    /// Lower bound of each parameter.
    pub lower: Vec<f64>,
    /// Upper bound of each parameter.
    pub upper: Vec<f64>,
}

impl ParamBounds {
    /// `pattern` of (lower, upper) pairs repeated `times` times.
    pub fn repeat(pattern: &[(f64, f64)], times: usize) -> Self {
        let mut b = ParamBounds::default();
        b.extend(pattern, times);
        b
    }

    /// Appends `pattern` repeated `times` times.
    pub fn extend(&mut self, pattern: &[(f64, f64)], times: usize) {
        for _ in 0..times {
            for (lo, hi) in pattern {
                self.lower.push(*lo);
                self.upper.push(*hi);
            }
        }
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.lower.len()
    }

    /// True when there are no parameters.
    pub fn is_empty(&self) -> bool {
        self.lower.is_empty()
    }

    /// True when every value lies within its bounds.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.len()
            && x.iter().zip(self.lower.iter().zip(&self.upper)).all(|(v, (lo, hi))| lo <= v && v <= hi)
    }
}

/// Checks a flat vector's length and finiteness before a controller reads it.
pub fn check_params(controller: &'static str, x: &[f64], expected: usize) -> Result<(), ControlError> {
    if x.len() != expected {
        return Err(ControlError::ParamCount { controller, expected, found: x.len() });
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(ControlError::NonFiniteParam { controller, index, value: x[index] }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_params_names_the_problem() {
        assert_eq!(
            check_params("pid", &[1.0; 3], 4),
            Err(ControlError::ParamCount { controller: "pid", expected: 4, found: 3 })
        );
        let e = check_params("pid", &[1.0, f64::INFINITY], 2).unwrap_err();
        assert_eq!(e.to_string(), "pid parameter 1 is not finite (inf)");
    }
}
