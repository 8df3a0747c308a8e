//! Running the episodes of an evaluation.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::EvalError;
use crate::control::params::ControllerKind;
use crate::gait::{plan, GaitParams, GaitPlan, LegGeometry};
use crate::model::Model;
use crate::scenario::{Scenario, Variation};
use crate::sim::{Episode, EpisodeConfig, EpisodeMetrics};
use crate::terrain::Terrain;

/// A controller under evaluation: its kind, parameters and where they came from. A trained
/// controller may enter several times, once per training run (the same training with another
/// optimiser seed), so that a claim can be told apart from the luck of one training run.
#[derive(Debug, Clone)]
pub struct Contestant {
    /// Controller kind.
    pub kind: ControllerKind,
    /// Index of its training run among this kind's contestants (0 for the only one).
    pub run: usize,
    /// Parameter vector.
    pub params: Vec<f64>,
    /// Source of the parameters (a weights file, or "preset").
    pub source: String,
    /// The optimiser seed of its training run (from the weights' provenance), if trained.
    pub training_seed: Option<u64>,
}

/// What to evaluate.
#[derive(Debug, Clone)]
pub struct EvalSpec {
    /// Controllers, in report order.
    pub contestants: Vec<Contestant>,
    /// Every terrain some scenario walks (each with the plan of its nominal version).
    pub terrains: Vec<Terrain>,
    /// Scenarios; every controller runs the same episodes.
    pub scenarios: Vec<ScenarioRun>,
    /// Seed of episode 0; episode `k` uses `first_seed + k` for its initial pose and variation.
    pub first_seed: u64,
    /// Episode settings.
    pub config: EpisodeConfig,
}

impl EvalSpec {
    /// All seeds the episodes use, `first_seed ..= first_seed + (most episodes) − 1`.
    pub fn seeds(&self) -> Result<std::ops::RangeInclusive<u64>, EvalError> {
        let most = self.scenarios.iter().map(|s| s.episodes).max().unwrap_or(0);
        if self.scenarios.iter().any(|s| s.episodes == 0) || most == 0 {
            return Err(EvalError::NoEpisodes);
        }
        let last = self
            .first_seed
            .checked_add(most - 1)
            .ok_or(EvalError::SeedRange { first: self.first_seed, episodes: most })?;
        Ok(self.first_seed..=last)
    }

    /// The controllers in report order, each once however many training runs it has.
    pub fn kinds(&self) -> Vec<ControllerKind> {
        let mut kinds = Vec::new();
        for c in &self.contestants {
            if !kinds.contains(&c.kind) {
                kinds.push(c.kind);
            }
        }
        kinds
    }

    /// Number of training runs of `kind` under evaluation.
    pub fn runs_of(&self, kind: ControllerKind) -> u64 {
        self.contestants.iter().filter(|c| c.kind == kind).count() as u64
    }

    /// Number of episodes in all.
    pub fn total_episodes(&self) -> u64 {
        let per_controller: u64 = self.scenarios.iter().map(|s| s.episodes * s.terrains.len() as u64).sum();
        per_controller * self.contestants.len() as u64
    }
}

/// A scenario with its episodes per terrain and the terrains it walks.
#[derive(Debug, Clone)]
pub struct ScenarioRun {
    /// The scenario.
    pub scenario: Scenario,
    /// Episodes per (terrain, controller).
    pub episodes: u64,
    /// Indices into [`EvalSpec::terrains`].
    pub terrains: Vec<usize>,
}

/// One episode's outcome, a row of `evaluation.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// Controller name.
    pub controller: String,
    /// The controller's training run ([`Contestant::run`]).
    pub run: usize,
    /// Terrain name.
    pub terrain: String,
    /// Scenario name.
    pub scenario: String,
    /// Episode index within the cell.
    pub episode: u64,
    /// Its seed.
    pub seed: u64,
    /// The drawn conditions.
    pub variation: Variation,
    /// Cut short by an interrupt (not counted in the statistics).
    pub interrupted: bool,
    /// The episode's metrics.
    pub metrics: EpisodeMetrics,
}

/// Runs every episode of `spec` on `model`, calling `done` after each; rows come back ordered by
/// scenario, terrain, episode, controller whatever the thread count. Episodes not started when
/// `stop` is set are left out; the one cut short is marked `interrupted`.
pub fn run(
    model: &Model,
    spec: &EvalSpec,
    stop: Option<&AtomicBool>,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<EpisodeRow>, EvalError> {
    spec.seeds()?;
    let plans: Vec<GaitPlan> = spec
        .terrains
        .iter()
        .map(|t| {
            plan(t, &GaitParams::default(), &LegGeometry::default())
                .map_err(|source| EvalError::Plan { terrain: t.name.clone(), source })
        })
        .collect::<Result<_, _>>()?;
    let effort: Vec<f64> = model.joints.iter().map(|j| j.limits.effort).collect();
    let jobs: Vec<(usize, usize, u64)> = spec
        .scenarios
        .iter()
        .enumerate()
        .flat_map(|(s, run)| {
            run.terrains.iter().flat_map(move |&t| (0..run.episodes).map(move |k| (t, s, spec.first_seed + k)))
        })
        .collect();
    let per_job: Vec<Result<Vec<EpisodeRow>, EvalError>> = jobs
        .into_par_iter()
        .map(|(ti, si, seed)| {
            let (terrain, scenario, gait) = (&spec.terrains[ti], &spec.scenarios[si].scenario, &plans[ti]);
            let variation = Variation::draw(scenario, model, seed - spec.first_seed, seed);
            let plant_model = variation.plant_model(model);
            let plant_terrain = variation.plant_terrain(terrain);
            let config = variation.plant_config(&spec.config, terrain, spec.config.duration.unwrap_or(gait.duration()));
            let mut rows = Vec::with_capacity(spec.contestants.len());
            for c in &spec.contestants {
                if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                    break;
                }
                let mut controller =
                    c.kind.build(&c.params, &effort).map_err(|e| EvalError::Controller(e.to_string()))?;
                let metrics = Episode::new(&plant_model, &plant_terrain, gait, &config)
                    .and_then(|ep| ep.run(controller.as_mut(), Some(seed), &mut (), stop))
                    .map_err(|e| EvalError::Episode {
                        controller: c.kind.name().into(),
                        terrain: terrain.name.clone(),
                        scenario: scenario.name.clone(),
                        seed,
                        reason: e.to_string(),
                    })?;
                let cut = metrics.interrupted;
                rows.push(EpisodeRow {
                    controller: c.kind.name().into(),
                    run: c.run,
                    terrain: terrain.name.clone(),
                    scenario: scenario.name.clone(),
                    episode: seed - spec.first_seed,
                    seed,
                    variation: variation.clone(),
                    interrupted: cut,
                    metrics,
                });
                done();
            }
            Ok(rows)
        })
        .collect();
    let mut rows = Vec::new();
    for r in per_job {
        rows.extend(r?);
    }
    Ok(rows)
}
