//! Episode metrics: accumulated step by step, written as JSON, checked by snapshot tests.

use serde::{Deserialize, Serialize};

use super::fall::FallReason;
use super::realism::PlantKind;
use crate::terrain::{StairDirection, Stairs};

/// What one episode measured. Every field is documented because the JSON is a published output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeMetrics {
    /// Controller name (`pid`, `anffopid`, `mciwo-nn`).
    pub controller: String,
    /// Terrain name from its TOML file.
    pub terrain: String,
    /// The staircase walked, as used: a built-in terrain's is sized for the robot (the rule is
    /// `robot::Walker::terrain`'s, docs/robots.md), a terrain file's is as written. Absent off
    /// stairs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stairs: Option<StairsWalked>,
    /// Seed of the initial-pose perturbation (`null`: unperturbed).
    pub seed: Option<u64>,
    /// Whether Ctrl-C cut the episode short (its other fields cover the part that ran).
    #[serde(default)]
    pub interrupted: bool,
    /// Whether the episode ended in a fall.
    pub fell: bool,
    /// Why it fell (absent if it did not).
    pub fall_reason: Option<FallReason>,
    /// Whether the state became non-finite (the step is in `sim_steps`).
    pub diverged: bool,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Number of simulation steps taken.
    pub sim_steps: u64,
    /// Time step (s).
    pub dt_s: f64,
    /// Mean over steps and the 18 joints of |τ| (N·m).
    pub mean_abs_torque_nm: f64,
    /// Largest |τ| of any joint at any step (N·m).
    pub peak_torque_nm: f64,
    /// Mean over steps of the 12 leg joints' |τ| (N·m): the paper's "required torque".
    pub mean_abs_leg_torque_nm: f64,
    /// Root mean square of q_des − q over the episode, per joint (rad), in the model's joint
    /// order (`gaitlab model`). q_des is the reference the joint controllers tracked (the
    /// plan's, plus the stabiliser's correction when it is on) and q the true angle.
    pub rms_joint_error_rad: Vec<f64>,
    /// Root mean square of q_des − q over the episode and the 12 leg joints (rad).
    pub rms_leg_error_rad: f64,
    /// Root mean square of q_des − q over the episode and all 18 joints (rad).
    pub rms_joint_error_overall_rad: f64,
    /// Planned footsteps (swing-foot touchdowns) of the plan.
    pub footsteps_planned: usize,
    /// Planned footsteps matched by a measured touchdown of the same foot within 0.5 s of the
    /// planned time, before the episode ended.
    pub footsteps_completed: usize,
    /// The plan ran to its end without a fall and the torso ended within
    /// [`crate::sim::episode::ROUTE_END_TOLERANCE_M`] (× the robot's leg-length scale) of the
    /// plan's end.
    pub route_completed: bool,
    /// Fraction of loaded steps whose measured ZMP lies inside the support polygon.
    pub zmp_inside_fraction: f64,
    /// Smallest signed ZMP margin seen (m, negative = outside), over loaded steps with a proper
    /// support polygon (0 if there was none).
    pub min_zmp_margin_m: f64,
    /// Mean signed ZMP margin (m) over loaded steps with a proper (≥ 3-point) support polygon.
    pub mean_zmp_margin_m: f64,
    /// Mean |lateral offset of a foot marker − that foot's planned lateral offset| from the
    /// reference line (m): how far touchdowns wander sideways from the plan (Figs. 12/14/15).
    pub mean_lateral_deviation_m: f64,
    /// Mean distance (m) between each touchdown and its planned footstep.
    pub mean_footstep_error_m: f64,
    /// Deepest penetration of any foot contact (m): the compliance of the contact model.
    pub max_foot_sink_m: f64,
    /// The plant simulated: `real` (servos, stops, sensors, latency) or `ideal` (the paper's).
    pub plant: PlantKind,
    /// Whether the balance stabiliser corrected the references.
    pub balance: bool,
    /// Farthest any joint went past a URDF position limit (rad), on either plant.
    pub joint_limit_overshoot_max_rad: f64,
    /// Largest |joint rate| of any joint at any step (rad/s).
    pub peak_joint_speed_rad_s: f64,
    /// Steps where some applied torque lay outside its servo's torque–speed envelope (real
    /// plant; 0 by construction, checked independently of the clamp).
    pub torque_envelope_violations: u64,
    /// Root mean square over loaded steps of the distance between the measured and the planned
    /// ZMP (m, ground plane).
    pub zmp_planned_gap_rms_m: f64,
}

