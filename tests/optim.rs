//! Integration tests of the optimiser interface: convergence, determinism, exact budgets, errors.

use std::sync::atomic::{AtomicUsize, Ordering};

use gaitlab::optim::benchmark::{Benchmark, Problem, TestFunction};
use gaitlab::optim::{run, Bounds, Budget, OptimError, OptimizerKind, RunResult};

/// Largest final cost accepted on the 10-D sphere ([−100, 100]¹⁰, initial costs ≈ 3e4) with a
/// 30 × 300 budget, per optimiser, plain or shifted.
///
/// Measured worst of 10 runs (seeds 1000–1009, shifted): PSO 2.6e-5, MCIWO 2.0e-3, SMA 1.7e-2,
/// GA 6.3e-2, ISMA 1.5, CMA-ES below 1e-30. The tolerances leave a margin of about 3× above these. SMA and ISMA
/// reach 0 on the plain sphere because `vc·X` contracts towards the origin; on the shifted one
/// the same term pulls away from the optimum, and ISMA takes it for about half of its agents
/// (p < 0 in eq. 28), hence its loose tolerance.
fn sphere_tolerance(kind: OptimizerKind) -> f64 {
    match kind {
        OptimizerKind::Pso => 1e-4,
        OptimizerKind::Mciwo => 1e-2,
        OptimizerKind::Sma => 5e-2,
        OptimizerKind::Ga => 0.2,
        OptimizerKind::Isma => 5.0,
        OptimizerKind::Cmaes => 1e-12,
    }
}

fn sphere_run(kind: OptimizerKind, shifted: bool, seed: u64) -> (Problem, RunResult) {
    let problem = Problem::new(Benchmark { function: TestFunction::Sphere, shifted }, 10, seed).unwrap();
    let objective = |x: &[f64]| problem.cost(x);
    let result =
        run(kind, &objective, &problem.bounds(), Budget { population: 30, iterations: 300 }, seed, None).unwrap();
    (problem, result)
}

#[test]
fn every_optimizer_finds_the_sphere_optimum_plain_and_shifted() {
    for kind in OptimizerKind::ALL {
        for shifted in [false, true] {
            for seed in 0..3 {
                let (problem, result) = sphere_run(kind, shifted, seed);
                assert!(
                    result.best_cost < sphere_tolerance(kind),
                    "{kind} shifted={shifted} seed={seed}: best cost {}",
                    result.best_cost
                );
                assert_eq!(problem.cost(&result.best_x), result.best_cost);
            }
        }
    }
}

#[test]
fn same_seed_is_bit_identical_on_one_and_two_threads() {
    let problem = Problem::new("shifted-rastrigin".parse().unwrap(), 12, 4).unwrap();
    let objective = |x: &[f64]| problem.cost(x);
    let budget = Budget { population: 17, iterations: 40 };
    for kind in OptimizerKind::ALL {
        let with_threads = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| run(kind, &objective, &problem.bounds(), budget, 99, None)).unwrap()
        };
        let (one, two) = (with_threads(1), with_threads(2));
        let bits = |r: &RunResult| r.best_per_iteration.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
        assert_eq!(bits(&one), bits(&two), "{kind}");
        assert_eq!(one, two, "{kind}");
        let other_seed = run(kind, &objective, &problem.bounds(), budget, 100, None).unwrap();
        assert_ne!(one.evaluations, other_seed.evaluations, "{kind}: the seed must matter");
    }
}

