//! Running the episodes of an evaluation.

use crate::servo::Servo;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::EvalError;
use crate::control::params::ControllerKind;
use crate::gait::GaitPlan;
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
    /// The robot's servos, joint order (the varied robot of a scenario keeps them).
    pub servos: Vec<Servo>,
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

/// A block of episodes of one cell: episodes `first .. first + count` of contestant
/// `contestant` on terrain `terrain` under scenario `scenario` (indices into the [`EvalSpec`]).
/// The unit of work a sharded evaluation computes and stores.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Block {
    /// Index into [`EvalSpec::scenarios`].
    pub scenario: usize,
    /// Index into [`EvalSpec::terrains`].
    pub terrain: usize,
    /// Index into [`EvalSpec::contestants`].
    pub contestant: usize,
    /// First episode index.
    pub first: u64,
    /// Episodes in the block.
    pub count: u64,
}

impl EvalSpec {
    /// Every episode cut into blocks of at most `size` episodes, in canonical order: scenario,
    /// terrain (the scenario's order), block, contestant — the order rows come back in.
    pub fn blocks(&self, size: u64) -> Vec<Block> {
        let size = size.max(1);
        let mut out = Vec::new();
        for (scenario, run) in self.scenarios.iter().enumerate() {
            for &terrain in &run.terrains {
                for first in (0..run.episodes).step_by(size as usize) {
                    let count = size.min(run.episodes - first);
                    for contestant in 0..self.contestants.len() {
                        out.push(Block { scenario, terrain, contestant, first, count });
                    }
                }
            }
        }
        out
    }

    /// The gait plan of each terrain for `model` (nominal model and terrain), in
    /// [`EvalSpec::terrains`]' order.
    pub fn plans(&self, model: &Model) -> Result<Vec<GaitPlan>, EvalError> {
        let walker = crate::robot::Walker::find(model).map_err(|e| EvalError::Controller(e.to_string()))?;
        self.terrains
            .iter()
            .map(|t| walker.plan(model, t).map_err(|source| EvalError::Plan { terrain: t.name.clone(), source }))
            .collect()
    }
}

/// Runs the episodes of `block` (in parallel, returned in episode order whatever the thread
/// count) on `model`, with `plans` from [`EvalSpec::plans`]; calls `done` after each. Episodes
/// not started when `stop` is set are left out; the ones cut short are marked `interrupted`.
pub fn run_block(
    model: &Model,
    spec: &EvalSpec,
    plans: &[GaitPlan],
    block: &Block,
    stop: Option<&AtomicBool>,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<EpisodeRow>, EvalError> {
    let (terrain, scenario, gait) =
        (&spec.terrains[block.terrain], &spec.scenarios[block.scenario].scenario, &plans[block.terrain]);
    let c = &spec.contestants[block.contestant];
    let effort = crate::robot::layout::controller_efforts(model);
    let rows: Vec<Option<Result<EpisodeRow, EvalError>>> = (block.first..block.first + block.count)
        .into_par_iter()
        .map(|episode| {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return None;
            }
            let seed = spec.first_seed + episode;
            let variation = Variation::draw(scenario, model, episode, seed);
            let plant_model = variation.plant_model(model);
            let plant_terrain = variation.plant_terrain(terrain);
            let config = variation.plant_config(&spec.config, terrain, spec.config.duration.unwrap_or(gait.duration()));
            let row = c
                .kind
                .build(&c.params, &effort)
                .map_err(|e| EvalError::Controller(e.to_string()))
                .and_then(|mut controller| {
                    Episode::new(&plant_model, &plant_terrain, gait, &config)
                        .map(|ep| ep.with_servos(spec.servos.clone()))
                        .and_then(|ep| ep.run(controller.as_mut(), Some(seed), &mut (), stop))
                        .map_err(|e| EvalError::Episode {
                            controller: c.kind.name().into(),
                            terrain: terrain.name.clone(),
                            scenario: scenario.name.clone(),
                            seed,
                            reason: e.to_string(),
                        })
                })
                .map(|metrics| EpisodeRow {
                    controller: c.kind.name().into(),
                    run: c.run,
                    terrain: terrain.name.clone(),
                    scenario: scenario.name.clone(),
                    episode,
                    seed,
                    variation,
                    interrupted: metrics.interrupted,
                    metrics,
                });
            done();
            Some(row)
        })
        .collect();
    rows.into_iter().flatten().collect()
}

/// `rows` of blocks in canonical order ([`EvalSpec::blocks`]) rearranged into the evaluation's
/// row order: scenario, terrain, episode, contestant (paired rows side by side).
pub fn in_row_order(spec: &EvalSpec, blocks: &[Block], rows: Vec<Vec<EpisodeRow>>) -> Vec<EpisodeRow> {
    let mut keyed: Vec<((usize, usize, u64, usize), EpisodeRow)> = blocks
        .iter()
        .zip(rows)
        .flat_map(|(b, rows)| {
            let position = spec.scenarios[b.scenario].terrains.iter().position(|&t| t == b.terrain).unwrap_or(0);
            rows.into_iter().map(move |r| ((b.scenario, position, r.episode, b.contestant), r))
        })
        .collect();
    keyed.sort_by_key(|(k, _)| *k);
    keyed.into_iter().map(|(_, r)| r).collect()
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
    let plans = spec.plans(model)?;
    let blocks = spec.blocks(u64::MAX);
    let rows = blocks.iter().map(|b| run_block(model, spec, &plans, b, stop, done)).collect::<Result<Vec<_>, _>>()?;
    Ok(in_row_order(spec, &blocks, rows))
}
