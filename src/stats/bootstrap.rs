//! Percentile bootstrap intervals, seeded.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use super::error::{check_finite, check_level, StatsError};

/// A point estimate with a confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// The estimate from the whole sample.
    pub estimate: f64,
    /// Lower end.
    pub lower: f64,
    /// Upper end.
    pub upper: f64,
}

/// Median of `values` with a percentile bootstrap interval at confidence `level` from
/// `resamples` resamples drawn with a generator seeded by `seed` (Efron & Tibshirani 1993,
/// ch. 13): the same inputs give the same interval bit for bit.
///
/// The interval's ends are the `(1 − level)/2` and `(1 + level)/2` quantiles (linear
/// interpolation between order statistics, R's type 7) of the resampled medians.
pub fn bootstrap_median_ci(values: &[f64], level: f64, resamples: usize, seed: u64) -> Result<Interval, StatsError> {
    check_finite(values)?;
    check_level(level)?;
    if resamples == 0 {
        return Err(StatsError::Empty);
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut sample = vec![0.0; values.len()];
    let mut medians: Vec<f64> = (0..resamples)
        .map(|_| {
            for s in sample.iter_mut() {
                *s = values[rng.random_range(0..values.len())];
            }
            median_in_place(&mut sample)
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    let alpha = 1.0 - level;
    Ok(Interval {
        estimate: median_in_place(&mut values.to_vec()),
        lower: quantile_sorted(&medians, alpha / 2.0),
        upper: quantile_sorted(&medians, 1.0 - alpha / 2.0),
    })
}

/// Median (mean of the middle two for an even count) of a non-empty slice, reordering it.
fn median_in_place(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    quantile_sorted(values, 0.5)
}

/// Type-7 quantile of a sorted, non-empty slice.
fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let (i, frac) = (h.floor() as usize, h - h.floor());
    match sorted.get(i + 1) {
        Some(next) if frac > 0.0 => sorted[i] + frac * (next - sorted[i]),
        _ => sorted[i],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_7_quantiles_hand_values() {
        let s = [1.0, 2.0, 4.0, 8.0];
        assert_eq!(quantile_sorted(&s, 0.5), 3.0);
        assert_eq!(quantile_sorted(&s, 0.0), 1.0);
        assert_eq!(quantile_sorted(&s, 1.0), 8.0);
        // h = 3·0.25 = 0.75: 1 + 0.75·(2 − 1).
        assert_eq!(quantile_sorted(&s, 0.25), 1.75);
        assert_eq!(median_in_place(&mut [5.0, 1.0, 3.0]), 3.0);
    }

    #[test]
    fn bootstrap_is_seeded_and_brackets_the_median() {
        let v: Vec<f64> = (0..31).map(|i| ((i * 7919) % 31) as f64).collect();
        let a = bootstrap_median_ci(&v, 0.95, 2000, 11).unwrap();
        let b = bootstrap_median_ci(&v, 0.95, 2000, 11).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.estimate, 15.0);
        assert!(a.lower < 15.0 && a.upper > 15.0 && a.lower >= 0.0 && a.upper <= 30.0);
        // The median's standard error for a uniform 0..30 sample of 31 is about 30/(2·√31·…):
        // the interval is a few units wide, far narrower than the range.
        assert!(a.upper - a.lower < 15.0, "{a:?}");
        // Another seed draws other resamples (with continuous data the ends move).
        let w: Vec<f64> = (0..32).map(|i| (i as f64 * 0.37).sin()).collect();
        assert_ne!(bootstrap_median_ci(&w, 0.95, 101, 11).unwrap(), bootstrap_median_ci(&w, 0.95, 101, 12).unwrap());
    }

    #[test]
    fn bootstrap_of_a_constant_is_that_constant() {
        let ci = bootstrap_median_ci(&[2.5; 9], 0.9, 100, 0).unwrap();
        assert_eq!(ci, Interval { estimate: 2.5, lower: 2.5, upper: 2.5 });
    }

    #[test]
    fn bootstrap_rejects_bad_input() {
        assert_eq!(bootstrap_median_ci(&[], 0.95, 10, 0), Err(StatsError::Empty));
        assert_eq!(bootstrap_median_ci(&[1.0, f64::NAN], 0.95, 10, 0), Err(StatsError::NonFinite));
        assert_eq!(bootstrap_median_ci(&[1.0], 0.95, 0, 0), Err(StatsError::Empty));
        assert_eq!(bootstrap_median_ci(&[1.0], 0.0, 10, 0), Err(StatsError::Level(0.0)));
    }
}
