//! Classical test functions F1–F13 (Yao et al. 1999, as used in the SMA paper of Li et al. 2020)
//! to validate the optimisers before trusting them on the robot, optionally shifted so that the
//! optimum is not at the origin or at the centre of the box.

use std::f64::consts::{E, PI};
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::stats::{mean, median, std_dev};
use super::{run, Bounds, Budget, OptimError, OptimizerKind};

/// The thirteen test functions, numbered as in the SMA paper (F1 … F13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TestFunction {
    /// F1 `Σ x²` on [−100, 100].
    Sphere,
    /// F2 `Σ|x| + Π|x|` on [−10, 10].
    Schwefel222,
    /// F3 `Σ_i (Σ_{j≤i} x_j)²` on [−100, 100].
    Schwefel12,
    /// F4 `max |x_i|` on [−100, 100].
    Schwefel221,
    /// F5 `Σ 100(x_{i+1} − x_i²)² + (x_i − 1)²` on [−30, 30], optimum at x = 1.
    Rosenbrock,
    /// F6 `Σ ⌊x + 0.5⌋²` on [−100, 100].
    Step,
    /// F7 `Σ i·x_i⁴ + noise`, noise in [0, 1), on [−1.28, 1.28] ([`quartic_noise`]).
    Quartic,
    /// F8 `Σ −x sin√|x|` on [−500, 500], optimum −418.9829·D at x = 420.9687.
    Schwefel226,
    /// F9 `Σ x² − 10 cos 2πx + 10` on [−5.12, 5.12].
    Rastrigin,
    /// F10 `−20 exp(−0.2 √(mean x²)) − exp(mean cos 2πx) + 20 + e` on [−32, 32].
    Ackley,
    /// F11 `Σ x²/4000 − Π cos(x_i/√i) + 1` on [−600, 600].
    Griewank,
    /// F12 generalized penalized function 1 on [−50, 50], optimum at x = −1.
    Penalized1,
    /// F13 generalized penalized function 2 on [−50, 50], optimum at x = 1.
    Penalized2,
}

impl TestFunction {
    /// All functions in order F1 … F13.
    pub const ALL: [TestFunction; 13] = [
        TestFunction::Sphere,
        TestFunction::Schwefel222,
        TestFunction::Schwefel12,
        TestFunction::Schwefel221,
        TestFunction::Rosenbrock,
        TestFunction::Step,
        TestFunction::Quartic,
        TestFunction::Schwefel226,
        TestFunction::Rastrigin,
        TestFunction::Ackley,
        TestFunction::Griewank,
        TestFunction::Penalized1,
        TestFunction::Penalized2,
    ];

