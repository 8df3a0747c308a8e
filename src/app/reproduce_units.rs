//! `reproduce` as batch units: the optimiser runs of its comparison, one unit per terrain
//! walking both contestants with the shipped weights (metrics, figure traces, recording), and
//! the blocks of episodes of the held-out evaluation that decides the controller claims (the
//! units of `evaluate --preset P`).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::compare::{contestant_params, CONTESTANTS};
use super::evaluate::EvaluateOptions;
use super::evaluate_units::{EpisodeBlock, EvaluatePlan};
use super::inputs::{load_terrain_for, PlantChoice, TERRAINS};
use super::interrupt::Interrupted;
use super::optimizer_runs::{plant_of, OptimizerRuns};
use super::optimizers::Preset;
use super::robot::RobotSource;
use super::simulate::{episode, open_recording, plan_for, RECORD_EVERY};
use crate::batch::{Experiment, Pending, Plan, UnitId};
use crate::model::Model;
use crate::plot::Trace;
use crate::record::Sink;
use crate::sim::{Episode, EpisodeMetrics};
use crate::train::RunOutcome;

/// The artifact role of a walk's recording.
pub const RECORDING: &str = "rrd";

/// Both contestants' episodes on one terrain.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct WalkOutcome {
    /// The terrain's name.
    pub terrain: String,
    /// One episode per contestant, in [`CONTESTANTS`] order.
    pub episodes: Vec<EpisodeMetrics>,
    /// Their traces for the figures, same order.
    pub traces: Vec<Trace>,
}

/// What a unit of `reproduce` computed.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReproduceOutcome {
    /// An optimiser run.
    Run(RunOutcome),
    /// A terrain's walks.
    Walk(WalkOutcome),
    /// A block of the evaluation's episodes.
    Episodes(EpisodeBlock),
}

/// Every unit of `reproduce`: the comparison's runs, the walks in the paper's terrain order,
/// then the evaluation's blocks.
pub struct ReproducePlan {
    experiment: Experiment,
    runs: OptimizerRuns,
    evaluation: EvaluatePlan,
    units: Vec<UnitId>,
    model: Model,
    params: Vec<Vec<f64>>,
    live: Option<Sink>,
    plant: PlantChoice,
}

impl ReproducePlan {
    /// The robot the study runs on.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The plan of `reproduce --preset P --seed S` on `robot`; `live` streams the walks to a
    /// viewer instead of recording them into unit files.
    pub fn new(
        preset: Preset,
        seed: u64,
        live: Option<Sink>,
        plant: PlantChoice,
        robot: &RobotSource,
        weights: &[(String, PathBuf)],
    ) -> Result<Self> {
        let runs = OptimizerRuns::new("reproduce", preset, None, seed, plant, robot)?;
        // `evaluate --preset P --weights …` exactly: its seeds, controllers, training runs and
        // scenarios, the weights files made absolute as it records them.
        let weights: Vec<(String, PathBuf)> =
            weights.iter().map(|(c, p)| (c.clone(), std::path::absolute(p).unwrap_or_else(|_| p.clone()))).collect();
        let options =
            EvaluateOptions { preset, plant, robot: robot.clone(), weights: weights.clone(), ..Default::default() };
        let evaluation = EvaluatePlan::new("reproduce", &options)?;
        let mut units = runs.units().to_vec();
        for (name, _) in TERRAINS {
            units.push(UnitId::new(format!("walk-{name}"))?);
        }
        units.extend_from_slice(evaluation.units());
        let mut experiment = runs.experiment().clone();
        let e = evaluation.experiment();
        let settings = serde_json::json!({ "seed": e.seed, "settings": e.settings });
        experiment.settings.insert("evaluation".to_owned(), settings);
        let model = evaluation.model().clone();
        let params = contestant_params(&weights, robot, &model)?;
        Ok(ReproducePlan { experiment, runs, evaluation, units, model, params, live, plant })
    }

