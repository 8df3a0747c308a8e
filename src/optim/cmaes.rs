//! The (μ/μ_w, λ)-CMA-ES with the default strategy parameters of Hansen's tutorial
//! (N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, 2016, Table 1 and
//! Fig. 6), beside ISMA as the field's standard for continuous black-box problems.
//!
//! λ is the budget's population (every iteration samples and evaluates λ points, iteration 0
//! included, so the budget is the other optimisers'), μ = ⌊λ/2⌋ with the positive weights
//! w_i ∝ ln((λ+1)/2) − ln i, c_m = 1, and c_σ, d_σ, c_c, c_1, c_μ as the tutorial gives them.
//!
//! The search runs in the box's normalised coordinates u = (x − lower)/(upper − lower) ∈ [0, 1]ⁿ
//! so that one step size fits every dimension: the initial mean is uniform in the box and
//! σ₀ = 0.3, the tutorial's advice for an optimum expected anywhere in [a, b] ("x₀ uniformly at
//! random in [a, b], σ₀ = 0.3 (b − a)").
//!
//! **Bounds.** A sample outside the box is repaired by projection onto it, and the repaired
//! point is what is evaluated and what enters the update (y = (u_repaired − m)/σ): every
//! evaluated point lies in the box as for the other optimisers, and the distribution learns from
//! the points whose costs it was told. Hansen's own code offers a penalty or a smooth transform
//! instead; projection is the simplest rule that keeps the evaluated points feasible, and on the
//! controllers' boxes (gains whose optima are inside) it is rarely active.
//!
//! The eigendecomposition of C is refreshed lazily, once every λ/((c_1 + c_μ) n 10) iterations
//! (tutorial, B.2), which for the controllers' 470 dimensions means about once in 90 iterations.
//! Normal deviates are Box–Muller pairs from the run's one generator, so a seed reproduces the
//! run whatever the thread count.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::RngExt;

use super::evaluation::Tracker;
use super::{Bounds, Budget, OptimRng};

/// Initial step size in normalised coordinates.
const SIGMA0: f64 = 0.3;

/// The strategy parameters of dimension `n` and population `lambda` (tutorial, Table 1).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Strategy {
    /// Recombination weights, best first, summing to 1.
    pub weights: Vec<f64>,
    /// Variance-effective selection mass 1/Σwᵢ².
    pub mu_eff: f64,
    /// Learning rate of the step-size path.
    pub c_sigma: f64,
    /// Step-size damping.
    pub d_sigma: f64,
    /// Learning rate of the covariance path.
    pub c_c: f64,
    /// Rank-one learning rate.
    pub c_1: f64,
    /// Rank-μ learning rate.
    pub c_mu: f64,
    /// E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²)).
    pub chi_n: f64,
}

impl Strategy {
    /// The defaults for `n` dimensions and `lambda ≥ 1` samples an iteration.
    pub(crate) fn new(n: usize, lambda: usize) -> Strategy {
        let nf = n as f64;
        let mu = (lambda / 2).max(1);
        let raw: Vec<f64> = (1..=mu).map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln()).collect();
        // λ = 1 or 2 gives μ = 1 and one weight ln(1) or ln(1.5) − 0: one parent, weight 1.
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = if sum > 0.0 { raw.iter().map(|w| w / sum).collect() } else { vec![1.0] };
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu = (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff)).max(0.0);
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Strategy { weights, mu_eff, c_sigma, d_sigma, c_c, c_1, c_mu, chi_n }
    }
}

