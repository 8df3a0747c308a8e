//! Summary statistics and the Wilcoxon rank-sum test used to compare optimisers' final costs.

use serde::{Deserialize, Serialize};

use super::OptimError;

/// Arithmetic mean; NaN for an empty slice.
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// Median (mean of the two middle values for an even count); NaN for an empty slice.
pub fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mid = sorted.len() / 2;
    if sorted.len().is_multiple_of(2) {
        0.5 * (sorted[mid - 1] + sorted[mid])
    } else {
        sorted[mid]
    }
}

/// Sample standard deviation (denominator `n − 1`); 0 for a single value, NaN for none.
pub fn std_dev(values: &[f64]) -> f64 {
    match values.len() {
        0 => f64::NAN,
        1 => 0.0,
        n => {
            let m = mean(values);
            (values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        }
    }
}

/// Outcome of [`rank_sum_test`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RankSum {
    /// Sum of the (mid-)ranks of the first sample in the pooled sample.
    pub w: f64,
    /// Normal-approximation statistic, with tie and continuity corrections.
    pub z: f64,
    /// Two-sided p-value `P(|Z| ≥ |z|)`.
    pub p_value: f64,
}

/// Wilcoxon rank-sum (Mann–Whitney) test of `x` against `y`, normal approximation.
///
/// Tied values share their mid-rank. With `N = n1 + n2`, `E[W] = n1(N + 1)/2` and the
/// tie-corrected variance `Var[W] = n1·n2/12·((N + 1) − Σ(t³ − t)/(N(N − 1)))`, `t` the size of
/// each tie group; `z = (W − E[W] ∓ 1/2)/√Var[W]` (continuity correction towards 0, as MATLAB's
/// `ranksum`), `p = erfc(|z|/√2)`. If every value is tied the variance is 0 and `p = 1`.
/// Infinite values are allowed (they rank last); NaN and empty samples are errors.
pub fn rank_sum_test(x: &[f64], y: &[f64]) -> Result<RankSum, OptimError> {
    if x.is_empty() || y.is_empty() {
        return Err(OptimError::EmptySample);
    }
    if x.iter().chain(y).any(|v| v.is_nan()) {
        return Err(OptimError::NanSample);
    }
    let (n1, n2) = (x.len() as f64, y.len() as f64);
    let n = n1 + n2;
    let mut pooled: Vec<(f64, bool)> = x.iter().map(|&v| (v, true)).chain(y.iter().map(|&v| (v, false))).collect();
    pooled.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut w, mut ties) = (0.0, 0.0);
    let mut start = 0;
    while start < pooled.len() {
        let end = start + pooled[start..].iter().take_while(|p| p.0 == pooled[start].0).count();
        // 1-based ranks start+1 ..= end share their mean.
        let mid_rank = (start + end + 1) as f64 / 2.0;
        w += mid_rank * pooled[start..end].iter().filter(|p| p.1).count() as f64;
        let t = (end - start) as f64;
        ties += t * t * t - t;
        start = end;
    }
    let expected = n1 * (n + 1.0) / 2.0;
    let variance = n1 * n2 / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
    if variance <= 0.0 {
        return Ok(RankSum { w, z: 0.0, p_value: 1.0 });
    }
    let deviation = w - expected;
    // signum(0) is 1 in Rust, MATLAB's sign(0) is 0: no correction when W equals its mean.
    let corrected = if deviation == 0.0 { 0.0 } else { deviation - 0.5 * deviation.signum() };
    let z = corrected / variance.sqrt();
    Ok(RankSum { w, z, p_value: erfc(z.abs() / std::f64::consts::SQRT_2).min(1.0) })
}

/// Complementary error function, Chebyshev fit of Numerical Recipes (`erfcc`, fractional error
/// below 1.2e-7 everywhere), enough for p-values.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98 + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let value = t * poly.exp();
    if x >= 0.0 {
        value
    } else {
        2.0 - value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_statistics_hand_values() {
        let v = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert_eq!(mean(&v), 5.0);
        assert_eq!(median(&v), 4.5);
        assert!((std_dev(&v) - (32.0_f64 / 7.0).sqrt()).abs() < 1e-15);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(std_dev(&[3.0]), 0.0);
        assert!(mean(&[]).is_nan() && median(&[]).is_nan());
    }

    #[test]
    fn erfc_matches_tabulated_values() {
        for (x, expected) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_1),
            (2.0, 0.004_677_734_981_047_265),
            (3.0, 2.209_049_699_858_544e-5),
        ] {
            assert!((erfc(x) - expected).abs() <= 1.2e-7 * expected, "erfc({x}) = {}", erfc(x));
            assert!((erfc(-x) - (2.0 - expected)).abs() <= 1.2e-7 * 2.0);
        }
    }

    #[test]
    fn rank_sum_separated_samples() {
        // Ranks of x are 1..5: W = 15, E = 27.5, Var = 25·11/12; z = (15 − 27.5 + 0.5)/√Var.
        let r = rank_sum_test(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 10.0]).unwrap();
        assert_eq!(r.w, 15.0);
        assert!((r.z - (-12.0 / (25.0_f64 * 11.0 / 12.0).sqrt())).abs() < 1e-12);
        assert!((r.p_value - 0.012_185_780_355_344_818).abs() < 1e-8, "{}", r.p_value);
    }

    #[test]
    fn rank_sum_with_ties_hand_computed() {
        // Pooled: 1(x) 2(x) 2(x) 2(y) 3(x) 3(y) 4(y) 5(y); mid-ranks 1, 3, 3, 3, 5.5, 5.5, 7, 8.
        // W = 1 + 3 + 3 + 5.5 = 12.5, E = 18, ties Σ(t³ − t) = 24 + 6,
        // Var = 16/12·(9 − 30/56) = 11.2857…, z = −5/√Var = −1.48835, p = 0.136658.
        let r = rank_sum_test(&[1.0, 2.0, 2.0, 3.0], &[2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(r.w, 12.5);
        assert!((r.z - (-5.0 / (16.0_f64 / 12.0 * (9.0 - 30.0 / 56.0)).sqrt())).abs() < 1e-12);
        assert!((r.p_value - 0.136_658_247_738_147_5).abs() < 1e-7, "{}", r.p_value);
        // Swapping the samples flips z and keeps p.
        let s = rank_sum_test(&[2.0, 3.0, 4.0, 5.0], &[1.0, 2.0, 2.0, 3.0]).unwrap();
        assert!((s.z + r.z).abs() < 1e-12 && (s.p_value - r.p_value).abs() < 1e-15);
    }

    #[test]
    fn rank_sum_edge_cases() {
        assert_eq!(rank_sum_test(&[1.0, 1.0], &[1.0]).unwrap().p_value, 1.0);
        assert_eq!(rank_sum_test(&[], &[1.0]), Err(OptimError::EmptySample));
        assert_eq!(rank_sum_test(&[f64::NAN], &[1.0]), Err(OptimError::NanSample));
        let r = rank_sum_test(&[f64::INFINITY, f64::INFINITY], &[1.0, 2.0]).unwrap();
        assert_eq!(r.w, 7.0);
    }
}
