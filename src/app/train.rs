//! `gaitlab train`: one optimiser trains one controller; the weights file says how.

use std::path::PathBuf;

use anyhow::{anyhow, bail, Context, Result};

use super::inputs::{controller_kind, duration, given_once, load_terrain_for, PlantChoice};
use super::interrupt::{interrupt_flag, Interrupted};
use super::output::check_writable;
use super::progress::bar;
use super::robot::RobotSource;
use super::simulate::plan_for;
use crate::control::params::{ControllerKind, ParamFile, Provenance};
use crate::gait::GaitPlan;
use crate::model::Model;
use crate::optim::{run_until, Bounds, Budget, OptimError, OptimizerKind};
use crate::servo::Servo;
use crate::terrain::Terrain;
use crate::train::cost::TRAINING_SEED;
use crate::train::{Fingerprint, TrainingCost, TrainingSetting};

/// Options of `gaitlab train`.
#[derive(Clone, Debug)]
pub struct TrainOptions {
    /// Controller to train (`anffopid`, `mciwo-nn`, `pid`).
    pub controller: String,
    /// Optimiser (`isma`, `sma`, `pso`, `ga`, `mciwo`, `cmaes`).
    pub optimizer: String,
    /// Terrains of the cost (files or built-in names); empty = all three.
    pub terrains: Vec<PathBuf>,
    /// Population size.
    pub population: usize,
    /// Iterations.
    pub iterations: usize,
    /// Seed of the optimiser.
    pub seed: u64,
    /// Shortens every training episode to this many seconds (default: the whole walk).
    pub duration: Option<f64>,
    /// Weights file to write.
    pub out: PathBuf,
    /// The command line, recorded in the weights file.
    pub command: String,
    /// Plant and stabiliser of the training episodes.
    pub plant: PlantChoice,
    /// The robot (default: the shipped biped).
    pub robot: RobotSource,
}

/// The robot, terrains and plans of a training cost, loaded once.
pub struct Walks {
    /// The robot.
    pub model: Model,
    /// Terrains and their plans.
    pub walks: Vec<(Terrain, GaitPlan)>,
    /// The robot's servos ([`RobotSource::servos`]).
    pub servos: Vec<Servo>,
}

impl Walks {
    /// The shipped biped's walks on the terrains (empty = all three shipped ones).
    pub fn load(terrains: &[PathBuf]) -> Result<Walks> {
        Self::load_for(terrains, &RobotSource::biped(), PlantChoice::default())
    }

    /// Loads the robot (refusing one the gait cannot walk yet, before anything else) and its
    /// servos for `plant`, and the terrains (empty = all three shipped ones), and plans them.
    pub fn load_for(terrains: &[PathBuf], robot: &RobotSource, plant: PlantChoice) -> Result<Walks> {
        let model = robot.load_walking()?;
        let servos = robot.plant_servos(&model, plant)?;
        let names: Vec<PathBuf> = if terrains.is_empty() {
            super::inputs::TERRAINS.iter().map(|(n, _)| PathBuf::from(n)).collect()
        } else {
            terrains.to_vec()
        };
        let walks = names
            .iter()
            .map(|p| {
                let t = load_terrain_for(p, &model)?;
                let plan = plan_for(&t, &model)?;
                Ok((t, plan))
            })
            .collect::<Result<Vec<_>>>()?;
        given_once("--terrain", walks.iter().map(|(t, _): &(Terrain, _)| t.name.as_str()))?;
        Ok(Walks { model, walks, servos })
    }

    /// The fingerprint of training `kind` on these walks ([`Fingerprint`]), `robot` being the
    /// robot they were loaded for, each episode `duration` s long (default: the whole walk) on
    /// `plant`.
    pub fn fingerprint(
        &self,
        robot: &RobotSource,
        kind: ControllerKind,
        duration: Option<f64>,
        plant: PlantChoice,
    ) -> Result<Fingerprint> {
        let digest = robot.content_sha256(&self.model)?;
        let config = plant.config(duration);
        let setting = TrainingSetting {
            robot_digest: &digest,
            model: &self.model,
            servos: &self.servos,
            walks: self.walks.iter().map(|(t, p)| (t, p)).collect(),
            config: &config,
            kind,
        };
        Ok(Fingerprint::of(&setting)?)
    }

