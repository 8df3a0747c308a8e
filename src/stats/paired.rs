//! Paired comparisons: two controllers on the same scenario seeds.

use serde::{Deserialize, Serialize};
use statrs::distribution::{Binomial, ContinuousCDF, DiscreteCDF};

use super::error::{check_finite, StatsError};
use super::proportion::standard_normal;

/// Largest number of non-zero differences for which [`signed_rank_test`] computes the exact
/// null distribution (the count of subsets of 1..=n with each rank sum fits a u64 up to n = 63;
/// past 50 the normal approximation is within 1e-4 of it).
const EXACT_MAX_N: usize = 50;

/// Outcome of [`signed_rank_test`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SignedRank {
    /// Pairs with a non-zero difference (zeros are dropped, Wilcoxon's convention and R's).
    pub n: usize,
    /// Sum of the ranks of the positive differences `x − y` (R's `V`).
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub w_minus: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Whether `p_value` is exact (no ties, `n ≤ 50`) or the tie- and continuity-corrected normal
    /// approximation.
    pub exact: bool,
}

/// Wilcoxon signed-rank test of the paired differences `x[i] − y[i]` against a distribution
/// symmetric about 0 (Wilcoxon 1945; Hollander & Wolfe, *Nonparametric Statistical Methods*,
/// §3.1).
///
/// Zero differences are dropped; tied |differences| share their mid-rank. Without ties and for
/// `n ≤ 50` the p-value is exact, `2·min(P(W⁺ ≤ w), P(W⁺ ≥ w))` capped at 1; otherwise
/// `z = (W⁺ − n(n+1)/4 ∓ ½)/σ` with `σ² = n(n+1)(2n+1)/24 − Σ(t³ − t)/48` over tie groups.
pub fn signed_rank_test(x: &[f64], y: &[f64]) -> Result<SignedRank, StatsError> {
    if x.len() != y.len() {
        return Err(StatsError::Unpaired(x.len(), y.len()));
    }
    check_finite(x)?;
    check_finite(y)?;
    let mut d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).filter(|d| *d != 0.0).collect();
    d.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let n = d.len();
    let (mut w_plus, mut w_minus, mut ties) = (0.0, 0.0, 0.0);
    let mut start = 0;
    while start < n {
        let end = start + d[start..].iter().take_while(|v| v.abs() == d[start].abs()).count();
        let mid_rank = (start + end + 1) as f64 / 2.0;
        for v in &d[start..end] {
            if *v > 0.0 {
                w_plus += mid_rank;
            } else {
                w_minus += mid_rank;
            }
        }
        let t = (end - start) as f64;
        ties += t * t * t - t;
        start = end;
    }
    if n == 0 {
        return Ok(SignedRank { n, w_plus, w_minus, p_value: 1.0, exact: true });
    }
    let exact = ties == 0.0 && n <= EXACT_MAX_N;
    let p_value = if exact {
        exact_two_sided(n, w_plus as usize)
    } else {
        let nf = n as f64;
        let deviation = w_plus - nf * (nf + 1.0) / 4.0;
        let variance = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties / 48.0;
        if variance <= 0.0 {
            1.0
        } else {
            let corrected = if deviation == 0.0 { 0.0 } else { deviation - 0.5 * deviation.signum() };
            (2.0 * standard_normal().sf(corrected.abs() / variance.sqrt())).min(1.0)
        }
    };
    Ok(SignedRank { n, w_plus, w_minus, p_value, exact })
}

/// Exact two-sided p-value of W⁺ = `w` for `n` untied ranks: the number of subsets of 1..=n
/// with each sum, by the usual subset-sum recursion, over 2ⁿ.
fn exact_two_sided(n: usize, w: usize) -> f64 {
    let max = n * (n + 1) / 2;
    let mut counts = vec![0u64; max + 1];
    counts[0] = 1;
    for rank in 1..=n {
        for s in (rank..=max).rev() {
            counts[s] += counts[s - rank];
        }
    }
    let total = 2f64.powi(n as i32);
    let lower: u64 = counts[..=w].iter().sum();
    let upper: u64 = counts[w..].iter().sum();
    (2.0 * lower.min(upper) as f64 / total).min(1.0)
}

/// Matched-pairs rank-biserial correlation (Kerby 2014), `(W⁺ − W⁻)/(W⁺ + W⁻)` in [−1, 1]: the
/// share of rank mass favouring `x > y` minus that favouring `x < y`; 0 when every pair ties.
pub fn rank_biserial(test: &SignedRank) -> f64 {
    let total = test.w_plus + test.w_minus;
    if total == 0.0 {
        0.0
    } else {
        (test.w_plus - test.w_minus) / total
    }
}

