//! Real-coded genetic algorithm: binary tournament, SBX crossover, polynomial mutation, elitism.
//!
//! Generation `t ∈ 1..T` (iteration 0 evaluates the initial population) breeds exactly `N`
//! children: pairs of parents picked by binary tournaments (two random individuals, the cheaper
//! wins) are crossed with probability `p_c = 0.9` by simulated binary crossover ([`sbx`],
//! `η_c = 15`, each variable crossed with probability 1/2 as in Deb's reference code), otherwise
//! copied; each child variable mutates with probability `p_m = 1/D` by polynomial mutation
//! ([`polynomial_delta`], `η_m = 20`); children are clamped to the bounds. With `N` odd the
//! second child of the last pair is dropped.
//!
//! Elitism: the children replace the parents, except that each of the `min(2, N)` best parents
//! replaces the current worst child if it is cheaper. Elites keep their known cost, so a
//! generation costs exactly `N` evaluations.

use rand::RngExt;

use super::evaluation::Tracker;
use super::{Bounds, Budget, OptimRng};

/// Crossover probability per pair.
const P_CROSSOVER: f64 = 0.9;
/// SBX distribution index.
const ETA_C: f64 = 15.0;
/// Polynomial-mutation distribution index.
const ETA_M: f64 = 20.0;
/// Number of best parents that survive into the next generation.
pub(crate) const ELITES: usize = 2;

/// SBX spread factor `β(u)` (Deb & Agrawal 1995): `(2u)^(1/(η+1))` for `u ≤ 1/2`, else
/// `(1/(2(1 − u)))^(1/(η+1))`.
pub(crate) fn sbx_beta(u: f64, eta: f64) -> f64 {
    let exponent = 1.0 / (eta + 1.0);
    if u <= 0.5 {
        (2.0 * u).powf(exponent)
    } else {
        (1.0 / (2.0 * (1.0 - u))).powf(exponent)
    }
}

/// SBX of two parent values with spread `beta`: children `½[(1 ± β)p1 + (1 ∓ β)p2]`, whose mean
/// is the parents' mean.
pub(crate) fn sbx(p1: f64, p2: f64, beta: f64) -> (f64, f64) {
    (0.5 * ((1.0 + beta) * p1 + (1.0 - beta) * p2), 0.5 * ((1.0 - beta) * p1 + (1.0 + beta) * p2))
}

/// Polynomial mutation step `δ(u) ∈ [−1, 1]` (Deb & Goyal 1996), in units of the range:
/// `(2u)^(1/(η+1)) − 1` for `u < 1/2`, else `1 − (2(1 − u))^(1/(η+1))`.
pub(crate) fn polynomial_delta(u: f64, eta: f64) -> f64 {
    let exponent = 1.0 / (eta + 1.0);
    if u < 0.5 {
        (2.0 * u).powf(exponent) - 1.0
    } else {
        1.0 - (2.0 * (1.0 - u)).powf(exponent)
    }
}

/// Index of the winner of a binary tournament (ties go to the first pick).
fn tournament(costs: &[f64], rng: &mut OptimRng) -> usize {
    let (i, j) = (rng.random_range(0..costs.len()), rng.random_range(0..costs.len()));
    if costs[j] < costs[i] {
        j
    } else {
        i
    }
}

/// Two children of the parents `a` and `b`: SBX with probability [`P_CROSSOVER`], then mutation.
fn breed(a: &[f64], b: &[f64], bounds: &Bounds, rng: &mut OptimRng) -> [Vec<f64>; 2] {
    let (mut c1, mut c2) = (a.to_vec(), b.to_vec());
    let dim = bounds.dim();
    if rng.random::<f64>() < P_CROSSOVER {
        for j in 0..dim {
            if rng.random::<f64>() < 0.5 {
                (c1[j], c2[j]) = sbx(a[j], b[j], sbx_beta(rng.random::<f64>(), ETA_C));
            }
        }
    }
    let p_mutation = 1.0 / dim as f64;
    for child in [&mut c1, &mut c2] {
        for (j, value) in child.iter_mut().enumerate() {
            if rng.random::<f64>() < p_mutation {
                *value += polynomial_delta(rng.random::<f64>(), ETA_M) * bounds.width(j);
            }
        }
        bounds.clamp(child);
    }
    [c1, c2]
}

