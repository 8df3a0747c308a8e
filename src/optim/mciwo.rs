//! Modified chaotic invasive weed optimisation (MCIWO, the paper's ref. [15]).
//!
//! Invasive weed optimisation (Mehrabian & Lucas 2006) with a logistic map ([`LogisticMap`])
//! replacing the uniform draws of seed dispersal and a chaotically modulated σ schedule. The
//! variant's exact equations are not public; this implementation uses the following, with `c` the
//! next value of one logistic-map orbit started from the seeded generator, `T` the budget's
//! iterations and `t ∈ 1..T` the sowing iteration (iteration 0 evaluates the initial colony of
//! `N` uniform weeds):
//!
//! 1. Seeds per weed, linear in the fitness rank `k` (0 = best) of the `M` weeds:
//!    `s_k = s_min + (s_max − s_min)·(M − 1 − k)/(M − 1)` with `s_min = 0`, `s_max = 5`, then
//!    scaled to sum to exactly `N` (largest remainder, ties to the better rank) so that every
//!    iteration costs `N` evaluations ([`seed_counts`]). Rank rather than raw fitness keeps the
//!    counts independent of the cost scale and of infinite costs.
//! 2. σ schedule (Mehrabian & Lucas): `σ_t = ((T′ − t)/T′)^n (σ_init − σ_final) + σ_final`
//!    with `T′ = T − 1` (the last sowing uses `σ_final`), `n = 3`, `σ_init = 0.2`,
//!    `σ_final = 1e-6`, as fractions of each dimension's range ([`sigma`]).
//! 3. Chaotic modulation: each weed sows with `σ = σ_t·(0.5 + c)`, a factor in (0.5, 1.5) of
//!    mean 1 ([`modulated_sigma`]), so step sizes differ between weeds of the same iteration.
//! 4. Dispersal: seed coordinate `x_j = clamp(parent_j + σ·(upper_j − lower_j)·(2c − 1))`, one
//!    `c` per coordinate ([`disperse`]); `2c − 1` has the arcsine law on (−1, 1), which favours
//!    steps near ±σ over small ones.
//! 5. Competitive exclusion: weeds and seeds together are ranked by cost (stable) and the best
//!    `p_max = N` form the next colony ([`exclude`]).

use rand::RngExt;

use super::chaos::LogisticMap;
use super::evaluation::Tracker;
use super::{Bounds, Budget, OptimRng};

/// Seeds of the worst weed before scaling.
const S_MIN: f64 = 0.0;
/// Seeds of the best weed before scaling.
const S_MAX: f64 = 5.0;
/// Non-linear modulation index of the σ schedule.
const MODULATION_INDEX: i32 = 3;
/// Initial dispersal, as a fraction of the range.
const SIGMA_INIT: f64 = 0.2;
/// Final dispersal, as a fraction of the range.
const SIGMA_FINAL: f64 = 1e-6;

/// Number of seeds of each weed; `costs[i]` is weed `i`'s cost and the counts sum to `total`.
pub(crate) fn seed_counts(costs: &[f64], total: usize) -> Vec<usize> {
    let m = costs.len();
    let mut ranked: Vec<usize> = (0..m).collect();
    ranked.sort_by(|&i, &j| costs[i].total_cmp(&costs[j]));
    let raw: Vec<f64> = (0..m)
        .map(|k| if m == 1 { S_MAX } else { S_MIN + (S_MAX - S_MIN) * (m - 1 - k) as f64 / (m - 1) as f64 })
        .collect();
    let sum: f64 = raw.iter().sum();
    let quota: Vec<f64> = raw.iter().map(|r| total as f64 * r / sum).collect();
    // Counts by rank, rounded down, then the remainder to the largest fractional parts.
    let mut by_rank: Vec<usize> = quota.iter().map(|q| q.floor() as usize).collect();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| (quota[b] - quota[b].floor()).total_cmp(&(quota[a] - quota[a].floor())));
    let missing = total - by_rank.iter().sum::<usize>();
    for &k in order.iter().cycle().take(missing) {
        by_rank[k] += 1;
    }
    let mut counts = vec![0; m];
    for (k, &i) in ranked.iter().enumerate() {
        counts[i] = by_rank[k];
    }
    counts
}

/// `σ_t = ((T′ − t)/T′)^n (σ_init − σ_final) + σ_final` at sowing iteration `t` of `t_max = T′`.
pub(crate) fn sigma(t: usize, t_max: usize) -> f64 {
    let remaining = (t_max - t) as f64 / t_max as f64;
    remaining.powi(MODULATION_INDEX) * (SIGMA_INIT - SIGMA_FINAL) + SIGMA_FINAL
}

/// `σ_t·(0.5 + c)`: the schedule modulated by the chaotic value `c ∈ (0, 1)`.
pub(crate) fn modulated_sigma(sigma_t: f64, c: f64) -> f64 {
    sigma_t * (0.5 + c)
}