    /// Lowercase name, e.g. `"rastrigin"`.
    pub fn name(self) -> &'static str {
        match self {
            TestFunction::Sphere => "sphere",
            TestFunction::Schwefel222 => "schwefel2.22",
            TestFunction::Schwefel12 => "schwefel1.2",
            TestFunction::Schwefel221 => "schwefel2.21",
            TestFunction::Rosenbrock => "rosenbrock",
            TestFunction::Step => "step",
            TestFunction::Quartic => "quartic",
            TestFunction::Schwefel226 => "schwefel2.26",
            TestFunction::Rastrigin => "rastrigin",
            TestFunction::Ackley => "ackley",
            TestFunction::Griewank => "griewank",
            TestFunction::Penalized1 => "penalized1",
            TestFunction::Penalized2 => "penalized2",
        }
    }

    /// The SMA paper's number, 1 … 13.
    pub fn number(self) -> usize {
        Self::ALL.iter().position(|&f| f == self).map_or(0, |i| i + 1)
    }

    /// The standard search interval, the same in every dimension.
    pub fn domain(self) -> (f64, f64) {
        match self {
            TestFunction::Sphere | TestFunction::Schwefel12 | TestFunction::Schwefel221 | TestFunction::Step => {
                (-100.0, 100.0)
            }
            TestFunction::Schwefel222 => (-10.0, 10.0),
            TestFunction::Rosenbrock => (-30.0, 30.0),
            TestFunction::Quartic => (-1.28, 1.28),
            TestFunction::Schwefel226 => (-500.0, 500.0),
            TestFunction::Rastrigin => (-5.12, 5.12),
            TestFunction::Ackley => (-32.0, 32.0),
            TestFunction::Griewank => (-600.0, 600.0),
            TestFunction::Penalized1 | TestFunction::Penalized2 => (-50.0, 50.0),
        }
    }

    /// The coordinate of the (unshifted) optimum, the same in every dimension.
    pub fn optimum_coordinate(self) -> f64 {
        match self {
            TestFunction::Rosenbrock | TestFunction::Penalized2 => 1.0,
            TestFunction::Penalized1 => -1.0,
            TestFunction::Schwefel226 => SCHWEFEL_226_ARGMIN,
            _ => 0.0,
        }
    }

    /// The known optimal value in `dim` dimensions (F7: 0 plus the noise, which is in [0, 1)).
    pub fn optimum_value(self, dim: usize) -> f64 {
        match self {
            TestFunction::Schwefel226 => -SCHWEFEL_226_MIN * dim as f64,
            _ => 0.0,
        }
    }

    /// The function's value at `x`; `noise_seed` selects F7's noise (ignored by the others).
    pub fn value(self, x: &[f64], noise_seed: u64) -> f64 {
        let n = x.len() as f64;
        match self {
            TestFunction::Sphere => x.iter().map(|v| v * v).sum(),
            TestFunction::Schwefel222 => {
                x.iter().map(|v| v.abs()).sum::<f64>() + x.iter().map(|v| v.abs()).product::<f64>()
            }
            TestFunction::Schwefel12 => x
                .iter()
                .scan(0.0, |partial, v| {
                    *partial += v;
                    Some(*partial * *partial)
                })
                .sum(),
            TestFunction::Schwefel221 => x.iter().fold(0.0, |m, v| m.max(v.abs())),
            TestFunction::Rosenbrock => {
                x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2)).sum()
            }
            TestFunction::Step => x.iter().map(|v| (v + 0.5).floor().powi(2)).sum(),
            TestFunction::Quartic => {
                x.iter().enumerate().map(|(i, v)| (i + 1) as f64 * v.powi(4)).sum::<f64>()
                    + quartic_noise(x, noise_seed)
            }
            TestFunction::Schwefel226 => x.iter().map(|v| -v * v.abs().sqrt().sin()).sum(),
            TestFunction::Rastrigin => x.iter().map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0).sum(),
            TestFunction::Ackley => {
                let square = x.iter().map(|v| v * v).sum::<f64>() / n;
                let cosine = x.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n;
                -20.0 * (-0.2 * square.sqrt()).exp() - cosine.exp() + 20.0 + E
            }
            TestFunction::Griewank => {
                let sum = x.iter().map(|v| v * v).sum::<f64>() / 4000.0;
                let product: f64 = x.iter().enumerate().map(|(i, v)| (v / ((i + 1) as f64).sqrt()).cos()).product();
                sum - product + 1.0
            }
            TestFunction::Penalized1 => {
                let y: Vec<f64> = x.iter().map(|v| 1.0 + (v + 1.0) / 4.0).collect();
                let inner: f64 =
                    y.windows(2).map(|w| (w[0] - 1.0).powi(2) * (1.0 + 10.0 * (PI * w[1]).sin().powi(2))).sum();
                let last = y[y.len() - 1] - 1.0;
                PI / n * (10.0 * (PI * y[0]).sin().powi(2) + inner + last * last) + penalty(x, 10.0)
            }
            TestFunction::Penalized2 => {
                let inner: f64 =
                    x.windows(2).map(|w| (w[0] - 1.0).powi(2) * (1.0 + (3.0 * PI * w[1]).sin().powi(2))).sum();
                let last = x[x.len() - 1];
                0.1 * ((3.0 * PI * x[0]).sin().powi(2)
                    + inner
                    + (last - 1.0).powi(2) * (1.0 + (2.0 * PI * last).sin().powi(2)))
                    + penalty(x, 5.0)
            }
        }
    }
}

