//! Grünwald–Letnikov (GL) fractional derivative / integral with a fixed short memory.
//!
//! D^α x(t_n) ≈ h^(−α) · Σ_{j=0}^{N−1} w_j · x(t_{n−j}),  w_0 = 1,  w_j = w_{j−1}·(1 − (α+1)/j),
//! for a uniform sampling step h; α > 0 is a derivative, α < 0 the integral of order −α, α = 0 the
//! identity and α = 1 the backward difference (w = 1, −1, 0, …); α = −1 is the rectangle rule.
//! Samples before the first push count as zero (the signal starts at the first sample, as in the
//! Riemann–Liouville definition with lower terminal t_0). The scheme is first order in h.
//!
//! Memory: only the last N samples count (the short-memory principle). [`DEFAULT_MEMORY`] =
//! 1024 samples, i.e. 1.024 s at the 1 kHz control rate, about two gait steps. It was 256
//! (0.256 s) first: then the windowed I term (below) was too weak to remove the stance knee's
//! gravity sag, and ANFFOPID fell on the stairs where MCIWO-NN's unbounded integer-order
//! integral did not.
//!
//! # Evaluation: exact or sum of exponentials ([`GlMethod`])
//! The exact sum costs O(N) a step: 7.5 µs for the 24 sums of the 12 leg joints at N = 1024
//! (`gaitlab bench`), most of an ANFFOPID step. The default, [`GlMethod::ExponentialSum`], sums
//! w_0..w_{J−1} directly (J = [`DIRECT_WEIGHTS`] = 32) and writes the tail as
//! w_j ≈ Σ_l c_l·r_l^j for J ≤ j < N ([`super::exponential_sum`], after Jiang et al., Commun.
//! Comput. Phys. 21 (2017)); each exponential's share of the window,
//! S_l = Σ_{j=J}^{N−1} c_l·r_l^j·x_{n−j}, obeys S_l ← r_l·S_l + c_l·r_l^J·x_{n−J} − c_l·r_l^N·x_{n−N}
//! per new sample. The last term makes the window's hard edge exact: the operator approximated
//! is this module's *windowed* GL sum, not the infinite-memory one, so the exact sum stays the
//! reference, the I term keeps its windowed anti-windup, and controllers trained with the exact
//! sum behave the same (the shipped weights' walks agree to 4 significant digits, tests/walk.rs).
//! The ring buffer of N samples remains (memory O(N)); the work per step is J + 3P
//! multiply-adds with P = 42 exponentials at N = 1024 (43 for α < −1; P grows as log N).
//!
//! Why this and not Oustaloup's recursive filter (CRONE): Oustaloup fits s^α by a rational
//! transfer function over a frequency band, with errors of 1e-2 to 1e-3 in gain/phase at the
//! band's edges and no exact relation to the GL sum; it could not be held to 1e-6 of the
//! reference. The sum of exponentials approximates the GL weights themselves, through their
//! exact Laplace representation, so its error is a property of the weights alone: every tail
//! weight is within 2e-10 relative of the recursion's on the whole window (1.2e-10 measured) (checked for orders in
//! (−2, 2) in [`super::exponential_sum`]), hence |fast − exact| ≤ 2e-10·Σ_j |w_j·x_{n−j}| plus
//! rounding. On the closed-form tests (t, t², sin t; full and wrapped windows) the two agree
//! to ≤ 2.6e-8 relative of the result: a GL derivative of a smooth signal cancels samples of
//! size 1 down to O(h^α), so its relative error is 10³–10⁴ times the weights'.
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

use super::exponential_sum::ExponentialSum;
use super::gamma::gamma;
use super::ControlError;

/// Default GL memory length in samples (1.024 s at 1 kHz; see the module docs).
pub const DEFAULT_MEMORY: usize = 1024;

/// Weights summed directly by [`GlMethod::ExponentialSum`]; the exponentials start at w_J.
pub const DIRECT_WEIGHTS: usize = 32;

/// An exponential with r^(N−J) below this (2^(−60)) forgets a sample before it leaves the window.
const FAST_MODE: f64 = 8.673_617_379_884_035e-19;

/// How a [`GlOperator`] evaluates its windowed sum (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GlMethod {
    /// w_0..w_{J−1} directly and w_J..w_{N−1} as a sum of exponentials updated once per sample:
    /// a cost per step independent of N, weights within 2e-10 relative of the exact ones.
    #[default]
    ExponentialSum,
    /// The N-term dot product: the reference.
    Exact,
}

