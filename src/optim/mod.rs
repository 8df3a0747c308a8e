//! Population-based optimisers behind one interface (paper section 5, DESIGN.md "Optimisers").
//!
//! [`run`] minimises a black-box objective over a box with one of six algorithms
//! ([`OptimizerKind`]: the paper's five and CMA-ES). All of them share these rules, so that comparisons between them are fair:
//!
//! - **Budget.** A [`Budget`] of `population × iterations` allows exactly that many objective
//!   evaluations, never more. Iteration 0 evaluates the initial population; every later iteration
//!   evaluates exactly `population` new points. How each algorithm fills an iteration:
//!   - SMA / ISMA: the whole swarm is re-evaluated each iteration (as in the reference code); the
//!     position update after the last evaluation is skipped because nothing would evaluate it.
//!   - PSO: the swarm moves and is re-evaluated each iteration.
//!   - GA: each generation breeds exactly `population` children; elites are carried over
//!     without being re-evaluated (their cost is known).
//!   - MCIWO: the colony (at most `population` weeds) sows exactly `population` seeds per
//!     iteration; the seed count per weed is scaled down to that total (see `mciwo.rs`).
//!   - CMA-ES: λ = `population` samples of the current distribution per iteration, iteration 0
//!     included; the update after the last evaluation is skipped (see `cmaes.rs`).
//! - **Parallelism and determinism.** Each iteration's points are evaluated as one batch with
//!   rayon (order preserved); every random number is drawn on the calling thread from one
//!   xoshiro256++ generator seeded with `seed`, so a result is bit-identical for any thread count.
//! - **Non-finite costs** (NaN, ±inf) count as `+inf`: such a point is never preferred to a finite
//!   one, and NaN cannot poison comparisons. [`RunResult::evaluations`] stores the sanitised cost.
//! - **Bounds.** Every evaluated point lies inside the bounds (each algorithm clamps).
//! - **Stopping early.** [`run_until`] asks a stop predicate before each iteration after the
//!   first; once it says stop, nothing more is evaluated and the result (best so far, the
//!   iterations that ran) says [`RunResult::stopped`]. Ctrl-C and a systemic error in the
//!   objective (a bad terrain) use it.
//! - Nothing is tuned per problem: every algorithm uses the fixed constants documented in its file.

pub mod benchmark;
pub mod chaos;
pub mod stats;

mod cmaes;
mod evaluation;
mod ga;
mod mciwo;
mod pso;
mod sma;

use std::fmt;
use std::str::FromStr;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// The random generator of every optimiser: a named algorithm (xoshiro256++, always built into
/// rand) rather than `StdRng`, whose algorithm may change between rand releases, so that a seed
/// keeps reproducing the same run.
pub(crate) type OptimRng = Xoshiro256PlusPlus;

/// Errors of the optimiser part; each message names the offending input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimError {
    /// The bounds have no dimension.
    #[error("bounds are empty: at least one dimension is required")]
    EmptyBounds,
    /// `lower` and `upper` differ in length.
    #[error("bounds mismatch: {lower} lower values but {upper} upper values")]
    BoundsLength {
        /// Length of `lower`.
        lower: usize,
        /// Length of `upper`.
        upper: usize,
    },
    /// A bound is not finite or `lower >= upper`.
    #[error("invalid bounds in dimension {dim}: need finite lower < upper, got [{lower}, {upper}]")]
    InvalidBounds {
        /// Index of the dimension.
        dim: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// `Budget::population` is zero.
    #[error("budget population must be at least 1")]
    ZeroPopulation,
    /// `Budget::iterations` is zero.
    #[error("budget iterations must be at least 1")]
    ZeroIterations,
    /// `population × iterations` exceeds [`MAX_EVALUATIONS`] (or does not fit in `usize`).
    #[error("a budget of {population} × {iterations} evaluations exceeds the limit of {MAX_EVALUATIONS} evaluations per run")]
    TooManyEvaluations {
        /// Requested population.
        population: usize,
        /// Requested iterations.
        iterations: usize,
    },
    /// The search space has more than [`MAX_DIMENSION`] dimensions.
    #[error("{dim} dimensions exceed the limit of {MAX_DIMENSION}")]
    TooManyDimensions {
        /// Requested dimensions.
        dim: usize,
    },
    /// `population × dimensions` exceeds [`MAX_POPULATION_VALUES`].
    #[error(
        "a population of {population} points of {dim} dimensions exceeds the limit of \
         {MAX_POPULATION_VALUES} coordinates (population × dimensions)"
    )]
    TooManyValues {
        /// Requested population.
        population: usize,
        /// Dimensions of the search space.
        dim: usize,
    },
    /// An optimiser name that is not one of [`OptimizerKind::name`]'s values.
    #[error("unknown optimiser '{0}': expected one of isma, sma, pso, ga, mciwo, cmaes")]
    UnknownOptimizer(String),
    /// A benchmark function name that [`benchmark::TestFunction`] does not know.
    #[error("unknown benchmark function '{0}': expected f1..f13 or a name such as sphere, rastrigin (optionally prefixed by 'shifted-')")]
    UnknownBenchmark(String),
    /// A statistical test got an empty sample.
    #[error("statistical test needs two non-empty samples")]
    EmptySample,
    /// A statistical test got a NaN value.
    #[error("statistical test sample contains NaN")]
    NanSample,
    /// A benchmark problem needs at least one dimension.
    #[error("benchmark dimension must be at least 1")]
    ZeroDimension,
    /// A benchmark report needs at least one run.
    #[error("benchmark report needs at least 1 run")]
    ZeroRuns,
}

