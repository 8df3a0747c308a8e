//! `gaitlab evaluate`: the held-out evaluation (controllers × terrains × scenarios) with its
//! statistics, report, figures and the worst episode of each (controller, scenario) recorded.
//!
//! The episodes run as batch units (blocks of episodes of one cell, [`EvaluatePlan`]), so an
//! evaluation shards (`--shard I/N`), resumes (`--resume`), runs on Slurm and merges; without
//! `--shard` it is shard 0/1 and ends with [`assemble`], which `gaitlab merge` runs too.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::evaluate_units::{EpisodeBlock, EvaluatePlan};
use super::inputs::PlantChoice;
use super::interrupt::Interrupted;
use super::optimizers::Preset;
use super::output::{check_writable_dir, count, write_json};
use super::robot::RobotSource;
use super::simulate::{episode, open_recording, plan_for};
use super::units::{estimate, run_units, BatchOptions, Ran};
use crate::batch::{Finished, Plan as _};
use crate::eval::{
    across_runs, compare, in_row_order, pooled_falls, push_recovery, summarise, AcrossRuns, CellSummary, Claim,
    EpisodeRow, EvalSpec, PooledFalls, PushCurve, METRICS, SURVIVAL,
};
use crate::plot::boxplot::{box_plot, BoxGroup};
use crate::plot::chart::{color, save, Panel, Series, Style};
use crate::record::style::color_of;
use crate::record::Sink;
use crate::scenario::Scenario;
use crate::sim::Episode;
use crate::train::cost_of;

/// Options of `gaitlab evaluate`.
#[derive(Clone, Debug)]
pub struct EvaluateOptions {
    /// Size of the evaluation.
    pub preset: Preset,
    /// Controllers (names); empty = PID, ANFFOPID, MCIWO-NN.
    pub controllers: Vec<String>,
    /// Terrains (files or shipped names); empty = the three paper terrains.
    pub terrains: Vec<PathBuf>,
    /// Scenarios (files or shipped names); empty = every shipped family.
    pub scenarios: Vec<String>,
    /// Episodes per cell, overriding the preset's: 1 to [`MAX_EPISODES`].
    pub episodes: Option<u64>,
    /// Seed of episode 0.
    pub seed: u64,
    /// Weights files by controller (`anffopid=FILE`): that controller then has one training run.
    pub weights: Vec<(String, PathBuf)>,
    /// Shipped training runs per trained controller (1–5); `None` = the preset's (quick 1,
    /// else 5).
    pub training_runs: Option<usize>,
    /// Output folder.
    pub out: PathBuf,
    /// Where the worst episodes' recordings go instead of `out` (a viewer).
    pub sink: Option<Sink>,
    /// Plant and stabiliser of every episode.
    pub plant: PlantChoice,
    /// `--shard` and `--resume`.
    pub batch: BatchOptions,
    /// The robot (default: the shipped biped).
    pub robot: RobotSource,
}

/// Most episodes per cell `--episodes` may ask for, 10 000: 33 times the paper preset's largest
/// (300), a fall rate to within a percentage point (Wilson 95 %). The default cells then make
/// 2.9 million episodes (days on a cluster) in 286 000 units, which take a minute to plan; a
/// million per cell would take days to plan and more memory than a machine has to assemble.
pub const MAX_EPISODES: u64 = 10_000;

/// First evaluation seed by default: far above the training episodes' seeds (0, the unperturbed
/// pose) and the 0–9 seeds tests and the docs/results.md tables use.
pub const DEFAULT_SEED: u64 = 1000;

impl Default for EvaluateOptions {
    fn default() -> Self {
        Self {
            preset: Preset::Default,
            controllers: Vec::new(),
            terrains: Vec::new(),
            scenarios: Vec::new(),
            episodes: None,
            seed: DEFAULT_SEED,
            weights: Vec::new(),
            training_runs: None,
            out: PathBuf::from("recordings/evaluate"),
            sink: None,
            plant: PlantChoice::default(),
            batch: BatchOptions::default(),
            robot: RobotSource::biped(),
        }
    }
}