#[test]
fn budgets_are_exact_and_histories_consistent() {
    let bounds = Bounds::uniform(6, -5.0, 5.0).unwrap();
    for kind in OptimizerKind::ALL {
        for (population, iterations) in [(1, 1), (1, 7), (2, 5), (7, 1), (13, 9), (30, 4)] {
            let count = AtomicUsize::new(0);
            let objective = |x: &[f64]| {
                count.fetch_add(1, Ordering::Relaxed);
                x.iter().map(|v| (v - 1.0).abs()).sum::<f64>()
            };
            let budget = Budget { population, iterations };
            let progress_calls = AtomicUsize::new(0);
            let progress = |iteration: usize, best: f64| {
                assert_eq!(iteration, progress_calls.fetch_add(1, Ordering::Relaxed));
                assert!(best.is_finite());
            };
            let result = run(kind, &objective, &bounds, budget, 5, Some(&progress)).unwrap();
            let label = format!("{kind} {population}x{iterations}");
            assert_eq!(count.load(Ordering::Relaxed), population * iterations, "{label}");
            assert_eq!(result.evaluations.len(), population * iterations, "{label}");
            assert_eq!(result.best_per_iteration.len(), iterations, "{label}");
            assert_eq!(progress_calls.load(Ordering::Relaxed), iterations, "{label}");
            assert!(result.best_per_iteration.windows(2).all(|w| w[1] <= w[0]), "{label}");
            let min = result.evaluations.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(result.best_cost, min, "{label}");
            assert_eq!(*result.best_per_iteration.last().unwrap(), min, "{label}");
            // best_per_iteration[k] is the minimum over the first (k + 1) batches.
            for (k, &best) in result.best_per_iteration.iter().enumerate() {
                let prefix = &result.evaluations[..(k + 1) * population];
                assert_eq!(best, prefix.iter().copied().fold(f64::INFINITY, f64::min), "{label} k={k}");
            }
        }
    }
}

#[test]
fn non_finite_costs_are_treated_as_infinite() {
    // NaN on half of the box: the optimisers must still converge in the other half.
    let bounds = Bounds::uniform(3, -1.0, 1.0).unwrap();
    let objective = |x: &[f64]| {
        if x[0] < 0.0 {
            f64::NAN
        } else {
            x.iter().map(|v| (v - 0.5).powi(2)).sum()
        }
    };
    for kind in OptimizerKind::ALL {
        let result = run(kind, &objective, &bounds, Budget { population: 20, iterations: 60 }, 1, None).unwrap();
        assert!(result.evaluations.iter().all(|c| !c.is_nan()), "{kind}");
        assert!(result.evaluations.contains(&f64::INFINITY), "{kind}: the NaN half was never sampled?");
        assert!(result.best_cost < 1e-2, "{kind}: {}", result.best_cost);
    }
}

#[test]
fn invalid_inputs_are_errors() {
    let objective = |x: &[f64]| x[0];
    let ok = Bounds::uniform(2, 0.0, 1.0).unwrap();
    let budget = Budget { population: 4, iterations: 3 };
    for kind in OptimizerKind::ALL {
        let bad = Bounds { lower: vec![0.0, 2.0], upper: vec![1.0, 1.0] };
        assert!(matches!(run(kind, &objective, &bad, budget, 0, None), Err(OptimError::InvalidBounds { dim: 1, .. })));
        let empty = Bounds { lower: vec![], upper: vec![] };
        assert_eq!(run(kind, &objective, &empty, budget, 0, None), Err(OptimError::EmptyBounds));
        let zero_pop = Budget { population: 0, iterations: 3 };
        assert_eq!(run(kind, &objective, &ok, zero_pop, 0, None), Err(OptimError::ZeroPopulation));
        let zero_it = Budget { population: 4, iterations: 0 };
        assert_eq!(run(kind, &objective, &ok, zero_it, 0, None), Err(OptimError::ZeroIterations));
    }
    let message =
        run(OptimizerKind::Pso, &objective, &Bounds { lower: vec![1.0], upper: vec![f64::NAN] }, budget, 0, None)
            .unwrap_err()
            .to_string();
    assert!(message.contains("dimension 0"), "{message}");
}

