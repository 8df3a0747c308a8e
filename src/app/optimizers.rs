//! `gaitlab optimizers`: the paper's optimiser comparison (Figs. 7–8), or the optimisers on the
//! classical benchmark functions (`--benchmark`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{bail, Context, Result};

use super::inputs::PlantChoice;
use super::optimizer_runs::{check_runs, OptimizerRuns};
use super::output::{check_distinct, check_writable_dir, count, write_json};
use super::robot::RobotSource;
use super::train::budget;
use super::units::{estimate, run_units, BatchOptions, Ran};
use crate::batch::{Finished, Plan};
use crate::optim::benchmark::{benchmark_report, Benchmark, TestFunction};
use crate::optim::{Budget, OptimizerKind};
use crate::record::style::label_of;
use crate::record::{Recorder, Sink};
use crate::train::{ComparisonReport, RunOutcome};

/// Size presets of the experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Seconds: CI and a first look (2 runs, 6 × 4 evaluations, 3 s of the flat walk).
    Quick,
    /// Minutes (5 runs, 10 × 10 evaluations, the whole flat walk).
    Default,
    /// The paper's size (30 runs, 30 × 50 evaluations, all three terrains): hours.
    Paper,
}

impl Preset {
    /// The name `--preset` takes.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Quick => "quick",
            Preset::Default => "default",
            Preset::Paper => "paper",
        }
    }
}

impl FromStr for Preset {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "quick" => Ok(Preset::Quick),
            "default" => Ok(Preset::Default),
            "paper" => Ok(Preset::Paper),
            _ => bail!("unknown preset `{s}` (expected quick, default or paper)"),
        }
    }
}

/// What a preset runs.
#[derive(Clone, Debug)]
pub struct PresetSpec {
    /// Runs per optimiser.
    pub runs: usize,
    /// Budget of a run.
    pub budget: Budget,
    /// Terrains of the cost.
    pub terrains: Vec<PathBuf>,
    /// Training episodes shortened to this many seconds, if set.
    pub duration: Option<f64>,
}

impl Preset {
    /// The preset's settings.
    pub fn spec(self) -> PresetSpec {
        let t = |names: &[&str]| names.iter().map(PathBuf::from).collect();
        match self {
            Preset::Quick => PresetSpec {
                runs: 2,
                budget: Budget { population: 6, iterations: 4 },
                terrains: t(&["flat"]),
                duration: Some(3.0),
            },
            Preset::Default => PresetSpec {
                runs: 5,
                budget: Budget { population: 10, iterations: 10 },
                terrains: t(&["flat"]),
                duration: None,
            },
            Preset::Paper => PresetSpec {
                runs: 30,
                budget: Budget { population: 30, iterations: 50 },
                terrains: t(&["flat", "stairs-up", "stairs-down"]),
                duration: None,
            },
        }
    }
}

/// Options of `gaitlab optimizers` (comparison mode).
#[derive(Clone, Debug)]
pub struct OptimizersOptions {
    /// Size preset.
    pub preset: Preset,
    /// Overrides the preset's runs.
    pub runs: Option<usize>,
    /// Output folder.
    pub out: PathBuf,
    /// First seed.
    pub seed: u64,
    /// Where the recording goes (default: `OUT/optimizers.rrd`).
    pub sink: Option<Sink>,
    /// Plant and stabiliser of the training episodes.
    pub plant: PlantChoice,
    /// `--shard` and `--resume`.
    pub batch: BatchOptions,
    /// The robot trained (default: the shipped biped).
    pub robot: RobotSource,
}