impl EvaluateOptions {
    /// The command-line arguments that give these options (but `--out`, the viewer and
    /// `--shard`/`--resume`): what a Slurm task runs.
    pub fn args(&self) -> Vec<String> {
        let mut a = vec!["evaluate".to_owned(), "--preset".into(), self.preset.name().into()];
        let mut push = |flag: &str, v: String| a.extend([flag.to_owned(), v]);
        for c in &self.controllers {
            push("--controller", c.clone());
        }
        for t in &self.terrains {
            push("--terrain", t.display().to_string());
        }
        for s in &self.scenarios {
            push("--scenario", s.clone());
        }
        if let Some(n) = self.episodes {
            push("--episodes", n.to_string());
        }
        push("--seed", self.seed.to_string());
        for (c, f) in &self.weights {
            push("--weights", format!("{c}={}", f.display()));
        }
        if let Some(r) = self.training_runs {
            push("--training-runs", r.to_string());
        }
        push("--plant", self.plant.plant.name().into());
        push("--balance", if self.plant.balance { "on" } else { "off" }.into());
        // Its files absolute: the tasks run elsewhere.
        a.extend(self.robot.args());
        a
    }
}

/// A contestant as `evaluation.json` lists it.
#[derive(Serialize)]
struct ContestantInfo<'a> {
    controller: &'static str,
    run: usize,
    training_seed: Option<u64>,
    source: &'a str,
}

/// What `evaluation.json` holds.
#[derive(Serialize)]
struct Evaluation<'a> {
    preset: String,
    plant: &'static str,
    balance: bool,
    first_seed: u64,
    controllers: Vec<ContestantInfo<'a>>,
    scenarios: Vec<(&'a Scenario, u64)>,
    interrupted: bool,
    incomplete_cells: Vec<String>,
    cells: &'a [CellSummary],
    claims: &'a [Claim],
    across_runs: &'a [AcrossRuns],
    pooled_falls: &'a [PooledFalls],
    push_recovery: &'a [PushCurve],
    episodes: &'a [EpisodeRow],
}

/// An evaluation's statistics, as [`assemble`] wrote them.
#[derive(Clone, Debug)]
pub struct EvaluationResult {
    /// Every episode, in the evaluation's row order.
    pub rows: Vec<EpisodeRow>,
    /// Per (controller, terrain, scenario) cell.
    pub cells: Vec<CellSummary>,
    /// Every paired claim, Holm-corrected.
    pub claims: Vec<Claim>,
    /// The claims grouped over training runs.
    pub across_runs: Vec<AcrossRuns>,
    /// Falls per scenario, paired and pooled over terrains and training runs.
    pub pooled_falls: Vec<PooledFalls>,
    /// Push-recovery curves.
    pub curves: Vec<PushCurve>,
    /// The cells that lack episodes (`controller / terrain / scenario: k of n episodes`).
    pub incomplete: Vec<String>,
}