/// The memory of a fractional operator: window length N and evaluation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GlMemory {
    /// Window length N in samples (≥ 1).
    pub samples: usize,
    /// Evaluation method.
    pub method: GlMethod,
}

impl Default for GlMemory {
    fn default() -> Self {
        GlMemory { samples: DEFAULT_MEMORY, method: GlMethod::default() }
    }
}

impl GlMemory {
    /// The default method with `samples` samples.
    pub fn samples(samples: usize) -> Self {
        GlMemory { samples, ..Default::default() }
    }
}

/// Precomputed GL weights of one order (immutable; shared by all joints using that order).
#[derive(Debug, Clone, PartialEq)]
pub struct GlOperator {
    order: f64,
    weights: Vec<f64>,
    method: GlMethod,
    /// Weights summed directly: N for [`GlMethod::Exact`], min(J, N) otherwise.
    direct: usize,
    /// The exponentials in blocks of 4 (padded with zeros), so that the update vectorises: first
    /// `windowed` blocks of slow ones, then fast ones whose r^(N−J) is below 2^(−60), for which
    /// the leaving sample's term is below the rounding of the entering one's and is skipped.
    blocks: Vec<Block>,
    windowed: usize,
    /// Number of exponentials L (without the padding).
    exponentials: usize,
}

/// The last N samples of one signal and the exponentials' partial sums (mutable per-joint
/// state).
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// x_{n−j} is at index head + j and, mirrored, at head + j − N or head + j + N, so that any
    /// window of the last N samples is one contiguous slice.
    samples: Vec<f64>,
    head: usize,
    /// S_l = Σ_{j=J}^{N−1} c_l·r_l^j·x_{n−j}, in the operator's blocks.
    modes: Vec<[f64; 4]>,
    /// Σ_l S_l, summed by the last push.
    tail: f64,
}

/// Four exponentials l: r_l, c_l·r_l^J (gain of the sample entering the tail) and c_l·r_l^N
/// (gain of the sample leaving the window).
#[derive(Debug, Clone, PartialEq)]
struct Block {
    rate: [f64; 4],
    enter: [f64; 4],
    leave: [f64; 4],
}

impl GlOperator {
    /// Builds the weights w_0..w_{N−1} for order α ∈ (−2, 2) and memory N ≥ 1.
    pub fn new(order: f64, memory: GlMemory) -> Result<Self, ControlError> {
        if !(order.is_finite() && order.abs() < 2.0) {
            return Err(ControlError::FractionalOrder(order));
        }
        let n = memory.samples;
        if n == 0 {
            return Err(ControlError::ZeroMemory);
        }
        let mut weights = Vec::with_capacity(n);
        let mut w = 1.0;
        weights.push(w);
        for j in 1..n {
            w *= 1.0 - (order + 1.0) / j as f64;
            weights.push(w);
        }
        let (direct, tail) = match memory.method {
            GlMethod::Exact => (n, ExponentialSum::default()),
            GlMethod::ExponentialSum if n <= DIRECT_WEIGHTS => (n, ExponentialSum::default()),
            GlMethod::ExponentialSum => {
                (DIRECT_WEIGHTS, ExponentialSum::gl_tail(order, DIRECT_WEIGHTS, n, weights[DIRECT_WEIGHTS]))
            }
        };
        let (slow, fast): (Vec<usize>, Vec<usize>) =
            (0..tail.len()).partition(|&l| tail.rates[l].powi((n - direct) as i32) >= FAST_MODE);
        let blocks_of = |lanes: &[usize], windowed: bool| -> Vec<Block> {
            lanes
                .chunks(4)
                .map(|chunk| {
                    // Padding lanes: r = c = 0, so their S stays 0.
                    let gain = |k: usize, power: usize| {
                        chunk.get(k).map_or(0.0, |&l| tail.coefficients[l] * tail.rates[l].powi(power as i32))
                    };
                    Block {
                        rate: std::array::from_fn(|k| chunk.get(k).map_or(0.0, |&l| tail.rates[l])),
                        enter: std::array::from_fn(|k| gain(k, DIRECT_WEIGHTS)),
                        leave: std::array::from_fn(|k| if windowed { gain(k, n) } else { 0.0 }),
                    }
                })
                .collect()
        };
        let mut blocks = blocks_of(&slow, true);
        let windowed = blocks.len();
        blocks.extend(blocks_of(&fast, false));
        Ok(GlOperator { order, method: memory.method, direct, blocks, windowed, exponentials: tail.len(), weights })
    }