/// Argmin per coordinate of F8 on [−500, 500].
const SCHWEFEL_226_ARGMIN: f64 = 420.968_746_012_723;
/// `−min_x(−x sin√|x|)` on [−500, 500], per coordinate.
const SCHWEFEL_226_MIN: f64 = 418.982_887_272_433_8;

/// F12/F13's boundary penalty `Σ u(x_i, a, 100, 4)`, `u = 100(|x| − a)⁴` outside [−a, a], else 0.
fn penalty(x: &[f64], a: f64) -> f64 {
    x.iter().map(|v| if v.abs() > a { 100.0 * (v.abs() - a).powi(4) } else { 0.0 }).sum()
}

/// F7's noise term in [0, 1): a hash of `noise_seed` and the bits of `x` (SplitMix64).
///
/// A pure function of the point rather than a shared generator, so that parallel evaluation in
/// any order and any thread count gives the same costs.
pub fn quartic_noise(x: &[f64], noise_seed: u64) -> f64 {
    let hash = x.iter().fold(splitmix64(noise_seed), |h, v| splitmix64(h ^ v.to_bits()));
    (hash >> 11) as f64 / (1u64 << 53) as f64
}

/// SplitMix64 finaliser (Steele et al. 2014): a bijective 64-bit mix.
fn splitmix64(state: u64) -> u64 {
    let mut z = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A test function, plain or shifted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Benchmark {
    /// The underlying function.
    pub function: TestFunction,
    /// Whether the optimum is moved by the fixed offset of [`Problem`].
    pub shifted: bool,
}

impl fmt::Display for Benchmark {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let prefix = if self.shifted { "shifted-" } else { "" };
        write!(f, "{prefix}{}", self.function.name())
    }
}

impl FromStr for Benchmark {
    type Err = OptimError;

    /// Parses `[shifted-](f1 … f13 | name)`, case-insensitively, e.g. `"shifted-rastrigin"`, `"F9"`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let lower = s.trim().to_ascii_lowercase();
        let (shifted, name) = match lower.strip_prefix("shifted-") {
            Some(rest) => (true, rest),
            None => (false, lower.as_str()),
        };
        TestFunction::ALL
            .into_iter()
            .find(|f| f.name() == name || format!("f{}", f.number()) == name)
            .map(|function| Benchmark { function, shifted })
            .ok_or_else(|| OptimError::UnknownBenchmark(s.to_string()))
    }
}

/// A benchmark instance in `dim` dimensions, ready to be optimised.
///
/// Shifted: `g(x) = f(clamp(x − o))`, clamped to the function's domain, with the fixed offset
/// `o_j = ±(0.8·frac((j + 1)·φ) − 0.4)·h` (`φ` the golden ratio, `h` the domain's half-width), the
/// sign chosen so that the shifted optimum `x* + o` stays in the domain. The clamp keeps `f` on
/// its domain, so the optimum value is unchanged (F8 would otherwise have lower values outside).
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Which function, plain or shifted.
    pub benchmark: Benchmark,
    offset: Vec<f64>,
    noise_seed: u64,
}

impl Problem {
    /// The instance of `benchmark` in `dim ≥ 1` dimensions; `noise_seed` seeds F7's noise.
    pub fn new(benchmark: Benchmark, dim: usize, noise_seed: u64) -> Result<Problem, OptimError> {
        if dim == 0 {
            return Err(OptimError::ZeroDimension);
        }
        let (lower, upper) = benchmark.function.domain();
        let half_width = 0.5 * (upper - lower);
        let x_star = benchmark.function.optimum_coordinate();
        let offset = (0..dim)
            .map(|j| {
                if !benchmark.shifted {
                    return 0.0;
                }
                let golden = 0.5 * (1.0 + 5f64.sqrt());
                let o = (0.8 * ((j + 1) as f64 * golden).fract() - 0.4) * half_width;
                if (lower..=upper).contains(&(x_star + o)) {
                    o
                } else {
                    -o
                }
            })
            .collect();
        Ok(Problem { benchmark, offset, noise_seed })
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.offset.len()
    }

    /// The search box (the function's domain in every dimension).
    pub fn bounds(&self) -> Bounds {
        let (lower, upper) = self.benchmark.function.domain();
        Bounds { lower: vec![lower; self.dim()], upper: vec![upper; self.dim()] }
    }