/// `gaitlab evaluate`: runs the units (one file per block of episodes in `OUT/units`) and writes
/// the outputs; returns the statistics. With `--shard`, runs that shard's units only and returns
/// `None`.
///
/// Ctrl-C stops it after the block in flight, which is lost: the finished blocks are kept as
/// unit files and written as outputs whose JSON and report name the incomplete cells
/// (`--resume` continues), and it fails with [`Interrupted`].
pub fn evaluate(o: &EvaluateOptions) -> Result<Option<EvaluationResult>> {
    // First: a Ctrl-C while the plan is built (a second or more) must stop the run, not kill it.
    super::interrupt::interrupt_flag()?;
    if o.batch.shard.is_some() && o.sink.is_some() {
        bail!("--spawn and --connect do nothing with --shard: a shard writes only unit files, `gaitlab merge` writes the outputs");
    }
    let plan = EvaluatePlan::new("evaluate", o)?;
    super::weights_check::warn(plan.weights_checks());
    if let Some(s) = &o.sink {
        s.check()?;
    }
    check_writable_dir(&o.out)?;
    let spec = plan.spec();
    let cells: usize = spec.scenarios.iter().map(|s| s.terrains.len()).sum::<usize>() * spec.kinds().len();
    println!(
        "== evaluate, preset {}: {} as {} (a trained one once per training run) on {}, {} (seeds {}..), in {} of ≤ \
         {} episodes ==",
        o.preset.name(),
        count(spec.kinds().len() as u64, "controller"),
        count(spec.contestants.len() as u64, "contestant"),
        count(cells as u64, "cell"),
        count(spec.total_episodes(), "episode"),
        o.seed,
        count(plan.units().len() as u64, "unit"),
        super::evaluate_units::BLOCK,
    );
    let seconds = estimate(plan.units(), plan.unit_seconds()?);
    match run_units(&plan, &o.out, o.batch, "evaluate", &seconds)? {
        Ran::Complete(finished) => assemble(&plan, finished, &o.out, o.sink.as_ref(), true).map(Some).map_err(|e| {
            match e.downcast::<Interrupted>() {
                Ok(Interrupted(why)) => {
                    Interrupted(format!("{why}; `gaitlab merge {}` makes them all", o.out.display())).into()
                }
                Err(e) => e,
            }
        }),
        Ran::Interrupted(finished, e) => {
            let r = assemble(&plan, finished, &o.out, o.sink.as_ref(), true)?;
            Err(Interrupted(format!(
                "{} cells incomplete (evaluation.json and report.md in {} name them; no worst-episode recordings until every unit is done); {}",
                r.incomplete.len(),
                o.out.display(),
                e.0
            ))
            .into())
        }
        Ran::Shard => Ok(None),
    }
}