/// A seed of `parent`: `clamp(parent_j + σ·width_j·(2c − 1))` with one chaotic `c` per coordinate.
pub(crate) fn disperse(parent: &[f64], sigma: f64, bounds: &Bounds, map: &mut LogisticMap) -> Vec<f64> {
    let mut seed: Vec<f64> =
        parent.iter().enumerate().map(|(j, &p)| p + sigma * bounds.width(j) * (2.0 * map.next_value() - 1.0)).collect();
    bounds.clamp(&mut seed);
    seed
}

/// Competitive exclusion: the `keep` cheapest of weeds and seeds (stable: weeds first on ties).
pub(crate) fn exclude(mut points: Vec<Vec<f64>>, costs: Vec<f64>, keep: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&i, &j| costs[i].total_cmp(&costs[j]));
    order.truncate(keep);
    let kept_costs = order.iter().map(|&i| costs[i]).collect();
    let kept = order.iter().map(|&i| std::mem::take(&mut points[i])).collect();
    (kept, kept_costs)
}

/// Runs MCIWO for the whole budget.
pub(crate) fn run(tracker: &mut Tracker, bounds: &Bounds, budget: Budget, rng: &mut OptimRng) {
    let n = budget.population;
    let mut colony = bounds.sample_population(n, rng);
    let mut costs = tracker.evaluate(&colony);
    let mut map = LogisticMap::new(rng.random::<f64>());
    let t_max = budget.iterations - 1;
    for t in 1..budget.iterations {
        if tracker.stopped() {
            break;
        }
        let sigma_t = sigma(t, t_max);
        let mut seeds = Vec::with_capacity(n);
        for (weed, count) in colony.iter().zip(seed_counts(&costs, n)) {
            let weed_sigma = modulated_sigma(sigma_t, map.next_value());
            seeds.extend((0..count).map(|_| disperse(weed, weed_sigma, bounds, &mut map)));
        }
        let seed_costs = tracker.evaluate(&seeds);
        colony.extend(seeds);
        costs.extend(seed_costs);
        (colony, costs) = exclude(colony, costs, n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_counts_are_linear_in_rank_and_sum_to_the_total() {
        // Ranks: weed 1 best (raw 5), weed 2 (2.5), weed 0 worst (0).
        let costs = [9.0, 1.0, 4.0];
        assert_eq!(seed_counts(&costs, 3), vec![0, 2, 1]);
        // Quotas 8/3, 4/3, 0 → floors 2, 1, 0 and the remainder to the larger fraction (2/3).
        assert_eq!(seed_counts(&costs, 4), vec![0, 3, 1]);
        let many = [3.0, 1.0, 2.0, 8.0, 5.0, 0.5, 7.0];
        for total in [1, 7, 30, 31] {
            let counts = seed_counts(&many, total);
            assert_eq!(counts.iter().sum::<usize>(), total);
            let mut by_cost: Vec<(f64, usize)> = many.iter().copied().zip(counts).collect();
            by_cost.sort_by(|a, b| a.0.total_cmp(&b.0));
            assert!(by_cost.windows(2).all(|w| w[0].1 >= w[1].1), "{by_cost:?}");
        }
        assert_eq!(seed_counts(&[2.0], 5), vec![5]);
    }

    #[test]
    fn sigma_schedule_endpoints_and_midpoint() {
        assert!((sigma(0, 10) - SIGMA_INIT).abs() < 1e-15);
        assert_eq!(sigma(10, 10), SIGMA_FINAL);
        let expected = 0.125 * (SIGMA_INIT - SIGMA_FINAL) + SIGMA_FINAL; // (1/2)^3
        assert!((sigma(5, 10) - expected).abs() < 1e-15);
    }

    #[test]
    fn modulation_factor_is_half_to_three_halves() {
        assert_eq!(modulated_sigma(0.2, 0.5), 0.2);
        assert!((modulated_sigma(0.2, 0.0) - 0.1).abs() < 1e-15);
        assert!((modulated_sigma(0.2, 1.0) - 0.3).abs() < 1e-15);
    }

    #[test]
    fn dispersal_uses_the_chaotic_values_and_stays_in_bounds() {
        let bounds = Bounds::new(vec![0.0, -10.0], vec![1.0, 10.0]).unwrap();
        let mut map = LogisticMap::new(0.3);
        let mut replay = map.clone();
        let seed = disperse(&[0.5, 9.0], 0.1, &bounds, &mut map);
        let c0 = replay.next_value();
        let c1 = replay.next_value();
        assert!((seed[0] - (0.5 + 0.1 * 1.0 * (2.0 * c0 - 1.0))).abs() < 1e-15);
        assert_eq!(seed[1], (9.0 + 0.1 * 20.0 * (2.0 * c1 - 1.0)).min(10.0));
        let far = disperse(&[1.0, 10.0], 5.0, &bounds, &mut map);
        assert!(far[0] >= 0.0 && far[0] <= 1.0 && far[1] >= -10.0 && far[1] <= 10.0);
    }

    #[test]
    fn exclusion_keeps_the_cheapest() {
        let points = vec![vec![0.0], vec![1.0], vec![2.0], vec![3.0]];
        let (kept, costs) = exclude(points, vec![4.0, 1.0, f64::INFINITY, 1.0], 2);
        assert_eq!(kept, vec![vec![1.0], vec![3.0]]);
        assert_eq!(costs, vec![1.0, 1.0]);
    }
}
