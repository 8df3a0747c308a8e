//! `gaitlab evaluate`: the held-out evaluation (controllers × terrains × scenarios) with its
//! statistics, report, figures and the worst episode of each (controller, scenario) recorded.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::inputs::{
    controller_kind, load_model, load_terrain, shipped_runs, PlantChoice, MORE_TRAINING_RUNS, TERRAINS, WEIGHTS,
};
use super::interrupt::{interrupt_flag, Interrupted};
use super::optimizers::Preset;
use super::output::{check_writable_dir, write_json};
use super::progress::bar;
use super::simulate::{episode, open_recording, plan_for};
use crate::control::params::ParamFile;
use crate::eval::{
    across_runs, compare, push_recovery, run, summarise, AcrossRuns, CellSummary, Claim, Contestant, EpisodeRow,
    EvalError, EvalSpec, PushCurve, ScenarioRun, METRICS, SURVIVAL,
};
use crate::plot::boxplot::{box_plot, BoxGroup};
use crate::plot::chart::{color, save, Panel, Series, Style};
use crate::record::style::color_of;
use crate::record::Sink;
use crate::scenario::{Family, Scenario, SHIPPED};
use crate::sim::Episode;
use crate::terrain::Terrain;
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
    /// Episodes per cell, overriding the preset's.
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
}

/// First evaluation seed by default: far above the training episodes' seeds (0, the unperturbed
/// pose) and the 0–9 seeds tests and README tables use.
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
        }
    }
}