/// Writes the evaluation's outputs into `out` from its finished units (canonical order; a
/// complete run has them all): `evaluation.json`, `evaluation.csv`, `report.md`, the figures,
/// and — when every unit is there and `worst` asks for them — the worst episode of each
/// (controller, scenario), re-run recorded into `sink` or `out/worst-<controller>-<scenario>.rrd`
/// (an interrupted `reproduce` does not: its Ctrl-C would cut the re-runs). What `evaluate` ends with,
/// what `gaitlab merge` runs, and the evaluation half of `reproduce`.
///
/// The worst episodes are re-run rather than recorded by every unit: an episode is a function
/// of its seed, so the re-run is the same episode (its metrics are checked against the row),
/// and it costs one recorded episode per (controller, scenario) instead of one per unit.
pub fn assemble(
    plan: &EvaluatePlan,
    finished: Vec<Finished<EpisodeBlock>>,
    out: &Path,
    sink: Option<&Sink>,
    worst: bool,
) -> Result<EvaluationResult> {
    let spec = plan.spec();
    let units = plan.units();
    let complete = finished.len() == units.len();
    let mut blocks = Vec::with_capacity(finished.len());
    let mut rows = Vec::with_capacity(finished.len());
    for f in finished {
        let k = units.iter().position(|u| *u == f.unit).with_context(|| format!("no evaluation unit `{}`", f.unit))?;
        blocks.push(plan.blocks()[k]);
        rows.push(f.outcome.rows);
    }
    let rows = in_row_order(spec, &blocks, rows);
    let first_seed = spec.first_seed;

    // A cell pools a controller's training runs: episodes × runs make it complete.
    let expected = |controller: &str, scenario: &str| {
        let runs = spec.kinds().into_iter().find(|k| k.name() == controller).map_or(0, |k| spec.runs_of(k));
        spec.scenarios.iter().find(|s| s.scenario.name == scenario).map_or(0, |s| s.episodes * runs)
    };
    let cells = summarise(&rows, expected, first_seed)?;
    let claims = compare(&rows)?;
    let runs = across_runs(&claims);
    let pooled = pooled_falls(&rows)?;
    let curves = push_recovery(&rows)?;
    let mut incomplete = Vec::new();
    for kind in spec.kinds() {
        for run in &spec.scenarios {
            for t in run.terrains.iter().map(|&i| &spec.terrains[i]) {
                let (s, n) = (&run.scenario.name, expected(kind.name(), &run.scenario.name));
                let done = cells
                    .iter()
                    .find(|x| x.controller == kind.name() && x.terrain == t.name && &x.scenario == s)
                    .map_or(0, |x| x.episodes);
                if done < n {
                    incomplete.push(format!("{} / {} / {s}: {done} of {n} episodes", kind.name(), t.name));
                }
            }
        }
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create `{}`", out.display()))?;
    let evaluation = Evaluation {
        preset: plan.preset().name().to_owned(),
        plant: spec.config.plant.kind.name(),
        balance: spec.config.balance,
        first_seed,
        controllers: spec
            .contestants
            .iter()
            .map(|c| ContestantInfo {
                controller: c.kind.name(),
                run: c.run,
                training_seed: c.training_seed,
                source: &c.source,
            })
            .collect(),
        scenarios: spec.scenarios.iter().map(|s| (&s.scenario, s.episodes)).collect(),
        interrupted: !complete,
        incomplete_cells: incomplete.clone(),
        cells: &cells,
        claims: &claims,
        across_runs: &runs,
        pooled_falls: &pooled,
        push_recovery: &curves,
        episodes: &rows,
    };
    write_json(&out.join("evaluation.json"), &evaluation)?;
    write_csv(&out.join("evaluation.csv"), &rows)?;
    figures(out, spec, &rows, &curves)?;
    let result = EvaluationResult { rows, cells, claims, across_runs: runs, pooled_falls: pooled, curves, incomplete };
    let report = report(spec, &result, !complete);
    std::fs::write(out.join("report.md"), &report)
        .with_context(|| format!("cannot write `{}`", out.join("report.md").display()))?;
    if complete && worst {
        record_worst(plan, out, sink, &result.rows)?;
    }
    println!("{report}");
    println!("evaluation written to {}", out.display());
    Ok(result)
}

/// One CSV row per episode.
fn write_csv(path: &Path, rows: &[EpisodeRow]) -> Result<()> {
    let mut s = String::from(
        "controller,run,terrain,scenario,episode,seed,variation,interrupted,fell,route_completed,sim_time_s,\
         rms_leg_error_rad,mean_abs_leg_torque_nm,zmp_inside_fraction,mean_zmp_margin_m,mean_lateral_deviation_m\n",
    );
    for r in rows {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},\"{}\",{},{},{},{},{},{},{},{},{}",
            r.controller,
            r.run + 1,
            r.terrain,
            r.scenario,
            r.episode,
            r.seed,
            r.variation.describe().replace('"', "'"),
            r.interrupted,
            m.fell,
            m.route_completed,
            m.sim_time_s,
            m.rms_leg_error_rad,
            m.mean_abs_leg_torque_nm,
            m.zmp_inside_fraction,
            m.mean_zmp_margin_m,
            m.mean_lateral_deviation_m
        );
    }
    std::fs::write(path, s).with_context(|| format!("cannot write `{}`", path.display()))
}

/// A box plot per metric: every episode, grouped by scenario and controller, terrains pooled.
fn figures(dir: &Path, spec: &EvalSpec, rows: &[EpisodeRow], curves: &[PushCurve]) -> Result<()> {
    for metric in &METRICS {
        let groups: Vec<BoxGroup> = spec
            .scenarios
            .iter()
            .map(|run| &run.scenario)
            .flat_map(|s| {
                spec.kinds().into_iter().map(move |kind| BoxGroup {
                    label: format!("{} {}", s.name, kind.name()),
                    color: color(color_of(kind.name())),
                    values: rows
                        .iter()
                        .filter(|r| !r.interrupted && r.scenario == s.name && r.controller == kind.name())
                        .map(|r| (metric.get)(&r.metrics))
                        .collect(),
                })
            })
            .filter(|g| !g.values.is_empty())
            .collect();
        let path = dir.join(format!("eval-{}.png", metric.key));
        save(&path, (1400, 700), &format!("held-out evaluation — {}", metric.key), |a| {
            box_plot(a, "every episode, terrains pooled", metric.key, &groups)
        })?;
    }
    push_figure(&dir.join("eval-push-recovery.png"), curves)
}

