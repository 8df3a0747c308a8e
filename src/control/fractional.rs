//! Grünwald–Letnikov (GL) fractional derivative / integral with a fixed short memory.
//!
//! D^α x(t_n) ≈ h^(−α) · Σ_{j=0}^{N−1} w_j · x(t_{n−j}),  w_0 = 1,  w_j = w_{j−1}·(1 − (α+1)/j),
//! for a uniform sampling step h; α > 0 is a derivative, α < 0 the integral of order −α, α = 0 the
//! identity and α = 1 the backward difference (w = 1, −1, 0, …); α = −1 is the rectangle rule.
//! Samples before the first push count as zero (the signal starts at the first sample, as in the
//! Riemann–Liouville definition with lower terminal t_0). The scheme is first order in h.
//!
//! Memory: only the last N samples are kept (the short-memory principle), so one step costs
//! O(N) with weights precomputed once per order. [`DEFAULT_MEMORY`] = 1024 samples, i.e. 1.024 s
//! at the 1 kHz control rate, about two gait steps. It was 256 (0.256 s) first: then the windowed
//! I term (below) was too weak to remove the stance knee's gravity sag, and ANFFOPID fell on the
//! stairs where MCIWO-NN's unbounded integer-order integral did not. 1024 samples cost ≈ 7.5 µs
//! for the 24 GL sums of the 12 leg joints (`gaitlab bench`), inside the 10 µs budget of one
//! control step.
//!
//! Short-memory error: for a derivative (α > 0) of a signal with |x| ≤ M, dropping the past
//! beyond L = N·h changes the result by at most M·L^(−α)/|Γ(1−α)| ([`short_memory_bound`]):
//! 0 for α = 1, 0.10·M for α = 0.9, 0.56·M for α = 0.5 at the default L = 1.024 s (0.36·M and
//! 1.1·M at the former 0.256 s). Measured on sin t at t = 2 s (h = 1 ms) against the closed
//! form: error 0.025 for α = 0.9 and 0.083 for α = 0.5 with N = 1024 (0.28 and 0.63 with
//! N = 256: low orders keep a long memory that a short window cannot hold); with full memory the
//! same error is below 1e-3 (first-order discretisation error only). For an integral (α < 0)
//! the dropped tail does not vanish: the operator becomes a windowed integral over the last L
//! seconds (a constant c saturates at ≈ c·L^(−α)/Γ(1−α) instead of growing as c·t^(−α)/Γ(1−α)),
//! which acts as a built-in anti-windup; this is a deliberate property of the I term.

use super::gamma::gamma;
use super::ControlError;

/// Default GL memory length in samples (1.024 s at 1 kHz; see the module docs).
pub const DEFAULT_MEMORY: usize = 1024;

/// Precomputed GL weights of one order (immutable; shared by all joints using that order).
#[derive(Debug, Clone, PartialEq)]
pub struct GlOperator {
    order: f64,
    weights: Vec<f64>,
}

/// The last N samples of one signal (ring buffer; mutable per-joint state).
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// x_{n−j} is at index (head + j) mod N.
    samples: Vec<f64>,
    head: usize,
}

impl GlOperator {
    /// Builds the weights w_0..w_{N−1} for order α ∈ (−2, 2) and memory N ≥ 1.
    pub fn new(order: f64, memory: usize) -> Result<Self, ControlError> {
        if !(order.is_finite() && order.abs() < 2.0) {
            return Err(ControlError::FractionalOrder(order));
        }
        if memory == 0 {
            return Err(ControlError::ZeroMemory);
        }
        let mut weights = Vec::with_capacity(memory);
        let mut w = 1.0;
        weights.push(w);
        for j in 1..memory {
            w *= 1.0 - (order + 1.0) / j as f64;
            weights.push(w);
        }
        Ok(GlOperator { order, weights })
    }

    /// Order α (negative for an integral).
    pub fn order(&self) -> f64 {
        self.order
    }

    /// Memory length N in samples.
    pub fn memory(&self) -> usize {
        self.weights.len()
    }

    /// Weights w_0..w_{N−1}.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// An empty (all-zero) history of matching length.
    pub fn history(&self) -> History {
        History { samples: vec![0.0; self.memory()], head: 0 }
    }

