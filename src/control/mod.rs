//! Joint-space controllers of the paper's sections 3–4 (ANFFOPID), its MCIWO-NN baseline and a
//! plain PID, behind one [`Controller`] trait.
//!
//! All three controllers share: the 18-joint order (legs 0..11, arms 12..17), the
//! fixed arm PD ([`pid::arm_pd`]), the four leg joint groups ([`group::JointGroup`]) and torque
//! saturation at per-joint effort limits given at construction ([`saturate`]). They differ only
//! in how the 12 leg torques are computed.

pub mod anffopid;
pub mod bounds;
pub mod error;
pub mod exponential_sum;
pub mod fopid;
pub mod fractional;
pub mod fuzzy;
pub mod gain;
pub mod gamma;
pub mod group;
pub mod mciwo_nn;
pub mod membership;
pub mod params;
pub mod pid;
pub mod search;

pub use error::ControlError;

/// Number of actuated joints (joint order: 12 leg joints, then 6 arm joints).
pub const NUM_JOINTS: usize = 18;
/// Number of leg joints; their scaled errors are the paper's 12 network inputs.
pub const NUM_LEG_JOINTS: usize = 12;

/// What a controller sees at one control step (joint space, 18 actuated joints).
pub struct ControlInput<'a> {
    /// Simulation time (s).
    pub t: f64,
    /// Control period (s); fractional operators assume it is constant within an episode.
    pub dt: f64,
    /// Measured joint angles (rad).
    pub q: &'a [f64],
    /// Measured joint rates (rad/s).
    pub v: &'a [f64],
    /// Desired joint angles (rad). Every controller's joint error is e = q_des − q: eq. 14's
    /// e(Ω_i) = Ω_if − Ω_is with the gait plan's angle as the final and the measured angle as the
    /// present one.
    pub q_des: &'a [f64],
    /// Desired joint rates (rad/s).
    pub v_des: &'a [f64],
    /// Factor on each joint's derivative term (empty: 1 everywhere), from the robot's
    /// [`crate::robot::Walker::damping_scale`].
    pub d_scale: &'a [f64],
}

impl ControlInput<'_> {
    /// The factor on joint `j`'s derivative term.
    #[inline]
    pub fn d_factor(&self, j: usize) -> f64 {
        self.d_scale.get(j).copied().unwrap_or(1.0)
    }
}

/// A joint-space torque controller for the 18 actuated joints.
pub trait Controller: Send {
    /// Short stable name used in logs and metric files.
    fn name(&self) -> &'static str;
    /// Clears integrator / fractional memory, so the next step behaves as a fresh controller.
    fn reset(&mut self);
    /// Writes 18 torques (N·m), saturated at the effort limits.
    ///
    /// # Panics
    /// If any slice of `input` or `tau` is shorter than 18 (a simulator bug, not user input).
    fn torques(&mut self, input: &ControlInput, tau: &mut [f64]);
    /// The gains (and fuzzy firing strengths) chosen at the last step, for gain-scheduling
    /// controllers; logged to the recordings.
    fn schedule(&self) -> Option<Schedule> {
        None
    }
}

/// What a gain-scheduling controller chose at its last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Normalised rule firing strengths (eq. 17), for ANFFOPID.
    pub firing: Option<[f64; fuzzy::NUM_RULES]>,
    /// Effective (P, D, I) gains of the four joint groups.
    pub gains: [fopid::PidGains; group::NUM_GROUPS],
}

/// Checks and copies the 18 per-joint effort limits (N·m) a controller is built with.
pub fn effort_limits(limits: &[f64]) -> Result<[f64; NUM_JOINTS], ControlError> {
    let limits: [f64; NUM_JOINTS] = limits.try_into().map_err(|_| ControlError::EffortLimitCount(limits.len()))?;
    if let Some(j) = limits.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
        return Err(ControlError::EffortLimit { joint: j, value: limits[j] });
    }
    Ok(limits)
}

/// Clamps each torque to ±its effort limit (the actuator cannot deliver more).
pub fn saturate(tau: &mut [f64], limits: &[f64; NUM_JOINTS]) {
    for (t, l) in tau.iter_mut().zip(limits) {
        *t = t.clamp(-l, *l);
    }
}

/// The common end of every controller's step: the arms get the shared PD (so only the legs
/// differ between controllers) and all 18 torques are saturated.
pub fn finish_step(input: &ControlInput, tau: &mut [f64], limits: &[f64; NUM_JOINTS]) {
    pid::arm_pd(input, tau);
    saturate(&mut tau[..NUM_JOINTS], limits);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturate_clamps_both_signs_and_keeps_small_torques() {
        let limits = [4.1; NUM_JOINTS];
        let mut tau = [0.0; NUM_JOINTS];
        tau[0] = 10.0;
        tau[1] = -7.5;
        tau[2] = 1.25;
        saturate(&mut tau, &limits);
        assert_eq!(tau[0], 4.1);
        assert_eq!(tau[1], -4.1);
        assert_eq!(tau[2], 1.25);
    }

    #[test]
    fn effort_limits_reject_wrong_count_and_nonpositive() {
        assert_eq!(effort_limits(&[4.1; 17]), Err(ControlError::EffortLimitCount(17)));
        let mut l = [4.1; NUM_JOINTS];
        l[5] = 0.0;
        assert_eq!(effort_limits(&l), Err(ControlError::EffortLimit { joint: 5, value: 0.0 }));
        assert!(effort_limits(&[4.1; NUM_JOINTS]).is_ok());
    }
}
