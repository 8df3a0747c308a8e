//! ANFFOPID, eqs. 18–24: a Takagi–Sugeno fuzzy-scheduled FOPID with 468 network weights plus the
//! fractional orders λ, μ.
//!
//! # Reading of eqs. 18–24
//! Eqs. 18–21 taken literally map the 12 fuzzy-weighted inputs to ONE scalar
//! u = G·Σ_k w2_k·Σ_j w1_kj·w_k·x_j, and eq. 22–23 merely rename G·w1_kj·w2_k as gains
//! KP_1k, KD_1k, KI_1k, KP_2k, … multiplying x_1, x_2, x_3, x_4, …. One scalar cannot drive 12
//! joints, and "KD_1k·λ_2" only makes sense if x_2 is a derivative signal; eq. 24 and the text
//! ("these variables stand for the outputs u_i of the fuzzy FOPID, eq. 16") say what is meant:
//! column triple (3g, 3g+1, 3g+2) of w1 holds the (P, D, I) gains of joint group g
//! ([`JointGroup`]), and the three inputs of a triple are the three FOPID signals of eq. 13.
//!
//! So for leg joint i in group g, the input vector of eq. 18 is x⁽ⁱ⁾ ∈ R¹² with
//! x⁽ⁱ⁾_{3g} = ė_i, x⁽ⁱ⁾_{3g+1} = D^μ ė_i, x⁽ⁱ⁾_{3g+2} = D^(−λ) ė_i and zeros elsewhere
//! ([`joint_inputs`]), while the firing strengths w_k(λ) come from all 12 scaled errors
//! (eq. 17, [`firing_strengths`]). Eqs. 18–21 on x⁽ⁱ⁾ ([`Anffopid::output_eq21`]) then equal,
//! by distributivity, eqs. 23–24 with rule gains KP_gk = G·w1_{k,3g}·w2_k,
//! KD_gk = G·w1_{k,3g+1}·w2_k, KI_gk = G·w1_{k,3g+2}·w2_k:
//! τ_i = Σ_k w_k·(KP_gk·ė_i + KD_gk·D^μ ė_i + KI_gk·D^(−λ) ė_i) = KP_g·ė_i + KD_g·D^μ ė_i + KI_g·D^(−λ) ė_i
//! with the scheduled gains KP_g = Σ_k w_k·KP_gk etc. ([`Anffopid::scheduled_gains`]). The
//! controller uses this gain form (432 multiply-adds per step instead of 12 × 432); a test checks
//! that both agree to 1e-12, and also that eq. 21 on the raw λ vector equals eq. 23 literally.
//!
//! # Parameters (470) and bounds
//! `[w1 (36 × 12, row-major: rule k, column c), w2 (36), λ, μ]`. The rule weights sum to 1, so a
//! group's gain is a convex combination of the rules' G·w1·w2; with w1 ∈ [0, GAIN_MAX/G] per
//! column type and w2 ∈ [0, 1] the reachable gains are exactly [0, `GAIN_MAX`], the range every
//! controller of the comparison shares. λ, μ ∈ [0.5, 1.5] (within half an order of the integer
//! PID). Lower bounds of 0 exclude positive-feedback gains.

use super::bounds::{check_params, ParamBounds};
use super::fopid::{Fopid, FopidState, PidGains, Terms};
use super::fractional::GlMemory;
use super::fuzzy::{firing_strengths, NUM_RULES};
use super::gain::NonlinearGain;
use super::group::{JointGroup, GAIN_MAX, LEG_GROUPS, NUM_GROUPS};
use super::{effort_limits, finish_step, ControlError, ControlInput, Controller, Schedule};
use super::{NUM_JOINTS, NUM_LEG_JOINTS};

/// Output gain G of eq. 20. It only rescales the search box: every gain is G·w1·w2 and the w1
/// bounds are `GAIN_MAX / G`, so any other G reaches exactly the same gains, hence the same
/// set of controllers; G changes how w1 is written down, not what ANFFOPID can do.
pub const G: f64 = 0.01;
/// Columns of w1: (P, D, I) for each of the 4 groups.
pub const NUM_COLUMNS: usize = 3 * NUM_GROUPS;
/// Trainable network weights: w1 (36 × 12) + w2 (36) = 468.
pub const NUM_WEIGHTS: usize = NUM_RULES * NUM_COLUMNS + NUM_RULES;
/// Flat parameter count: the 468 weights plus λ and μ.
pub const ANFFOPID_PARAM_COUNT: usize = NUM_WEIGHTS + 2;
/// Integral order λ of the preset: a fractional PI^λ D (λ = μ = 1 is the integer PID).
pub const PRESET_LAMBDA: f64 = 0.9;
/// Derivative order μ of the preset. An integer derivative: with μ = 0.9 (and 0.95) the
/// preset falls on flat ground, because D^0.9 keeps 1 s of memory of past errors and lags the
/// swing-phase error changes (test
/// `the_anffopid_preset_with_a_fractional_derivative_falls_on_flat_ground`).
pub const PRESET_MU: f64 = 1.0;

