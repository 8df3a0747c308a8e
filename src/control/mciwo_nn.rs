//! MCIWO-NN baseline (the paper's ref. \[15\]): a small neural network schedules integer-order PID
//! gains for the same four joint groups from the same 12 scaled-error inputs.
//!
//! # Architecture (462 parameters, within a factor 2 of ANFFOPID's 470)
//! - inputs x_j = λ_j / 0.1 rad (the 12 signed scaled errors of eq. 12, normalised so that a
//!   typical walking error is O(1) for the tanh layer);
//! - hidden layer: a = tanh(W1·x + b1), 18 units (W1: 18 × 12, b1: 18);
//! - output layer: z = W2·a + b2, 12 outputs (W2: 12 × 18, b2: 12) in the column order of eq. 23
//!   (P, D, I of group 0, then group 1, …);
//! - gains: K_c = Kmax_c·σ(z_c) with the logistic σ and Kmax = [`GAIN_MAX`], the gain range
//!   shared by every controller: always positive and physically bounded.
//!
//! Flat layout `[W1 row-major, b1, W2 row-major, b2]`; bounds W1, b1, W2 ∈ [−5, 5] and
//! b2 ∈ [−6, 6] (σ(±6) spans 0.25 %–99.75 % of Kmax). The preset zeroes W1, b1, W2 and sets
//! b2 = logit(K/Kmax) for the group preset gains, so the network outputs those constant gains
//! (a plain PID).
//!
//! # PID law
//! τ_i = KP_g·ė_i + KD_g·Δė_i/h + KI_g·h·Σ ė_i on the same scaled error ė as ANFFOPID: the
//! derivative is the backward difference (GL order 1; zero at the first step, like ANFFOPID's
//! Caputo offset) and the integral an unbounded running sum (GL order −1 with infinite memory),
//! so the two controllers differ only in the gain scheduler and in the fractional orders/memory.

use super::bounds::{check_params, ParamBounds};
use super::fopid::{PidGains, Terms};
use super::gain::NonlinearGain;
use super::group::{JointGroup, GAIN_MAX, LEG_GROUPS, NUM_GROUPS};
use super::{effort_limits, finish_step, ControlError, ControlInput, Controller, Schedule};
use super::{NUM_JOINTS, NUM_LEG_JOINTS};

/// Hidden units.
pub const NUM_HIDDEN: usize = 18;
/// Network outputs: (P, D, I) for each group.
pub const NUM_OUTPUTS: usize = 3 * NUM_GROUPS;
/// Flat parameter count: 18·12 + 18 + 12·18 + 12 = 462.
pub const MCIWO_NN_PARAM_COUNT: usize =
    NUM_HIDDEN * NUM_LEG_JOINTS + NUM_HIDDEN + NUM_OUTPUTS * NUM_HIDDEN + NUM_OUTPUTS;
/// Input normalisation (rad).
pub const INPUT_SCALE: f64 = 0.1;
/// Largest gain per (P, D, I) output.
const KMAX: [f64; 3] = [GAIN_MAX.kp, GAIN_MAX.kd, GAIN_MAX.ki];

/// The MCIWO-NN controller (legs) with the shared arm PD.
#[derive(Debug, Clone, PartialEq)]
pub struct MciwoNn {
    params: Vec<f64>,
    gain: NonlinearGain,
    effort: [f64; NUM_JOINTS],
    /// Previous scaled error per leg joint (None right after a reset).
    prev: [Option<f64>; NUM_LEG_JOINTS],
    /// h·Σ ė per leg joint (rad·s).
    integral: [f64; NUM_LEG_JOINTS],
    /// Gains of the last step (for [`Controller::schedule`]).
    last: Option<Schedule>,
}

fn sigmoid(z: f64) -> f64 {
    1.0 / (1.0 + (-z).exp())
}

impl MciwoNn {
    /// Builds from the 462-vector and 18 effort limits (N·m), default eq. 12 gain.
    pub fn from_params(x: &[f64], effort: &[f64]) -> Result<Self, ControlError> {
        MciwoNn::new(x, effort, NonlinearGain::default())
    }

    /// Builds with an explicit eq. 12 gain (use the same one as ANFFOPID for a fair comparison).
    pub fn new(x: &[f64], effort: &[f64], gain: NonlinearGain) -> Result<Self, ControlError> {
        check_params("mciwo-nn", x, MCIWO_NN_PARAM_COUNT)?;
        Ok(MciwoNn {
            params: x.to_vec(),
            gain,
            effort: effort_limits(effort)?,
            last: None,
            prev: [None; NUM_LEG_JOINTS],
            integral: [0.0; NUM_LEG_JOINTS],
        })
    }

    /// The flat parameter vector.
    pub fn params(&self) -> Vec<f64> {
        self.params.clone()
    }

    /// Parameters whose network outputs the constant `gains` (zero weights, output biases
    /// logit(K/Kmax)). Gains must lie strictly inside (0, Kmax).
    pub fn preset_with(gains: &[PidGains; NUM_GROUPS]) -> Vec<f64> {
        let mut x = vec![0.0; MCIWO_NN_PARAM_COUNT - NUM_OUTPUTS];
        for g in gains {
            for (k, kmax) in [g.kp, g.kd, g.ki].into_iter().zip(KMAX) {
                let p = k / kmax;
                x.push((p / (1.0 - p)).ln());
            }
        }
        x
    }

    /// The hand-set preset: the group preset gains as a plain PID.
    pub fn preset() -> Vec<f64> {
        MciwoNn::preset_with(&JointGroup::ALL.map(JointGroup::preset_gains))
    }