/// Most objective evaluations one run may take, 10⁸. A run records every cost
/// ([`RunResult::evaluations`], 8 bytes each), so this caps that record at 800 MB, which a
/// workstation holds; the paper's runs take 1 500 evaluations, the benchmark default 15 000 and
/// the largest budgets of the CEC benchmark suites about 10⁶.
pub const MAX_EVALUATIONS: usize = 100_000_000;

/// Most dimensions of a search space, 10⁶: the controllers have at most 470 parameters and
/// large-scale benchmark suites go to a few thousand; one point is then 8 MB.
pub const MAX_DIMENSION: usize = 1_000_000;

/// Most coordinates of one population (population × dimensions), 10⁷: 80 MB per copy, and an
/// optimiser keeps a few copies (PSO: positions, velocities and personal bests). The paper's
/// ANFFOPID runs hold 30 × 470 = 14 100.
pub const MAX_POPULATION_VALUES: usize = 10_000_000;

/// Box constraints `lower[j] <= x[j] <= upper[j]` of the search space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower bound of each dimension.
    pub lower: Vec<f64>,
    /// Upper bound of each dimension.
    pub upper: Vec<f64>,
}

impl Bounds {
    /// Validated bounds: same length ≥ 1, finite, `lower < upper` in every dimension.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, OptimError> {
        let bounds = Bounds { lower, upper };
        bounds.validate()?;
        Ok(bounds)
    }

    /// The same interval `[lower, upper]` in each of `dim` dimensions, validated.
    pub fn uniform(dim: usize, lower: f64, upper: f64) -> Result<Self, OptimError> {
        // Before allocating: a huge `dim` would abort the process rather than fail.
        if dim > MAX_DIMENSION {
            return Err(OptimError::TooManyDimensions { dim });
        }
        Self::new(vec![lower; dim], vec![upper; dim])
    }

    /// Checks the invariants of [`Bounds::new`] (the fields are public, so [`run`] re-checks),
    /// and that there are at most [`MAX_DIMENSION`] dimensions.
    pub fn validate(&self) -> Result<(), OptimError> {
        if self.lower.len() != self.upper.len() {
            return Err(OptimError::BoundsLength { lower: self.lower.len(), upper: self.upper.len() });
        }
        if self.lower.is_empty() {
            return Err(OptimError::EmptyBounds);
        }
        if self.lower.len() > MAX_DIMENSION {
            return Err(OptimError::TooManyDimensions { dim: self.lower.len() });
        }
        for (dim, (&lower, &upper)) in self.lower.iter().zip(&self.upper).enumerate() {
            // `!(lower < upper)` also rejects NaN.
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(OptimError::InvalidBounds { dim, lower, upper });
            }
        }
        Ok(())
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Projects `x` onto the box, dimension by dimension.
    pub fn clamp(&self, x: &mut [f64]) {
        for ((xj, &lo), &hi) in x.iter_mut().zip(&self.lower).zip(&self.upper) {
            *xj = xj.clamp(lo, hi);
        }
    }

    /// `upper - lower` of dimension `j`.
    pub(crate) fn width(&self, j: usize) -> f64 {
        self.upper[j] - self.lower[j]
    }

    /// A point drawn uniformly in the box.
    pub(crate) fn sample(&self, rng: &mut OptimRng) -> Vec<f64> {
        (0..self.dim()).map(|j| self.lower[j] + rng.random::<f64>() * self.width(j)).collect()
    }

    /// `count` points drawn uniformly in the box.
    pub(crate) fn sample_population(&self, count: usize, rng: &mut OptimRng) -> Vec<Vec<f64>> {
        (0..count).map(|_| self.sample(rng)).collect()
    }
}

