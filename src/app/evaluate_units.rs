//! The held-out evaluation as batch units: one unit per block of at most [`BLOCK`] episodes of
//! one cell (contestant × terrain × scenario), shared by `evaluate` and by `reproduce`.
//!
//! A unit is a pure function of the experiment and its id: episode `k` of a scenario draws its
//! variation from the seed `first_seed + k` alone, so a block gives the same rows whichever
//! shard, thread count or process computes it, and the assembled evaluation is the same as one
//! process's.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::evaluate::EvaluateOptions;
use super::inputs::{
    controller_kind, given_once, load_terrain_for, shipped_runs, MORE_TRAINING_RUNS, TERRAINS, UNSEEN_TERRAINS, WEIGHTS,
};
use super::interrupt::{interrupted, Interrupted};
use super::optimizer_runs::plant_of;
use super::optimizers::Preset;
use super::robot::RobotSource;
use super::simulate::plan_for;
use super::weights_check::WeightsCheck;
use crate::batch::{Experiment, Pending, Plan, UnitId};
use crate::control::params::{ControllerKind, ParamFile};
use crate::eval::{run_block, Block, Contestant, EpisodeRow, EvalError, EvalSpec, ScenarioRun};
use crate::gait::GaitPlan;
use crate::model::Model;
use crate::scenario::{Family, Scenario, SHIPPED};
use crate::sim::Episode;
use crate::terrain::Terrain;

/// Episodes per unit at most: a unit of the default preset takes about a second of one core,
/// small enough that a kill loses little, large enough that the unit files stay few (≈ 650).
pub const BLOCK: u64 = 10;

/// What a unit holds: its episodes, in episode order.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EpisodeBlock {
    /// One row per episode.
    pub rows: Vec<EpisodeRow>,
}

/// Episodes per cell of `scenario` for `preset`: nominal episodes are cheapest and carry the
/// paper's claims, so they get the most.
/// A push curve needs several episodes at each (direction, impulse): the default preset gives
/// each of the shipped scenario's 20 combinations 5 episodes per terrain.
pub fn episodes_for(preset: Preset, scenario: &Scenario) -> u64 {
    match (preset, &scenario.family) {
        (Preset::Quick, Family::Nominal) => 4,
        (Preset::Quick, Family::Push { .. }) => 8,
        (Preset::Quick, _) => 2,
        (Preset::Default, Family::Nominal) => 30,
        (Preset::Default, Family::Push { .. }) => 100,
        (Preset::Default, _) => 10,
        (Preset::Paper, Family::Nominal) => 100,
        (Preset::Paper, Family::Push { .. }) => 300,
        (Preset::Paper, _) => 30,
    }
}

/// Initial-pose seeds of the training episodes, from a weights file's provenance: the seeds of
/// its `training_episodes` (what `gaitlab train` writes; `null` is the unperturbed pose, which
/// no evaluation episode uses) and any `training_seeds` list (weights trained elsewhere).
fn training_seeds(file: &ParamFile) -> Vec<u64> {
    let extra = &file.provenance.extra;
    let listed = extra.get("training_seeds").and_then(|v| v.as_array()).into_iter().flatten();
    let episodes = extra.get("training_episodes").and_then(|v| v.as_array()).into_iter().flatten();
    listed.chain(episodes.filter_map(|e| e.get("seed"))).filter_map(|s| s.as_u64()).collect()
}

/// Shipped training runs per trained controller.
const SHIPPED_RUNS: usize = 1 + MORE_TRAINING_RUNS.len() / WEIGHTS.len();

/// Training runs per trained controller for `preset`: the quick preset checks the shipped
/// default only; the others follow every shipped training run.
fn runs_for(preset: Preset) -> usize {
    match preset {
        Preset::Quick => 1,
        Preset::Default | Preset::Paper => SHIPPED_RUNS,
    }
}

/// The evaluated controllers' names: `o.controllers`, or PID, ANFFOPID and MCIWO-NN.
fn controller_names(o: &EvaluateOptions) -> Vec<String> {
    if o.controllers.is_empty() {
        vec!["pid".into(), "anffopid".into(), "mciwo-nn".into()]
    } else {
        o.controllers.clone()
    }
}

