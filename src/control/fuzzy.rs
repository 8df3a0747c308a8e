//! Neuro-fuzzy layer of eqs. 15–17: 12 inputs × 3 terms → 36 normalised rule firing strengths.
//!
//! Inputs are the scaled errors λ_j of the 12 leg joints. Each input has the terms SMALL,
//! MEDIUM, LARGE on its magnitude |λ_j| (matching the magnitude reading of eq. 12: the schedule
//! depends on how large an error is, not on its direction):
//! SMALL = zmf(|λ|, [a b]), MEDIUM = pimf(|λ|, [a b b c]), LARGE = smf(|λ|, [b c]) with
//! a = 0.02, b = 0.10, c = 0.25 rad. These three terms are a partition of unity (for every x they
//! sum to exactly 1), so every input carries the same total weight. The breakpoints bracket the
//! errors a well-tuned leg PD shows while walking: below ~1° is SMALL, ~6° is MEDIUM, past ~14°
//! (about to fall) is LARGE.
//!
//! Rule nodes: R_n = 3 × 12 = 36 as the paper counts them, so rule k = 3j + m tests a single
//! input j against its term m and treats the other inputs as "don't care" (membership 1). The
//! product over the 12 inputs in eq. 17 then reduces to one membership, and the normalisation is
//! over the 36 nodes: w_k = μ_m(|λ_j|) / Σ_{k'} μ_{m'}(|λ_{j'}|). By the partition of unity the
//! denominator is always 12, hence never zero. The fuzzy states of the paper are w_k·λ_j.
//!
//! Consequence: an additive scheduler. With the constant denominator, a scheduled gain
//! Σ_k w_k·K_k = (1/12)·Σ_j Σ_m μ_m(|λ_j|)·K_{3j+m} is the mean over the 12 joints of one
//! smooth function of each joint's own error: the rules cannot express an interaction ("knee
//! LARGE and hip SMALL"), and one joint's error moves a gain by at most 1/12 of its range. The
//! alternative, a grid rule base with eq. 17's product over all 12 inputs, needs 3¹² = 531 441
//! rules (6.4 million w1 weights), against the paper's own count of 36 rules and 36 × 12 w1;
//! so we keep the paper's 36 single-input rules and say what they amount to (docs/decisions.md,
//! "Decisions").

use super::membership::{pimf, smf, zmf};
use super::NUM_LEG_JOINTS;

/// Number of fuzzy terms per input (SMALL, MEDIUM, LARGE).
pub const NUM_TERMS: usize = 3;
/// Number of rule nodes R_n = 3 × 12.
pub const NUM_RULES: usize = NUM_TERMS * NUM_LEG_JOINTS;

/// Breakpoints (rad) of the membership functions (see the module docs).
pub const BREAKS: [f64; 3] = [0.02, 0.10, 0.25];

/// Memberships (SMALL, MEDIUM, LARGE) of one scaled error λ (Fig. 6), on |λ|.
pub fn memberships(lambda: f64) -> [f64; NUM_TERMS] {
    let x = lambda.abs();
    let [a, b, c] = BREAKS;
    [zmf(x, a, b), pimf(x, a, b, b, c), smf(x, b, c)]
}

/// Eq. 17: normalised firing strengths of the 36 rule nodes, node k = 3j + m.
pub fn firing_strengths(lambda: &[f64; NUM_LEG_JOINTS]) -> [f64; NUM_RULES] {
    let mut w = [0.0; NUM_RULES];
    for (node, l) in w.chunks_exact_mut(NUM_TERMS).zip(lambda) {
        node.copy_from_slice(&memberships(*l));
    }
    let total: f64 = w.iter().sum();
    w.iter_mut().for_each(|x| *x /= total);
    w
}

/// Eq. 15/16: fuzzy output Σ_k w_k·δ_k for rule outputs δ_k.
pub fn infer(w: &[f64; NUM_RULES], rule_outputs: &[f64; NUM_RULES]) -> f64 {
    w.iter().zip(rule_outputs).map(|(a, b)| a * b).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memberships_partition_unity_and_hand_values() {
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15);
        assert_eq!(memberships(0.0), [1.0, 0.0, 0.0]);
        assert!(close(memberships(-0.06), [0.5, 0.5, 0.0]));
        assert_eq!(memberships(0.10), [0.0, 1.0, 0.0]);
        assert!(close(memberships(0.175), [0.0, 0.5, 0.5]));
        assert_eq!(memberships(1.0), [0.0, 0.0, 1.0]);
        // 0.04: smf(0.04, [0.02 0.1]) = 2·(0.25)² = 0.125
        let m = memberships(0.04);
        assert!((m[0] - 0.875).abs() < 1e-15 && (m[1] - 0.125).abs() < 1e-15);
        for i in 0..100 {
            let x = -0.4 + 0.008 * i as f64;
            assert!((memberships(x).iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn eq17_strengths_sum_to_one_and_follow_each_input() {
        let mut lambda = [0.0; NUM_LEG_JOINTS];
        let w = firing_strengths(&lambda);
        for j in 0..NUM_LEG_JOINTS {
            assert_eq!(w[3 * j], 1.0 / 12.0);
            assert_eq!(w[3 * j + 1], 0.0);
        }
        lambda[4] = 0.175;
        lambda[7] = -0.3;
        let w = firing_strengths(&lambda);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((w[13] - 0.5 / 12.0).abs() < 1e-16 && (w[14] - 0.5 / 12.0).abs() < 1e-16);
        assert_eq!(w[23], 1.0 / 12.0);
        let outputs: [f64; NUM_RULES] = std::array::from_fn(|k| k as f64);
        // Σ w_k·k = (0+3+…+33 except inputs 4, 7)/12 + (13+14)/24 + 23/12
        let small: f64 = (0..12).filter(|j| *j != 4 && *j != 7).map(|j| 3.0 * j as f64).sum();
        let want = small / 12.0 + 27.0 / 24.0 + 23.0 / 12.0;
        assert!((infer(&w, &outputs) - want).abs() < 1e-12);
    }
}