/// Evaluation budget: exactly `population × iterations` objective evaluations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Budget {
    /// Points evaluated per iteration (swarm size, GA population, seeds per IWO iteration).
    pub population: usize,
    /// Iterations, including iteration 0 that evaluates the initial population.
    pub iterations: usize,
}

impl Budget {
    /// Total evaluations `population × iterations`, or an error if a factor is zero or the
    /// total exceeds [`MAX_EVALUATIONS`].
    pub fn evaluations(&self) -> Result<usize, OptimError> {
        if self.population == 0 {
            return Err(OptimError::ZeroPopulation);
        }
        if self.iterations == 0 {
            return Err(OptimError::ZeroIterations);
        }
        self.population
            .checked_mul(self.iterations)
            .filter(|&n| n <= MAX_EVALUATIONS)
            .ok_or(OptimError::TooManyEvaluations { population: self.population, iterations: self.iterations })
    }

    /// [`Budget::evaluations`], and whether a population of this size in a search space of
    /// `dim` dimensions stays within [`MAX_DIMENSION`] and [`MAX_POPULATION_VALUES`]: what
    /// [`run`] checks before allocating anything, and what a caller can check before its own
    /// work (loading the problem).
    pub fn check(&self, dim: usize) -> Result<usize, OptimError> {
        let evaluations = self.evaluations()?;
        if dim > MAX_DIMENSION {
            return Err(OptimError::TooManyDimensions { dim });
        }
        if self.population.checked_mul(dim).is_none_or(|n| n > MAX_POPULATION_VALUES) {
            return Err(OptimError::TooManyValues { population: self.population, dim });
        }
        Ok(evaluations)
    }
}

/// The optimisers: the five the paper compares (section 6, Fig. 7) and CMA-ES.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OptimizerKind {
    /// Improved slime mould algorithm: SMA with the p rule of eq. 28.
    Isma,
    /// Slime mould algorithm (Li et al. 2020), eqs. 25–27.
    Sma,
    /// Particle swarm optimisation.
    Pso,
    /// Real-coded genetic algorithm.
    Ga,
    /// Modified chaotic invasive weed optimisation.
    Mciwo,
    /// CMA-ES, the (μ/μ_w, λ) evolution strategy with covariance matrix adaptation (Hansen's
    /// defaults): not in the paper, the reviewer's first question about ISMA.
    Cmaes,
}

impl OptimizerKind {
    /// Every optimiser, the paper's five in its order of presentation and then CMA-ES: what
    /// `train --optimizer` takes and what the optimiser study (`gaitlab optimizers`, `reproduce`)
    /// and the benchmark table run.
    pub const ALL: [OptimizerKind; 6] = [
        OptimizerKind::Isma,
        OptimizerKind::Sma,
        OptimizerKind::Pso,
        OptimizerKind::Ga,
        OptimizerKind::Mciwo,
        OptimizerKind::Cmaes,
    ];

    /// The five the paper compares: the paper's claims about ISMA are decided among these only,
    /// so that CMA-ES, a check beside the paper, cannot change their verdict.
    pub const PAPER: [OptimizerKind; 5] =
        [OptimizerKind::Isma, OptimizerKind::Sma, OptimizerKind::Pso, OptimizerKind::Ga, OptimizerKind::Mciwo];

    /// Whether the paper compares this optimiser (one of [`OptimizerKind::PAPER`]).
    pub fn in_paper(self) -> bool {
        OptimizerKind::PAPER.contains(&self)
    }

    /// The lowercase name of this kind.
    pub fn name(self) -> &'static str {
        match self {
            OptimizerKind::Isma => "isma",
            OptimizerKind::Sma => "sma",
            OptimizerKind::Pso => "pso",
            OptimizerKind::Ga => "ga",
            OptimizerKind::Mciwo => "mciwo",
            OptimizerKind::Cmaes => "cmaes",
        }
    }

    /// The name as figures, tables and reports print it (`ISMA`, `CMA-ES`).
    pub fn label(self) -> &'static str {
        match self {
            OptimizerKind::Isma => "ISMA",
            OptimizerKind::Sma => "SMA",
            OptimizerKind::Pso => "PSO",
            OptimizerKind::Ga => "GA",
            OptimizerKind::Mciwo => "MCIWO",
            OptimizerKind::Cmaes => "CMA-ES",
        }
    }
}

impl fmt::Display for OptimizerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for OptimizerKind {
    type Err = OptimError;