/// Episodes per cell of `scenario` for `preset`: nominal episodes are cheapest and carry the
/// paper's claims, so they get the most.
/// A push curve needs several episodes at each (direction, impulse): the default preset gives
/// each of the shipped scenario's 20 combinations 5 episodes per terrain.
fn episodes_for(preset: Preset, scenario: &Scenario) -> u64 {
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

/// Initial-pose seeds of the training episodes, from a weights file's provenance
/// (`training_seeds`); none when it has no such key (J(θ) was then computed on the unperturbed
/// pose, which no evaluation episode uses).
fn training_seeds(file: &ParamFile) -> Vec<u64> {
    match file.provenance.extra.get("training_seeds").and_then(|v| v.as_array()) {
        Some(seeds) => seeds.iter().filter_map(|s| s.as_u64()).collect(),
        None => Vec::new(),
    }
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

/// The controllers to evaluate with their parameters (a trained controller once per training
/// run: the `--weights` file, else the shipped runs), refusing seeds that overlap training.
fn contestants(o: &EvaluateOptions, seeds: &std::ops::RangeInclusive<u64>) -> Result<Vec<Contestant>> {
    let names: Vec<String> = if o.controllers.is_empty() {
        vec!["pid".into(), "anffopid".into(), "mciwo-nn".into()]
    } else {
        o.controllers.clone()
    };
    for (name, _) in &o.weights {
        if !names.iter().any(|n| n == name) {
            bail!("--weights {name}=…: `{name}` is not one of the evaluated controllers ({})", names.join(", "));
        }
    }
    let runs = o.training_runs.unwrap_or_else(|| runs_for(o.preset));
    if !(1..=SHIPPED_RUNS).contains(&runs) {
        bail!("--training-runs must be 1 to {SHIPPED_RUNS} (the shipped training runs), got {runs}");
    }
    let mut out = Vec::new();
    for name in &names {
        let kind = controller_kind(name)?;
        let files: Vec<(ParamFile, String)> = match o.weights.iter().find(|(n, _)| n == name) {
            Some((_, p)) => vec![(ParamFile::load_expecting(p, kind)?, p.display().to_string())],
            None => shipped_runs(kind)
                .into_iter()
                .take(runs)
                .map(|(path, text)| {
                    let p = Path::new(path);
                    Ok((ParamFile::parse(p, text)?.expecting(p, kind)?, path.to_string()))
                })
                .collect::<Result<_>>()?,
        };
        if files.is_empty() {
            out.push(Contestant { kind, run: 0, params: kind.preset(), source: "preset".into(), training_seed: None });
        }
        for (run, (file, source)) in files.into_iter().enumerate() {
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
            let training_seed = file.provenance.seed;
            out.push(Contestant { kind, run, params: file.values, source, training_seed });
        }
    }
    Ok(out)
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
    push_recovery: &'a [PushCurve],
    episodes: &'a [EpisodeRow],
}

/// `gaitlab evaluate`: returns the cell summaries and the claims.
pub fn evaluate(o: &EvaluateOptions) -> Result<(Vec<CellSummary>, Vec<Claim>)> {
    if o.episodes == Some(0) {
        bail!("--episodes must be at least 1");
    }
    let model = load_model(None)?;
    let base: Vec<PathBuf> = if o.terrains.is_empty() {
        TERRAINS.iter().map(|(n, _)| PathBuf::from(n)).collect()
    } else {
        o.terrains.clone()
    };
    let scenario_names: Vec<String> =
        if o.scenarios.is_empty() { SHIPPED.iter().map(|(n, _)| n.to_string()).collect() } else { o.scenarios.clone() };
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
            let t = load_terrain(p).with_context(|| format!("scenario `{}`", scenario.name))?;
            let i = match terrains.iter().position(|x| x.name == t.name) {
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
    let mut spec =
        EvalSpec { contestants: Vec::new(), terrains, scenarios, first_seed: o.seed, config: o.plant.config(None) };
    let seeds = spec.seeds()?;
    spec.contestants = contestants(o, &seeds)?;
    check_writable_dir(&o.out)?;
    if let Some(s) = &o.sink {
        s.check()?;
    }
    for t in &spec.terrains {
        plan_for(t)?;
    }

    let stop = interrupt_flag()?;
    let progress = bar(spec.total_episodes(), "evaluate", "episodes");
    let rows = run(&model, &spec, Some(&stop), &|| progress.inc(1))?;
    progress.finish_and_clear();
    let interrupted = stop.load(Ordering::Relaxed);

    // A cell pools a controller's training runs: episodes × runs make it complete.
    let expected = |controller: &str, scenario: &str| {
        let runs = spec.kinds().into_iter().find(|k| k.name() == controller).map_or(0, |k| spec.runs_of(k));
        spec.scenarios.iter().find(|s| s.scenario.name == scenario).map_or(0, |s| s.episodes * runs)
    };
    let cells = summarise(&rows, expected, o.seed)?;
    let claims = compare(&rows)?;
    let runs = across_runs(&claims);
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
    let evaluation = Evaluation {
        preset: o.preset.name().to_owned(),
        plant: o.plant.plant.name(),
        balance: o.plant.balance,
        first_seed: o.seed,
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
        interrupted,
        incomplete_cells: incomplete.clone(),
        cells: &cells,
        claims: &claims,
        across_runs: &runs,
        push_recovery: &curves,
        episodes: &rows,
    };
    write_json(&o.out.join("evaluation.json"), &evaluation)?;
    write_csv(&o.out.join("evaluation.csv"), &rows)?;
    figures(&o.out, &spec, &rows, &curves)?;
    let report = report(&spec, &cells, &claims, &runs, &curves, &incomplete, interrupted);
    std::fs::write(o.out.join("report.md"), &report)
        .with_context(|| format!("cannot write `{}`", o.out.join("report.md").display()))?;
    if !interrupted {
        record_worst(o, &model, &spec, &rows)?;
    }
    println!("{report}");
    println!("evaluation written to {}", o.out.display());
    if interrupted {
        return Err(Interrupted(format!(
            "{} cells incomplete; {} holds the episodes that ran (evaluation.json says which)",
            incomplete.len(),
            o.out.display()
        ))
        .into());
    }
    Ok((cells, claims))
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
/// scenario), over all its training runs: one `.rrd` each, laid out like `compare`'s.
fn record_worst(o: &EvaluateOptions, model: &crate::model::Model, spec: &EvalSpec, rows: &[EpisodeRow]) -> Result<()> {
    for kind in spec.kinds() {
        for s in spec.scenarios.iter().map(|run| &run.scenario) {
            let worst = rows
                .iter()
                .filter(|r| r.controller == kind.name() && r.scenario == s.name)
                .map(|r| {
                    let t = spec.terrains.iter().find(|t| t.name == r.terrain).expect("row of a spec terrain");
                    (
                        r,
                        t,
                        cost_of(
                            &r.metrics,
                            spec.config.duration.unwrap_or(f64::INFINITY).min(r.metrics.sim_time_s.max(1e-9)),
                        ),
                    )
                })
                .max_by(|a, b| a.2.total_cmp(&b.2));
            let Some((row, terrain, _)) = worst else { continue };
            let c = spec.contestants.iter().find(|c| c.kind == kind && c.run == row.run).expect("row of a contestant");
            let sink = match &o.sink {
                Some(s) => s.clone(),
                None => Sink::File(o.out.join(format!("worst-{}-{}.rrd", kind.name(), s.name))),
            };
            let plant_model = row.variation.plant_model(model);
            let plant_terrain = row.variation.plant_terrain(terrain);
            let gait = plan_for(terrain)?;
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
            let ep = Episode::new(&plant_model, &plant_terrain, &gait, &config)?;
            episode(&ep, kind, &c.params, Some(row.seed), Some(&mut rec), false, None)?;
            rec.finish()?;
        }
    }
    Ok(())
}

fn pct(i: &crate::stats::Interval) -> String {
    format!("{:.0} % [{:.0}, {:.0}]", 100.0 * i.estimate, 100.0 * i.lower, 100.0 * i.upper)
}

/// `report.md`: the cells, the claims, and the verdict on the paper's controller claims.
fn report(
    spec: &EvalSpec,
    cells: &[CellSummary],
    claims: &[Claim],
    runs: &[AcrossRuns],
    curves: &[PushCurve],
    incomplete: &[String],
    interrupted: bool,
) -> String {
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
    let _ = writeln!(
        r,
        "Episode seeds {}.. (disjoint from the training episodes'); every controller runs the same episodes, so the comparisons are paired. Intervals are 95 % (Wilson for rates, seeded percentile bootstrap for medians); claims are tested two-sided (Wilcoxon signed-rank on episodes where neither controller fell; exact McNemar for falls) and Holm-corrected over all {} claims.\n",
        spec.first_seed,
        claims.len()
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
    let statement = |metric: &str| match metric {
        "rms_leg_error_rad" => "tracks better (Figs. 9, 11–15)",
        "mean_abs_leg_torque_nm" => "needs less torque (Fig. 10)",
        "zmp_inside_fraction" => "keeps the ZMP inside more (Fig. 16)",
        "mean_lateral_deviation_m" => "walks straighter (Figs. 12, 14, 15)",
        _ => "falls less",
    };
    let verdict = |c: &AcrossRuns| match (c.a_better, c.b_better) {
        (a, 0) if a == c.runs => "holds".to_string(),
        (0, b) if b == c.runs => "reversed: MCIWO-NN better".to_string(),
        (0, 0) => "not shown".to_string(),
        (a, 0) => format!("holds in {a} of {} runs", c.runs),
        (0, b) => format!("reversed in {b} of {} runs", c.runs),
        _ => "depends on the training run".to_string(),
    };
    let paper = |c: &&AcrossRuns| c.a == "anffopid" && c.b == "mciwo-nn";
    let trained_runs = spec.kinds().into_iter().map(|k| spec.runs_of(k)).max().unwrap_or(1);
    let pairs = |x: &AcrossRuns| {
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
    };
    let _ = writeln!(
        r,
        "\n## The paper's controller claims (ANFFOPID vs MCIWO-NN), held-out nominal episodes\n\nEach claim is tested in each of {trained_runs} training run(s) (run k of ANFFOPID against run k of MCIWO-NN, the same optimiser seed), across that run's paired episodes; the verdict says in how many runs it held after Holm's correction. It holds across training runs only when it holds in every run.\n"
    );
    r.push_str("| claim | terrain | pairs per run | runs: ANFFOPID better / MCIWO-NN better / no difference | median effect (rank-biserial, + favours ANFFOPID) | verdict |\n|---|---|---|---|---|---|\n");
    for c in runs.iter().filter(paper).filter(|c| c.scenario == "nominal") {
        let none = c.runs - c.a_better - c.b_better;
        let _ = writeln!(
            r,
            "| ANFFOPID {} | {} | {} | {} / {} / {none} | {:+.2} | {} |",
            statement(&c.metric),
            c.terrain,
            pairs(c),
            c.a_better,
            c.b_better,
            c.median_effect,
            verdict(c)
        );
    }
    r.push_str("\n## Robustness: who holds up better, per scenario\n\nFalls over all terrains and training runs of the scenario (Wilson 95 % interval of the rate), and how many of the ANFFOPID-vs-MCIWO-NN claims (per terrain and metric) hold in every training run, are reversed in every run, or neither (mixed or no difference).\n\n| scenario | controller | falls / episodes | fall rate | ANFFOPID vs MCIWO-NN: holds / reversed / neither |\n|---|---|---|---|---|\n");
    for s in spec.scenarios.iter().map(|run| &run.scenario) {
        let mine: Vec<&AcrossRuns> = runs.iter().filter(paper).filter(|c| c.scenario == s.name).collect();
        let holds = mine.iter().filter(|c| c.a_better == c.runs).count();
        let reversed = mine.iter().filter(|c| c.b_better == c.runs).count();
        let tally = format!("{holds} / {reversed} / {}", mine.len() - holds - reversed);
        for (i, kind) in spec.kinds().into_iter().enumerate() {
            let (falls, n) = cells
                .iter()
                .filter(|x| x.scenario == s.name && x.controller == kind.name())
                .fold((0, 0), |(f, n), x| (f + x.falls, n + x.episodes));
            let rate = crate::stats::wilson_interval(falls, n.max(1), 0.95).map(|i| pct(&i)).unwrap_or_default();
            let _ = writeln!(
                r,
                "| {} | {} | {falls} / {n} | {rate} | {} |",
                s.name,
                kind.name(),
                if i == 0 { tally.as_str() } else { "" }
            );
        }
    }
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