    /// The cost of `kind` over these walks, each episode `duration` s long (default: the whole
    /// walk) on `plant`.
    pub fn cost(&self, kind: ControllerKind, duration: Option<f64>, plant: PlantChoice) -> TrainingCost<'_> {
        let walks = self.walks.iter().map(|(t, p)| (t, p)).collect();
        TrainingCost::new(&self.model, &self.servos, walks, kind, plant.config(duration))
    }
}

/// Checks a budget from the command line for a search space of `dim` dimensions against the
/// optimisers' limits ([`Budget::check`]) before any work, the error naming the options;
/// `dim_option` is the option that set `dim` (`--dim`), `None` when the controller fixes it.
pub fn budget(population: usize, iterations: usize, dim: usize, dim_option: Option<&str>) -> Result<Budget> {
    let budget = Budget { population, iterations };
    budget.check(dim).map_err(|e| {
        let options = match (&e, dim_option) {
            (OptimError::ZeroPopulation, _) | (OptimError::TooManyValues { .. }, None) => "--population".to_owned(),
            (OptimError::ZeroIterations, _) => "--iterations".to_owned(),
            (OptimError::TooManyValues { .. }, Some(d)) => format!("--population × {d}"),
            (OptimError::TooManyDimensions { .. }, Some(d)) => d.to_owned(),
            _ => "--population × --iterations".to_owned(),
        };
        anyhow!("{options}: {e}")
    })?;
    Ok(budget)
}

/// The terrain arguments of a training run, files made absolute, when one of them is a file
/// (not a built-in name); `None` when every one is a built-in terrain.
fn terrain_files(terrains: &[PathBuf]) -> Option<Vec<String>> {
    let builtin = |p: &PathBuf| {
        let name = p.to_string_lossy();
        super::inputs::TERRAINS.iter().chain(&super::inputs::UNSEEN_TERRAINS).any(|(n, _)| *n == name)
    };
    let file = |p: &PathBuf| !builtin(p) && p.exists();
    terrains.iter().any(file).then(|| {
        terrains
            .iter()
            .map(|p| match file(p) {
                true => std::path::absolute(p).unwrap_or_else(|_| p.clone()).display().to_string(),
                false => p.display().to_string(),
            })
            .collect()
    })
}

/// The version of the code: the crate version and the git commit it was built from
/// (`-dirty` when the tree had uncommitted changes), recorded in every weights file.
pub const CODE_VERSION: &str =
    concat!("gaitlab ", env!("CARGO_PKG_VERSION"), " (git ", env!("GAITLAB_GIT_COMMIT"), ")");