    /// Parses a name case-insensitively ("ISMA" and "isma" both work).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let lower = s.trim().to_ascii_lowercase();
        OptimizerKind::ALL
            .into_iter()
            .find(|kind| kind.name() == lower)
            .ok_or_else(|| OptimError::UnknownOptimizer(s.to_string()))
    }
}

/// Outcome of one optimiser run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Best point evaluated.
    pub best_x: Vec<f64>,
    /// Its (sanitised) cost.
    pub best_cost: f64,
    /// Best-so-far cost after each iteration (length = `Budget::iterations`, non-increasing).
    pub best_per_iteration: Vec<f64>,
    /// Every evaluation's sanitised cost, in evaluation order (length = population × iterations
    /// unless stopped early).
    pub evaluations: Vec<f64>,
    /// Whether the stop predicate ended the run before its budget was spent.
    #[serde(default)]
    pub stopped: bool,
}

/// The objective: maps a point to a cost to minimise; called from several threads at once.
pub type Objective<'a> = dyn Fn(&[f64]) -> f64 + Sync + 'a;

/// Observer called after each iteration with (iteration index from 0, best-so-far cost).
pub type Progress<'a> = dyn Fn(usize, f64) + Sync + 'a;

/// Asked before every iteration after the first: `true` ends the run there.
pub type Stop<'a> = dyn Fn() -> bool + Sync + 'a;

/// Minimises `objective` over `bounds` with the optimiser `kind`, using exactly
/// `budget.population × budget.iterations` evaluations and the random stream of `seed`.
pub fn run(
    kind: OptimizerKind,
    objective: &Objective,
    bounds: &Bounds,
    budget: Budget,
    seed: u64,
    progress: Option<&Progress>,
) -> Result<RunResult, OptimError> {
    run_until(kind, objective, bounds, budget, seed, progress, &|| false)
}