/// The ANFFOPID controller (legs) with the shared arm PD.
#[derive(Debug, Clone, PartialEq)]
pub struct Anffopid {
    /// w1, row-major 36 × 12.
    w1: Vec<f64>,
    w2: Vec<f64>,
    lambda: f64,
    mu: f64,
    /// rule_gains[k][c] = G·w1[k, c]·w2[k] (eq. 23), row by rule for the per-step products.
    rule_gains: [[f64; NUM_COLUMNS]; NUM_RULES],
    gain: NonlinearGain,
    fopid: Fopid,
    joints: Vec<FopidState>,
    effort: [f64; NUM_JOINTS],
    /// Firing strengths and gains of the last step (for [`Controller::schedule`]).
    last: Option<Schedule>,
    /// The control period and its [`Fopid::scales`]: the period does not change, and the two
    /// `powf` calls were 0.6 % of a walking step.
    scales: Option<(f64, (f64, f64))>,
}

/// Eq. 18 input vector of one leg joint: its (P, D, I) signals in its group's columns.
pub fn joint_inputs(group: JointGroup, terms: &Terms) -> [f64; NUM_COLUMNS] {
    let mut x = [0.0; NUM_COLUMNS];
    let c = 3 * group.index();
    x[c..c + 3].copy_from_slice(&[terms.p, terms.d, terms.i]);
    x
}

impl Anffopid {
    /// Builds from the 470-vector with the default eq. 12 gain and GL memory.
    pub fn from_params(x: &[f64], effort: &[f64]) -> Result<Self, ControlError> {
        Anffopid::new(x, effort, NonlinearGain::default(), GlMemory::default())
    }

    /// Builds from the 470-vector with an explicit eq. 12 gain and GL memory.
    pub fn new(x: &[f64], effort: &[f64], gain: NonlinearGain, memory: GlMemory) -> Result<Self, ControlError> {
        check_params("anffopid", x, ANFFOPID_PARAM_COUNT)?;
        let (w1, rest) = x.split_at(NUM_RULES * NUM_COLUMNS);
        let (w2, orders) = rest.split_at(NUM_RULES);
        let (lambda, mu) = (orders[0], orders[1]);
        let fopid = Fopid::new(lambda, mu, memory)?;
        let rule_gains = std::array::from_fn(|k| std::array::from_fn(|c| G * w1[k * NUM_COLUMNS + c] * w2[k]));
        Ok(Anffopid {
            w1: w1.to_vec(),
            w2: w2.to_vec(),
            lambda,
            mu,
            rule_gains,
            gain,
            joints: vec![fopid.state(); NUM_LEG_JOINTS],
            fopid,
            effort: effort_limits(effort)?,
            last: None,
            scales: None,
        })
    }

    /// The flat 470-vector (inverse of [`Self::from_params`]).
    pub fn params(&self) -> Vec<f64> {
        [&self.w1[..], &self.w2[..], &[self.lambda, self.mu]].concat()
    }

    /// Parameters making every rule give the same gains: w1[k, 3g..3g+3] = (KP, KD, KI)_g / G,
    /// w2 = 1, so the scheduled gains equal `gains` whatever the errors (a plain FOPID).
    pub fn preset_with(gains: &[PidGains; NUM_GROUPS], lambda: f64, mu: f64) -> Vec<f64> {
        let row: Vec<f64> = gains.iter().flat_map(|g| [g.kp / G, g.kd / G, g.ki / G]).collect();
        let mut x = row.repeat(NUM_RULES);
        x.extend(std::iter::repeat_n(1.0, NUM_RULES));
        x.extend([lambda, mu]);
        x
    }

    /// The hand-set preset: group preset gains with λ = [`PRESET_LAMBDA`], μ = [`PRESET_MU`].
    pub fn preset() -> Vec<f64> {
        Anffopid::preset_with(&JointGroup::ALL.map(JointGroup::preset_gains), PRESET_LAMBDA, PRESET_MU)
    }

