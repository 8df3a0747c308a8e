//! Plain joint PID (the baseline) and the fixed arm PD shared by every controller.
//!
//! The plain PID acts on the raw joint error e = q_des − q (no eq. 12 scaling) with the measured
//! velocity error v_des − v as its derivative signal and a running rectangle-rule integral, as a
//! servo's own PID would. Its 12 leg joints have individual gains; the arms use [`arm_pd`].

use super::bounds::ParamBounds;
use super::fopid::{PidGains, Terms};
use super::group::{GAIN_MAX, LEG_GROUPS};
use super::{effort_limits, finish_step, ControlError, ControlInput, Controller};
use super::{NUM_JOINTS, NUM_LEG_JOINTS};

/// Fixed PD of the six arm joints (12..17), identical for all controllers so that only the legs
/// differ between them. An arm swings 0.25 kg at ~0.08 m (≈ 0.2 N·m gravity torque) behind the
/// 0.011 kg·m² rotor inertia: KP = 6 N·m/rad gives ~17 rad/s bandwidth and a 0.03 rad sag,
/// KD = 0.3 N·m·s/rad (with 0.05 passive damping) a damping ratio of about 0.6.
pub const ARM_GAINS: PidGains = PidGains { kp: 6.0, kd: 0.3, ki: 0.0 };

/// Writes the arm PD torques τ_i = KP·(q_des − q) + KD·(v_des − v) for joints 12..17
/// (unsaturated; the caller saturates all 18).
pub fn arm_pd(input: &ControlInput, tau: &mut [f64]) {
    for (t, i) in tau[NUM_LEG_JOINTS..NUM_JOINTS].iter_mut().zip(NUM_LEG_JOINTS..) {
        let terms =
            Terms { p: input.q_des[i] - input.q[i], d: input.d_factor(i) * (input.v_des[i] - input.v[i]), i: 0.0 };
        *t = ARM_GAINS.torque(&terms);
    }
}

/// Number of PID parameters: (KP, KD, KI) for each of the 12 leg joints.
pub const PID_PARAM_COUNT: usize = 3 * NUM_LEG_JOINTS;

/// Plain integer-order PID on the leg joints plus the arm PD.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    gains: [PidGains; NUM_LEG_JOINTS],
    effort: [f64; NUM_JOINTS],
    /// ∫e dt of each leg joint (rad·s).
    integral: [f64; NUM_LEG_JOINTS],
}

impl Pid {
    /// A PID with the given per-leg-joint gains and 18 effort limits (N·m).
    pub fn new(gains: [PidGains; NUM_LEG_JOINTS], effort: &[f64]) -> Result<Self, ControlError> {
        Ok(Pid { gains, effort: effort_limits(effort)?, integral: [0.0; NUM_LEG_JOINTS] })
    }

    /// Builds from the flat vector [KP_0, KD_0, KI_0, …, KP_11, KD_11, KI_11].
    pub fn from_params(x: &[f64], effort: &[f64]) -> Result<Self, ControlError> {
        super::bounds::check_params("pid", x, PID_PARAM_COUNT)?;
        let gains = std::array::from_fn(|j| PidGains { kp: x[3 * j], kd: x[3 * j + 1], ki: x[3 * j + 2] });
        Pid::new(gains, effort)
    }

    /// The flat parameter vector (inverse of [`Self::from_params`]).
    pub fn params(&self) -> Vec<f64> {
        self.gains.iter().flat_map(|g| [g.kp, g.kd, g.ki]).collect()
    }

    /// Preset: each joint gets its group's [`super::group::JointGroup::preset_gains`].
    pub fn preset() -> Vec<f64> {
        LEG_GROUPS
            .iter()
            .flat_map(|g| {
                let p = g.preset_gains();
                [p.kp, p.kd, p.ki]
            })
            .collect()
    }

    /// Bounds per gain: [0, `GAIN_MAX`], the range shared by every controller.
    /// They contain the preset with room for ×2 and exclude negative (positive-feedback) gains.
    pub fn bounds() -> ParamBounds {
        ParamBounds::repeat(&[(0.0, GAIN_MAX.kp), (0.0, GAIN_MAX.kd), (0.0, GAIN_MAX.ki)], NUM_LEG_JOINTS)
    }
}

impl Controller for Pid {
    fn name(&self) -> &'static str {
        "pid"
    }

    fn reset(&mut self) {
        self.integral = [0.0; NUM_LEG_JOINTS];
    }

    fn torques(&mut self, input: &ControlInput, tau: &mut [f64]) {
        for (j, t) in tau[..NUM_LEG_JOINTS].iter_mut().enumerate() {
            let e = input.q_des[j] - input.q[j];
            self.integral[j] += e * input.dt;
            let terms = Terms { p: e, d: input.d_factor(j) * (input.v_des[j] - input.v[j]), i: self.integral[j] };
            *t = self.gains[j].torque(&terms);
        }
        finish_step(input, tau, &self.effort);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pid_torque_by_hand_and_arm_pd() {
        let mut pid = Pid::from_params(&Pid::preset(), &[4.1; NUM_JOINTS]).unwrap();
        let (mut q, v, mut q_des, mut v_des) = ([0.0; 18], [0.0; 18], [0.0; 18], [0.0; 18]);
        let k = crate::control::group::JointGroup::Knee.preset_gains();
        q_des[3] = 0.05;
        v_des[3] = 0.5;
        q[14] = -0.2; // elbow: arm PD pulls back to 0
        let mut tau = [0.0; 18];
        let input = ControlInput { d_scale: &[], t: 0.0, dt: 1e-3, q: &q, v: &v, q_des: &q_des, v_des: &v_des };
        pid.torques(&input, &mut tau);
        assert!((tau[3] - (k.kp * 0.05 + k.kd * 0.5 + k.ki * 0.05 * 1e-3)).abs() < 1e-12);
        assert!((tau[14] - 1.2).abs() < 1e-12);
        assert_eq!(tau[0], 0.0);
        let mut q2 = q;
        q2[14] = -1.0; // 6 N·m requested, saturated
        pid.torques(&ControlInput { q: &q2, ..input }, &mut tau);
        assert_eq!(tau[14], 4.1);
        assert_eq!(Pid::from_params(&pid.params(), &[4.1; 18]).unwrap().params(), Pid::preset());
    }
}