/// [`run`], ended early (after the iteration in flight, never before the first) once `stop`
/// returns `true`; the evaluations made are exactly those of [`run`]'s first iterations.
pub fn run_until(
    kind: OptimizerKind,
    objective: &Objective,
    bounds: &Bounds,
    budget: Budget,
    seed: u64,
    progress: Option<&Progress>,
    stop: &Stop,
) -> Result<RunResult, OptimError> {
    bounds.validate()?;
    budget.check(bounds.dim())?;
    let mut rng = OptimRng::seed_from_u64(seed);
    let mut tracker = evaluation::Tracker::new(objective, progress, budget, stop);
    match kind {
        OptimizerKind::Isma => sma::run(sma::PRule::Isma, &mut tracker, bounds, budget, &mut rng),
        OptimizerKind::Sma => sma::run(sma::PRule::Sma, &mut tracker, bounds, budget, &mut rng),
        OptimizerKind::Pso => pso::run(&mut tracker, bounds, budget, &mut rng),
        OptimizerKind::Ga => ga::run(&mut tracker, bounds, budget, &mut rng),
        OptimizerKind::Mciwo => mciwo::run(&mut tracker, bounds, budget, &mut rng),
        OptimizerKind::Cmaes => cmaes::run(&mut tracker, bounds, budget, &mut rng),
    }
    Ok(tracker.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_names_round_trip_and_unknown_is_an_error() {
        for (kind, name) in OptimizerKind::ALL.into_iter().zip(["isma", "sma", "pso", "ga", "mciwo", "cmaes"]) {
            assert_eq!(kind.to_string(), name);
            assert_eq!(name.parse::<OptimizerKind>(), Ok(kind));
            assert_eq!(kind.in_paper(), kind != OptimizerKind::Cmaes, "{kind}");
        }
        assert_eq!(OptimizerKind::Cmaes.label(), "CMA-ES");
        assert_eq!("ISMA".parse::<OptimizerKind>(), Ok(OptimizerKind::Isma));
        let err = "de".parse::<OptimizerKind>().unwrap_err();
        assert!(err.to_string().contains("'de'"), "{err}");
    }

    #[test]
    fn bounds_validation_names_the_dimension() {
        assert!(Bounds::uniform(3, -1.0, 1.0).is_ok());
        assert_eq!(Bounds::uniform(0, -1.0, 1.0), Err(OptimError::EmptyBounds));
        let err = Bounds::new(vec![0.0, 1.0], vec![1.0, 1.0]).unwrap_err();
        assert!(matches!(err, OptimError::InvalidBounds { dim: 1, .. }), "{err}");
        assert!(Bounds::new(vec![f64::NAN], vec![1.0]).is_err());
        assert!(Bounds::new(vec![0.0], vec![f64::INFINITY]).is_err());
        assert!(matches!(Bounds::new(vec![0.0], vec![1.0, 2.0]), Err(OptimError::BoundsLength { .. })));
    }

    #[test]
    fn budget_rejects_zero_and_overflow() {
        assert_eq!(Budget { population: 3, iterations: 4 }.evaluations(), Ok(12));
        assert_eq!(Budget { population: 0, iterations: 4 }.evaluations(), Err(OptimError::ZeroPopulation));
        assert_eq!(Budget { population: 3, iterations: 0 }.evaluations(), Err(OptimError::ZeroIterations));
        assert!(Budget { population: usize::MAX, iterations: 2 }.evaluations().is_err());
    }

    #[test]
    fn budget_limits_hold_at_their_edges() {
        let at = |population, iterations| Budget { population, iterations }.evaluations();
        assert_eq!(at(MAX_EVALUATIONS, 1), Ok(MAX_EVALUATIONS));
        assert_eq!(at(10_000, 10_000), Ok(MAX_EVALUATIONS));
        for (p, i) in
            [(MAX_EVALUATIONS + 1, 1), (1, MAX_EVALUATIONS + 1), (100_000, 100_000), (3_037_000_500, 3_037_000_500)]
        {
            let err = at(p, i).unwrap_err();
            assert_eq!(err, OptimError::TooManyEvaluations { population: p, iterations: i });
            assert!(err.to_string().contains("100000000"), "{err}");
        }
        let budget = Budget { population: 10_000, iterations: 1 };
        assert_eq!(budget.check(1_000), Ok(10_000));
        assert_eq!(budget.check(1_001), Err(OptimError::TooManyValues { population: 10_000, dim: 1_001 }));
        assert_eq!(budget.check(usize::MAX), Err(OptimError::TooManyDimensions { dim: usize::MAX }));
        let one = Budget { population: 1, iterations: 1 };
        assert_eq!(one.check(MAX_DIMENSION + 1), Err(OptimError::TooManyDimensions { dim: MAX_DIMENSION + 1 }));
    }

    #[test]
    fn too_many_dimensions_fail_before_allocating() {
        // 10¹¹ dimensions would be 800 GB per bound: the check must come first.
        let err = Bounds::uniform(100_000_000_000, -1.0, 1.0).unwrap_err();
        assert_eq!(err, OptimError::TooManyDimensions { dim: 100_000_000_000 });
        assert!(Bounds::uniform(MAX_DIMENSION, -1.0, 1.0).is_ok());
    }

    #[test]
    fn run_refuses_a_huge_budget_before_evaluating() {
        let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let objective = |_: &[f64]| {
            calls.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            0.0
        };
        for kind in OptimizerKind::ALL {
            let huge = Budget { population: 3_037_000_500, iterations: 3_037_000_500 };
            assert!(matches!(
                run(kind, &objective, &bounds, huge, 0, None),
                Err(OptimError::TooManyEvaluations { .. })
            ));
            let wide = Budget { population: 6_000_000, iterations: 1 };
            assert!(matches!(run(kind, &objective, &bounds, wide, 0, None), Err(OptimError::TooManyValues { .. })));
        }
        assert_eq!(calls.load(std::sync::atomic::Ordering::SeqCst), 0);
    }

    #[test]
    fn a_stopped_run_keeps_the_iterations_that_ran_and_their_best() {
        let bounds = Bounds::uniform(3, -1.0, 1.0).unwrap();
        let budget = Budget { population: 5, iterations: 8 };
        let objective = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
        for kind in OptimizerKind::ALL {
            let full = run(kind, &objective, &bounds, budget, 4, None).unwrap();
            let calls = std::sync::atomic::AtomicUsize::new(0);
            // Says stop from its third question on: iterations 0, 1, 2 run.
            let stop = || calls.fetch_add(1, std::sync::atomic::Ordering::SeqCst) >= 2;
            let part = run_until(kind, &objective, &bounds, budget, 4, None, &stop).unwrap();
            assert!(part.stopped && !full.stopped, "{kind}");
            assert_eq!(part.best_per_iteration, full.best_per_iteration[..3], "{kind}");
            assert_eq!(part.evaluations, full.evaluations[..15], "{kind}");
            assert_eq!(part.best_cost, part.best_per_iteration[2], "{kind}");
        }
    }

    #[test]
    fn clamp_projects_onto_the_box() {
        let bounds = Bounds::new(vec![-1.0, 0.0], vec![1.0, 2.0]).unwrap();
        let mut x = [-3.0, 1.5];
        bounds.clamp(&mut x);
        assert_eq!(x, [-1.0, 1.5]);
    }
}