/// Runs the GA for the whole budget.
pub(crate) fn run(tracker: &mut Tracker, bounds: &Bounds, budget: Budget, rng: &mut OptimRng) {
    let n = budget.population;
    let mut population = bounds.sample_population(n, rng);
    let mut costs = tracker.evaluate(&population);
    for _ in 1..budget.iterations {
        if tracker.stopped() {
            break;
        }
        let mut children = Vec::with_capacity(n + 1);
        while children.len() < n {
            let a = tournament(&costs, rng);
            let b = tournament(&costs, rng);
            children.extend(breed(&population[a], &population[b], bounds, rng));
        }
        children.truncate(n);
        let child_costs = tracker.evaluate(&children);
        (population, costs) = survive(population, &costs, children, child_costs);
    }
}

/// Next generation: the children, where each of the [`ELITES`] best parents replaces the current
/// worst child if it is cheaper.
fn survive(
    parents: Vec<Vec<f64>>,
    parent_costs: &[f64],
    mut children: Vec<Vec<f64>>,
    mut child_costs: Vec<f64>,
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut ranked: Vec<usize> = (0..parents.len()).collect();
    ranked.sort_by(|&i, &j| parent_costs[i].total_cmp(&parent_costs[j]));
    for &elite in ranked.iter().take(ELITES) {
        let worst = (0..child_costs.len()).max_by(|&i, &j| child_costs[i].total_cmp(&child_costs[j]));
        if let Some(worst) = worst.filter(|&w| parent_costs[elite] < child_costs[w]) {
            children[worst].clone_from(&parents[elite]);
            child_costs[worst] = parent_costs[elite];
        }
    }
    (children, child_costs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sbx_beta_hand_values() {
        assert_eq!(sbx_beta(0.5, ETA_C), 1.0);
        assert!((sbx_beta(0.25, 15.0) - 0.5_f64.powf(1.0 / 16.0)).abs() < 1e-15);
        assert!((sbx_beta(0.75, 15.0) - 2.0_f64.powf(1.0 / 16.0)).abs() < 1e-15);
    }

    #[test]
    fn sbx_preserves_the_mean_and_spreads_by_beta() {
        let (c1, c2) = sbx(1.0, 3.0, 1.5);
        assert!((c1 + c2 - 4.0).abs() < 1e-15);
        assert!(((c2 - c1) - 1.5 * 2.0).abs() < 1e-15);
        assert_eq!(sbx(1.0, 3.0, 1.0), (1.0, 3.0));
    }

    #[test]
    fn polynomial_delta_hand_values() {
        assert_eq!(polynomial_delta(0.5, ETA_M), 0.0);
        assert!((polynomial_delta(0.25, 20.0) - (0.5_f64.powf(1.0 / 21.0) - 1.0)).abs() < 1e-15);
        assert!((polynomial_delta(0.75, 20.0) - (1.0 - 0.5_f64.powf(1.0 / 21.0))).abs() < 1e-15);
        assert_eq!(polynomial_delta(0.0, 20.0), -1.0);
    }

    #[test]
    fn tournament_prefers_the_cheaper_pick() {
        let costs = [5.0, 1.0];
        let mut rng = <OptimRng as rand::SeedableRng>::seed_from_u64(3);
        // Only a (0, 0) draw returns 0; probability 1/4 per tournament.
        let zeros = (0..4000).filter(|_| tournament(&costs, &mut rng) == 0).count();
        assert!((zeros as f64 / 4000.0 - 0.25).abs() < 0.03, "{zeros}");
    }

    #[test]
    fn elitism_replaces_the_worst_children_by_better_parents() {
        let parents = vec![vec![1.0], vec![5.0], vec![6.0]];
        let children = vec![vec![7.0], vec![2.0], vec![9.0]];
        let costs = |xs: &[Vec<f64>]| xs.iter().map(|x| x[0]).collect::<Vec<f64>>();
        let (next, next_costs) = survive(parents.clone(), &costs(&parents), children.clone(), costs(&children));
        // Parent 1 replaces child 9, parent 5 replaces child 7; parent 6 is not an elite.
        assert_eq!(next_costs, vec![5.0, 2.0, 1.0]);
        assert_eq!(next, vec![vec![5.0], vec![2.0], vec![1.0]]);
        // Elites that are not cheaper than the worst child change nothing.
        let good_children = vec![vec![0.1], vec![0.2], vec![0.3]];
        let (_, kept) = survive(parents.clone(), &costs(&parents), good_children.clone(), costs(&good_children));
        assert_eq!(kept, vec![0.1, 0.2, 0.3]);
    }
}