/// The controllers to evaluate with their parameters (a trained controller once per training
/// run: the `--weights` file, else the shipped runs), refusing seeds that overlap training;
/// with the digest of every weights file read and each file's fingerprint check.
fn contestants(
    o: &EvaluateOptions,
    names: &[String],
    runs: usize,
    seeds: &std::ops::RangeInclusive<u64>,
    model: &Model,
) -> Result<(Vec<Contestant>, String, Vec<WeightsCheck>)> {
    for (name, _) in &o.weights {
        if !names.iter().any(|n| n == name) {
            bail!("--weights {name}=…: `{name}` is not one of the evaluated controllers ({})", names.join(", "));
        }
    }
    if !(1..=SHIPPED_RUNS).contains(&runs) {
        bail!("--training-runs must be 1 to {SHIPPED_RUNS} (the shipped training runs), got {runs}");
    }
    let shipped = |name: &String| {
        !o.weights.iter().any(|(n, _)| n == name) && controller_kind(name).is_ok_and(|k| !shipped_runs(k).is_empty())
    };
    if o.training_runs.is_some() && !names.iter().any(shipped) {
        bail!("--training-runs does nothing here: no evaluated controller uses the shipped trained weights");
    }
    let mut digest = Sha256::new();
    let (mut out, mut checks) = (Vec::new(), Vec::new());
    for name in names {
        let kind = controller_kind(name)?;
        let texts: Vec<(String, String)> = match o.weights.iter().find(|(n, _)| n == name) {
            Some((_, p)) => {
                let text = std::fs::read_to_string(p).with_context(|| format!("cannot read `{}`", p.display()))?;
                vec![(p.display().to_string(), text)]
            }
            None => shipped_runs(kind).into_iter().take(runs).map(|(p, t)| (p.to_string(), t.to_string())).collect(),
        };
        if texts.is_empty() {
            out.push(Contestant { kind, run: 0, params: kind.preset(), source: "preset".into(), training_seed: None });
        }
        for (run, (source, text)) in texts.into_iter().enumerate() {
            let p = Path::new(&source);
            let file = ParamFile::parse(p, &text)?.expecting(p, kind)?;
            o.robot.check_weights(model, kind, p, &file.provenance)?;
            checks.push(super::weights_check::check(&source, &file));
            if let Some(seed) = training_seeds(&file).into_iter().find(|s| seeds.contains(s)) {
                return Err(EvalError::SeedOverlap {
                    controller: kind.name().into(),
                    file: source,
                    seed,
                    first: *seeds.start(),
                    last: *seeds.end(),
                }
                .into());
            }
            digest.update(format!("{}\0{text}\0", kind.name()));
            let training_seed = file.provenance.seed;
            out.push(Contestant { kind, run, params: file.values, source, training_seed });
        }
    }
    Ok((out, hex(digest), checks))
}