/// Runs the comparison (one unit file per optimiser run in `OUT/units`) and writes its files;
/// returns the report. With `--shard`, runs that shard's units only and returns `None`.
///
/// Ctrl-C stops it after the run in flight, which is lost: the runs finished so far are kept
/// as unit files and written as outputs (the report says `interrupted`; `--resume` continues),
/// and it fails with [`super::Interrupted`].
pub fn optimizers(o: &OptimizersOptions) -> Result<Option<ComparisonReport>> {
    // First: a Ctrl-C while the plan is built must stop the run, not kill it.
    super::interrupt::interrupt_flag()?;
    // Before the output folder is made: a refused run count must leave nothing behind.
    if let Some(r) = o.runs {
        check_runs(r)?;
    }
    if o.batch.shard.is_some() && o.sink.is_some() {
        bail!("--rrd, --spawn and --connect do nothing with --shard: a shard writes only unit files, `gaitlab merge` writes the recording");
    }
    let plan = OptimizerRuns::new("optimizers", o.preset, o.runs, o.seed, o.plant, &o.robot)?;
    if let Some(sink) = &o.sink {
        if let Sink::File(rrd) = sink {
            let files = OUTPUT_FILES.map(|name| (name, o.out.join(name)));
            let mut outputs: Vec<(&str, &Path)> = vec![("--rrd", rrd)];
            outputs.extend(files.iter().map(|(n, p)| (*n, p.as_path())));
            check_distinct(&outputs)?;
        }
        sink.check()?;
    }
    check_writable_dir(&o.out)?;
    let spec = plan.spec();
    println!(
        "{} × {} optimisers × {}×{} evaluations of ANFFOPID, one unit per run",
        count(spec.runs as u64, "run"),
        OptimizerKind::ALL.len(),
        spec.budget.population,
        spec.budget.iterations,
    );
    let seconds = estimate(plan.units(), plan.unit_seconds());
    let outcomes = |finished: Vec<Finished<RunOutcome>>| finished.into_iter().map(|f| f.outcome).collect::<Vec<_>>();
    match run_units(&plan, &o.out, o.batch, "optimizers", &seconds)? {
        Ran::Complete(finished) => assemble(&plan, &outcomes(finished), &o.out, o.sink.clone()).map(Some),
        Ran::Interrupted(finished, e) => {
            assemble(&plan, &outcomes(finished), &o.out, o.sink.clone())?;
            Err(e.into())
        }
        Ran::Shard => Ok(None),
    }
}

/// Writes the comparison's outputs into `out` from the outcomes of its units and prints it:
/// what `optimizers` ends with, and what `gaitlab merge` and `reproduce` run.
pub fn assemble(
    plan: &OptimizerRuns,
    outcomes: &[RunOutcome],
    out: &Path,
    sink: Option<Sink>,
) -> Result<ComparisonReport> {
    let report = plan.report(outcomes)?;
    write_outputs(&report, out, sink)?;
    print_report(&report);
    Ok(report)
}

/// The files [`write_outputs`] writes into the output folder besides the recording.
const OUTPUT_FILES: [&str; 4] = ["convergence.csv", "torque.csv", "rank_sum.csv", "report.json"];

/// Writes [`OUTPUT_FILES`] and the recording.
pub fn write_outputs(r: &ComparisonReport, dir: &Path, sink: Option<Sink>) -> Result<()> {
    let mut conv = String::from("iteration");
    for s in &r.summaries {
        write!(conv, ",{0}_mean,{0}_median", s.optimizer)?;
    }
    conv.push('\n');
    for i in 0..r.iterations {
        write!(conv, "{i}")?;
        for s in &r.summaries {
            write!(conv, ",{},{}", s.mean_curve[i], s.median_curve[i])?;
        }
        conv.push('\n');
    }
    let mut torque = String::from("optimizer,run,best_cost,mean_abs_leg_torque_nm,falls\n");
    for s in &r.summaries {
        for (k, ((c, t), f)) in s.best_costs.iter().zip(&s.torque_per_run).zip(&s.falls_per_run).enumerate() {
            writeln!(torque, "{},{k},{c},{t},{f}", s.optimizer)?;
        }
    }
    let mut ranks = String::from("a,b,median_a,median_b,p_value\n");
    for t in &r.rank_sum {
        writeln!(ranks, "{},{},{},{},{}", t.a, t.b, t.median_a, t.median_b, t.p_value)?;
    }
    let [conv_csv, torque_csv, ranks_csv, report_json] = OUTPUT_FILES;
    for (name, text) in [(conv_csv, conv), (torque_csv, torque), (ranks_csv, ranks)] {
        let p = dir.join(name);
        std::fs::write(&p, text).with_context(|| format!("cannot write `{}`", p.display()))?;
    }
    write_json(&dir.join(report_json), r)?;
    let sink = sink.unwrap_or_else(|| Sink::File(dir.join("optimizers.rrd")));
    let mut rec = Recorder::new(sink, "gaitlab", "optimizers")?;
    for s in &r.summaries {
        rec.optimizer_curve(&s.optimizer, &s.mean_curve)?;
    }
    let torques: Vec<(&str, &[f64])> =
        r.summaries.iter().map(|s| (s.optimizer.as_str(), &s.torque_per_run[..])).collect();
    rec.torque_distributions(&torques)?;
    rec.send_blueprint(&[], &[], true)?;
    rec.finish()?;
    Ok(())
}

