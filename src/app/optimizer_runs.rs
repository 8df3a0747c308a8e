//! The optimiser comparison as batch units: one unit per (optimiser, run), shared by
//! `optimizers` and by the comparison half of `reproduce`.

use std::cmp::Ordering::{Equal, Less};
use std::time::Instant;

use anyhow::{bail, Context, Result};

use super::inputs::PlantChoice;
use super::interrupt::{interrupted, Interrupted};
use super::optimizers::{Preset, PresetSpec};
use super::robot::RobotSource;
use super::train::Walks;
use crate::batch::{Experiment, Pending, Plan, UnitId};
use crate::control::params::ControllerKind;
use crate::optim::OptimizerKind;
use crate::train::{optimizer_run, summarise, ComparisonReport, RunOutcome};

/// The controller every optimiser trains in the comparison.
const TRAINED: ControllerKind = ControllerKind::Anffopid;

/// Most runs per optimiser, 10 000: a comparison plans one unit (and one file) per run and
/// optimiser, and the paper's statistics need 30; 10 000 runs already make 50 000 unit files.
pub const MAX_RUNS: usize = 10_000;

/// Checks a `--runs` value: from 1 to [`MAX_RUNS`], before anything is planned or allocated.
pub fn check_runs(runs: usize) -> Result<()> {
    if runs == 0 || runs > MAX_RUNS {
        bail!("--runs must be from 1 to {MAX_RUNS}, got {runs}");
    }
    Ok(())
}

/// Every run of every optimiser of a comparison, with what computing one needs.
pub struct OptimizerRuns {
    experiment: Experiment,
    preset: Preset,
    spec: PresetSpec,
    /// Unit ids, optimiser-major in [`OptimizerKind::ALL`]'s order (the paper's five, then
    /// CMA-ES), runs in order.
    units: Vec<UnitId>,
    /// (optimiser, run) of each unit.
    runs: Vec<(OptimizerKind, usize)>,
    walks: Walks,
    plant: PlantChoice,
    robot: RobotSource,
}

impl OptimizerRuns {
    /// The runs of `command` (`optimizers` or `reproduce`) for a preset, optionally with
    /// another number of runs, from a first seed, training `robot` on `plant`.
    pub fn new(
        command: &str,
        preset: Preset,
        runs: Option<usize>,
        seed: u64,
        plant: PlantChoice,
        robot: &RobotSource,
    ) -> Result<Self> {
        let mut spec = preset.spec();
        if let Some(r) = runs {
            check_runs(r)?;
            spec.runs = r;
        }
        // Run r uses seed + r: past u64::MAX two runs would share a seed.
        if seed.checked_add(spec.runs.saturating_sub(1) as u64).is_none() {
            bail!("--seed {seed} + {} runs overflows the seeds (run r uses seed + r)", spec.runs);
        }
        // First the robot: one the gait cannot walk is refused before anything else.
        let walks = Walks::load_for(&spec.terrains, robot, plant)?;
        let mut experiment = Experiment {
            command: command.to_owned(),
            preset: preset.name().to_owned(),
            seed,
            settings: [
                ("runs".to_owned(), serde_json::json!(spec.runs)),
                ("plant".to_owned(), serde_json::json!(plant.plant.name())),
                ("balance".to_owned(), serde_json::json!(plant.balance)),
            ]
            .into(),
        };
        experiment.settings.extend(robot.settings(&walks.model)?);
        let runs: Vec<(OptimizerKind, usize)> =
            OptimizerKind::ALL.iter().flat_map(|&k| (0..spec.runs).map(move |r| (k, r))).collect();
        let units = runs.iter().map(|(k, r)| UnitId::new(format!("run-{k}-{r:03}"))).collect::<Result<_, _>>()?;
        Ok(OptimizerRuns { experiment, preset, spec, units, runs, walks, plant, robot: robot.clone() })
    }

    /// The runs of a stored experiment (for `gaitlab merge`).
    pub fn of(experiment: &Experiment) -> Result<Self> {
        let preset: Preset = experiment.preset.parse()?;
        let runs = experiment.settings.get("runs").and_then(serde_json::Value::as_u64);
        let runs = runs.with_context(|| format!("experiment `{experiment}` has no `runs` setting"))?;
        let robot = RobotSource::of_experiment(experiment)?;
        Self::new(&experiment.command, preset, Some(runs as usize), experiment.seed, plant_of(experiment)?, &robot)
    }