/// Fraction of the coordinates SMA/ISMA evaluate that sit exactly on a bound of the box they
/// search (where the clamp put them): ANFFOPID's parameter box itself (`raw`), or the logistic
/// search space the controllers are trained in. The objective is the same quadratic of each
/// parameter's position in its range (optimum at 30–70 %) either way.
fn fraction_on_a_bound(kind: OptimizerKind, raw: bool) -> f64 {
    use gaitlab::control::params::ControllerKind;
    use std::sync::Mutex;
    let range = ControllerKind::Anffopid.bounds();
    let space = ControllerKind::Anffopid.search_space();
    let searched = if raw { range.clone() } else { space.search_box() };
    let bounds = Bounds::new(searched.lower.clone(), searched.upper.clone()).unwrap();
    let counts = Mutex::new((0usize, 0usize));
    let objective = |x: &[f64]| {
        let on = x.iter().zip(searched.lower.iter().zip(&searched.upper)).filter(|(x, (lo, hi))| x == lo || x == hi);
        let theta = if raw { x.to_vec() } else { space.params(x) };
        let mut c = counts.lock().unwrap();
        c.0 += on.count();
        c.1 += x.len();
        theta
            .iter()
            .zip(range.lower.iter().zip(&range.upper))
            .enumerate()
            .map(|(i, (t, (lo, hi)))| ((t - lo) / (hi - lo) - 0.3 - 0.4 * (i % 7) as f64 / 6.0).powi(2))
            .sum()
    };
    run(kind, &objective, &bounds, Budget { population: 30, iterations: 50 }, 3, None).unwrap();
    let (on, all) = *counts.lock().unwrap();
    on as f64 / all as f64
}

#[test]
fn sma_and_isma_no_longer_pile_agents_on_a_bound() {
    for kind in [OptimizerKind::Sma, OptimizerKind::Isma] {
        let (raw, mapped) = (fraction_on_a_bound(kind, true), fraction_on_a_bound(kind, false));
        println!("{}: raw box {:.3}, search space {:.3}", kind.name(), raw, mapped);
        // Measured (paper budget 30 × 50, seed 3): SMA 9.8 % → 3.0 %, ISMA 38.5 % → 0.5 %. What
        // SMA keeps is its other branch's early steps (vb ∈ [−a, a], a = atanh(1 − t/T) is
        // large at first), a property of the rule that the box does not change.
        assert!(raw > 0.05, "{}: the raw box should show the pile-up ({raw:.3})", kind.name());
        assert!(mapped < raw / 3.0 && mapped < 0.04, "{}: {mapped:.3} of the coordinates on a bound", kind.name());
    }
}

/// Evaluations CMA-ES takes to reach 1e-8 on the 10-D sphere and Rosenbrock function, against
/// pycma 4.6.0 run once to record them (11 seeds, x0 = 3·1, σ0 = 2, λ = 10, `ftarget` 1e-8:
/// sphere median 1 430, range 1 250–1 580; Rosenbrock median 5 310, range 4 730–6 760): ours
/// (mean uniform in [−5, 5]¹⁰, σ0 = 0.3 of the box, λ = 10) within 1.5× of those medians.
/// Measured: sphere median 1 515 (1 374–1 608), Rosenbrock 6 279 (5 549–6 911), every seed
/// reaching 1e-8.
#[test]
fn cmaes_reaches_1e_8_about_as_fast_as_pycma() {
    let bounds = Bounds::uniform(10, -5.0, 5.0).unwrap();
    let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    let rosenbrock =
        |x: &[f64]| x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum::<f64>();
    let objectives: [(&str, &gaitlab::optim::Objective, f64); 2] =
        [("sphere", &sphere, 1430.0), ("rosenbrock", &rosenbrock, 5310.0)];
    for (name, f, pycma) in objectives {
        let mut reached: Vec<usize> = (1..=11)
            .map(|seed| {
                let r = run(OptimizerKind::Cmaes, f, &bounds, Budget { population: 10, iterations: 2000 }, seed, None)
                    .unwrap();
                r.evaluations.iter().position(|&c| c <= 1e-8).map_or(usize::MAX, |k| k + 1)
            })
            .collect();
        reached.sort_unstable();
        let median = reached[5] as f64;
        assert!(
            median <= 1.5 * pycma && median >= pycma / 1.5,
            "{name}: median {median} evaluations ({reached:?}) vs pycma's {pycma}"
        );
    }
}
