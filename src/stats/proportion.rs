//! Binomial proportions: the Wilson score interval.

use statrs::distribution::{ContinuousCDF, Normal};

use super::error::{check_level, StatsError};
use super::Interval;

/// Wilson score interval (Wilson 1927; Newcombe 1998, method 3) for `successes` out of `trials`
/// at confidence `level` (0.95 for 95 %), without continuity correction.
///
/// With p̂ = x/n and z the two-sided normal quantile,
/// centre = (p̂ + z²/2n)/(1 + z²/n), half-width = z/(1 + z²/n)·√(p̂(1 − p̂)/n + z²/4n²).
pub fn wilson_interval(successes: u64, trials: u64, level: f64) -> Result<Interval, StatsError> {
    check_level(level)?;
    if trials == 0 {
        return Err(StatsError::Empty);
    }
    if successes > trials {
        return Err(StatsError::Impossible { successes, trials });
    }
    let z = standard_normal().inverse_cdf(0.5 + level / 2.0);
    let n = trials as f64;
    let p = successes as f64 / n;
    let denominator = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denominator;
    let half = z / denominator * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    // Exact 0 and 1 at the ends (the formula gives them up to rounding).
    let lower = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let upper = if successes == trials { 1.0 } else { (centre + half).min(1.0) };
    Ok(Interval { estimate: p, lower, upper })
}

pub(super) fn standard_normal() -> Normal {
    Normal::standard()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_newcombe_1998_table_i() {
        // Newcombe (1998), Statist. Med. 17:857–872, Table I, method 3 (score, no CC).
        for (x, n, lower, upper) in
            [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0, 0.1611), (1, 29, 0.0061, 0.1718)]
        {
            let ci = wilson_interval(x, n, 0.95).unwrap();
            assert!((ci.lower - lower).abs() < 5e-5, "{x}/{n}: lower {}", ci.lower);
            assert!((ci.upper - upper).abs() < 5e-5, "{x}/{n}: upper {}", ci.upper);
            assert_eq!(ci.estimate, x as f64 / n as f64);
        }
    }

    #[test]
    fn wilson_is_symmetric_and_exact_at_the_ends() {
        let a = wilson_interval(3, 10, 0.95).unwrap();
        let b = wilson_interval(7, 10, 0.95).unwrap();
        assert!((a.lower - (1.0 - b.upper)).abs() < 1e-15 && (a.upper - (1.0 - b.lower)).abs() < 1e-15);
        let all = wilson_interval(10, 10, 0.95).unwrap();
        assert_eq!(all.upper, 1.0);
        assert!(all.lower > 0.6);
    }

    #[test]
    fn wilson_rejects_impossible_input() {
        assert_eq!(wilson_interval(1, 0, 0.95), Err(StatsError::Empty));
        assert_eq!(wilson_interval(3, 2, 0.95), Err(StatsError::Impossible { successes: 3, trials: 2 }));
        assert_eq!(wilson_interval(1, 2, 1.0), Err(StatsError::Level(1.0)));
        assert!(wilson_interval(1, 2, f64::NAN).is_err());
    }
}