/// Survival rate against impulse: a panel per (terrain, direction), a line per controller.
fn push_figure(path: &Path, curves: &[PushCurve]) -> Result<()> {
    let mut cells: Vec<(&str, crate::scenario::Direction)> = Vec::new();
    for c in curves {
        if !cells.contains(&(c.terrain.as_str(), c.direction)) {
            cells.push((&c.terrain, c.direction));
        }
    }
    if cells.is_empty() {
        return Ok(());
    }
    let directions = cells.iter().map(|c| c.1).fold(Vec::new(), |mut v, d| {
        if !v.contains(&d) {
            v.push(d);
        }
        v
    });
    let rows = cells.len().div_ceil(directions.len());
    let panels: Vec<Panel> = cells
        .iter()
        .enumerate()
        .map(|(i, &(terrain, direction))| Panel {
            title: format!("{terrain}, push {}", direction.name()),
            x_label: "impulse (N·s)".into(),
            y_label: "episodes without a fall".into(),
            y_range: Some(-0.05..1.2),
            legend: i == 0,
            series: curves
                .iter()
                .filter(|c| c.terrain == terrain && c.direction == direction)
                .flat_map(|c| {
                    let col = color(color_of(&c.controller));
                    let points: Vec<(f64, f64)> = c.points.iter().map(|p| (p.impulse_ns, p.rate.estimate)).collect();
                    [
                        Series::new(Some(c.controller.clone()), col, Style::Line, points.clone()),
                        Series::new(None, col, Style::Dots, points),
                    ]
                })
                .chain(std::iter::once(Series::new(
                    None,
                    plotters::style::RGBColor(120, 120, 120),
                    Style::Dashed,
                    curves.iter().flat_map(|c| c.points.iter().map(|p| (p.impulse_ns, SURVIVAL))).collect(),
                )))
                .collect(),
            ..Default::default()
        })
        .collect();
    save(path, (400 * directions.len() as u32, 320 * rows as u32), "push recovery (survival vs impulse)", |a| {
        for (panel, area) in panels.iter().zip(a.split_evenly((rows, directions.len())).iter()) {
            panel.draw(area)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Re-runs, recorded, the worst episode (highest training cost J) of each (controller,
/// scenario), over all its training runs: one `.rrd` each, laid out like `compare`'s. The
/// re-run must give the row's metrics exactly, or the recording would show another episode.
fn record_worst(plan: &EvaluatePlan, out: &Path, sink: Option<&Sink>, rows: &[EpisodeRow]) -> Result<()> {
    let (spec, model) = (plan.spec(), plan.model());
    for kind in spec.kinds() {
        for s in spec.scenarios.iter().map(|run| &run.scenario) {
            let worst = rows
                .iter()
                .filter(|r| r.controller == kind.name() && r.scenario == s.name)
                .filter_map(|r| {
                    let t = spec.terrains.iter().find(|t| t.name == r.terrain)?;
                    let duration = spec.config.duration.unwrap_or(f64::INFINITY).min(r.metrics.sim_time_s.max(1e-9));
                    Some((r, t, cost_of(&r.metrics, duration)))
                })
                .max_by(|a, b| a.2.total_cmp(&b.2));
            let Some((row, terrain, _)) = worst else { continue };
            let c = spec
                .contestants
                .iter()
                .find(|c| c.kind == kind && c.run == row.run)
                .with_context(|| format!("no contestant {} run {}", kind.name(), row.run + 1))?;
            let sink = match sink {
                Some(s) => s.clone(),
                None => Sink::File(out.join(format!("worst-{}-{}.rrd", kind.name(), s.name))),
            };
            let plant_model = row.variation.plant_model(model);
            let plant_terrain = row.variation.plant_terrain(terrain);
            let gait = plan_for(terrain, model)?;
            let config =
                row.variation.plant_config(&spec.config, terrain, spec.config.duration.unwrap_or(gait.duration()));
            let name = format!(
                "evaluate worst {} (run {}) {} {} seed {}",
                kind.name(),
                c.run + 1,
                s.name,
                terrain.name,
                row.seed
            );
            let mut rec = open_recording(&sink, &name, &plant_model, &plant_terrain, &[kind])?;
            let ep = Episode::new(&plant_model, &plant_terrain, &gait, &config)?.with_servos(spec.servos.clone());
            let m = episode(&ep, kind, &c.params, Some(row.seed), Some(&mut rec), false, None)?;
            rec.finish()?;
            if m.interrupted {
                // The statistics were written whole before the recordings began.
                return Err(Interrupted(format!(
                    "the statistics in {} are complete, but the recording of the worst {} {} episode was cut short \
                     and the worst-episode recordings after it were not made",
                    out.display(),
                    kind.name(),
                    s.name,
                ))
                .into());
            }
            if serde_json::to_value(&m)? != serde_json::to_value(&row.metrics)? {
                anyhow::bail!(
                    "the re-run of {name} does not reproduce its unit's metrics: the episodes are not deterministic"
                );
            }
        }
    }
    Ok(())
}

fn pct(i: &crate::stats::Interval) -> String {
    format!("{:.0} % [{:.0}, {:.0}]", 100.0 * i.estimate, 100.0 * i.lower, 100.0 * i.upper)
}

/// `report.md`: the cells, the claims, and the verdict on the paper's controller claims.
fn report(spec: &EvalSpec, e: &EvaluationResult, interrupted: bool) -> String {
    let (cells, claims, curves, incomplete) = (&e.cells, &e.claims, &e.curves, &e.incomplete);
    let mut r = String::from("# Held-out evaluation\n\n");
    if interrupted || !incomplete.is_empty() {
        let _ = writeln!(
            r,
            "**Incomplete{}: {} cells lack episodes.** Statistics cover the episodes that ran.\n",
            if interrupted { " (interrupted)" } else { "" },
            incomplete.len()
        );
        for i in incomplete {
            let _ = writeln!(r, "- {i}");
        }
        r.push('\n');
    }
    let tests = match claims.len() {
        0 => "no claims are tested (they compare two controllers; this evaluation has one)".to_owned(),
        n => format!("claims are tested two-sided (Wilcoxon signed-rank on episodes where neither controller fell; exact McNemar for falls) and Holm-corrected over all {n} claims"),
    };
    let _ = writeln!(
        r,
        "Episode seeds {}.. (disjoint from the training episodes'); every controller runs the same episodes, so the comparisons are paired. Intervals are 95 % (Wilson for rates, seeded percentile bootstrap for medians); {tests}.\n",
        spec.first_seed,
    );
    r.push_str("## Cells\n\n| controller | terrain | scenario | episodes | fall rate | completed | median RMS leg error (rad) | median mean \\|τ\\| (N·m) | median ZMP inside |\n|---|---|---|---|---|---|---|---|---|\n");
    for c in cells {
        let m = |k: usize| &c.medians[k].1;
        let _ = writeln!(
            r,
            "| {} | {} | {} | {} | {} | {} | {:.4} [{:.4}, {:.4}] | {:.3} [{:.3}, {:.3}] | {} |",
            c.controller,
            c.terrain,
            c.scenario,
            c.episodes,
            pct(&c.fall_rate),
            pct(&c.completion_rate),
            m(0).estimate,
            m(0).lower,
            m(0).upper,
            m(1).estimate,
            m(1).lower,
            m(1).upper,
            pct(m(2)),
        );
    }
    r += &claims_section(spec, claims, &e.across_runs);
    r += &robustness_section(spec, cells, &e.across_runs, &e.pooled_falls);
    if !curves.is_empty() {
        r.push_str("\n## Push recovery\n\nLargest impulse survived in ≥ 90 % of episodes at it and every smaller impulse (N·s; — = not even the smallest); `eval-push-recovery.png` has the curves.\n\n| controller | terrain | direction | largest survived (N·s) | survival per impulse |\n|---|---|---|---|---|\n");
        for c in curves {
            let points: Vec<String> =
                c.points.iter().map(|p| format!("{}: {}/{}", p.impulse_ns, p.survived, p.episodes)).collect();
            let largest = c.largest_survived_ns.map_or("—".to_string(), |v| format!("{v}"));
            let _ = writeln!(
                r,
                "| {} | {} | {} | {largest} | {} |",
                c.controller,
                c.terrain,
                c.direction.name(),
                points.join(", ")
            );
        }
    }
    r.push_str("\nEvery pairwise claim (PID included, per training run) is in `evaluation.json` under `claims`, and grouped over training runs under `across_runs`.\n");
    r
}

/// What ANFFOPID is claimed to do better in `metric` (a [`METRICS`] key or `falls`), with the
/// paper's figures.
pub fn statement(metric: &str) -> &'static str {
    match metric {
        "rms_leg_error_rad" => "tracks better (Figs. 9, 11–15)",
        "mean_abs_leg_torque_nm" => "needs less torque (Fig. 10)",
        "zmp_inside_fraction" => "keeps the ZMP inside more (Fig. 16)",
        "mean_lateral_deviation_m" => "walks straighter (Figs. 12, 14, 15)",
        _ => "falls less",
    }
}

/// The verdict on a claim of ANFFOPID (`a`) over MCIWO-NN (`b`) across training runs: it holds
/// only when it holds in every run.
pub fn verdict(c: &AcrossRuns) -> String {
    match (c.a_better, c.b_better) {
        (a, 0) if a == c.runs => "holds".to_string(),
        (0, b) if b == c.runs => "reversed: MCIWO-NN better".to_string(),
        (0, 0) => "not shown".to_string(),
        (a, 0) => format!("holds in {a} of {} runs", c.runs),
        (0, b) => format!("reversed in {b} of {} runs", c.runs),
        _ => "depends on the training run".to_string(),
    }
}

/// Whether a grouped claim is one of the paper's (ANFFOPID against MCIWO-NN).
pub fn is_paper_claim(c: &AcrossRuns) -> bool {
    c.a == "anffopid" && c.b == "mciwo-nn"
}

/// The pairs per training run a grouped claim rests on (`30`, or `27–30` when runs differ).
pub fn pairs_per_run(claims: &[Claim], x: &AcrossRuns) -> String {
    let per_run: Vec<usize> = claims
        .iter()
        .filter(|c| {
            c.a == x.a && c.b == x.b && c.terrain == x.terrain && c.scenario == x.scenario && c.metric == x.metric
        })
        .map(|c| c.pairs)
        .collect();
    match (per_run.iter().min(), per_run.iter().max()) {
        (Some(lo), Some(hi)) if lo != hi => format!("{lo}–{hi}"),
        (Some(n), _) => n.to_string(),
        _ => String::new(),
    }
}

/// The report's section on the paper's controller claims (nominal scenario), as a markdown
/// heading and table.
pub fn claims_section(spec: &EvalSpec, claims: &[Claim], runs: &[AcrossRuns]) -> String {
    let mut r = String::new();
    let kinds = spec.kinds();
    if !["anffopid", "mciwo-nn"].iter().all(|name| kinds.iter().any(|k| k.name() == *name)) {
        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
        let _ = writeln!(
            r,
            "\n## The paper's controller claims (ANFFOPID vs MCIWO-NN)\n\nNot tested: they compare ANFFOPID with MCIWO-NN, and this evaluation has {}.",
            names.join(", ")
        );
        return r;
    }
    let trained_runs = kinds.into_iter().map(|k| spec.runs_of(k)).max().unwrap_or(1);
    let _ = writeln!(
        r,
        "\n## The paper's controller claims (ANFFOPID vs MCIWO-NN), held-out nominal episodes\n\nEach claim is tested in each of {trained_runs} training run(s) (run k of ANFFOPID against run k of MCIWO-NN, the same optimiser seed), across that run's paired episodes; the verdict says in how many runs it held after Holm's correction. It holds across training runs only when it holds in every run.\n"
    );
    r.push_str("| claim | terrain | pairs per run | runs: ANFFOPID better / MCIWO-NN better / no difference | median effect (rank-biserial, + favours ANFFOPID) | verdict |\n|---|---|---|---|---|---|\n");
    for c in runs.iter().filter(|c| is_paper_claim(c)).filter(|c| c.scenario == "nominal") {
        let none = c.runs - c.a_better - c.b_better;
        let _ = writeln!(
            r,
            "| ANFFOPID {} | {} | {} | {} / {} / {none} | {:+.2} | {} |",
            statement(&c.metric),
            c.terrain,
            pairs_per_run(claims, c),
            c.a_better,
            c.b_better,
            c.median_effect,
            verdict(c)
        );
    }
    r
}

/// The report's robustness section: per scenario family, each controller's falls, the paired
/// falls of ANFFOPID against MCIWO-NN pooled over terrains and runs, and how the paper's claims
/// came out.
pub fn robustness_section(
    spec: &EvalSpec,
    cells: &[CellSummary],
    runs: &[AcrossRuns],
    pooled: &[PooledFalls],
) -> String {
    let mut r = String::from("\n## Robustness: who holds up better, per scenario\n\nFalls over all terrains and training runs of the scenario (Wilson 95 % interval of the rate); the paired falls of ANFFOPID against MCIWO-NN pooled over the scenario's terrains and training runs (episodes where only one of them fell, exact McNemar, Holm over every scenario and pair of controllers); and how many of the ANFFOPID-vs-MCIWO-NN claims (per terrain and metric) hold in every training run, are reversed in every run, or neither (mixed or no difference).\n\n| scenario | controller | falls / episodes | fall rate | paired falls: only ANFFOPID / only MCIWO-NN, p (Holm) | ANFFOPID vs MCIWO-NN claims: holds / reversed / neither |\n|---|---|---|---|---|---|\n");
    for s in spec.scenarios.iter().map(|run| &run.scenario) {
        let mine: Vec<&AcrossRuns> =
            runs.iter().filter(|c| is_paper_claim(c)).filter(|c| c.scenario == s.name).collect();
        let holds = mine.iter().filter(|c| c.a_better == c.runs).count();
        let reversed = mine.iter().filter(|c| c.b_better == c.runs).count();
        let tally = match mine.len() {
            0 => "—".to_owned(),
            n => format!("{holds} / {reversed} / {}", n - holds - reversed),
        };
        let paired = pooled
            .iter()
            .find(|p| p.a == "anffopid" && p.b == "mciwo-nn" && p.scenario == s.name)
            .map(|p| {
                let who = p.better.as_deref().map_or("no difference".to_string(), |b| format!("{b} falls less"));
                format!("{} / {} of {} pairs, p = {:.3} ({who})", p.a_only, p.b_only, p.pairs, p.p_holm)
            })
            .unwrap_or_else(|| "—".to_owned());
        let kinds = spec.kinds();
        // The scenario's ANFFOPID-vs-MCIWO-NN columns go on ANFFOPID's row, their subject (on
        // the first row only when ANFFOPID is not evaluated, where they are empty).
        let subject = kinds.iter().position(|k| k.name() == "anffopid").unwrap_or(0);
        for (i, kind) in kinds.into_iter().enumerate() {
            let (falls, n) = cells
                .iter()
                .filter(|x| x.scenario == s.name && x.controller == kind.name())
                .fold((0, 0), |(f, n), x| (f + x.falls, n + x.episodes));
            let rate = crate::stats::wilson_interval(falls, n.max(1), 0.95).map(|i| pct(&i)).unwrap_or_default();
            let _ = writeln!(
                r,
                "| {} | {} | {falls} / {n} | {rate} | {} | {} |",
                s.name,
                kind.name(),
                if i == subject { paired.as_str() } else { "" },
                if i == subject { tally.as_str() } else { "" }
            );
        }
    }
    r
}