    /// Bounds of the 470 parameters (see the module docs).
    pub fn bounds() -> ParamBounds {
        let column = [(0.0, GAIN_MAX.kp / G), (0.0, GAIN_MAX.kd / G), (0.0, GAIN_MAX.ki / G)];
        let mut b = ParamBounds::repeat(&column, NUM_RULES * NUM_GROUPS);
        b.extend(&[(0.0, 1.0)], NUM_RULES);
        b.extend(&[(0.5, 1.5), (0.5, 1.5)], 1);
        b
    }

    /// Eqs. 23–24: gains of each group scheduled by the firing strengths w (eq. 17),
    /// KP_g = Σ_k w_k·G·w1_{k,3g}·w2_k (and KD, KI from columns 3g+1, 3g+2).
    pub fn scheduled_gains(&self, w: &[f64; NUM_RULES]) -> [PidGains; NUM_GROUPS] {
        // The 12 sums of eq. 15 ([`super::fuzzy::infer`]) side by side, rule by rule: each is still summed in
        // rule order from −0 (as `Iterator::sum`), so the same bits, but the 12 chains of
        // dependent additions now run at once instead of one after the other (and vectorise).
        let mut k = [-0.0; NUM_COLUMNS];
        for (wk, row) in w.iter().zip(&self.rule_gains) {
            for (sum, gain) in k.iter_mut().zip(row) {
                *sum += wk * gain;
            }
        }
        std::array::from_fn(|g| PidGains { kp: k[3 * g], kd: k[3 * g + 1], ki: k[3 * g + 2] })
    }

    /// Eqs. 18–21 literally: h_k = Σ_j w1_kj·w_k·x_j (18), Q = Σ_k w2_k·h_k (19), u = G·Q (20).
    /// Reference path used to verify the gain form; x is [`joint_inputs`] for a joint torque.
    pub fn output_eq21(&self, w: &[f64; NUM_RULES], x: &[f64; NUM_COLUMNS]) -> f64 {
        let q: f64 = (0..NUM_RULES)
            .map(|k| {
                let row = &self.w1[k * NUM_COLUMNS..(k + 1) * NUM_COLUMNS];
                let h: f64 = row.iter().zip(x).map(|(w1, xj)| w1 * w[k] * xj).sum();
                self.w2[k] * h
            })
            .sum();
        G * q
    }

    /// Scaled errors λ_j = e_j·K(e_j) of the 12 leg joints (the network inputs).
    pub fn scaled_errors(&self, input: &ControlInput) -> [f64; NUM_LEG_JOINTS] {
        std::array::from_fn(|j| self.gain.scaled(input.q_des[j] - input.q[j]))
    }
}