/// The first 16 hex digits of a SHA-256: enough to tell two inputs apart, short enough for
/// the one-line errors that print an experiment.
fn hex(digest: Sha256) -> String {
    digest.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// `o` with its files (terrains, scenarios and weights given as paths) made absolute; shipped
/// names stay names. The experiment records them, and `merge`, `--resume` or a Slurm task run
/// from another folder must read the same files: relative, they were looked for there.
pub(crate) fn anchored(o: &EvaluateOptions) -> Result<EvaluateOptions> {
    let absolute = |p: &Path| std::path::absolute(p).with_context(|| format!("cannot resolve `{}`", p.display()));
    let shipped_terrain = |p: &Path| TERRAINS.iter().chain(&UNSEEN_TERRAINS).any(|(n, _)| Path::new(n) == p);
    let mut a = o.clone();
    for t in a.terrains.iter_mut().filter(|t| !shipped_terrain(t) && t.exists()) {
        *t = absolute(t)?;
    }
    for s in a.scenarios.iter_mut().filter(|s| !SHIPPED.iter().any(|(n, _)| n == s) && Path::new(s).exists()) {
        *s = absolute(Path::new(s))?.display().to_string();
    }
    for (_, w) in &mut a.weights {
        *w = absolute(w)?;
    }
    Ok(a)
}

/// Every unit of an evaluation: its experiment, spec, and the blocks behind the unit ids.
pub struct EvaluatePlan {
    experiment: Experiment,
    preset: Preset,
    model: Model,
    spec: EvalSpec,
    plans: Vec<GaitPlan>,
    units: Vec<UnitId>,
    blocks: Vec<Block>,
    weights_checks: Vec<WeightsCheck>,
}

impl EvaluatePlan {
    /// The plan of `o` as units of `command` (`evaluate`, or `reproduce` for its evaluation
    /// half). Checks every input (names, files, seed overlap, the terrains' gait plans) first,
    /// so that bad input fails before any file is written.
    pub fn new(command: &str, o: &EvaluateOptions) -> Result<Self> {
        let o = &anchored(o)?;
        if let Some(n) = o.episodes.filter(|n| !(1..=super::evaluate::MAX_EPISODES).contains(n)) {
            bail!("--episodes must be from 1 to {} per cell, got {n}", super::evaluate::MAX_EPISODES);
        }
        let model = o.robot.load_walking()?;
        let base: Vec<PathBuf> = if o.terrains.is_empty() {
            TERRAINS.iter().map(|(n, _)| PathBuf::from(n)).collect()
        } else {
            o.terrains.clone()
        };
        let scenario_names: Vec<String> = if o.scenarios.is_empty() {
            SHIPPED.iter().map(|(n, _)| n.to_string()).collect()
        } else {
            o.scenarios.clone()
        };
        given_once("--scenario", scenario_names.iter().map(String::as_str))?;
        given_once("--controller", o.controllers.iter().map(String::as_str))?;
        given_once("--weights for", o.weights.iter().map(|(c, _)| c.as_str()))?;
        let base_terrains = base.iter().map(|p| load_terrain_for(p, &model)).collect::<Result<Vec<_>>>()?;
        given_once("--terrain", base_terrains.iter().map(|t| t.name.as_str()))?;
        let mut terrains: Vec<Terrain> = Vec::new();
        let mut scenarios = Vec::new();
        for name in &scenario_names {
            let scenario = Scenario::load(name)?;
            let paths: Vec<PathBuf> = match &scenario.family {
                Family::Terrain { terrains } => terrains.iter().map(PathBuf::from).collect(),
                _ => base.clone(),
            };
            let mut indices = Vec::new();
            for p in &paths {
                let t = load_terrain_for(p, &model).with_context(|| format!("scenario `{}`", scenario.name))?;
                let i = match terrains.iter().position(|x| x.name == t.name) {
                    // One name, one terrain: cells, unit ids and files are named by it.
                    Some(i) if format!("{:?}", terrains[i]) != format!("{t:?}") => bail!(
                        "scenario `{}`: terrain `{}` differs from another terrain of that name; rename one",
                        scenario.name,
                        t.name
                    ),
                    Some(i) => i,
                    None => {
                        terrains.push(t);
                        terrains.len() - 1
                    }
                };
                indices.push(i);
            }
            let episodes = o.episodes.unwrap_or_else(|| episodes_for(o.preset, &scenario));
            scenarios.push(ScenarioRun { scenario, episodes, terrains: indices });
        }
        let mut spec = EvalSpec {
            contestants: Vec::new(),
            terrains,
            scenarios,
            first_seed: o.seed,
            config: o.plant.config(None),
            servos: o.robot.plant_servos(&model, o.plant)?,
        };
        let seeds = spec.seeds()?;
        let names = controller_names(o);
        let runs = o.training_runs.unwrap_or_else(|| runs_for(o.preset));
        let (contestants, weights_sha256, weights_checks) = contestants(o, &names, runs, &seeds, &model)?;
        spec.contestants = contestants;
        for t in &spec.terrains {
            plan_for(t, &model)?;
        }
        let plans = spec.plans(&model)?;

        // What decides the episodes besides the code: the terrains and scenarios as loaded
        // (a file edited between two shards changes this) and the weights files' text.
        let mut conditions = Sha256::new();
        for t in &spec.terrains {
            conditions.update(format!("{t:?}\0"));
        }
        for s in &spec.scenarios {
            conditions.update(serde_json::to_string(&s.scenario)? + "\0");
        }
        let text = |v: &[PathBuf]| v.iter().map(|p| p.display().to_string()).collect::<Vec<_>>();
        let weights: Vec<(String, String)> =
            o.weights.iter().map(|(c, p)| (c.clone(), p.display().to_string())).collect();
        let mut experiment = Experiment {
            command: command.to_owned(),
            preset: o.preset.name().to_owned(),
            seed: o.seed,
            settings: [
                ("controllers".to_owned(), serde_json::json!(names)),
                ("training_runs".to_owned(), serde_json::json!(runs)),
                ("terrains".to_owned(), serde_json::json!(text(&base))),
                ("scenarios".to_owned(), serde_json::json!(scenario_names)),
                (
                    "episodes".to_owned(),
                    serde_json::json!(spec.scenarios.iter().map(|s| s.episodes).collect::<Vec<_>>()),
                ),
                ("weights".to_owned(), serde_json::json!(weights)),
                ("plant".to_owned(), serde_json::json!(o.plant.plant.name())),
                ("balance".to_owned(), serde_json::json!(o.plant.balance)),
                ("weights_sha256".to_owned(), serde_json::json!(weights_sha256)),
                ("conditions_sha256".to_owned(), serde_json::json!(hex(conditions))),
            ]
            .into(),
        };
        experiment.settings.extend(o.robot.settings(&model)?);
        let blocks = spec.blocks(BLOCK);
        let mut units: Vec<UnitId> = Vec::with_capacity(blocks.len());
        // A set, not `units.contains`: a scan per block made planning quadratic (58 s for
        // 10 000 episodes a cell).
        let mut seen = std::collections::HashSet::with_capacity(blocks.len());
        for b in &blocks {
            let id = UnitId::new(unit_name(&spec, b))?;
            if !seen.insert(id.clone()) {
                bail!("two cells of the evaluation have the unit id `{id}`: give the terrains or scenarios distinct names");
            }
            units.push(id);
        }
        Ok(EvaluatePlan { experiment, preset: o.preset, model, spec, plans, units, blocks, weights_checks })
    }

    /// The options of a stored experiment (for `gaitlab merge`): [`EvaluatePlan::new`] on them
    /// gives the same experiment when the inputs are unchanged, which the merge checks.
    pub fn options_of(experiment: &Experiment) -> Result<EvaluateOptions> {
        let get = |key: &str| {
            experiment.settings.get(key).with_context(|| format!("experiment `{experiment}` has no `{key}` setting"))
        };
        let parse = |key: &str| -> Result<serde_json::Value> { Ok(get(key)?.clone()) };
        let strings = |key: &str| -> Result<Vec<String>> {
            serde_json::from_value(parse(key)?).with_context(|| format!("experiment `{experiment}`: `{key}`"))
        };
        let episodes: Vec<u64> = serde_json::from_value(parse("episodes")?)
            .with_context(|| format!("experiment `{experiment}`: `episodes`"))?;
        let weights: Vec<(String, PathBuf)> = serde_json::from_value(parse("weights")?)
            .with_context(|| format!("experiment `{experiment}`: `weights`"))?;
        let runs =
            get("training_runs")?.as_u64().with_context(|| format!("experiment `{experiment}`: `training_runs`"))?;
        let preset: Preset = experiment.preset.parse()?;
        let scenarios = strings("scenarios")?;
        // One override for every scenario only if the stored counts are not the preset's own.
        let preset_counts: Vec<u64> =
            scenarios.iter().map(|s| Scenario::load(s).map(|s| episodes_for(preset, &s))).collect::<Result<_, _>>()?;
        let episodes = if episodes == preset_counts { None } else { episodes.first().copied() };
        Ok(EvaluateOptions {
            preset,
            controllers: strings("controllers")?,
            terrains: strings("terrains")?.into_iter().map(PathBuf::from).collect(),
            scenarios,
            episodes,
            seed: experiment.seed,
            weights,
            // As given: only a count other than the preset's was an option.
            training_runs: Some(runs as usize).filter(|&r| r != runs_for(preset)),
            plant: plant_of(experiment)?,
            robot: RobotSource::of_experiment(experiment)?,
            ..Default::default()
        })
    }

    /// The plan of a stored `evaluate` experiment (for `gaitlab merge`).
    pub fn of(experiment: &Experiment) -> Result<Self> {
        Self::new(&experiment.command, &Self::options_of(experiment)?)
    }

    /// The preset.
    pub fn preset(&self) -> Preset {
        self.preset
    }

    /// The robot.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The fingerprint check of every weights file evaluated, in the contestants' order.
    pub fn weights_checks(&self) -> &[WeightsCheck] {
        &self.weights_checks
    }

    /// What is evaluated.
    pub fn spec(&self) -> &EvalSpec {
        &self.spec
    }

    /// Whether `unit` is one of these blocks.
    pub fn has(&self, unit: &UnitId) -> bool {
        self.units.contains(unit)
    }

    /// The blocks, in the units' order.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// Seconds of one core for each unit, from one timed second of walking per controller:
    /// an upper estimate (an episode that falls ends early).
    pub fn unit_seconds(&self) -> Result<Vec<f64>> {
        const TIMED_S: f64 = 1.0;
        let terrain = &self.spec.terrains[0];
        let mut per_sim_second = Vec::new();
        for kind in self.spec.kinds() {
            let c = self.spec.contestants.iter().find(|c| c.kind == kind).context("a contestant per kind")?;
            let config = crate::sim::EpisodeConfig { duration: Some(TIMED_S), ..self.spec.config };
            let ep = Episode::new(&self.model, terrain, &self.plans[0], &config)?.with_servos(self.spec.servos.clone());
            let mut controller = c.kind.build(&c.params, &super::inputs::effort_limits(&self.model))?;
            let t0 = Instant::now();
            ep.run(controller.as_mut(), Some(self.spec.first_seed), &mut (), None)?;
            per_sim_second.push((kind, t0.elapsed().as_secs_f64() / TIMED_S));
        }
        let cost = |k: ControllerKind| per_sim_second.iter().find(|(x, _)| *x == k).map_or(0.0, |(_, s)| *s);
        Ok(self
            .blocks
            .iter()
            .map(|b| {
                let duration = self.spec.config.duration.unwrap_or(self.plans[b.terrain].duration());
                b.count as f64 * duration * cost(self.spec.contestants[b.contestant].kind)
            })
            .collect())
    }
}

/// `ep-<scenario>-<terrain>-<controller>[-run<k>]-<block>`, e.g. `ep-push-stairs-up-anffopid-run2-003`
/// (block 3 of that cell; the run is 1-based and named only for a controller with several).
fn unit_name(spec: &EvalSpec, b: &Block) -> String {
    let c = &spec.contestants[b.contestant];
    let run = if spec.runs_of(c.kind) > 1 { format!("-run{}", c.run + 1) } else { String::new() };
    format!(
        "ep-{}-{}-{}{run}-{:03}",
        slug(&spec.scenarios[b.scenario].scenario.name),
        slug(&spec.terrains[b.terrain].name),
        c.kind.name(),
        b.first / BLOCK
    )
}

/// A name as lowercase letters, digits and single `-`.
fn slug(name: &str) -> String {
    let mut s = String::new();
    for ch in name.chars() {
        if ch.is_ascii_alphanumeric() {
            s.push(ch.to_ascii_lowercase());
        } else if !s.ends_with('-') {
            s.push('-');
        }
    }
    s.trim_matches('-').to_owned()
}

impl Plan for EvaluatePlan {
    type Outcome = EpisodeBlock;
    type Error = anyhow::Error;

    fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    fn units(&self) -> &[UnitId] {
        &self.units
    }

    fn run(&self, unit: &UnitId, _work: &mut Pending<'_>) -> Result<EpisodeBlock> {
        let k = self.units.iter().position(|u| u == unit).with_context(|| format!("no evaluation unit `{unit}`"))?;
        let stop = super::interrupt::interrupt_flag()?;
        let rows = run_block(&self.model, &self.spec, &self.plans, &self.blocks[k], Some(&stop), &|| {})?;
        if interrupted() || rows.iter().any(|r| r.interrupted) {
            return Err(Interrupted(format!("evaluation unit `{unit}` cut short")).into());
        }
        Ok(EpisodeBlock { rows })
    }

    fn check(&self, unit: &UnitId, outcome: &EpisodeBlock) -> std::result::Result<(), String> {
        let k = self.units.iter().position(|u| u == unit).ok_or("not a unit of this evaluation")?;
        let count = self.blocks[k].count;
        if outcome.rows.len() as u64 != count {
            return Err(format!("it has {} episodes, not {count}", outcome.rows.len()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_names_are_file_names() {
        assert_eq!(slug("Stairs_Up (r=20 mm)"), "stairs-up-r-20-mm");
        assert_eq!(slug("flat"), "flat");
    }
}
