//! Sum-of-exponentials (SOE) approximation of the Grünwald–Letnikov weights' tail,
//! w_j ≈ Σ_l c_l·r_l^j for J ≤ j < N, so that a windowed GL sum can be updated in O(L) per
//! sample instead of O(N) ([`super::fractional`]).
//!
//! The construction follows Jiang, Zhang, Zhang & Zhang, "Fast evaluation of the Caputo
//! fractional derivative and its applications to fractional diffusion equations", Commun.
//! Comput. Phys. 21 (2017) 650–678: write the kernel as a Laplace integral of e^(−jt) and
//! discretise that integral by Gauss–Jacobi quadrature near t = 0 (where the density is
//! singular) and Gauss–Legendre quadrature on geometrically growing panels beyond; each node t_l
//! becomes one exponential r_l = e^(−t_l). They approximate the continuous kernel t^(−1−α) of
//! the L1 scheme; here the same recipe is applied to the discrete GL weights themselves, which
//! have an exact Laplace (moment) representation. For −1 < α < 2 and j > α,
//!
//! w_j = (−1)^j·C(α, j) = Γ(j−α)/(Γ(−α)·Γ(j+1)) = −(sin πα/π)·B(j−α, α+1)
//!     = ∫_0^∞ e^(−jt)·g_α(t) dt,   g_α(t) = −(sin πα/π)·(e^t − 1)^α
//!
//! (substitute s = e^(−t) in the Beta integral ∫_0^1 s^(j−1−α)(1−s)^α ds). g_α(t) ∼ t^α at 0,
//! which Gauss–Jacobi with weight t^α integrates exactly, and grows like e^(αt), which e^(−jt)
//! beats for j ≥ J > α. For −2 < α ≤ −1 (integrals of order ≥ 1, whose weights grow with j)
//! the density is not integrable; there w^(α) is the running sum of w^(α+1) (the generating
//! function (1−z)^α is (1−z)^(α+1)/(1−z)), so with α' = α + 1 ∈ (−1, 0]
//!
//! w_j = w_J + Σ_{i=J+1}^{j} w^(α')_i = w_J + ∫_0^∞ (e^(−(J+1)t) − e^(−(j+1)t))·g_α'(t)/(1 − e^(−t)) dt,
//!
//! whose integrand is again ∼ t^α' at 0. Its discretisation is a constant (r = 1) plus
//! decaying exponentials, and it is exact at j = J by construction.
//!
//! Only the finite window J ≤ j < N is needed, which bounds the quadrature's range: the
//! Gauss–Jacobi panel is [0, t_1] with t_1 = [`JACOBI_SPAN`]/N (e^(−jt) is a low-degree
//! polynomial there for every j < N), and the panels stop where e^(−(J−α)t) drops below 1e-13.

use nalgebra::DMatrix;

/// The exponentials: w_j ≈ Σ_l coefficients[l]·rates[l]^j on the window.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExponentialSum {
    /// r_l = e^(−t_l) ∈ (0, 1]; 1 only for the constant of an integral of order ≥ 1.
    pub rates: Vec<f64>,
    /// c_l.
    pub coefficients: Vec<f64>,
}

// Quadrature sizes, chosen by a scan over these five numbers (J = 32, N = 1024, orders in
// (−2, 2)) for the fewest exponentials with every tail weight within 2e-10 relative of the
// recursion's: 42 exponentials at N = 1024 (6 + 3 panels × 12; one more for α < −1), 54 at
// N = 4096 (the panels cover ln(t_max/t_1), which grows as ln N).
/// Gauss–Jacobi nodes on the first panel.
const JACOBI_NODES: usize = 6;
/// The first panel is [0, JACOBI_SPAN/N].
const JACOBI_SPAN: f64 = 2.0;
/// Gauss–Legendre nodes per panel beyond the first.
const LEGENDRE_NODES: usize = 12;
/// Width of those panels in ln t.
const PANEL_WIDTH: f64 = 2.1;
/// The last panel ends where e^(−(J−α)t) is this small.
const CUTOFF: f64 = 1e-13;

impl ExponentialSum {
    /// Number of exponentials L.
    pub fn len(&self) -> usize {
        self.rates.len()
    }

    /// True when there are none (integer orders α ≥ 0, whose tail weights are exactly 0).
    pub fn is_empty(&self) -> bool {
        self.rates.is_empty()
    }

    /// The approximated weight Σ_l c_l·r_l^j.
    pub fn weight(&self, j: usize) -> f64 {
        self.rates.iter().zip(&self.coefficients).map(|(r, c)| c * r.powi(j as i32)).sum()
    }