    /// The plan of a stored experiment (for `gaitlab merge`).
    pub fn of(experiment: &Experiment) -> Result<Self> {
        let robot = RobotSource::of_experiment(experiment)?;
        let weights = match experiment.settings.get("evaluation").and_then(|e| e["settings"].get("weights")) {
            Some(w) => {
                serde_json::from_value(w.clone()).with_context(|| format!("experiment `{experiment}`: `weights`"))?
            }
            None => Vec::new(),
        };
        Self::new(experiment.preset.parse()?, experiment.seed, None, plant_of(experiment)?, &robot, &weights)
    }

    /// The comparison half.
    pub fn runs(&self) -> &OptimizerRuns {
        &self.runs
    }

    /// The evaluation that decides the controller claims.
    pub fn evaluation(&self) -> &EvaluatePlan {
        &self.evaluation
    }

    /// Seconds of one core for each unit: an optimiser run's evaluations timed, the
    /// evaluation's blocks as [`EvaluatePlan::unit_seconds`] says; the walks take seconds and
    /// count as none.
    pub fn unit_seconds(&self) -> Result<Vec<f64>> {
        let runs = self.runs.unit_seconds();
        let blocks = self.evaluation.unit_seconds()?;
        let mut seconds = vec![0.0; self.units.len()];
        // The runs come first in the canonical order, then the walks, then the blocks.
        seconds[..runs.len()].copy_from_slice(&runs);
        let first = self.units.len() - blocks.len();
        seconds[first..].copy_from_slice(&blocks);
        Ok(seconds)
    }

    /// Walks `terrain` with both contestants, recording into `sink`.
    fn walk(&self, name: &str, sink: &Sink) -> Result<WalkOutcome> {
        let terrain = load_terrain_for(Path::new(name), &self.model)?;
        let plan = plan_for(&terrain, &self.model)?;
        let mut rec = open_recording(sink, &format!("reproduce {name}"), &self.model, &terrain, &CONTESTANTS)?;
        let (mut episodes, mut traces) = (Vec::new(), Vec::new());
        for (&kind, x) in CONTESTANTS.iter().zip(&self.params) {
            let mut trace = Trace::new(&self.model, RECORD_EVERY)?;
            let ep = Episode::new(&self.model, &terrain, &plan, &self.plant.config(None))?
                .with_servos(self.evaluation.spec().servos.clone());
            let m = episode(&ep, kind, x, None, Some(&mut rec), true, Some(&mut trace))?;
            let cut = m.interrupted;
            episodes.push(m);
            traces.push(trace);
            if cut {
                rec.finish()?;
                return Err(Interrupted(format!("the walks on `{name}` cut short")).into());
            }
        }
        rec.finish()?;
        Ok(WalkOutcome { terrain: terrain.name, episodes, traces })
    }
}

impl Plan for ReproducePlan {
    type Outcome = ReproduceOutcome;
    type Error = anyhow::Error;

    fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    fn units(&self) -> &[UnitId] {
        &self.units
    }

    fn run(&self, unit: &UnitId, work: &mut Pending<'_>) -> Result<ReproduceOutcome> {
        if self.runs.has(unit) {
            return Ok(ReproduceOutcome::Run(self.runs.run(unit, work)?));
        }
        if self.evaluation.has(unit) {
            return Ok(ReproduceOutcome::Episodes(self.evaluation.run(unit, work)?));
        }
        let name = unit.as_str().strip_prefix("walk-").with_context(|| format!("no unit `{unit}` in reproduce"))?;
        let sink = self.live.clone().unwrap_or_else(|| Sink::File(work.artifact(RECORDING)));
        Ok(ReproduceOutcome::Walk(self.walk(name, &sink)?))
    }

    fn check(&self, unit: &UnitId, outcome: &ReproduceOutcome) -> std::result::Result<(), String> {
        match outcome {
            ReproduceOutcome::Run(o) if self.runs.has(unit) => self.runs.check(unit, o),
            ReproduceOutcome::Episodes(b) if self.evaluation.has(unit) => self.evaluation.check(unit, b),
            ReproduceOutcome::Walk(_) if unit.as_str().starts_with("walk-") => Ok(()),
            _ => Err("its outcome is of another kind of unit".into()),
        }
    }
}
