//! Particle swarm optimisation (global-best topology, linearly decreasing inertia).
//!
//! Per particle `i` and dimension `j`, at update `t ∈ 1..T` (iteration 0 evaluates the initial
//! swarm):
//!
//! `v ← w(t)·v + c1·r1·(pbest − x) + c2·r2·(gbest − x)`, `r1, r2 ~ U[0, 1)`,
//! `v ← clamp(v, −v_max, v_max)`, `x ← x + v`,
//!
//! with `w(t) = 0.9 − 0.5·t/(T − 1)` (0.9 → 0.4, reaching 0.4 at the last update),
//! `c1 = c2 = 2` and `v_max = 0.2·(upper − lower)` per dimension: without a clamp, `c1 = c2 = 2`
//! with `w` near 1 makes the swarm diverge. Walls absorb: a coordinate that leaves the box is
//! clamped and its velocity set to 0, so the particle does not keep pushing into the wall.
//! Initial velocities are uniform in `[−v_max, v_max]`.

use rand::RngExt;

use super::evaluation::Tracker;
use super::{Bounds, Budget, OptimRng};

/// Inertia at the first update.
const W_START: f64 = 0.9;
/// Inertia at the last update.
const W_END: f64 = 0.4;
/// Cognitive acceleration coefficient (pull towards the particle's best).
const C1: f64 = 2.0;
/// Social acceleration coefficient (pull towards the swarm's best).
const C2: f64 = 2.0;
/// Velocity clamp as a fraction of each dimension's range.
pub(crate) const V_MAX_FRACTION: f64 = 0.2;

/// Inertia weight of update `t ∈ 1..T` of a run of `max_t = T` iterations.
pub(crate) fn inertia(t: usize, max_t: usize) -> f64 {
    W_START - (W_START - W_END) * t as f64 / (max_t - 1) as f64
}

/// Runs PSO for the whole budget.
pub(crate) fn run(tracker: &mut Tracker, bounds: &Bounds, budget: Budget, rng: &mut OptimRng) {
    let (n, dim) = (budget.population, bounds.dim());
    let v_max: Vec<f64> = (0..dim).map(|j| V_MAX_FRACTION * bounds.width(j)).collect();
    let mut x = bounds.sample_population(n, rng);
    let mut v: Vec<Vec<f64>> =
        (0..n).map(|_| v_max.iter().map(|&m| m * (2.0 * rng.random::<f64>() - 1.0)).collect()).collect();
    let mut pbest_cost = tracker.evaluate(&x);
    let mut pbest = x.clone();
    for t in 1..budget.iterations {
        if tracker.stopped() {
            break;
        }
        let w = inertia(t, budget.iterations);
        let gbest = tracker.best_x().to_vec();
        for i in 0..n {
            for j in 0..dim {
                let (r1, r2) = (rng.random::<f64>(), rng.random::<f64>());
                let vij = w * v[i][j] + C1 * r1 * (pbest[i][j] - x[i][j]) + C2 * r2 * (gbest[j] - x[i][j]);
                v[i][j] = vij.clamp(-v_max[j], v_max[j]);
                let moved = x[i][j] + v[i][j];
                x[i][j] = moved.clamp(bounds.lower[j], bounds.upper[j]);
                if x[i][j] != moved {
                    v[i][j] = 0.0;
                }
            }
        }
        let costs = tracker.evaluate(&x);
        for i in 0..n {
            if costs[i] < pbest_cost[i] {
                pbest_cost[i] = costs[i];
                pbest[i].clone_from(&x[i]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::{run as run_optimizer, OptimizerKind};

    #[test]
    fn inertia_goes_linearly_from_0_9_to_0_4() {
        assert!((inertia(1, 6) - 0.8).abs() < 1e-15);
        assert!((inertia(3, 6) - 0.6).abs() < 1e-15);
        assert!((inertia(5, 6) - 0.4).abs() < 1e-15);
    }

    #[test]
    fn steps_never_exceed_the_velocity_clamp_and_points_stay_in_bounds() {
        // Record the points of each iteration and check the per-dimension step of each particle.
        let bounds = Bounds::new(vec![-1.0, 0.0], vec![1.0, 10.0]).unwrap();
        let budget = Budget { population: 8, iterations: 20 };
        let seen = std::sync::Mutex::new(Vec::new());
        // Call order inside a parallel batch is arbitrary: one thread keeps it in batch order.
        let objective = |x: &[f64]| {
            seen.lock().unwrap().push(x.to_vec());
            (x[0] - 0.3).powi(2) + (x[1] - 7.0).powi(2)
        };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        pool.install(|| run_optimizer(OptimizerKind::Pso, &objective, &bounds, budget, 5, None)).unwrap();
        let points = seen.into_inner().unwrap();
        for (k, x) in points.iter().enumerate().skip(budget.population) {
            let prev = &points[k - budget.population];
            for j in 0..2 {
                assert!(bounds.lower[j] <= x[j] && x[j] <= bounds.upper[j]);
                let step = (x[j] - prev[j]).abs();
                assert!(step <= V_MAX_FRACTION * bounds.width(j) + 1e-12, "step {step} in dim {j}");
            }
        }
    }
}