    /// The GL tail of order α ∈ (−2, 2) on the window first ≤ j < memory; `w_first` is the exact
    /// weight w_J (used for α ≤ −1). Requires first ≥ 2 (so that j > α on the window).
    pub fn gl_tail(order: f64, first: usize, memory: usize, w_first: f64) -> ExponentialSum {
        debug_assert!(first >= 2 && order.abs() < 2.0);
        let mut sum = ExponentialSum::default();
        if memory <= first {
            return sum;
        }
        // The density's exponent α' and the kernel e^(−k(t)) it multiplies.
        let cumulative = order <= -1.0;
        let a = if cumulative { order + 1.0 } else { order };
        let scale = -(std::f64::consts::PI * a).sin() / std::f64::consts::PI;
        if scale == 0.0 || a == a.round() {
            // Integer order: tail weights are 0 (α ≥ 0) or all 1 (α = −1).
            if cumulative {
                sum.push(1.0, w_first);
            }
            return sum;
        }
        let t1 = JACOBI_SPAN / memory as f64;
        let t_max = -CUTOFF.ln() / (first as f64 - a.max(0.0));
        // Each node t with quadrature weight ω (for ∫ … dt) contributes ω·density(t)·e^(−jt).
        let density = |t: f64| {
            let g = scale * t.exp_m1().powf(a);
            if cumulative {
                g / -(-t).exp_m1()
            } else {
                g
            }
        };
        let mut constant = w_first;
        let mut add = |sum: &mut ExponentialSum, t: f64, omega_times_density: f64| {
            let r = (-t).exp();
            if cumulative {
                constant += omega_times_density * r.powi(first as i32 + 1);
                sum.push(r, -omega_times_density * r);
            } else {
                sum.push(r, omega_times_density);
            }
        };
        // [0, t_1]: t = t_1(1+x)/2, ∫ t^a·f dt = (t_1/2)^(a+1)·∫ (1+x)^a·f dx, f = density/t^a.
        let (x, w) = gauss_jacobi(JACOBI_NODES, a);
        for (xi, wi) in x.iter().zip(&w) {
            let t = 0.5 * t1 * (1.0 + xi);
            add(&mut sum, t, (0.5 * t1).powf(a + 1.0) * wi * density(t) / t.powf(a));
        }
        // [t_1, t_max] in u = ln t, dt = t du.
        let (u0, u1) = (t1.ln(), t_max.ln());
        if u1 > u0 {
            let panels = ((u1 - u0) / PANEL_WIDTH).ceil() as usize;
            let width = (u1 - u0) / panels as f64;
            let (x, w) = gauss_jacobi(LEGENDRE_NODES, 0.0);
            for p in 0..panels {
                let mid = u0 + (p as f64 + 0.5) * width;
                for (xi, wi) in x.iter().zip(&w) {
                    let t = (mid + 0.5 * width * xi).exp();
                    add(&mut sum, t, 0.5 * width * wi * t * density(t));
                }
            }
        }
        if cumulative {
            sum.push(1.0, constant);
        }
        sum
    }

    fn push(&mut self, rate: f64, coefficient: f64) {
        self.rates.push(rate);
        self.coefficients.push(coefficient);
    }
}

/// Gauss–Jacobi rule for ∫_{−1}^{1} (1+x)^b·f(x) dx, b > −1, by Golub–Welsch: the nodes are the
/// eigenvalues of the Jacobi matrix of the orthogonal polynomials, the weights μ_0·v_0² with
/// μ_0 = 2^(b+1)/(b+1). b = 0 is Gauss–Legendre. Nodes ascending.
pub fn gauss_jacobi(m: usize, b: f64) -> (Vec<f64>, Vec<f64>) {
    let mut jacobi = DMatrix::zeros(m, m);
    for n in 0..m {
        let s = 2.0 * n as f64 + b;
        jacobi[(n, n)] = if n == 0 { b / (b + 2.0) } else { b * b / (s * (s + 2.0)) };
        if n > 0 {
            let nf = n as f64;
            let off = 2.0 * nf * (nf + b) / (s * ((s + 1.0) * (s - 1.0)).sqrt());
            jacobi[(n, n - 1)] = off;
            jacobi[(n - 1, n)] = off;
        }
    }
    let eigen = jacobi.symmetric_eigen();
    let mu0 = 2f64.powf(b + 1.0) / (b + 1.0);
    let mut rule: Vec<(f64, f64)> =
        (0..m).map(|i| (eigen.eigenvalues[i], mu0 * eigen.eigenvectors[(0, i)].powi(2))).collect();
    rule.sort_by(|p, q| p.0.total_cmp(&q.0));
    rule.into_iter().unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact GL weights w_0..w_{n−1} by the recursion.
    fn weights(order: f64, n: usize) -> Vec<f64> {
        let mut w = vec![1.0];
        for j in 1..n {
            w.push(w[j - 1] * (1.0 - (order + 1.0) / j as f64));
        }
        w
    }

    fn worst_relative_error(order: f64, first: usize, memory: usize) -> f64 {
        let w = weights(order, memory);
        let s = ExponentialSum::gl_tail(order, first, memory, w[first]);
        (first..memory).map(|j| ((s.weight(j) - w[j]) / w[j]).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn gauss_rules_integrate_polynomials_exactly() {
        // Legendre: ∫ x^4 = 2/5; Jacobi b = −0.5: ∫ (1+x)^(−1/2)·(1+x) dx = (2^(3/2))/(3/2).
        let (x, w) = gauss_jacobi(5, 0.0);
        let i4: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(4)).sum();
        assert!((i4 - 0.4).abs() < 1e-14);
        let (x, w) = gauss_jacobi(5, -0.5);
        let i1: f64 = x.iter().zip(&w).map(|(x, w)| w * (1.0 + x)).sum();
        assert!((i1 - 2f64.powf(1.5) / 1.5).abs() < 1e-13);
    }

    #[test]
    fn tail_weights_match_the_recursion() {
        // Measured worst 1.2e-10 (α = 1.9, N = 1024).
        for order in [0.3, 0.5, 0.9, 1.05, 1.5, 1.9, -0.3, -0.51, -0.9, -1.0, -1.2, -1.5, -1.9] {
            for memory in [40, 64, 256, 1024, 4096] {
                let e = worst_relative_error(order, 32, memory);
                assert!(e < 2e-10, "α={order} N={memory}: {e}");
            }
        }
        assert_eq!(ExponentialSum::gl_tail(0.5, 32, 1024, 1.0).len(), 42);
        assert_eq!(ExponentialSum::gl_tail(-1.5, 32, 1024, 1.0).len(), 43);
    }
}