impl Controller for Anffopid {
    fn name(&self) -> &'static str {
        "anffopid"
    }

    fn reset(&mut self) {
        self.joints.iter_mut().for_each(FopidState::clear);
        self.last = None;
    }

    fn torques(&mut self, input: &ControlInput, tau: &mut [f64]) {
        let lambda = self.scaled_errors(input);
        let firing = firing_strengths(&lambda);
        let gains = self.scheduled_gains(&firing);
        self.last = Some(Schedule { firing: Some(firing), gains });
        let scales = match self.scales {
            Some((h, scales)) if h.to_bits() == input.dt.to_bits() => scales,
            _ => self.scales.insert((input.dt, self.fopid.scales(input.dt))).1,
        };
        for (j, state) in self.joints.iter_mut().enumerate() {
            let mut terms = self.fopid.terms(state, lambda[j], scales);
            terms.d *= input.d_factor(j);
            tau[j] = gains[LEG_GROUPS[j].index()].torque(&terms);
        }
        finish_step(input, tau, &self.effort);
    }

    fn schedule(&self) -> Option<Schedule> {
        self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in [0, 1) (64-bit LCG, top 53 bits).
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_controller(seed: &mut u64) -> Anffopid {
        let b = Anffopid::bounds();
        let x: Vec<f64> = b.lower.iter().zip(&b.upper).map(|(l, u)| l + (u - l) * lcg(seed)).collect();
        Anffopid::from_params(&x, &[4.1; NUM_JOINTS]).unwrap()
    }

    #[test]
    fn scheduled_gains_are_eq15_of_each_column_bit_for_bit() {
        use crate::control::fuzzy::infer;
        let mut seed = 7;
        for _ in 0..20 {
            let c = random_controller(&mut seed);
            let lambda: [f64; 12] = std::array::from_fn(|_| 0.6 * lcg(&mut seed) - 0.3);
            let w = firing_strengths(&lambda);
            let column = |col: usize| -> [f64; NUM_RULES] { std::array::from_fn(|k| c.rule_gains[k][col]) };
            for (g, gains) in c.scheduled_gains(&w).iter().enumerate() {
                let expected = [0, 1, 2].map(|t| infer(&w, &column(3 * g + t)).to_bits());
                assert_eq!([gains.kp, gains.kd, gains.ki].map(f64::to_bits), expected, "group {g}");
            }
        }
    }

    #[test]
    fn eq18_21_equals_eq23_24_per_joint_and_on_raw_inputs() {
        let mut seed = 42;
        let mut worst: f64 = 0.0;
        for _ in 0..50 {
            let c = random_controller(&mut seed);
            let lambda: [f64; 12] = std::array::from_fn(|_| 0.6 * lcg(&mut seed) - 0.3);
            let w = firing_strengths(&lambda);
            let gains = c.scheduled_gains(&w);
            for group in JointGroup::ALL {
                let terms = Terms { p: lcg(&mut seed) - 0.5, d: 4.0 * lcg(&mut seed) - 2.0, i: lcg(&mut seed) - 0.5 };
                let literal = c.output_eq21(&w, &joint_inputs(group, &terms));
                let fast = gains[group.index()].torque(&terms);
                worst = worst.max((literal - fast).abs() / fast.abs().max(1.0));
            }
            // eq. 21 on the raw λ vector is eq. 23 read literally: Σ_c K_c·λ_c
            let flat: Vec<f64> = gains.iter().flat_map(|g| [g.kp, g.kd, g.ki]).collect();
            let eq23: f64 = flat.iter().zip(&lambda).map(|(k, l)| k * l).sum();
            assert!((c.output_eq21(&w, &lambda) - eq23).abs() < 1e-12 * eq23.abs().max(1.0));
        }
        assert!(worst < 1e-12, "relative mismatch {worst}");
    }

    #[test]
    fn scheduling_depends_on_rules_when_weights_differ() {
        // Rule 0 (input 0 SMALL) gets a doubled w2: gains rise by 1/12 of the KP when all
        // errors are small, and not at all when input 0 is LARGE.
        let mut x = Anffopid::preset();
        x[NUM_RULES * NUM_COLUMNS] = 2.0;
        let c = Anffopid::from_params(&x, &[4.1; NUM_JOINTS]).unwrap();
        let small = c.scheduled_gains(&firing_strengths(&[0.0; 12]));
        let knee = JointGroup::Knee.preset_gains().kp;
        assert!((small[1].kp - knee * 13.0 / 12.0).abs() < 1e-12);
        let mut lambda = [0.0; 12];
        lambda[0] = 0.5;
        let large = c.scheduled_gains(&firing_strengths(&lambda));
        assert!((large[1].kp - knee).abs() < 1e-12);
    }

    #[test]
    fn preset_equals_a_plain_fopid_with_group_gains() {
        let h = 1e-3;
        let mut c = Anffopid::from_params(&Anffopid::preset(), &[100.0; NUM_JOINTS]).unwrap();
        let fopid = Fopid::new(PRESET_LAMBDA, PRESET_MU, GlMemory::default()).unwrap();
        let mut states = vec![fopid.state(); NUM_LEG_JOINTS];
        let gain = NonlinearGain::default();
        let (v, q_des, v_des) = ([0.0; 18], [0.0; 18], [0.0; 18]);
        let mut tau = [0.0; 18];
        for n in 0..400 {
            let q: [f64; 18] = std::array::from_fn(|i| 0.2 * ((n as f64) * h * 3.0 + i as f64).sin());
            let input =
                ControlInput { d_scale: &[], t: n as f64 * h, dt: h, q: &q, v: &v, q_des: &q_des, v_des: &v_des };
            c.torques(&input, &mut tau);
            for j in 0..NUM_LEG_JOINTS {
                let terms = fopid.terms(&mut states[j], gain.scaled(-q[j]), fopid.scales(h));
                let want = LEG_GROUPS[j].preset_gains().torque(&terms);
                assert!((tau[j] - want).abs() < 1e-12 * want.abs().max(1.0), "step {n} joint {j}");
            }
        }
    }

    #[test]
    fn params_round_trip_and_bad_orders_rejected() {
        let x = Anffopid::preset();
        assert_eq!(x.len(), ANFFOPID_PARAM_COUNT);
        let c = Anffopid::from_params(&x, &[4.1; NUM_JOINTS]).unwrap();
        assert_eq!(c.params(), x);
        let mut bad = x.clone();
        bad[ANFFOPID_PARAM_COUNT - 1] = 2.5;
        assert_eq!(
            Anffopid::from_params(&bad, &[4.1; NUM_JOINTS]),
            Err(ControlError::FopidOrder { name: "mu", value: 2.5 })
        );
    }
}