/// A standard normal deviate (Box–Muller; the second of the pair is dropped so that each
/// deviate costs the same two uniforms whatever the parity of n).
fn normal(rng: &mut OptimRng) -> f64 {
    let u1 = 1.0 - rng.random::<f64>(); // (0, 1]: ln never sees 0
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Runs CMA-ES for the whole budget.
pub(crate) fn run(tracker: &mut Tracker, bounds: &Bounds, budget: Budget, rng: &mut OptimRng) {
    let (n, lambda) = (bounds.dim(), budget.population);
    let s = Strategy::new(n, lambda);
    let to_x = |u: &DVector<f64>| -> Vec<f64> { (0..n).map(|j| bounds.lower[j] + u[j] * bounds.width(j)).collect() };
    let mut mean = DVector::from_fn(n, |_, _| rng.random::<f64>());
    let mut sigma = SIGMA0;
    let mut c = DMatrix::<f64>::identity(n, n);
    let (mut b, mut d) = (DMatrix::<f64>::identity(n, n), DVector::<f64>::from_element(n, 1.0));
    let (mut p_sigma, mut p_c) = (DVector::<f64>::zeros(n), DVector::<f64>::zeros(n));
    let eigen_every = (lambda as f64 / ((s.c_1 + s.c_mu) * n as f64 * 10.0)).max(1.0);
    let mut last_eigen = 0usize;
    for g in 0..budget.iterations {
        if g > 0 && tracker.stopped() {
            break;
        }
        // Sample, repair into the box, evaluate.
        let mut ys = Vec::with_capacity(lambda);
        let mut points = Vec::with_capacity(lambda);
        for _ in 0..lambda {
            let z = DVector::from_fn(n, |_, _| normal(rng));
            let mut u = &mean + (&b * d.component_mul(&z)) * sigma;
            u.iter_mut().for_each(|x| *x = x.clamp(0.0, 1.0));
            points.push(to_x(&u));
            ys.push((u - &mean) / sigma);
        }
        let costs = tracker.evaluate(&points);
        if g + 1 == budget.iterations {
            break; // nothing would evaluate the next distribution
        }
        // Rank: stable, so ties keep sampling order (deterministic).
        let mut order: Vec<usize> = (0..lambda).collect();
        order.sort_by(|&i, &j| costs[i].total_cmp(&costs[j]));
        let y_w: DVector<f64> = order.iter().zip(&s.weights).fold(DVector::zeros(n), |acc, (&i, &w)| acc + &ys[i] * w);
        mean += &y_w * sigma;
        // C^{-1/2} y_w = B D⁻¹ Bᵀ y_w.
        let c_inv_sqrt_yw = &b * (b.transpose() * &y_w).component_div(&d);
        p_sigma = p_sigma * (1.0 - s.c_sigma) + c_inv_sqrt_yw * (s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff).sqrt();
        let ps_norm = p_sigma.norm();
        let h_sigma = ps_norm / (1.0 - (1.0 - s.c_sigma).powi(2 * (g as i32 + 1))).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * s.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        p_c = p_c * (1.0 - s.c_c) + &y_w * (h * (s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt());
        let delta_h = (1.0 - h) * s.c_c * (2.0 - s.c_c);
        c *= 1.0 + s.c_1 * delta_h - s.c_1 - s.c_mu;
        c.ger(s.c_1, &p_c, &p_c, 1.0);
        for (&i, &w) in order.iter().zip(&s.weights) {
            c.ger(s.c_mu * w, &ys[i], &ys[i], 1.0);
        }
        sigma *= ((s.c_sigma / s.d_sigma) * (ps_norm / s.chi_n - 1.0)).exp();
        if (g + 1 - last_eigen) as f64 >= eigen_every {
            last_eigen = g + 1;
            // Symmetrise against rounding, then C = B D² Bᵀ; a tiny negative eigenvalue from
            // rounding is floored so D stays real.
            let sym = (&c + c.transpose()) * 0.5;
            let eig = SymmetricEigen::new(sym.clone());
            c = sym;
            b = eig.eigenvectors;
            d = eig.eigenvalues.map(|e| e.max(1e-300).sqrt());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_strategy_parameters_are_the_tutorials() {
        // n = 10, λ = 10 (the default 4 + ⌊3 ln 10⌋): hand-computed from Table 1.
        let s = Strategy::new(10, 10);
        assert_eq!(s.weights.len(), 5);
        let raw: Vec<f64> = (1..=5).map(|i| 5.5f64.ln() - (i as f64).ln()).collect();
        let sum: f64 = raw.iter().sum();
        for (w, r) in s.weights.iter().zip(&raw) {
            assert!((w - r / sum).abs() < 1e-15);
        }
        let mu_eff = 1.0 / raw.iter().map(|r| (r / sum).powi(2)).sum::<f64>();
        assert!((s.mu_eff - mu_eff).abs() < 1e-12 && (mu_eff - 3.1672).abs() < 1e-3, "{mu_eff}");
        assert!((s.c_sigma - (mu_eff + 2.0) / (15.0 + mu_eff)).abs() < 1e-15);
        assert!((s.c_1 - 2.0 / (11.3f64.powi(2) + mu_eff)).abs() < 1e-15);
        assert!((s.c_mu - 2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / (144.0 + mu_eff)).abs() < 1e-15);
        assert!((s.chi_n - 10f64.sqrt() * (1.0 - 1.0 / 40.0 + 1.0 / 2100.0)).abs() < 1e-15);
        // d_σ = 1 + c_σ when μ_eff − 1 < n + 1.
        assert!((s.d_sigma - 1.0 - s.c_sigma).abs() < 1e-15);
    }

    #[test]
    fn box_muller_deviates_have_unit_variance() {
        let mut rng = <OptimRng as rand::SeedableRng>::seed_from_u64(3);
        let x: Vec<f64> = (0..200_000).map(|_| normal(&mut rng)).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01, "{mean} {var}");
    }
}