    /// The robot trained.
    pub fn robot(&self) -> &RobotSource {
        &self.robot
    }

    /// The preset.
    pub fn preset(&self) -> Preset {
        self.preset
    }

    /// The preset's settings, with the run count in effect.
    pub fn spec(&self) -> &PresetSpec {
        &self.spec
    }

    /// Whether `unit` is one of these runs.
    pub fn has(&self, unit: &UnitId) -> bool {
        self.units.contains(unit)
    }

    /// Seconds of one training-cost evaluation here (the median of [`TIMED_EVALUATIONS`]
    /// timed evaluations of the untrained preset controller, which walks every terrain to its
    /// end): the unit of the run-time estimates. An untimed evaluation first builds what every
    /// later one shares (the plans' [`crate::gait::PlannedIk`] tables, a tenth of an
    /// evaluation), so the figure is what each of a run's evaluations costs at most.
    /// Timed on one thread: an evaluation runs its walks in parallel, and the estimate is in
    /// seconds of one core.
    pub fn seconds_per_evaluation(&self) -> f64 {
        let cost = self.walks.cost(TRAINED, self.spec.duration, self.plant);
        let time = || {
            cost.cost(&TRAINED.preset());
            let mut times: Vec<f64> = (0..TIMED_EVALUATIONS)
                .map(|_| {
                    let t0 = Instant::now();
                    cost.cost(&TRAINED.preset());
                    t0.elapsed().as_secs_f64()
                })
                .collect();
            times.sort_by(f64::total_cmp);
            times[times.len() / 2]
        };
        match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
            Ok(pool) => pool.install(time),
            // No thread to spare: timed on this pool, an under-estimate on more than one thread.
            Err(_) => time(),
        }
    }

    /// Seconds of one core for each unit, in the order of [`Plan::units`]: a run's evaluations
    /// at [`Self::seconds_per_evaluation`], scaled by the share of full walks its candidates
    /// simulate ([`walked_share`]) and by what a candidate's step costs over the preset's
    /// ([`CANDIDATE_STEP_COST`]).
    pub fn unit_seconds(&self) -> Vec<f64> {
        let per_run = self.evaluations_per_run() as f64 * self.seconds_per_evaluation();
        self.runs.iter().map(|&(kind, _)| per_run * CANDIDATE_STEP_COST * walked_share(self.preset, kind)).collect()
    }

    /// Evaluations in one run (and one more for its best point's episodes).
    pub fn evaluations_per_run(&self) -> usize {
        self.spec.budget.population * self.spec.budget.iterations + 1
    }

    /// The comparison from the outcomes of every run.
    pub fn report(&self, outcomes: &[RunOutcome]) -> Result<ComparisonReport> {
        let s = &self.spec;
        Ok(summarise(TRAINED.name(), &OptimizerKind::ALL, s.budget, s.runs, self.experiment.seed, outcomes)?)
    }
}

/// Evaluations timed for [`OptimizerRuns::seconds_per_evaluation`]; the median is taken, so
/// that one evaluation disturbed by other work on the machine does not set the estimate.
const TIMED_EVALUATIONS: usize = 5;

/// How much more a simulated step of a run's candidates costs than a step of the preset
/// controller's walks that [`OptimizerRuns::seconds_per_evaluation`] times: measured in the
/// sixteenth session from run 0 of each of the six optimisers (one core each: 8.66–9.66 µs a
/// step, mean 9.04, against 7.54 µs for the timed preset on the same machine; the fourteenth
/// session's ISMA run read 8.94 against 7.48). Where the difference goes was not profiled; the
/// preset walks every terrain upright, the candidates wobble and fall.
pub const CANDIDATE_STEP_COST: f64 = 1.2;

