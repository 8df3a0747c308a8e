//! The training cost J(θ) of a controller's parameters.
//!
//! `J(θ) = mean over terrains of  w_e·RMS_leg(θ) + w_τ·mean|τ_leg|(θ) + [fell]·(c_f + w_f·(1 − t_survived/T))`
//!
//! with the RMS leg-joint tracking error in rad (the paper's objective, "minimum angular
//! displacement error of the joint motors"), the mean absolute leg torque in N·m (the paper's
//! "required torque", Fig. 8) and the fraction of the planned walk that was lost to a fall.
//! Weights ([`COST_WEIGHTS`]): w_e = 100 /rad (0.01 rad of error costs 1), w_τ = 0.1 /(N·m) (a
//! tie-breaker: 0.4 N·m costs 0.04), c_f = 5 for any fall (the error cost of a 0.05 rad RMS
//! walk, several times what walking controllers make) plus w_f = 10 times the fraction of the
//! walk lost, so that a late fall still loses to any plausible walk and falling earlier costs
//! more. The same J, budget and seeds serve every controller and every optimiser.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use rayon::prelude::*;

use crate::control::params::ControllerKind;
use crate::control::ControlError;
use crate::gait::GaitPlan;
use crate::model::Model;
use crate::servo::Servo;
use crate::sim::{Episode, EpisodeConfig, EpisodeMetrics, SimError};
use crate::terrain::Terrain;

/// Why a θ could not be scored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CostError {
    /// θ is outside the controller's domain: that candidate costs +∞, the run goes on.
    #[error("parameters outside the controller's domain: {0}")]
    Params(#[from] ControlError),
    /// The episode cannot be set up whatever θ is (the terrain, the model, the settings): the
    /// training run must stop.
    #[error("training episodes cannot run: {0}")]
    Systemic(#[from] SimError),
}

/// The initial-pose seed of every training episode: none, the plan's exact pose. Evaluations
/// use seeds (0, 1, …), so no evaluation episode is a training episode.
pub const TRAINING_SEED: Option<u64> = None;

/// Weights (w_e per rad, w_τ per N·m, c_f, w_f) of the cost terms; see the module docs.
pub const COST_WEIGHTS: (f64, f64, f64, f64) = (100.0, 0.1, 5.0, 10.0);

/// J of one episode's metrics, with the episode's planned duration `planned_s` (s).
pub fn cost_of(m: &EpisodeMetrics, planned_s: f64) -> f64 {
    let (we, wt, cf, wf) = COST_WEIGHTS;
    let fall = if m.fell { cf + wf * (1.0 - m.sim_time_s / planned_s).clamp(0.0, 1.0) } else { 0.0 };
    we * m.rms_leg_error_rad + wt * m.mean_abs_leg_torque_nm + fall
}

/// Everything needed to evaluate J(θ) for one controller kind: shared by the parallel
/// evaluations, immutable but for the first systemic error met (see [`TrainingCost::failure`]).
pub struct TrainingCost<'a> {
    /// The robot.
    pub model: &'a Model,
    /// Its servos, joint order.
    pub servos: &'a [Servo],
    /// Terrains with their gait plans.
    pub walks: Vec<(&'a Terrain, &'a GaitPlan)>,
    /// Controller being trained.
    pub kind: ControllerKind,
    /// Episode settings (its `duration`, when set, shortens every walk).
    pub config: EpisodeConfig,
    failure: OnceLock<SimError>,
    steps: AtomicU64,
}

impl<'a> TrainingCost<'a> {
    /// The cost of `kind` on `walks` with episode settings `config`.
    pub fn new(
        model: &'a Model,
        servos: &'a [Servo],
        walks: Vec<(&'a Terrain, &'a GaitPlan)>,
        kind: ControllerKind,
        config: EpisodeConfig,
    ) -> Self {
        Self { model, servos, walks, kind, config, failure: OnceLock::new(), steps: AtomicU64::new(0) }
    }

    /// Simulation steps of every episode run so far through this cost: the work of a training
    /// run, which unlike its time does not depend on the machine or its load (a candidate that
    /// falls ends its walk early, so runs of the same budget differ). A sum of whole numbers,
    /// the same whatever the thread count.
    pub fn simulated_steps(&self) -> u64 {
        self.steps.load(Ordering::Relaxed)
    }

    /// The episodes of θ, one per terrain (unperturbed).
    pub fn episodes(&self, theta: &[f64]) -> Result<Vec<EpisodeMetrics>, CostError> {
        let effort = crate::robot::layout::controller_efforts(self.model);
        // The walks in parallel too (in order, each with its own seed): a batch's work is then
        // its candidates' walks, whose stragglers at the batch's end are a third of a
        // candidate's, so the threads idle less.
        self.walks
            .par_iter()
            .map(|(terrain, plan)| {
                let mut c = self.kind.build(theta, &effort)?;
                let m = Episode::new(self.model, terrain, plan, &self.config)?.with_servos(self.servos.to_vec()).run(
                    c.as_mut(),
                    TRAINING_SEED,
                    &mut (),
                    None,
                )?;
                self.steps.fetch_add(m.sim_steps, Ordering::Relaxed);
                Ok(m)
            })
            .collect()
    }