    /// Unscaled GL sum Σ_j w_j·x_{n−j}; multiply by h^(−α) to get D^α x (lets callers compute the
    /// scale once per step for many joints).
    pub fn sum(&self, history: &History) -> f64 {
        debug_assert_eq!(history.samples.len(), self.weights.len());
        let split = self.weights.len() - history.head;
        dot(&self.weights[..split], &history.samples[history.head..])
            + dot(&self.weights[split..], &history.samples[..history.head])
    }

    /// D^α x at the newest sample for sampling step h (s).
    pub fn apply(&self, history: &History, h: f64) -> f64 {
        h.powf(-self.order) * self.sum(history)
    }
}

impl History {
    /// Appends the newest sample, dropping the oldest.
    pub fn push(&mut self, x: f64) {
        self.head = if self.head == 0 { self.samples.len() - 1 } else { self.head - 1 };
        self.samples[self.head] = x;
    }

    /// Forgets every sample (as if freshly created).
    pub fn clear(&mut self) {
        self.samples.fill(0.0);
        self.head = 0;
    }
}

/// Upper bound on the short-memory error of D^α (α > 0) for |x| ≤ `bound` with N samples of step
/// h: bound·(N·h)^(−α)/|Γ(1−α)| (zero at integer orders); infinite for integrals (α ≤ 0), whose
/// dropped past is not small (see the module docs).
pub fn short_memory_bound(order: f64, memory: usize, h: f64, bound: f64) -> f64 {
    if order <= 0.0 {
        return f64::INFINITY;
    }
    let g = gamma(1.0 - order);
    if g.is_finite() {
        bound * (memory as f64 * h).powf(-order) / g.abs()
    } else {
        0.0
    }
}