    /// The cost at `x`.
    pub fn cost(&self, x: &[f64]) -> f64 {
        let (lower, upper) = self.benchmark.function.domain();
        let unshifted: Vec<f64> = x.iter().zip(&self.offset).map(|(v, o)| (v - o).clamp(lower, upper)).collect();
        self.benchmark.function.value(&unshifted, self.noise_seed)
    }

    /// The optimal point `x* + o`.
    pub fn optimum_x(&self) -> Vec<f64> {
        let x_star = self.benchmark.function.optimum_coordinate();
        self.offset.iter().map(|o| x_star + o).collect()
    }

    /// The optimal value (F7: without the noise).
    pub fn optimum_value(&self) -> f64 {
        self.benchmark.function.optimum_value(self.dim())
    }
}

/// Final best costs of repeated runs of one optimiser on one benchmark.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchmarkReport {
    /// Optimiser.
    pub kind: OptimizerKind,
    /// Benchmark, e.g. `"shifted-rastrigin"`.
    pub benchmark: String,
    /// Dimension.
    pub dim: usize,
    /// Budget of each run.
    pub budget: Budget,
    /// Best cost of each run, in run order.
    pub best_costs: Vec<f64>,
    /// Mean of `best_costs`.
    pub mean: f64,
    /// Sample standard deviation of `best_costs`.
    pub std: f64,
    /// Median of `best_costs`.
    pub median: f64,
    /// Lowest of `best_costs`.
    pub best: f64,
    /// Highest of `best_costs`.
    pub worst: f64,
    /// The known optimal value, for reference.
    pub optimum: f64,
}