    /// Order α (negative for an integral).
    pub fn order(&self) -> f64 {
        self.order
    }

    /// Memory length N in samples.
    pub fn memory(&self) -> usize {
        self.weights.len()
    }

    /// Evaluation method.
    pub fn method(&self) -> GlMethod {
        self.method
    }

    /// Number of exponentials L (0 for the exact method, short windows and integer orders ≥ 0).
    pub fn exponentials(&self) -> usize {
        self.exponentials
    }

    /// Weights w_0..w_{N−1}.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// An empty (all-zero) history of matching length.
    pub fn history(&self) -> History {
        History { samples: vec![0.0; 2 * self.memory()], head: 0, modes: vec![[0.0; 4]; self.blocks.len()], tail: 0.0 }
    }

    /// Appends the newest sample x_n, dropping x_{n−N}: O(1) for the exact method, O(L) for
    /// the exponential sum (S_l ← r_l·S_l + c_l·r_l^J·x_{n−J} − c_l·r_l^N·x_{n−N}).
    pub fn push(&self, history: &mut History, x: f64) {
        debug_assert_eq!(history.samples.len(), 2 * self.memory());
        let n = self.memory();
        history.head = if history.head == 0 { n - 1 } else { history.head - 1 };
        let leaving = history.samples[history.head];
        history.samples[history.head] = x;
        history.samples[history.head + n] = x;
        if self.blocks.is_empty() {
            return;
        }
        let entering = history.samples[history.head + DIRECT_WEIGHTS];
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: this CPU has AVX, checked just above.
            history.tail =
                unsafe { update_modes_avx(&self.blocks, self.windowed, &mut history.modes, entering, leaving) };
            return;
        }
        history.tail = update_modes(&self.blocks, self.windowed, &mut history.modes, entering, leaving);
    }

    /// Unscaled GL sum Σ_j w_j·x_{n−j}; multiply by h^(−α) to get D^α x (lets callers compute the
    /// scale once per step for many joints).
    pub fn sum(&self, history: &History) -> f64 {
        let window = &history.samples[history.head..history.head + self.direct];
        dot(&self.weights[..self.direct], window) + history.tail
    }

    /// D^α x at the newest sample for sampling step h (s).
    pub fn apply(&self, history: &History, h: f64) -> f64 {
        h.powf(-self.order) * self.sum(history)
    }
}

impl History {
    /// Forgets every sample (as if freshly created).
    pub fn clear(&mut self) {
        self.samples.fill(0.0);
        self.modes.fill([0.0; 4]);
        self.tail = 0.0;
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

/// The exponentials' update S ← r·S + c·r^J·x_{n−J} − c·r^N·x_{n−N} (the fast ones without
/// the last term) and their sum Σ_l S_l, in one pass in a fixed order (deterministic).
#[inline(always)]
fn update_modes(blocks: &[Block], windowed: usize, modes: &mut [[f64; 4]], entering: f64, leaving: f64) -> f64 {
    let mut acc = [0.0; 4];
    let (slow, fast) = modes.split_at_mut(windowed);
    for (s, b) in slow.iter_mut().zip(&blocks[..windowed]) {
        for k in 0..4 {
            s[k] = b.rate[k] * s[k] + b.enter[k] * entering - b.leave[k] * leaving;
            acc[k] += s[k];
        }
    }
    for (s, b) in fast.iter_mut().zip(&blocks[windowed..]) {
        for k in 0..4 {
            s[k] = b.rate[k] * s[k] + b.enter[k] * entering;
            acc[k] += s[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// [`update_modes`] compiled for AVX: a block of four lanes is one instruction instead of two
/// (SSE2, the build's baseline). The same operations on the same lanes in the same order, and
/// no fused multiply-add (Rust never contracts), so the result is bit-identical to the SSE2
/// one: a run does not depend on the CPU it ran on.
///
/// # Safety
/// The CPU must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn update_modes_avx(
    blocks: &[Block],
    windowed: usize,
    modes: &mut [[f64; 4]],
    entering: f64,
    leaving: f64,
) -> f64 {
    update_modes(blocks, windowed, modes, entering, leaving)
}

/// [`dot_lanes`] in AVX: the four accumulators are the four lanes of one register, each
/// `acc_k + a_k·b_k` a separate multiply and add (no FMA), summed as `dot_lanes` sums them, so
/// the result is bit-identical. Written with intrinsics: compiled for AVX, `dot_lanes` came out
/// as 128-bit halves shuffled into place, 4.5 instructions an element (a tenth of an ANFFOPID
/// walking step for its 24 sums of 32 terms), this is 1.
///
/// # Safety
/// The CPU must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn dot_avx(a: &[f64], b: &[f64]) -> f64 {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let n = a.len().min(b.len());
    let body = n / 4 * 4;
    let tail: f64 = a[body..n].iter().zip(&b[body..n]).map(|(x, y)| x * y).sum();
    let mut acc = _mm256_setzero_pd();
    for (x, y) in a[..body].chunks_exact(4).zip(b[..body].chunks_exact(4)) {
        // SAFETY: each chunk holds 4 f64 (unaligned loads).
        let (x, y) = unsafe { (_mm256_loadu_pd(x.as_ptr()), _mm256_loadu_pd(y.as_ptr())) };
        acc = _mm256_add_pd(acc, _mm256_mul_pd(x, y));
    }
    let mut lanes = [0.0; 4];
    // SAFETY: `lanes` holds 4 f64.
    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), acc) };
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

/// `a · b`, through [`dot_avx`] where the CPU has AVX.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: this CPU has AVX, checked just above.
        return unsafe { dot_avx(a, b) };
    }
    dot_lanes(a, b)
}