    /// J(θ). A θ that cannot even be built (outside the controller's domain) costs +∞; so does
    /// every θ after a systemic error, which is kept for [`TrainingCost::failure`] (optimisers
    /// stop on it, see [`TrainingCost::failed`]).
    pub fn cost(&self, theta: &[f64]) -> f64 {
        if self.failed() {
            return f64::INFINITY;
        }
        match self.episodes(theta) {
            Ok(ms) => {
                let n = ms.len().max(1) as f64;
                ms.iter()
                    .zip(&self.walks)
                    .map(|(m, (_, plan))| cost_of(m, self.config.duration.unwrap_or(plan.duration())))
                    .sum::<f64>()
                    / n
            }
            Err(CostError::Params(_)) => f64::INFINITY,
            Err(CostError::Systemic(e)) => {
                let _ = self.failure.set(e);
                f64::INFINITY
            }
        }
    }

    /// Whether a systemic error was met: a training run's stop predicate.
    pub fn failed(&self) -> bool {
        self.failure.get().is_some()
    }

    /// The first systemic error met, if any: no candidate could be scored after it.
    pub fn failure(&self) -> Option<&SimError> {
        self.failure.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::inputs::{load_model, load_terrain};
    use crate::app::simulate::plan_for;
    use crate::optim::{run_until, Bounds, Budget, OptimizerKind};
    use crate::sim::metrics::{MetricsAccumulator, MetricsHeader};
    use crate::sim::FallReason;

    fn metrics(rms: f64, tau: f64, fell_at: Option<f64>) -> EpisodeMetrics {
        let mut m = MetricsAccumulator::new(18).finish(MetricsHeader {
            controller: "pid".into(),
            terrain: "flat".into(),
            stairs: None,
            seed: None,
            interrupted: false,
            dt: 1e-3,
            fall_reason: fell_at.map(|_| FallReason::Tilt { angle_rad: 1.0 }),
            diverged: false,
            footsteps_planned: 1,
            route_completed: fell_at.is_none(),
            plant: Default::default(),
            balance: true,
        });
        m.rms_leg_error_rad = rms;
        m.mean_abs_leg_torque_nm = tau;
        m.sim_time_s = fell_at.unwrap_or(10.0);
        m
    }

    #[test]
    fn cost_matches_hand_values() {
        // 100·0.012 + 0.1·0.4 = 1.24 for a walk; a fall at 2.5 s of 10 s adds 5 + 10·0.75.
        assert!((cost_of(&metrics(0.012, 0.4, None), 10.0) - 1.24).abs() < 1e-12);
        assert!((cost_of(&metrics(0.012, 0.4, Some(2.5)), 10.0) - 13.74).abs() < 1e-12);
    }

    #[test]
    fn any_fall_costs_more_than_a_sloppy_walk() {
        // 0.05 rad RMS is far worse than any walking controller here (≈ 0.012 rad).
        let sloppy_walk = cost_of(&metrics(0.045, 1.0, None), 10.0);
        let late_fall = cost_of(&metrics(0.001, 0.0, Some(9.99)), 10.0);
        assert!(sloppy_walk < late_fall, "{sloppy_walk} vs {late_fall}");
    }

    #[test]
    fn simulated_steps_count_every_episode_of_every_evaluation() {
        let model = load_model(None).unwrap();
        let servos = crate::servo::ServoTable::shipped().servos_for(&model).unwrap();
        let terrain = load_terrain(std::path::Path::new("flat")).unwrap();
        let plan = plan_for(&terrain, &model).unwrap();
        // 50 steps a walk (no fall in 50 ms from the plan's exact pose), two walks an evaluation.
        let config = EpisodeConfig { duration: Some(0.05), ..Default::default() };
        let cost =
            TrainingCost::new(&model, &servos, vec![(&terrain, &plan), (&terrain, &plan)], ControllerKind::Pid, config);
        assert_eq!(cost.simulated_steps(), 0);
        let theta = ControllerKind::Pid.preset();
        cost.cost(&theta);
        cost.cost(&theta);
        assert_eq!(cost.simulated_steps(), 2 * 2 * 50);
        // A θ outside the domain runs nothing.
        cost.cost(&[f64::NAN; 3]);
        assert_eq!(cost.simulated_steps(), 200);
    }

    #[test]
    fn a_systemic_error_stops_the_training_run_after_its_first_iteration() {
        let model = load_model(None).unwrap();
        let servos = crate::servo::ServoTable::shipped().servos_for(&model).unwrap();
        let terrain = load_terrain(std::path::Path::new("flat")).unwrap();
        let plan = plan_for(&terrain, &model).unwrap();
        // An impossible setting fails every episode whatever θ is.
        let config = EpisodeConfig { dt: -1e-3, duration: Some(0.05), ..Default::default() };
        let cost = TrainingCost::new(&model, &servos, vec![(&terrain, &plan)], ControllerKind::Pid, config);
        let b = ControllerKind::Pid.bounds();
        let bounds = Bounds::new(b.lower, b.upper).unwrap();
        let budget = Budget { population: 4, iterations: 50 };
        let res =
            run_until(OptimizerKind::Pso, &|x| cost.cost(x), &bounds, budget, 1, None, &|| cost.failed()).unwrap();
        assert!(res.stopped);
        assert_eq!(res.evaluations.len(), 4, "only the first iteration ran");
        assert!(matches!(cost.failure(), Some(SimError::Config(_))), "{:?}", cost.failure());
        // A θ outside the domain is no systemic error.
        let ok =
            TrainingCost::new(&model, &servos, vec![(&terrain, &plan)], ControllerKind::Pid, EpisodeConfig::default());
        assert_eq!(ok.cost(&[f64::NAN; 3]), f64::INFINITY);
        assert!(!ok.failed());
    }
}