/// Dot product with four independent accumulators so that the compiler can vectorise it; the
/// summation order is fixed, so results are deterministic.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pushes x(t_0..=t_n) with t_i = i·h and returns D^α x(t_n).
    fn gl_at(order: f64, memory: usize, h: f64, n: usize, x: impl Fn(f64) -> f64) -> f64 {
        let op = GlOperator::new(order, memory).unwrap();
        let mut hist = op.history();
        for i in 0..=n {
            hist.push(x(i as f64 * h));
        }
        op.apply(&hist, h)
    }

    /// Closed form D^α t^k = Γ(k+1)/Γ(k+1−α)·t^(k−α) (negative α: integral).
    fn power_closed_form(order: f64, k: f64, t: f64) -> f64 {
        gamma(k + 1.0) / gamma(k + 1.0 - order) * t.powf(k - order)
    }

    /// Closed form D^α sin t = Σ_m (−1)^m t^(2m+1−α)/Γ(2m+2−α) (lower terminal 0).
    fn sin_closed_form(order: f64, t: f64) -> f64 {
        (0..30)
            .map(|m| {
                let p = 2.0 * m as f64 + 1.0 - order;
                (-1f64).powi(m) * t.powf(p) / gamma(p + 1.0)
            })
            .sum()
    }

    #[test]
    fn weights_follow_the_recursion_and_integer_orders() {
        let op = GlOperator::new(0.5, 4).unwrap();
        // w = 1, −0.5, −0.125, −0.0625
        assert_eq!(op.weights(), &[1.0, -0.5, -0.125, -0.0625]);
        assert_eq!(GlOperator::new(1.0, 4).unwrap().weights(), &[1.0, -1.0, 0.0, 0.0]);
        assert_eq!(GlOperator::new(0.0, 3).unwrap().weights(), &[1.0, 0.0, 0.0]);
        assert_eq!(GlOperator::new(-1.0, 3).unwrap().weights(), &[1.0, 1.0, 1.0]);
    }

    #[test]
    fn order_zero_is_identity_order_one_is_backward_difference() {
        let x = |t: f64| (3.0 * t).sin() + t * t;
        let h = 1e-3;
        assert_eq!(gl_at(0.0, 16, h, 40, x), x(40.0 * h));
        let bd = (x(40.0 * h) - x(39.0 * h)) / h;
        assert!((gl_at(1.0, 16, h, 40, x) - bd).abs() < 1e-9);
        // the ordinary derivative 3cos(3t) + 2t at t = 0.04, to first order in h
        let d = 3.0 * (0.12f64).cos() + 0.08;
        assert!((gl_at(1.0, 16, h, 40, x) - d).abs() < 1e-3);
    }

    #[test]
    fn order_minus_one_is_the_ordinary_integral() {
        // ∫_0^1 t dt = 0.5; the rectangle rule over n+1 samples gives h²·n(n+1)/2.
        let h = 1e-3;
        let got = gl_at(-1.0, 2000, h, 1000, |t| t);
        assert!((got - 0.5005).abs() < 1e-12);
        assert!((got - 0.5).abs() < h);
    }

    #[test]
    fn powers_and_sine_match_closed_forms_with_full_memory() {
        // Full memory (N > n) isolates the discretisation error. GL equals the exact operator
        // evaluated at t − αh/2 to leading order, so for t^k the relative error is predicted as
        // −α·h·(k − α)/(2t); the measured error must match that prediction within 5 %.
        let (h, n) = (1e-3, 1000);
        let t = n as f64 * h;
        for order in [0.3, 0.5, 0.9, 1.5, -0.5, -0.9, -1.5] {
            for k in [1.0, 2.0] {
                let got = gl_at(order, 2048, h, n, |s| s.powf(k));
                let want = power_closed_form(order, k, t);
                let (rel, pred) = ((got - want) / want, -order * h * (k - order) / (2.0 * t));
                assert!((rel - pred).abs() < 0.05 * pred.abs() + 1e-6, "α={order} k={k}: {rel} vs {pred}");
            }
            let got = gl_at(order, 2048, h, n, f64::sin);
            let want = sin_closed_form(order, t);
            assert!((got - want).abs() < 1e-3, "α={order} sin: {got} vs {want}");
        }
        // Hand value: D^0.5 t at t = 1 is 1/Γ(1.5) = 2/√π.
        assert!((power_closed_form(0.5, 1.0, 1.0) - std::f64::consts::FRAC_2_SQRT_PI).abs() < 1e-14);
    }

    #[test]
    fn short_memory_error_of_sine_is_within_the_bound() {
        // Default memory at 1 kHz, 2 s of sin t: error against the closed form.
        let (h, n) = (1e-3, 2000);
        for order in [0.5, 0.9] {
            let got = gl_at(order, DEFAULT_MEMORY, h, n, f64::sin);
            let want = sin_closed_form(order, n as f64 * h);
            let bound = short_memory_bound(order, DEFAULT_MEMORY, h, 1.0);
            let err = (got - want).abs();
            assert!(err < bound, "α={order}: error {err} above bound {bound}");
            assert!(err > 1e-3, "α={order}: truncation should be visible, got {err}");
        }
        assert_eq!(short_memory_bound(1.0, DEFAULT_MEMORY, h, 1.0), 0.0);
        assert!((short_memory_bound(0.5, 256, 1e-3, 1.0) - 1.115_1).abs() < 1e-3);
    }

    #[test]
    fn short_memory_derivative_of_a_constant_matches_the_tail_bound() {
        // With zero past, x = 1 since t = 0; once t ≫ N·h the truncated sum is the exact
        // partial sum of weights, and the true value 1·t^(−α)/Γ(1−α) → 0.
        let (h, n, order) = (1e-3, 5000, 0.5);
        let got = gl_at(order, DEFAULT_MEMORY, h, n, |_| 1.0);
        let bound = short_memory_bound(order, DEFAULT_MEMORY, h, 1.0);
        let truth = 1.0 * (n as f64 * h).powf(-order) / gamma(1.0 - order);
        assert!((got - truth).abs() <= bound);
        assert!(got > 0.9 * bound && got < 1.1 * bound, "{got} vs {bound}");
    }

    #[test]
    fn ring_buffer_wraps_and_clear_forgets() {
        let op = GlOperator::new(-1.0, 3).unwrap();
        let mut hist = op.history();
        for x in [1.0, 2.0, 3.0, 4.0, 5.0] {
            hist.push(x);
        }
        assert_eq!(op.sum(&hist), 12.0); // 3 + 4 + 5
        hist.clear();
        assert_eq!(hist, op.history());
    }

    #[test]
    fn rejects_bad_order_and_memory() {
        assert_eq!(GlOperator::new(2.0, 8), Err(ControlError::FractionalOrder(2.0)));
        assert!(GlOperator::new(f64::NAN, 8).is_err());
        assert_eq!(GlOperator::new(0.5, 0), Err(ControlError::ZeroMemory));
    }
}