/// Running sums that become [`EpisodeMetrics`].
#[derive(Clone, Debug, Default)]
pub struct MetricsAccumulator {
    steps: u64,
    sum_abs_tau: f64,
    sum_abs_leg_tau: f64,
    peak_tau: f64,
    sum_sq_err: Vec<f64>,
    loaded_steps: u64,
    margin_steps: u64,
    inside_steps: u64,
    min_margin: f64,
    sum_margin: f64,
    lateral: Vec<f64>,
    footstep_error: Vec<f64>,
    max_sink: f64,
    max_overshoot: f64,
    peak_speed: f64,
    envelope_violations: u64,
    gap_steps: u64,
    sum_sq_gap: f64,
}

impl MetricsAccumulator {
    /// An empty accumulator for `n` joints.
    pub fn new(n: usize) -> Self {
        Self { sum_sq_err: vec![0.0; n], min_margin: f64::INFINITY, ..Default::default() }
    }

    /// Adds one step's torques and joint errors (`err = q_des − q`).
    pub fn step(&mut self, tau: &[f64], err: &[f64]) {
        self.steps += 1;
        // The first `n` joints only: a robot without arms has the 12 leg joints.
        for (i, ((&t, &e), sq)) in tau.iter().zip(err).zip(&mut self.sum_sq_err).enumerate() {
            let a = t.abs();
            self.sum_abs_tau += a;
            if i < 12 {
                self.sum_abs_leg_tau += a;
            }
            self.peak_tau = self.peak_tau.max(a);
            *sq += e * e;
        }
    }

    /// Adds one step's balance margin (only called while some contact is loaded).
    pub fn balance(&mut self, margin: Option<f64>) {
        self.loaded_steps += 1;
        // A degenerate polygon (a foot on an edge) has no inside: the step counts as outside.
        if let Some(m) = margin {
            if m >= 0.0 {
                self.inside_steps += 1;
            }
            self.min_margin = self.min_margin.min(m);
            self.sum_margin += m;
            self.margin_steps += 1;
        }
    }

    /// Adds a touchdown: its lateral deviation from the plan and its distance to the plan.
    pub fn touchdown(&mut self, lateral_deviation: f64, footstep_error: f64) {
        self.lateral.push(lateral_deviation);
        self.footstep_error.push(footstep_error);
    }

    /// Adds the current deepest foot penetration.
    pub fn sink(&mut self, depth: f64) {
        self.max_sink = self.max_sink.max(depth);
    }

    /// Adds one step's largest joint-limit overshoot (rad), largest |joint rate| (rad/s), and
    /// whether an applied torque left its envelope.
    pub fn realism(&mut self, overshoot: f64, speed: f64, envelope_violated: bool) {
        self.max_overshoot = self.max_overshoot.max(overshoot);
        self.peak_speed = self.peak_speed.max(speed);
        self.envelope_violations += u64::from(envelope_violated);
    }

    /// Adds one loaded step's distance between measured and planned ZMP (m).
    pub fn zmp_gap(&mut self, gap: f64) {
        self.gap_steps += 1;
        self.sum_sq_gap += gap * gap;
    }

    /// Number of touchdowns so far.
    pub fn touchdowns(&self) -> usize {
        self.lateral.len()
    }