/// The share of its evaluations' full walks that a run of `kind` simulates: candidates that
/// fall end their walks early, and some optimisers propose more of them. Measured for the
/// paper preset, from the simulated steps of run 0 of each optimiser (its unit file's
/// `simulated_steps`; docs/cluster.md, "Expected wall time of the paper preset") over 1501
/// evaluations × the 42 600 steps of the three full walks (63.9 M), on the sixteenth
/// session's code (the capture-point stabiliser: fewer candidates fall than before, when ISMA's
/// share was 0.78): ISMA 60.8 M, SMA 58.3 M, PSO 61.7 M, GA 62.5 M, MCIWO 61.8 M, CMA-ES
/// 47.2 M. The smaller presets' estimates keep the full walks (an upper bound): their
/// candidates' falls were not measured.
pub fn walked_share(preset: Preset, kind: OptimizerKind) -> f64 {
    if preset != Preset::Paper {
        return 1.0;
    }
    match kind {
        OptimizerKind::Isma => 0.95,
        OptimizerKind::Sma => 0.91,
        OptimizerKind::Cmaes => 0.74,
        OptimizerKind::Pso => 0.96,
        OptimizerKind::Mciwo => 0.97,
        OptimizerKind::Ga => 0.98,
    }
}

/// The plant and stabiliser a stored experiment ran on.
pub fn plant_of(experiment: &Experiment) -> Result<PlantChoice> {
    let get = |key: &str| {
        experiment.settings.get(key).with_context(|| format!("experiment `{experiment}` has no `{key}` setting"))
    };
    let plant = get("plant")?.as_str().with_context(|| format!("experiment `{experiment}`: `plant` is not a name"))?;
    let balance =
        get("balance")?.as_bool().with_context(|| format!("experiment `{experiment}`: `balance` is not true/false"))?;
    PlantChoice::parse(plant, if balance { "on" } else { "off" })
}

impl Plan for OptimizerRuns {
    type Outcome = RunOutcome;
    type Error = anyhow::Error;

    fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    fn units(&self) -> &[UnitId] {
        &self.units
    }

    fn run(&self, unit: &UnitId, _work: &mut Pending<'_>) -> Result<RunOutcome> {
        let k = self.units.iter().position(|u| u == unit).with_context(|| format!("no optimiser run `{unit}`"))?;
        let (kind, r) = self.runs[k];
        let cost = self.walks.cost(TRAINED, self.spec.duration, self.plant);
        match optimizer_run(&cost, kind, self.spec.budget, self.experiment.seed, r, &interrupted)? {
            Some(outcome) => Ok(outcome),
            None => match cost.failure() {
                Some(e) => bail!("the optimiser comparison stopped: {e}"),
                None => Err(Interrupted(format!("optimiser run `{unit}` cut short")).into()),
            },
        }
    }

    fn check(&self, unit: &UnitId, o: &RunOutcome) -> std::result::Result<(), String> {
        let k = self.units.iter().position(|u| u == unit).ok_or("not a unit of this comparison")?;
        let (kind, r) = self.runs[k];
        if (o.optimizer, o.run) != (kind, r) {
            return Err(format!("it holds run {} of {}, not run {r} of {}", o.run, o.optimizer.name(), kind.name()));
        }
        let iterations = self.spec.budget.iterations;
        if o.best_per_iteration.len() != iterations {
            return Err(format!(
                "its best cost per iteration has {} values, not {iterations}",
                o.best_per_iteration.len()
            ));
        }
        // What a run writes holds together; a hand-edited file is told by where it does not.
        if o.best_per_iteration.windows(2).any(|w| !matches!(w[1].partial_cmp(&w[0]), Some(Less | Equal))) {
            return Err("its best cost per iteration is not a best-so-far curve (it rises or is not a number)".into());
        }
        if o.best_per_iteration.last().is_some_and(|last| last.to_bits() != o.best_cost.to_bits()) {
            return Err(format!("its best cost {} is not its curve's last value", o.best_cost));
        }
        let dim = TRAINED.param_count();
        if o.best_x.len() != dim || !o.best_x.iter().all(|x| x.is_finite()) {
            return Err(format!("its best point has {} values, not {dim} finite ones", o.best_x.len()));
        }
        if !(o.torque.is_finite() && o.torque >= 0.0) {
            return Err(format!("its mean |τ| {} is not a finite non-negative number", o.torque));
        }
        Ok(())
    }
}