/// `gaitlab train`. Ctrl-C stops it after the iteration in flight: the best weights so far
/// are written with `interrupted` in their provenance, and it fails with [`Interrupted`].
pub fn train(o: &TrainOptions) -> Result<()> {
    let stop = interrupt_flag()?;
    let kind = controller_kind(&o.controller)?;
    let optimizer: OptimizerKind = o.optimizer.parse()?;
    let budget = budget(o.population, o.iterations, kind.param_count(), None)?;
    if let Some(d) = o.duration {
        duration("--duration", d, o.plant.config(None).dt)?;
    }
    check_writable(&o.out)?;
    let walks = Walks::load_for(&o.terrains, &o.robot, o.plant)?;
    let fingerprint = walks.fingerprint(&o.robot, kind, o.duration, o.plant)?;
    let cost = walks.cost(kind, o.duration, o.plant);
    let space = kind.search_space();
    let b = space.search_box();
    let bounds = Bounds::new(b.lower, b.upper)?;
    let pb = bar(budget.iterations as u64, &format!("{} {}", optimizer.name(), kind.name()), "iterations");
    let progress = |it: usize, best: f64| {
        pb.set_position(it as u64 + 1);
        pb.set_message(format!("best {best:.4}"));
    };
    let objective = |z: &[f64]| cost.cost(&space.params(z));
    let stop_if = || stop.load(std::sync::atomic::Ordering::Relaxed) || cost.failed();
    let res = run_until(optimizer, &objective, &bounds, budget, o.seed, Some(&progress), &stop_if)?;
    pb.finish_and_clear();
    if let Some(e) = cost.failure() {
        bail!("training stopped: {e}");
    }
    let done = res.best_per_iteration.len();
    let best = space.params(&res.best_x);
    // After Ctrl-C nothing more is simulated: the weights are not re-checked for falls.
    let cut = stop.load(std::sync::atomic::Ordering::Relaxed);
    let episodes = if cut { Vec::new() } else { cost.episodes(&best)? };
    let mut extra: std::collections::BTreeMap<String, serde_json::Value> = [
        ("population".to_string(), serde_json::json!(budget.population)),
        ("iterations".to_string(), serde_json::json!(budget.iterations)),
        (
            "terrains".to_string(),
            serde_json::json!(walks.walks.iter().map(|(t, _)| t.name.clone()).collect::<Vec<_>>()),
        ),
        // The episodes J(θ) was computed on: one per terrain, unperturbed (seed null), so that
        // evaluations on seeds 0, 1, … never reuse a training episode.
        (
            "training_episodes".to_string(),
            serde_json::json!(walks
                .walks
                .iter()
                .map(|(t, _)| serde_json::json!({ "terrain": t.name, "seed": TRAINING_SEED }))
                .collect::<Vec<_>>()),
        ),
    ]
    .into_iter()
    .chain(o.plant.provenance())
    // The robot trained on, when it is not the shipped biped (whose weights files stay as
    // they were): its URDF and the digest of its files.
    .chain(o.robot.settings(&walks.model)?)
    .collect();
    // What `weights_check` rebuilds the setting from: the duration, and terrains given as files
    // (their names alone would not find them again).
    if let Some(d) = o.duration {
        extra.insert(super::weights_check::DURATION_KEY.into(), serde_json::json!(d));
    }
    if let Some(files) = terrain_files(&o.terrains) {
        extra.insert(super::weights_check::TERRAIN_FILES_KEY.into(), serde_json::json!(files));
    }
    extra.insert(super::weights_check::FINGERPRINT_KEY.into(), serde_json::to_value(&fingerprint)?);
    if res.stopped {
        extra.insert("interrupted".into(), serde_json::json!(true));
        extra.insert("iterations_completed".into(), serde_json::json!(done));
    }
    if !cut {
        extra.insert("falls".into(), serde_json::json!(episodes.iter().filter(|m| m.fell).count()));
    }
    let provenance = Provenance {
        optimiser: Some(optimizer.name().to_string()),
        seed: Some(o.seed),
        budget: Some((budget.population * budget.iterations) as u64),
        cost: Some(res.best_cost),
        code_version: Some(CODE_VERSION.to_string()),
        command: Some(o.command.clone()),
        extra,
    };
    ParamFile { controller: kind, values: best, provenance }
        .save(&o.out)
        .with_context(|| format!("saving {}", o.out.display()))?;
    if cut {
        return Err(Interrupted(format!(
            "training stopped after {done} of {} iterations; the best weights so far (cost {:.4}) are in {}{}",
            budget.iterations,
            res.best_cost,
            o.out.display(),
            if res.stopped { ", marked interrupted" } else { " (its budget was spent; falls not re-checked)" }
        ))
        .into());
    }
    println!(
        "best cost {:.4} after {}; weights written to {}",
        res.best_cost,
        super::output::count(res.evaluations.len() as u64, "evaluation"),
        o.out.display()
    );
    for m in &episodes {
        println!(
            "  {:<12} {}  RMS leg error {:.4} rad, mean |τ| legs {:.3} N·m, {} of {} footsteps",
            m.terrain,
            if m.fell { "FELL " } else { "walks" },
            m.rms_leg_error_rad,
            m.mean_abs_leg_torque_nm,
            m.footsteps_completed,
            m.footsteps_planned
        );
    }
    Ok(())
}