    /// The finished metrics; the identification fields are filled by the caller.
    pub fn finish(&self, header: MetricsHeader) -> EpisodeMetrics {
        let n = self.steps.max(1) as f64;
        let nj = self.sum_sq_err.len();
        let rms: Vec<f64> = self.sum_sq_err.iter().map(|s| (s / n).sqrt()).collect();
        let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 };
        let leg = nj.min(12);
        EpisodeMetrics {
            controller: header.controller,
            terrain: header.terrain,
            stairs: header.stairs,
            seed: header.seed,
            interrupted: header.interrupted,
            fell: header.fall_reason.is_some(),
            fall_reason: header.fall_reason,
            diverged: header.diverged,
            sim_time_s: self.steps as f64 * header.dt,
            sim_steps: self.steps,
            dt_s: header.dt,
            mean_abs_torque_nm: self.sum_abs_tau / (n * nj.max(1) as f64),
            peak_torque_nm: self.peak_tau,
            mean_abs_leg_torque_nm: self.sum_abs_leg_tau / (n * leg.max(1) as f64),
            rms_leg_error_rad: (self.sum_sq_err[..leg].iter().sum::<f64>() / (n * leg.max(1) as f64)).sqrt(),
            rms_joint_error_overall_rad: (self.sum_sq_err.iter().sum::<f64>() / (n * nj.max(1) as f64)).sqrt(),
            rms_joint_error_rad: rms,
            footsteps_planned: header.footsteps_planned,
            footsteps_completed: self.touchdowns(),
            route_completed: header.route_completed,
            zmp_inside_fraction: if self.loaded_steps == 0 {
                0.0
            } else {
                self.inside_steps as f64 / self.loaded_steps as f64
            },
            min_zmp_margin_m: if self.min_margin.is_finite() { self.min_margin } else { 0.0 },
            mean_zmp_margin_m: if self.margin_steps == 0 { 0.0 } else { self.sum_margin / self.margin_steps as f64 },
            mean_lateral_deviation_m: mean(&self.lateral),
            mean_footstep_error_m: mean(&self.footstep_error),
            max_foot_sink_m: self.max_sink,
            plant: header.plant,
            balance: header.balance,
            joint_limit_overshoot_max_rad: self.max_overshoot,
            peak_joint_speed_rad_s: self.peak_speed,
            torque_envelope_violations: self.envelope_violations,
            zmp_planned_gap_rms_m: if self.gap_steps == 0 {
                0.0
            } else {
                (self.sum_sq_gap / self.gap_steps as f64).sqrt()
            },
        }
    }
}

/// The sizes of the staircase an episode walked (see [`EpisodeMetrics::stairs`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StairsWalked {
    /// Height of one riser (m).
    pub rise_m: f64,
    /// Depth of one tread along the route (m).
    pub tread_m: f64,
    /// Number of risers.
    pub count: usize,
    /// `up` or `down` along the route.
    pub direction: StairDirection,
}

impl From<&Stairs> for StairsWalked {
    fn from(stairs: &Stairs) -> Self {
        Self { rise_m: stairs.rise, tread_m: stairs.tread, count: stairs.count, direction: stairs.direction }
    }
}

/// The identification part of [`EpisodeMetrics`], known only when the episode ends.
#[derive(Clone, Debug)]
pub struct MetricsHeader {
    /// Controller name.
    pub controller: String,
    /// Terrain name.
    pub terrain: String,
    /// The staircase walked, if any.
    pub stairs: Option<StairsWalked>,
    /// Perturbation seed (`None`: unperturbed).
    pub seed: Option<u64>,
    /// Whether the episode was interrupted.
    pub interrupted: bool,
    /// Time step (s).
    pub dt: f64,
    /// Why the episode fell, if it did.
    pub fall_reason: Option<FallReason>,
    /// Whether the state became non-finite.
    pub diverged: bool,
    /// Footsteps in the plan.
    pub footsteps_planned: usize,
    /// Whether the route was completed.
    pub route_completed: bool,
    /// The plant simulated.
    pub plant: PlantKind,
    /// Whether the stabiliser was on.
    pub balance: bool,
}