/// Runs `kind` `runs` times on `benchmark` in `dim` dimensions; run `r` uses seed
/// `seed + r` (wrapping) for both the optimiser and F7's noise.
pub fn benchmark_report(
    kind: OptimizerKind,
    benchmark: Benchmark,
    dim: usize,
    runs: usize,
    budget: Budget,
    seed: u64,
) -> Result<BenchmarkReport, OptimError> {
    if runs == 0 {
        return Err(OptimError::ZeroRuns);
    }
    // Before the problem's own allocation (its shift has `dim` values), as `run` checks.
    budget.check(dim)?;
    // Grown, not reserved: `runs` is not bounded here, and a huge one must not abort at once.
    let mut best_costs = Vec::new();
    let mut optimum = 0.0;
    for r in 0..runs {
        let run_seed = seed.wrapping_add(r as u64);
        let problem = Problem::new(benchmark, dim, run_seed)?;
        optimum = problem.optimum_value();
        let objective = |x: &[f64]| problem.cost(x);
        best_costs.push(run(kind, &objective, &problem.bounds(), budget, run_seed, None)?.best_cost);
    }
    Ok(BenchmarkReport {
        kind,
        benchmark: benchmark.to_string(),
        dim,
        budget,
        mean: mean(&best_costs),
        std: std_dev(&best_costs),
        median: median(&best_costs),
        best: best_costs.iter().copied().fold(f64::INFINITY, f64::min),
        worst: best_costs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        best_costs,
        optimum,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_sizes_are_refused_before_anything_is_allocated() {
        let sphere = Benchmark { function: TestFunction::Sphere, shifted: true };
        let budget = Budget { population: 10, iterations: 10 };
        let huge = benchmark_report(OptimizerKind::Isma, sphere, usize::MAX / 2, 1, budget, 0);
        assert!(matches!(huge, Err(OptimError::TooManyDimensions { .. })), "{huge:?}");
    }

    #[test]
    fn every_function_takes_its_known_value_at_its_optimum() {
        for shifted in [false, true] {
            for function in TestFunction::ALL {
                let problem = Problem::new(Benchmark { function, shifted }, 30, 11).unwrap();
                let x = problem.optimum_x();
                let bounds = problem.bounds();
                assert!(x.iter().zip(&bounds.lower).zip(&bounds.upper).all(|((v, lo), hi)| lo <= v && v <= hi));
                let expected = match function {
                    TestFunction::Quartic => quartic_noise(&vec![0.0; 30], 11),
                    _ => problem.optimum_value(),
                };
                let value = problem.cost(&x);
                assert!((value - expected).abs() < 1e-9, "{function:?} shifted={shifted}: {value} vs {expected}");
            }
        }
    }

    #[test]
    fn values_off_the_optimum_match_hand_computations() {
        let x = [1.0, -2.0];
        assert_eq!(TestFunction::Sphere.value(&x, 0), 5.0);
        assert_eq!(TestFunction::Schwefel222.value(&x, 0), 5.0);
        assert_eq!(TestFunction::Schwefel12.value(&x, 0), 2.0);
        assert_eq!(TestFunction::Schwefel221.value(&x, 0), 2.0);
        assert_eq!(TestFunction::Rosenbrock.value(&x, 0), 900.0);
        assert_eq!(TestFunction::Step.value(&[0.4, -0.6, 1.5], 0), 5.0);
        assert!((TestFunction::Rastrigin.value(&[0.5], 0) - 20.25).abs() < 1e-12);
        assert!((TestFunction::Griewank.value(&[PI * 1000.0], 0) - PI * PI * 250.0).abs() < 1e-9);
        // Ackley at (1, 1): −20e^{−0.2} − e + 20 + e.
        assert!((TestFunction::Ackley.value(&[1.0, 1.0], 0) - (20.0 - 20.0 * (-0.2f64).exp())).abs() < 1e-12);
        assert_eq!(penalty(&[12.0, -3.0], 10.0), 1600.0);
        // F13 at x = (0): 0.1(0 + 1·(1 + 0)) = 0.1.
        assert!((TestFunction::Penalized2.value(&[0.0], 0) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn quartic_noise_is_seeded_and_in_unit_interval() {
        let x = [0.1, 0.2];
        assert_eq!(quartic_noise(&x, 1), quartic_noise(&x, 1));
        assert_ne!(quartic_noise(&x, 1), quartic_noise(&x, 2));
        let values: Vec<f64> = (0..1000).map(|s| quartic_noise(&x, s)).collect();
        assert!(values.iter().all(|v| (0.0..1.0).contains(v)));
        assert!((mean(&values) - 0.5).abs() < 0.05);
    }

    #[test]
    fn shift_moves_the_optimum_away_from_the_origin() {
        let problem = Problem::new("shifted-sphere".parse().unwrap(), 10, 0).unwrap();
        let x = problem.optimum_x();
        assert!(x.iter().all(|v| v.abs() > 1e-3 && v.abs() <= 40.0));
        assert!(problem.cost(&[0.0; 10]) > 100.0);
    }

    #[test]
    fn lookup_by_name_or_number_and_unknown_names_fail() {
        let b: Benchmark = "F9".parse().unwrap();
        assert_eq!(b, Benchmark { function: TestFunction::Rastrigin, shifted: false });
        let b: Benchmark = "shifted-griewank".parse().unwrap();
        assert_eq!(b.to_string(), "shifted-griewank");
        assert_eq!(TestFunction::Penalized2.number(), 13);
        let err = "f14".parse::<Benchmark>().unwrap_err();
        assert!(err.to_string().contains("'f14'"), "{err}");
        assert_eq!(Problem::new(b, 0, 0), Err(OptimError::ZeroDimension));
    }

    #[test]
    fn report_summarises_the_runs() {
        let budget = Budget { population: 10, iterations: 20 };
        let report = benchmark_report(OptimizerKind::Pso, "sphere".parse().unwrap(), 3, 4, budget, 1).unwrap();
        assert_eq!(report.best_costs.len(), 4);
        assert_eq!(report.best, report.best_costs.iter().copied().fold(f64::INFINITY, f64::min));
        assert!(report.best <= report.median && report.median <= report.worst);
        assert!((report.mean - mean(&report.best_costs)).abs() < 1e-15);
        assert!(matches!(
            benchmark_report(OptimizerKind::Pso, "sphere".parse().unwrap(), 3, 0, budget, 1),
            Err(OptimError::ZeroRuns)
        ));
    }
}
