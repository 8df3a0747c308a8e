//! Slime mould algorithm (SMA, Li et al. 2020) and the paper's improved variant (ISMA, eq. 28).
//!
//! One implementation, parameterised by the rule for the probability `p` ([`PRule`]). It follows
//! the authors' reference MATLAB code (`SMA.m`) step by step:
//!
//! 1. clamp every agent to the bounds, evaluate the swarm;
//! 2. sort the costs; `S = bestFitness − worstFitness + eps` (≤ 0);
//! 3. weights `W` ([`weight`]) from the rank: `1 + rand·log10(…)` for the better half, `1 − …`
//!    for the rest;
//! 4. update the destination `X_b` and `DF` (best ever);
//! 5. `a = atanh(1 − t/T)`, `b = 1 − t/T` ([`schedules`]);
//! 6. each agent: with probability `z = 0.03` restart at `lb + rand·(ub − lb)`; otherwise draw
//!    `vb ∈ U[−a, a]`, `vc ∈ U[−b, b]` per dimension and, per dimension, with `r = rand`:
//!    `X = X_b + vb·(W·X_A − X_B)` if `r < p` (agents `A`, `B` random), else `X = vc·X` (eq. 25).
//!
//! Faithful details of the reference code that matter:
//! - `t` runs from 1 to `T` (not from 0), so `a = atanh(1 − 1/T)` is finite at the first update
//!   (`atanh(1) = ∞`). Iteration `k` of the budget (from 0) is the reference's `it = k + 1`.
//! - Agents are updated in place, so agent `i` may pick an `X_A`, `X_B` that was already moved
//!   (and not yet clamped) in this iteration; clamping happens before the next evaluation.
//! - The restart draws ONE scalar `rand` for all dimensions (`X(i,:) = (ub−lb)*rand+lb`), i.e.
//!   the restarted agent lies on the diagonal of the box. Kept as in the reference.

use rand::RngExt;

use super::evaluation::Tracker;
use super::{Bounds, Budget, OptimRng};

/// Probability of a random restart per agent and iteration (`z` of the reference code).
pub(crate) const Z: f64 = 0.03;

/// The rule that gives the probability `p` of the approach branch of eq. 25.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PRule {
    /// SMA, eq. 26: `p = tanh|S(i) − DF|`, in `[0, 1)`.
    Sma,
    /// ISMA, eq. 28: `p = randi([−1000, 1000])/1000 · |S(i) − DF|`. The integer factor is
    /// negative with probability 1000/2001, and then `r < p` never holds: that agent always takes
    /// the `vc·X` branch. The paper's rule is implemented as written.
    Isma,
}

impl PRule {
    /// `p` for an agent of cost `cost` when the best cost ever is `destination` (eqs. 26, 28).
    pub(crate) fn p(self, cost: f64, destination: f64, rng: &mut OptimRng) -> f64 {
        // Equal costs (including two infinities, where the subtraction would give NaN) are at
        // distance 0.
        let distance = if cost == destination { 0.0 } else { (cost - destination).abs() };
        match self {
            PRule::Sma => distance.tanh(),
            PRule::Isma => {
                let k = rng.random_range(-1000..=1000_i32);
                // k = 0 with an infinite distance would give NaN; p = 0 is its limit.
                if k == 0 {
                    0.0
                } else {
                    f64::from(k) / 1000.0 * distance
                }
            }
        }
    }
}

/// `(a, b)` at reference iteration `t ∈ 1..=T`: `a = atanh(1 − t/T)` (eq. 27), `b = 1 − t/T`.
pub(crate) fn schedules(t: usize, max_t: usize) -> (f64, f64) {
    let b = 1.0 - t as f64 / max_t as f64;
    (b.atanh(), b)
}

/// The log10 term of the weight, `log10((bestFitness − f)/S + 1)` with
/// `S = bestFitness − worstFitness + eps`; in `[0, log10 2]`.
///
/// With an infinite worst cost the ratio is replaced by its limit: 0 for a finite `f`, 1 for an
/// infinite one (the formula would give NaN).
pub(crate) fn weight_term(best: f64, worst: f64, f: f64) -> f64 {
    let s = best - worst + f64::EPSILON;
    let ratio = if s.is_finite() {
        (best - f) / s
    } else if f.is_infinite() && f != best {
        1.0
    } else {
        0.0
    };
    (ratio + 1.0).log10()
}

/// Weights `W[i][j]` (reference code, "Eq. 2.5") for the costs of one iteration: the agent of
/// sorted position `i` (1-based, 1 = best) gets `1 + rand·term` if `i ≤ N/2`, else
/// `1 − rand·term`, as the MATLAB code's `if i<=(N/2)`; with an odd N the median agent is in
/// the worse half.
pub(crate) fn weights(costs: &[f64], dim: usize, rng: &mut OptimRng) -> Vec<Vec<f64>> {
    let n = costs.len();
    let order = sorted_order(costs);
    let best = costs[order[0]];
    let worst = costs[order[n - 1]];
    let mut w = vec![vec![0.0; dim]; n];
    for (rank, &i) in order.iter().enumerate() {
        let term = weight_term(best, worst, costs[i]);
        // MATLAB's 1-based `i <= N/2` is `2 (rank + 1) <= N` for the 0-based rank.
        let sign = if 2 * (rank + 1) <= n { 1.0 } else { -1.0 };
        for wij in &mut w[i] {
            *wij = 1.0 + sign * rng.random::<f64>() * term;
        }
    }
    w
}