/// Dot product with four independent accumulators so that the compiler can vectorise it; the
/// summation order is fixed, so results are deterministic.
#[inline(always)]
fn dot_lanes(a: &[f64], b: &[f64]) -> f64 {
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

    const METHODS: [GlMethod; 2] = [GlMethod::Exact, GlMethod::ExponentialSum];

    #[test]
    fn the_avx_dot_product_is_the_portable_one_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            let mut seed = 11u64;
            let mut next = || {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi((seed % 7) as i32 - 3)
            };
            for n in [0, 1, 3, 4, 5, 31, 32, 33, 1024, 1027] {
                let a: Vec<f64> = (0..n).map(|_| next()).collect();
                let b: Vec<f64> = (0..n).map(|_| next()).collect();
                // SAFETY: AVX checked just above.
                let avx = unsafe { dot_avx(&a, &b) };
                assert_eq!(avx.to_bits(), dot_lanes(&a, &b).to_bits(), "n = {n}");
            }
        }
    }

    fn memory(samples: usize, method: GlMethod) -> GlMemory {
        GlMemory { samples, method }
    }

    /// Pushes x(t_0..=t_n) with t_i = i·h and returns D^α x(t_n).
    fn gl_at(order: f64, memory: GlMemory, h: f64, n: usize, x: impl Fn(f64) -> f64) -> f64 {
        let op = GlOperator::new(order, memory).unwrap();
        let mut hist = op.history();
        for i in 0..=n {
            op.push(&mut hist, x(i as f64 * h));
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
        let op = GlOperator::new(0.5, GlMemory::samples(4)).unwrap();
        // w = 1, −0.5, −0.125, −0.0625
        assert_eq!(op.weights(), &[1.0, -0.5, -0.125, -0.0625]);
        let weights = |order| GlOperator::new(order, GlMemory::samples(3)).unwrap().weights().to_vec();
        assert_eq!(weights(1.0), [1.0, -1.0, 0.0]);
        assert_eq!(weights(0.0), [1.0, 0.0, 0.0]);
        assert_eq!(weights(-1.0), [1.0, 1.0, 1.0]);
    }

    #[test]
    fn order_zero_is_identity_order_one_is_backward_difference() {
        let x = |t: f64| (3.0 * t).sin() + t * t;
        let h = 1e-3;
        for method in METHODS {
            assert_eq!(gl_at(0.0, memory(64, method), h, 40, x), x(40.0 * h));
            let bd = (x(40.0 * h) - x(39.0 * h)) / h;
            assert!((gl_at(1.0, memory(64, method), h, 40, x) - bd).abs() < 1e-9);
            // the ordinary derivative 3cos(3t) + 2t at t = 0.04, to first order in h
            let d = 3.0 * (0.12f64).cos() + 0.08;
            assert!((gl_at(1.0, memory(64, method), h, 40, x) - d).abs() < 1e-3);
        }
    }

    #[test]
    fn order_minus_one_is_the_ordinary_integral() {
        // ∫_0^1 t dt = 0.5; the rectangle rule over n+1 samples gives h²·n(n+1)/2.
        let h = 1e-3;
        for method in METHODS {
            let got = gl_at(-1.0, memory(2000, method), h, 1000, |t| t);
            assert!((got - 0.5005).abs() < 1e-12, "{method:?}: {got}");
            assert!((got - 0.5).abs() < h);
        }
    }

    #[test]
    fn powers_and_sine_match_closed_forms_with_full_memory() {
        // Full memory (N > n) isolates the discretisation error. GL equals the exact operator
        // evaluated at t − αh/2 to leading order, so for t^k the relative error is predicted as
        // −α·h·(k − α)/(2t); the measured error must match that prediction within 5 %.
        let (h, n) = (1e-3, 1000);
        let t = n as f64 * h;
        for method in METHODS {
            for order in [0.3, 0.5, 0.9, 1.5, -0.5, -0.9, -1.5] {
                for k in [1.0, 2.0] {
                    let got = gl_at(order, memory(2048, method), h, n, |s| s.powf(k));
                    let want = power_closed_form(order, k, t);
                    let (rel, pred) = ((got - want) / want, -order * h * (k - order) / (2.0 * t));
                    assert!((rel - pred).abs() < 0.05 * pred.abs() + 1e-6, "α={order} k={k}: {rel} vs {pred}");
                }
                let got = gl_at(order, memory(2048, method), h, n, f64::sin);
                let want = sin_closed_form(order, t);
                assert!((got - want).abs() < 1e-3, "α={order} sin: {got} vs {want}");
            }
        }
        // Hand value: D^0.5 t at t = 1 is 1/Γ(1.5) = 2/√π.
        assert!((power_closed_form(0.5, 1.0, 1.0) - std::f64::consts::FRAC_2_SQRT_PI).abs() < 1e-14);
    }

    #[test]
    fn exponential_sum_matches_the_exact_sum_on_the_closed_form_signals() {
        // t, t², sin t with full memory (n = 1000 < N = 2048) and with the default window
        // wrapped three times (n = 3000): within 1e-6 relative of the exact GL sum everywhere.
        let h = 1e-3;
        type Signal = fn(f64) -> f64;
        let signals: [(&str, Signal); 3] = [("t", |t| t), ("t²", |t| t * t), ("sin", f64::sin)];
        let mut worst: f64 = 0.0;
        for order in [0.3, 0.51, 0.9, 1.05, 1.5, 1.9, -0.3, -0.51, -0.9, -1.0, -1.2, -1.5, -1.9] {
            for (samples, n) in [(2048, 1000), (DEFAULT_MEMORY, 3000)] {
                for (name, x) in signals {
                    let exact = gl_at(order, memory(samples, GlMethod::Exact), h, n, x);
                    let fast = gl_at(order, memory(samples, GlMethod::ExponentialSum), h, n, x);
                    let rel = ((fast - exact) / exact).abs();
                    assert!(rel <= 1e-6, "α={order} N={samples} n={n} {name}: {fast} vs {exact} ({rel:e})");
                    worst = worst.max(rel);
                }
            }
        }
        // Measured 2.6e-8, for α = 1.5 on t at t = 3: that GL sum cancels samples of size 3 down
        // to 6e-7, which turns the tail weights' 5e-11 error (on a tail sum of 5e-3) into 2.6e-8
        // of the result. A fourfold regression fails here.
        assert!(worst < 1e-7, "worst relative error {worst:e}");
    }

    #[test]
    fn exponential_sum_does_not_drift_over_a_long_episode() {
        // 100 s of a rough signal at 1 kHz: the fast sum stays within 1e-9 of the scale
        // Σ|w_j·x_{n−j}| of the exact one (the tail weights' 2e-10 plus rounding), at every step.
        let x = |i: usize| {
            let t = i as f64 * 1e-3;
            (7.0 * t).sin() + 0.3 * (53.0 * t).cos() + if (i / 700).is_multiple_of(2) { 0.5 } else { -0.2 }
        };
        for order in [0.51, 1.05, 1.5, -0.51, -1.2] {
            let exact = GlOperator::new(order, memory(DEFAULT_MEMORY, GlMethod::Exact)).unwrap();
            let fast = GlOperator::new(order, GlMemory::default()).unwrap();
            let (mut he, mut hf) = (exact.history(), fast.history());
            for i in 0..100_000 {
                exact.push(&mut he, x(i));
                fast.push(&mut hf, x(i));
                if i % 97 == 0 {
                    let window = &he.samples[he.head..he.head + DEFAULT_MEMORY];
                    let scale = dot(
                        &exact.weights.iter().map(|w| w.abs()).collect::<Vec<_>>(),
                        &window.iter().map(|v| v.abs()).collect::<Vec<_>>(),
                    );
                    let err = (fast.sum(&hf) - exact.sum(&he)).abs();
                    assert!(err <= 1e-9 * scale, "α={order} step {i}: error {err:e}, scale {scale}");
                }
            }
        }
    }

    #[test]
    fn exponential_sum_size_and_integer_orders() {
        // At most 43 exponentials at the default memory whatever the order (42, plus the
        // constant for α < −1); none for integer orders ≥ 0, one (the constant) for α = −1, none
        // for N ≤ J.
        let size = |order, samples| GlOperator::new(order, GlMemory::samples(samples)).unwrap().exponentials();
        for order in [0.3, 0.9, 1.5, 1.9, -0.5, -1.5] {
            assert!(size(order, DEFAULT_MEMORY) <= 43, "α={order}: {}", size(order, DEFAULT_MEMORY));
        }
        assert_eq!((size(1.0, DEFAULT_MEMORY), size(0.0, DEFAULT_MEMORY), size(-1.0, DEFAULT_MEMORY)), (0, 0, 1));
        assert_eq!(size(0.5, DIRECT_WEIGHTS), 0);
        let exact = GlOperator::new(0.5, memory(DEFAULT_MEMORY, GlMethod::Exact)).unwrap();
        assert_eq!((exact.exponentials(), exact.method()), (0, GlMethod::Exact));
    }

    #[test]
    fn short_memory_error_of_sine_is_within_the_bound() {
        // Default memory at 1 kHz, 2 s of sin t: error against the closed form.
        let (h, n) = (1e-3, 2000);
        for method in METHODS {
            for order in [0.5, 0.9] {
                let got = gl_at(order, memory(DEFAULT_MEMORY, method), h, n, f64::sin);
                let want = sin_closed_form(order, n as f64 * h);
                let bound = short_memory_bound(order, DEFAULT_MEMORY, h, 1.0);
                let err = (got - want).abs();
                assert!(err < bound, "α={order}: error {err} above bound {bound}");
                assert!(err > 1e-3, "α={order}: truncation should be visible, got {err}");
            }
        }
        assert_eq!(short_memory_bound(1.0, DEFAULT_MEMORY, h, 1.0), 0.0);
        assert!((short_memory_bound(0.5, 256, 1e-3, 1.0) - 1.115_1).abs() < 1e-3);
    }

    #[test]
    fn short_memory_derivative_of_a_constant_matches_the_tail_bound() {
        // With zero past, x = 1 since t = 0; once t ≫ N·h the truncated sum is the exact
        // partial sum of weights, and the true value 1·t^(−α)/Γ(1−α) → 0.
        let (h, n, order) = (1e-3, 5000, 0.5);
        for method in METHODS {
            let got = gl_at(order, memory(DEFAULT_MEMORY, method), h, n, |_| 1.0);
            let bound = short_memory_bound(order, DEFAULT_MEMORY, h, 1.0);
            let truth = 1.0 * (n as f64 * h).powf(-order) / gamma(1.0 - order);
            assert!((got - truth).abs() <= bound);
            assert!(got > 0.9 * bound && got < 1.1 * bound, "{got} vs {bound}");
        }
    }

    #[test]
    fn ring_buffer_wraps_and_clear_forgets() {
        for samples in [3, 40] {
            let op = GlOperator::new(-1.0, GlMemory::samples(samples)).unwrap();
            let mut hist = op.history();
            for i in 1..=samples + 2 {
                op.push(&mut hist, i as f64);
            }
            // the last N of 1..=N+2: (N+2)(N+3)/2 − 3
            assert_eq!(op.sum(&hist), ((samples + 2) * (samples + 3) / 2 - 3) as f64);
            hist.clear();
            assert_eq!(hist, op.history());
        }
    }

    #[test]
    fn rejects_bad_order_and_memory() {
        assert_eq!(GlOperator::new(2.0, GlMemory::default()), Err(ControlError::FractionalOrder(2.0)));
        assert!(GlOperator::new(f64::NAN, GlMemory::default()).is_err());
        assert_eq!(GlOperator::new(0.5, GlMemory::samples(0)), Err(ControlError::ZeroMemory));
    }
}