/// The comparison as a terminal table.
fn print_report(r: &ComparisonReport) {
    println!("\nANFFOPID trained by each optimiser: {} runs, budget {}×{}", r.runs, r.population, r.iterations);
    // The runs column: an interrupted comparison has fewer runs of some optimisers.
    println!(
        "{:<8} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12} {:>6}",
        "", "runs", "mean", "median", "std", "best", "worst", "torque N·m", "falls"
    );
    for s in &r.summaries {
        let torque = crate::optim::stats::mean(&s.torque_per_run);
        let falls: usize = s.falls_per_run.iter().sum();
        println!(
            "{:<8} {:>5} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>12.3} {:>6}",
            label_of(&s.optimizer),
            s.best_costs.len(),
            s.mean,
            s.median,
            s.std,
            s.best,
            s.worst,
            torque,
            falls
        );
    }
    if !r.rank_sum.is_empty() {
        println!("\nrank-sum p-values (two-sided):");
    }
    for t in &r.rank_sum {
        println!("  {:<6} vs {:<6} p = {:.4}", label_of(&t.a), label_of(&t.b), t.p_value);
    }
    println!("\n{}", r.verdict);
    if let Some(line) = &r.versus_cmaes {
        println!("{line}");
    }
}

/// Options of `gaitlab optimizers --benchmark`.
#[derive(Clone, Debug)]
pub struct BenchmarkOptions {
    /// Function name (e.g. `rastrigin`, `shifted-f9`); `None` = F1–F13, plain and shifted.
    pub function: Option<String>,
    /// Dimension.
    pub dim: usize,
    /// Runs per optimiser and function.
    pub runs: usize,
    /// Budget of a run.
    pub population: usize,
    /// Iterations of a run.
    pub iterations: usize,
    /// First seed.
    pub seed: u64,
}

/// `gaitlab optimizers --benchmark`: mean, std, best and worst per function and optimiser.
pub fn benchmarks(o: &BenchmarkOptions) -> Result<()> {
    if o.dim == 0 || o.runs == 0 {
        bail!("--dim and --runs must be at least 1");
    }
    check_runs(o.runs)?;
    let budget = budget(o.population, o.iterations, o.dim, Some("--dim"))?;
    let list: Vec<Benchmark> = match &o.function {
        Some(name) => vec![name.parse()?],
        None => TestFunction::ALL
            .iter()
            .flat_map(|&f| [false, true].map(|shifted| Benchmark { function: f, shifted }))
            .collect(),
    };
    println!("{} runs, D = {}, budget {}×{}", o.runs, o.dim, o.population, o.iterations);
    println!("{:<22} {:<6} {:>12} {:>12} {:>12} {:>12}", "function", "", "mean", "std", "best", "worst");
    for b in list {
        for kind in OptimizerKind::ALL {
            let r = benchmark_report(kind, b, o.dim, o.runs, budget, o.seed)?;
            println!(
                "{:<22} {:<6} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}",
                b.to_string(),
                kind.name(),
                r.mean,
                r.std,
                r.best,
                r.worst
            );
        }
    }
    Ok(())
}