/// Indices of `costs` from best to worst; stable, like MATLAB's `sort`.
fn sorted_order(costs: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&i, &j| costs[i].total_cmp(&costs[j]));
    order
}

/// Runs SMA or ISMA (selected by `rule`) for the whole budget.
pub(crate) fn run(rule: PRule, tracker: &mut Tracker, bounds: &Bounds, budget: Budget, rng: &mut OptimRng) {
    let (n, dim, max_t) = (budget.population, bounds.dim(), budget.iterations);
    let mut x = bounds.sample_population(n, rng);
    for iteration in 0..max_t {
        if tracker.stopped() {
            break;
        }
        for agent in &mut x {
            bounds.clamp(agent);
        }
        let costs = tracker.evaluate(&x);
        if iteration + 1 == max_t {
            break;
        }
        let w = weights(&costs, dim, rng);
        let destination = tracker.best_x().to_vec();
        let df = tracker.best_cost();
        let (a, b) = schedules(iteration + 1, max_t);
        for i in 0..n {
            if rng.random::<f64>() < Z {
                let u = rng.random::<f64>();
                x[i] = (0..dim).map(|j| bounds.lower[j] + u * bounds.width(j)).collect();
                continue;
            }
            let p = rule.p(costs[i], df, rng);
            let vb: Vec<f64> = (0..dim).map(|_| a * (2.0 * rng.random::<f64>() - 1.0)).collect();
            let vc: Vec<f64> = (0..dim).map(|_| b * (2.0 * rng.random::<f64>() - 1.0)).collect();
            for j in 0..dim {
                if rng.random::<f64>() < p {
                    let xa = x[rng.random_range(0..n)][j];
                    let xb = x[rng.random_range(0..n)][j];
                    x[i][j] = destination[j] + vb[j] * (w[i][j] * xa - xb);
                } else {
                    x[i][j] *= vc[j];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::{run as run_optimizer, OptimizerKind};
    use rand::SeedableRng;

    #[test]
    fn weight_term_matches_hand_values() {
        // costs 1 (best), 3, 5 (worst): S = −4 + eps.
        let s = 1.0 - 5.0 + f64::EPSILON;
        assert_eq!(weight_term(1.0, 5.0, 1.0), 0.0);
        assert!((weight_term(1.0, 5.0, 3.0) - 1.5_f64.log10()).abs() < 1e-15);
        assert!((weight_term(1.0, 5.0, 5.0) - ((-4.0 / s) + 1.0_f64).log10()).abs() < 1e-15);
        assert!((weight_term(1.0, 5.0, 5.0) - 2.0_f64.log10()).abs() < 1e-12);
        // Infinite worst: finite costs get the limit 0, the infinite one 1.
        assert_eq!(weight_term(1.0, f64::INFINITY, 3.0), 0.0);
        assert!((weight_term(1.0, f64::INFINITY, f64::INFINITY) - 2.0_f64.log10()).abs() < 1e-15);
        assert_eq!(weight_term(f64::INFINITY, f64::INFINITY, f64::INFINITY), 0.0);
    }

    #[test]
    fn weights_follow_rank_halves_on_a_hand_made_fitness_vector() {
        // Costs of 4 agents; sorted ranks: agent 2 (0.0), agent 0 (1.0), agent 3 (3.0), agent 1 (4.0).
        let costs = [1.0, 4.0, 0.0, 3.0];
        let dim = 3;
        let mut rng = OptimRng::seed_from_u64(7);
        let w = weights(&costs, dim, &mut rng);
        // Replay the same draws: ranks in order 2, 0, 3, 1; three draws each.
        let mut replay = OptimRng::seed_from_u64(7);
        let s = 0.0 - 4.0 + f64::EPSILON;
        for (rank, &i) in [2usize, 0, 3, 1].iter().enumerate() {
            let term = ((0.0 - costs[i]) / s + 1.0).log10();
            let sign = if rank < 2 { 1.0 } else { -1.0 };
            for (j, &wij) in w[i].iter().enumerate() {
                let expected = 1.0 + sign * replay.random::<f64>() * term;
                assert_eq!(wij, expected, "agent {i} dim {j}");
            }
        }
        // The best agent's term is 0, so its weights are exactly 1; better half ≥ 1, worse ≤ 1.
        assert!(w[2].iter().all(|&v| v == 1.0));
        assert!(w[0].iter().all(|&v| v > 1.0 && v <= 1.0 + 2f64.log10()));
        assert!(w[3].iter().chain(&w[1]).all(|&v| v < 1.0 && v >= 1.0 - 2f64.log10()));
    }

    #[test]
    fn with_an_odd_population_the_median_agent_is_in_the_worse_half_as_in_the_matlab_code() {
        // N = 5: MATLAB's `i <= N/2` (i = 1..5) gives + to i = 1, 2 and − to i = 3, the median.
        let costs = [2.0, 0.0, 4.0, 1.0, 3.0]; // ranks: agent 1, 3, 0, 4, 2
        let w = weights(&costs, 4, &mut OptimRng::seed_from_u64(3));
        assert!(w[1].iter().all(|&v| v == 1.0)); // the best: term 0
        assert!(w[3].iter().all(|&v| v > 1.0));
        assert!(w[0].iter().all(|&v| v < 1.0), "median agent: {:?}", w[0]);
        assert!(w[4].iter().chain(&w[2]).all(|&v| v < 1.0));
    }

    #[test]
    fn schedules_at_hand_picked_iterations() {
        let (a, b) = schedules(1, 4);
        assert!((b - 0.75).abs() < 1e-15);
        assert!((a - 0.5 * (1.75_f64 / 0.25).ln()).abs() < 1e-14); // atanh(x) = ½ ln((1+x)/(1−x))
        let (a, b) = schedules(2, 4);
        assert!((a - 0.5 * 3.0_f64.ln()).abs() < 1e-14 && (b - 0.5).abs() < 1e-15);
        assert_eq!(schedules(4, 4), (0.0, 0.0));
        // t = 0 is where atanh(1) = ∞: the reference code never uses it, neither do we.
        assert_eq!(schedules(0, 4).0, f64::INFINITY);
    }

    #[test]
    fn sma_p_is_tanh_of_the_distance() {
        let mut rng = OptimRng::seed_from_u64(1);
        assert!((PRule::Sma.p(3.0, 1.0, &mut rng) - 2.0_f64.tanh()).abs() < 1e-15);
        assert_eq!(PRule::Sma.p(f64::INFINITY, f64::INFINITY, &mut rng), 0.0);
        assert_eq!(PRule::Sma.p(f64::INFINITY, 1.0, &mut rng), 1.0);
    }

    #[test]
    fn isma_p_is_negative_about_half_the_time() {
        let mut rng = OptimRng::seed_from_u64(2);
        let draws = 20_000;
        let ps: Vec<f64> = (0..draws).map(|_| PRule::Isma.p(3.0, 1.0, &mut rng)).collect();
        let negative = ps.iter().filter(|&&p| p < 0.0).count() as f64 / draws as f64;
        // Expected 1000/2001 = 0.49975; 4 standard deviations ≈ 0.014.
        assert!((negative - 0.49975).abs() < 0.014, "negative fraction {negative}");
        // |p| ≤ |S(i) − DF| = 2, and values are multiples of 2/1000.
        assert!(ps.iter().all(|&p| p.abs() <= 2.0 && ((p * 500.0).round() - p * 500.0).abs() < 1e-9));
        assert!(ps.iter().any(|&p| p > 1.0), "eq. 28 is not limited to [−1, 1]");
    }

    #[test]
    fn restart_frequency_is_z() {
        // A constant objective makes p = 0 (S(i) = DF), so a non-restarted agent becomes vc·X
        // with |vc·X| ≤ b·2 = 1 (b = 1/2 at t = 1 of T = 2), which the clamp maps to the lower
        // bound 1 in every coordinate; a restarted agent lies on the box diagonal at 1 + u > 1.
        let bounds = Bounds::uniform(4, 1.0, 2.0).unwrap();
        let budget = Budget { population: 200, iterations: 2 };
        let mut restarts = 0usize;
        let mut total = 0usize;
        for seed in 0..20 {
            let seen = std::sync::Mutex::new(Vec::new());
            let objective = |x: &[f64]| {
                seen.lock().unwrap().push(x.to_vec());
                0.0
            };
            run_optimizer(OptimizerKind::Sma, &objective, &bounds, budget, seed, None).unwrap();
            let points = seen.into_inner().unwrap();
            for x in &points[200..] {
                total += 1;
                if x.iter().all(|&v| v == x[0]) && x[0] > 1.0 {
                    restarts += 1;
                }
            }
        }
        let rate = restarts as f64 / total as f64;
        // Expected z = 0.03 (minus u landing exactly on the bound, probability 0); σ ≈ 0.0027.
        assert!((rate - Z).abs() < 0.011, "restart rate {rate}");
    }

    #[test]
    fn evaluated_points_are_clamped_to_the_bounds() {
        let bounds = Bounds::new(vec![0.5, -2.0, 3.0], vec![1.0, -1.0, 4.0]).unwrap();
        for kind in [OptimizerKind::Sma, OptimizerKind::Isma] {
            let objective = |x: &[f64]| {
                assert!(x.iter().zip(&bounds.lower).zip(&bounds.upper).all(|((v, lo), hi)| lo <= v && v <= hi));
                x.iter().sum::<f64>()
            };
            run_optimizer(kind, &objective, &bounds, Budget { population: 20, iterations: 30 }, 3, None).unwrap();
        }
    }
}