/// Exact McNemar test for paired binary outcomes (e.g. falls): `b` pairs where only the first
/// controller had the event, `c` where only the second did. Under the null each discordant pair
/// is a fair coin: `p = min(1, 2·P(X ≤ min(b, c)))`, `X ~ Bin(b + c, ½)`; 1 with no discordant pair.
pub fn mcnemar_exact(b: u64, c: u64) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let binomial = Binomial::new(0.5, n).expect("p = 0.5 is a valid probability");
    (2.0 * binomial.cdf(b.min(c))).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R's `?wilcox.test` example (Hollander & Wolfe 1973, p. 29: depression scale before and
    /// after): `wilcox.test(x, y, paired = TRUE)` gives V = 40, p = 0.03906 (exact).
    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is a measurement of the example's data, not π.
    fn signed_rank_matches_r_documentation_example() {
        let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
        let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
        let t = signed_rank_test(&x, &y).unwrap();
        assert_eq!((t.n, t.w_plus, t.w_minus, t.exact), (9, 40.0, 5.0, true));
        // 10 of the 512 subsets of 1..=9 sum to ≤ 5: p = 2·10/512.
        assert_eq!(t.p_value, 20.0 / 512.0);
        assert!((rank_biserial(&t) - 35.0 / 45.0).abs() < 1e-15);
        let swapped = signed_rank_test(&y, &x).unwrap();
        assert_eq!(swapped.p_value, t.p_value);
        assert!((rank_biserial(&swapped) + rank_biserial(&t)).abs() < 1e-15);
    }

    #[test]
    fn signed_rank_with_ties_and_zeros_hand_computed() {
        // d = 1, 1, −2, 3, 0 → zero dropped, n = 4; |d| ranks 1.5, 1.5, 3, 4 (one tie pair).
        // W⁺ = 1.5 + 1.5 + 4 = 7, W⁻ = 3; σ² = 4·5·9/24 − 6/48 = 7.375;
        // z = (7 − 5 − 0.5)/√7.375 = 0.552345; p = 2·(1 − Φ(z)) = 0.580713.
        let t = signed_rank_test(&[2.0, 2.0, 0.0, 5.0, 1.0], &[1.0, 1.0, 2.0, 2.0, 1.0]).unwrap();
        assert_eq!((t.n, t.w_plus, t.w_minus, t.exact), (4, 7.0, 3.0, false));
        assert!((t.p_value - 0.580_713).abs() < 1e-5, "{}", t.p_value);
    }

    #[test]
    fn exact_and_normal_agree_for_large_n() {
        // n = 50 untied differences: exact p vs the normal approximation within 1e-3.
        let x: Vec<f64> = (1..=50).map(|i| if i % 3 == 0 { -(i as f64) } else { i as f64 }).collect();
        let y = vec![0.0; 50];
        let exact = signed_rank_test(&x, &y).unwrap();
        assert!(exact.exact);
        let nf = 50.0;
        let z = (exact.w_plus - nf * (nf + 1.0) / 4.0 - 0.5) / (nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0_f64).sqrt();
        let normal = 2.0 * standard_normal().sf(z.abs());
        assert!((exact.p_value - normal).abs() < 1e-3, "{} vs {normal}", exact.p_value);
    }

    #[test]
    fn signed_rank_edge_cases() {
        let t = signed_rank_test(&[1.0, 2.0], &[1.0, 2.0]).unwrap();
        assert_eq!((t.n, t.p_value), (0, 1.0));
        assert_eq!(rank_biserial(&t), 0.0);
        assert_eq!(signed_rank_test(&[1.0], &[1.0, 2.0]), Err(StatsError::Unpaired(1, 2)));
        assert_eq!(signed_rank_test(&[f64::INFINITY], &[1.0]), Err(StatsError::NonFinite));
        assert_eq!(signed_rank_test(&[], &[]), Err(StatsError::Empty));
        // One positive difference: p = 2·½ = 1.
        assert_eq!(signed_rank_test(&[2.0], &[1.0]).unwrap().p_value, 1.0);
    }

    #[test]
    fn mcnemar_hand_values() {
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        // 0 vs 6 discordant: 2·(½)⁶.
        assert!((mcnemar_exact(0, 6) - 0.031_25).abs() < 1e-12);
        // 2 vs 8: 2·(1 + 10 + 45)/1024.
        assert!((mcnemar_exact(8, 2) - 112.0 / 1024.0).abs() < 1e-12);
        assert_eq!(mcnemar_exact(3, 3), 1.0);
    }
}