    /// Bounds of the 462 parameters (see the module docs).
    pub fn bounds() -> ParamBounds {
        let mut b = ParamBounds::repeat(&[(-5.0, 5.0)], NUM_HIDDEN * NUM_LEG_JOINTS + NUM_HIDDEN);
        b.extend(&[(-5.0, 5.0)], NUM_OUTPUTS * NUM_HIDDEN);
        b.extend(&[(-6.0, 6.0)], NUM_OUTPUTS);
        b
    }

    /// Forward pass: the four groups' gains for scaled errors λ.
    pub fn scheduled_gains(&self, lambda: &[f64; NUM_LEG_JOINTS]) -> [PidGains; NUM_GROUPS] {
        let (w1, rest) = self.params.split_at(NUM_HIDDEN * NUM_LEG_JOINTS);
        let (b1, rest) = rest.split_at(NUM_HIDDEN);
        let (w2, b2) = rest.split_at(NUM_OUTPUTS * NUM_HIDDEN);
        let hidden: [f64; NUM_HIDDEN] = std::array::from_fn(|h| {
            let row = &w1[h * NUM_LEG_JOINTS..(h + 1) * NUM_LEG_JOINTS];
            (b1[h] + row.iter().zip(lambda).map(|(w, l)| w * l / INPUT_SCALE).sum::<f64>()).tanh()
        });
        let out = |c: usize| {
            let row = &w2[c * NUM_HIDDEN..(c + 1) * NUM_HIDDEN];
            KMAX[c % 3] * sigmoid(b2[c] + row.iter().zip(&hidden).map(|(w, a)| w * a).sum::<f64>())
        };
        std::array::from_fn(|g| PidGains { kp: out(3 * g), kd: out(3 * g + 1), ki: out(3 * g + 2) })
    }
}

impl Controller for MciwoNn {
    fn name(&self) -> &'static str {
        "mciwo-nn"
    }

    fn reset(&mut self) {
        self.prev = [None; NUM_LEG_JOINTS];
        self.integral = [0.0; NUM_LEG_JOINTS];
        self.last = None;
    }

    fn torques(&mut self, input: &ControlInput, tau: &mut [f64]) {
        let lambda: [f64; NUM_LEG_JOINTS] = std::array::from_fn(|j| self.gain.scaled(input.q_des[j] - input.q[j]));
        let gains = self.scheduled_gains(&lambda);
        self.last = Some(Schedule { firing: None, gains });
        for j in 0..NUM_LEG_JOINTS {
            let prev = self.prev[j].replace(lambda[j]).unwrap_or(lambda[j]);
            self.integral[j] += input.dt * lambda[j];
            let terms =
                Terms { p: lambda[j], d: input.d_factor(j) * ((lambda[j] - prev) / input.dt), i: self.integral[j] };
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

    #[test]
    fn preset_outputs_the_group_gains_for_any_input() {
        let c = MciwoNn::from_params(&MciwoNn::preset(), &[4.1; NUM_JOINTS]).unwrap();
        for lambda in [[0.0; 12], [0.3; 12], std::array::from_fn(|j| 0.05 * j as f64 - 0.3)] {
            let gains = c.scheduled_gains(&lambda);
            for g in JointGroup::ALL {
                let (got, want) = (gains[g.index()], g.preset_gains());
                assert!((got.kp - want.kp).abs() < 1e-12 && (got.kd - want.kd).abs() < 1e-14);
                assert!((got.ki - want.ki).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn forward_pass_by_hand() {
        // One hidden unit reading input 3 with weight 1: a = tanh(0.05/0.1) = tanh(0.5);
        // knee KP output (c = 3) weight 2 from that unit, bias 0: KP = GAIN_MAX.kp·σ(2·tanh 0.5)
        // with GAIN_MAX.kp = 80 N·m/rad, and σ(0) = 1/2 of it for the units with no input.
        let mut x = vec![0.0; MCIWO_NN_PARAM_COUNT];
        x[3] = 1.0; // W1[0][3]
        x[NUM_HIDDEN * 12 + NUM_HIDDEN + 3 * NUM_HIDDEN] = 2.0; // W2[3][0]
        let c = MciwoNn::from_params(&x, &[4.1; NUM_JOINTS]).unwrap();
        let mut lambda = [0.0; 12];
        lambda[3] = 0.05;
        let gains = c.scheduled_gains(&lambda);
        let want = GAIN_MAX.kp / (1.0 + (-2.0 * 0.5f64.tanh()).exp());
        assert!((gains[1].kp - want).abs() < 1e-12);
        assert!((gains[0].kp - GAIN_MAX.kp / 2.0).abs() < 1e-12); // σ(0) = 1/2
    }

    #[test]
    fn pid_law_by_hand() {
        let mut c = MciwoNn::from_params(&MciwoNn::preset(), &[100.0; NUM_JOINTS]).unwrap();
        let (v, v_des, mut q_des) = ([0.0; 18], [0.0; 18], [0.0; 18]);
        let q = [0.0; 18];
        let mut tau = [0.0; 18];
        let g = NonlinearGain::default();
        let h = 1e-3;
        let k = JointGroup::Knee.preset_gains();
        q_des[3] = 0.05;
        let input = ControlInput { d_scale: &[], t: 0.0, dt: h, q: &q, v: &v, q_des: &q_des, v_des: &v_des };
        c.torques(&input, &mut tau);
        let l1 = g.scaled(0.05);
        assert!((tau[3] - (k.kp * l1 + k.ki * h * l1)).abs() < 1e-12); // no derivative kick
        let mut q_des2 = q_des;
        q_des2[3] = 0.055;
        c.torques(&ControlInput { q_des: &q_des2, ..input }, &mut tau);
        let l2 = g.scaled(0.055);
        let want = k.kp * l2 + k.kd * (l2 - l1) / h + k.ki * h * (l1 + l2);
        assert!((tau[3] - want).abs() < 1e-12);
    }
}
