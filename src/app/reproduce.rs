//! `gaitlab reproduce`: the paper's section 6 in one command — the optimiser comparison
//! (Figs. 7–8), both controllers on the three terrains (Figs. 9–16), metrics, and a report that
//! checks each of the paper's claims against this run's numbers.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::compare::CONTESTANTS;
use super::evaluate::{
    self, claims_section, is_paper_claim, pairs_per_run, robustness_section, verdict, EvaluationResult,
};
use super::inputs::{PlantChoice, TERRAINS};
use super::interrupt::Interrupted;
use super::optimizers::{self, Preset};
use super::output::{check_writable_dir, metrics_markdown, write_json};
use super::progress::bar;
use super::reproduce_units::{ReproduceOutcome, ReproducePlan, RECORDING};
use super::robot::RobotSource;
use super::simulate::{plan_for, root_of};
use super::units::{estimate, run_units, BatchOptions, Ran};
use super::weights_check::WeightsCheck;
use crate::batch::{Finished, Plan};
use crate::eval::{EpisodeRow, ALPHA};
use crate::optim::stats::{median, rank_sum_test};
use crate::plot::figures::{self, Run, Walk};
use crate::record::style::label_of;
use crate::record::Sink;
use crate::sim::EpisodeMetrics;
use crate::stats::{holm_adjust, rank_biserial, signed_rank_test};
use crate::train::ComparisonReport;

/// Options of `gaitlab reproduce`.
#[derive(Clone, Debug)]
pub struct ReproduceOptions {
    /// Size of the optimiser comparison (the episodes are always the whole walks).
    pub preset: Preset,
    /// Output folder (figures, metrics, report, recordings).
    pub out: PathBuf,
    /// First optimiser seed (run r uses seed + r).
    pub seed: u64,
    /// A live viewer to stream every recording to instead of writing `.rrd` files into `out`
    /// (`Sink::Spawn` or `Sink::Connect`; `None` or a file sink: files in `out`).
    pub live: Option<Sink>,
    /// Plant and stabiliser of every episode (walks and training).
    pub plant: PlantChoice,
    /// `--shard` and `--resume`.
    pub batch: BatchOptions,
    /// The robot (default: the shipped biped).
    pub robot: RobotSource,
    /// Weights files by contestant (`anffopid=FILE`) in place of the shipped weights, for the
    /// walks and the evaluation (where that controller then has one training run).
    pub weights: Vec<(String, PathBuf)>,
}

/// One of the paper's claims and whether this run supports it.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// The figures the claim is read from.
    pub figures: &'static str,
    /// The claim, as the paper makes it.
    pub statement: &'static str,
    /// Whether this run's numbers support it.
    pub holds: bool,
    /// The numbers behind the verdict.
    pub evidence: String,
    /// What the verdict lacks when the run was interrupted (`k of n optimiser runs`, the
    /// evaluation's incomplete cells): the verdict is then one on the units that finished.
    pub incomplete: Option<String>,
}

/// What `reproduce` produced.
#[derive(Clone, Debug, Serialize)]
pub struct ReproduceSummary {
    /// The output folder.
    pub out: PathBuf,
    /// Every file in it, sorted.
    pub files: Vec<PathBuf>,
    /// The paper's claims, checked.
    pub claims: Vec<Claim>,
    /// Where ISMA stands against CMA-ES, which the paper does not compare: reported beside the
    /// claims, never part of them.
    pub versus_cmaes: String,
    /// Every (terrain, controller) episode, terrains in the paper's order.
    pub episodes: Vec<EpisodeMetrics>,
    /// Compute time: the units' wall-clock times added up (s).
    pub seconds: f64,
}

/// Figure files of the episodes: (figure number, terrain, view, file name).
const TRAJECTORY_FIGURES: [(u32, &str, View, &str); 5] = [
    (11, "stairs-up", View::Side, "fig11_stairs_up_side.png"),
    (12, "stairs-up", View::Top, "fig12_stairs_up_top.png"),
    (13, "stairs-down", View::Side, "fig13_stairs_down_side.png"),
    (14, "stairs-down", View::Top, "fig14_stairs_down_top.png"),
    (15, "flat", View::Top, "fig15_flat_top.png"),
];

/// The figures that need no terrain: (figure number, file name).
const SUMMARY_FIGURES: [(u32, &str); 4] =
    [(7, "fig07_convergence.png"), (8, "fig08_torque.png"), (9, "fig09_errors.png"), (10, "fig10_torques.png")];
const ZMP_FIGURE: &str = "fig16_zmp.png";

/// Side (x–z) or top (x–y) view of a walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum View {
    Side,
    Top,
}

/// `gaitlab reproduce`: runs everything (one unit file per optimiser run and per terrain in
/// `out/units`), writes `out`, returns what was found. With `--shard`, runs that shard's units
/// only and returns `None`.
///
/// Ctrl-C stops it after the unit in flight, which is lost: the finished units stay in
/// `out/units`, and the outputs are written from them as [`assemble`] writes a complete run's,
/// each marked incomplete where it lacks units (the report's title and claims, the pooled
/// figures' captions, the comparison's and the evaluation's JSON); it fails with
/// [`Interrupted`].
pub fn reproduce(o: &ReproduceOptions) -> Result<Option<ReproduceSummary>> {
    // First: a Ctrl-C while the plan is built (a second or more) must stop the run, not kill it.
    super::interrupt::interrupt_flag()?;
    let live = o.live.clone().filter(|s| !matches!(s, Sink::File(_)));
    if o.batch.shard.is_some() && live.is_some() {
        bail!("--spawn and --connect do nothing with --shard: a shard writes only unit files, `gaitlab merge` writes the outputs");
    }
    if let Some(sink) = &live {
        sink.check()?;
    }
    let plan = ReproducePlan::new(o.preset, o.seed, live.clone(), o.plant, &o.robot, &o.weights)?;
    check_writable_dir(&o.out)?;
    let runs = plan.runs();
    let blocks = plan.evaluation().units().len();
    println!(
        "== reproduce, preset {}: {} optimiser runs (Figs. 7–8), {} terrain walks (Figs. 11–16) and {blocks} blocks of \
         held-out episodes deciding the controller claims (Figs. 9–16, `evaluate --preset {}`), one unit each ==",
        o.preset.name(),
        runs.units().len(),
        plan.units().len() - runs.units().len() - blocks,
        o.preset.name(),
    );
    let seconds = estimate(plan.units(), plan.unit_seconds()?);
    match run_units(&plan, &o.out, o.batch, "reproduce", &seconds)? {
        Ran::Complete(finished) => assemble(&plan, finished, &o.out, live.as_ref()).map(Some),
        Ran::Interrupted(finished, e) => match assemble(&plan, finished, &o.out, live.as_ref()) {
            Ok(_) => Err(Interrupted(format!(
                "{}; the figures, metrics and report.md of the finished units are in {} (marked INCOMPLETE)",
                e.0,
                o.out.display()
            ))
            .into()),
            Err(w) => Err(w.context(e.0)),
        },
        Ran::Shard => Ok(None),
    }
}

/// Writes every output of `reproduce` into `out` from its finished units (canonical order): the
/// comparison's files, each terrain's recording, the figures, metrics and `report.md`. What
/// `reproduce` ends with and what `gaitlab merge` runs; `live` streams the comparison's
/// recording to a viewer instead of `out/optimizers.rrd`.
///
/// With only some of the units (an interrupted run) it writes what they make: the figures of
/// the walks that finished and, captioned INCOMPLETE, the figures pooling over runs or terrains;
/// the claims decided on what finished, each saying what it lacks; a report titled INTERRUPTED.
pub fn assemble(
    plan: &ReproducePlan,
    finished: Vec<Finished<ReproduceOutcome>>,
    out: &Path,
    live: Option<&Sink>,
) -> Result<ReproduceSummary> {
    let seconds: f64 = finished.iter().map(|f| f.provenance.seconds).sum();
    let (done, total) = (finished.len(), plan.units().len());
    let (mut outcomes, mut walks, mut episodes, mut blocks) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for f in finished {
        match f.outcome {
            ReproduceOutcome::Run(r) => outcomes.push(r),
            ReproduceOutcome::Episodes(b) => {
                blocks.push(Finished { unit: f.unit, provenance: f.provenance, artifacts: f.artifacts, outcome: b })
            }
            ReproduceOutcome::Walk(w) => {
                if let Some(rrd) = f.artifacts.get(RECORDING) {
                    let to = out.join(format!("{}.rrd", w.terrain));
                    std::fs::copy(rrd, &to)
                        .with_context(|| format!("cannot copy `{}` to `{}`", rrd.display(), to.display()))?;
                }
                let terrain = super::inputs::load_terrain_for(Path::new(&w.terrain), plan.model())?;
                let gait = plan_for(&terrain, plan.model())?;
                let runs = CONTESTANTS.iter().zip(w.traces).zip(&w.episodes);
                let runs = runs
                    .map(|((&kind, trace), m)| Run {
                        root: root_of(kind),
                        fell_at: m.fell.then_some(m.sim_time_s),
                        trace,
                    })
                    .collect();
                episodes.extend(w.episodes);
                walks.push(Walk { terrain, plan: gait, runs });
            }
        }
    }
    println!("\n== optimiser comparison (Figs. 7–8) ==");
    let report = optimizers::assemble(plan.runs(), &outcomes, out, live.cloned())?;
    println!("\n== held-out evaluation (the controller claims of Figs. 9–16) ==");
    let evaluation = evaluate::assemble(plan.evaluation(), blocks, &out.join(EVALUATION_DIR), live, done == total)
        .map_err(|e| match e.downcast::<Interrupted>() {
            Ok(Interrupted(why)) => Interrupted(format!(
                "{why}; the figures, metrics and report.md were not written; `gaitlab merge {}` writes everything",
                out.display()
            ))
            .into(),
            Err(e) => e,
        })?;
    let missing = Missing::of(plan, &report, &evaluation, &walks);
    let drawn = draw_figures(out, &report, &walks, &missing)?;
    let claims = check_claims(&report, &evaluation, &missing);
    let versus_cmaes = versus_cmaes(&report, missing.runs.as_deref());
    let incomplete: Vec<&str> =
        [&missing.runs, &missing.walks, &missing.evaluation].into_iter().flatten().map(String::as_str).collect();
    write_json(
        &out.join("metrics.json"),
        &WalkMetrics { interrupted: done < total, incomplete: &incomplete, episodes: &episodes },
    )?;
    write_file(&out.join("metrics.csv"), &metrics_csv(&episodes))?;
    let interrupted = (done < total).then_some((done, total));
    let text =
        report_markdown(plan, &report, &episodes, &claims, &versus_cmaes, &evaluation, seconds, &drawn, interrupted);
    write_file(&out.join("report.md"), &text)?;
    let files = list_files(out)?;
    print_summary(out, &claims, &versus_cmaes, &files, seconds);
    Ok(ReproduceSummary { out: out.to_owned(), files, claims, versus_cmaes, episodes, seconds })
}

/// `metrics.json`: the terrain walks' episode metrics (one per terrain × controller), and
/// whether the run they come from was interrupted and what it lacks (like `evaluation.json`'s
/// `interrupted` and `incomplete_cells`), so that a shorter file says why it is short.
#[derive(Serialize)]
struct WalkMetrics<'a> {
    interrupted: bool,
    /// Each incomplete part, e.g. `2 of 3 terrains walked` (empty when complete).
    incomplete: &'a [&'a str],
    episodes: &'a [EpisodeMetrics],
}

/// The subfolder of `reproduce`'s output with the evaluation's files (those of
/// `gaitlab evaluate --preset P`).
pub const EVALUATION_DIR: &str = "evaluate";

/// What an interrupted run's outputs lack, per part: `None` where the part is complete.
#[derive(Debug, Default)]
struct Missing {
    /// The optimiser comparison's (Figs. 7–8): `k of n optimiser runs`.
    runs: Option<String>,
    /// The terrain walks' (Figs. 9–16's trajectories): `k of n terrains walked`.
    walks: Option<String>,
    /// The held-out evaluation's (the controller claims): `k of n cells incomplete`.
    evaluation: Option<String>,
}

impl Missing {
    fn of(plan: &ReproducePlan, report: &ComparisonReport, evaluation: &EvaluationResult, walks: &[Walk]) -> Self {
        let runs_done: usize = report.summaries.iter().map(|s| s.best_costs.len()).sum();
        let runs_total = plan.runs().units().len();
        let spec = plan.evaluation().spec();
        let cells = spec.scenarios.iter().map(|s| s.terrains.len()).sum::<usize>() * spec.kinds().len();
        Missing {
            runs: (runs_done < runs_total).then(|| format!("{runs_done} of {runs_total} optimiser runs")),
            walks: (walks.len() < TERRAINS.len())
                .then(|| format!("{} of {} terrains walked", walks.len(), TERRAINS.len())),
            evaluation: (!evaluation.incomplete.is_empty())
                .then(|| format!("{} of the evaluation's {cells} cells incomplete", evaluation.incomplete.len())),
        }
    }
}

/// Writes Figs. 7–16 into `dir`, those that the finished units make (`missing` says what is
/// missing: the comparison's figures need a run, a walk's figures its walk, the pooled ones at
/// least one walk, and their captions say what they lack); returns the files drawn.
fn draw_figures(dir: &Path, report: &ComparisonReport, walks: &[Walk], missing: &Missing) -> Result<Vec<&'static str>> {
    let pb = bar((SUMMARY_FIGURES.len() + TRAJECTORY_FIGURES.len() + 1) as u64, "figures", "PNGs");
    let mut drawn = Vec::new();
    let [f7, f8, f9, f10] = SUMMARY_FIGURES.map(|(_, f)| f);
    if !report.summaries.is_empty() {
        figures::fig07_convergence(&dir.join(f7), report, missing.runs.as_deref())?;
        figures::fig08_torque(&dir.join(f8), report, missing.runs.as_deref())?;
        drawn.extend([f7, f8]);
    }
    if !walks.is_empty() {
        figures::fig09_errors(&dir.join(f9), walks, missing.walks.as_deref())?;
        figures::fig10_torques(&dir.join(f10), walks, missing.walks.as_deref())?;
        drawn.extend([f9, f10]);
    }
    pb.inc(4);
    for (n, terrain, view, file) in TRAJECTORY_FIGURES {
        if let Some(walk) = walks.iter().find(|w| w.terrain.name == terrain) {
            match view {
                View::Side => figures::side_view(&dir.join(file), n, walk)?,
                View::Top => figures::top_view(&dir.join(file), n, walk)?,
            }
            drawn.push(file);
        }
        pb.inc(1);
    }
    if !walks.is_empty() {
        figures::fig16_zmp(&dir.join(ZMP_FIGURE), walks, missing.walks.as_deref())?;
        drawn.push(ZMP_FIGURE);
    }
    pb.finish_and_clear();
    Ok(drawn)
}

/// A controller claim of the paper decided by the evaluation: ANFFOPID better than MCIWO-NN in
/// `metric` on every paper terrain under the nominal scenario, in every training run (each run
/// a Wilcoxon signed-rank test over its paired episodes, Holm-corrected with every claim of the
/// evaluation).
fn evaluated_claim(
    figures: &'static str,
    statement: &'static str,
    metric: &str,
    unit: &str,
    e: &EvaluationResult,
) -> Claim {
    let mut holds = true;
    let mut evidence = String::new();
    let median = |controller: &str, terrain: &str| {
        e.cells
            .iter()
            .find(|c| c.controller == controller && c.terrain == terrain && c.scenario == NOMINAL)
            .and_then(|c| c.medians.iter().find(|(k, _)| k == metric))
            .map_or(f64::NAN, |(_, i)| i.estimate)
    };
    for (t, _) in TERRAINS {
        let found = e
            .across_runs
            .iter()
            .find(|c| is_paper_claim(c) && c.scenario == NOMINAL && c.terrain == t && c.metric == metric);
        let Some(c) = found else {
            holds = false;
            let _ = write!(evidence, "{t}: no paired episodes where neither fell; ");
            continue;
        };
        holds &= c.a_better == c.runs;
        let _ = write!(
            evidence,
            "{t}: {} (ANFFOPID better in {} of {} training runs, MCIWO-NN in {}; {} pairs per run; medians ANFFOPID {:.4} vs MCIWO-NN {:.4} {unit}; median effect {:+.2}); ",
            verdict(c),
            c.a_better,
            c.runs,
            c.b_better,
            pairs_per_run(&e.claims, c),
            median("anffopid", t),
            median("mciwo-nn", t),
            c.median_effect
        );
    }
    let _ = write!(
        evidence,
        "held-out nominal episodes; per training run a Wilcoxon signed-rank test on the pairs where neither fell, Holm-corrected over the evaluation's {} claims ({EVALUATION_DIR}/report.md).",
        e.claims.len()
    );
    Claim { figures, statement, holds, evidence, incomplete: None }
}

/// The evaluation's nominal scenario: the training conditions on unseen initial poses.
const NOMINAL: &str = "nominal";

/// Lowest median ZMP-inside fraction (lower end of its 95 % bootstrap interval) of a cell for
/// "the ZMP stays inside the support polygon": the measured ZMP jumps at every impact.
const INSIDE: f64 = 0.99;

/// Fig. 16 from the evaluation's nominal episodes: (a) in every (controller, terrain) cell the
/// median ZMP-inside fraction is at least [`INSIDE`] (the lower end of its bootstrap interval);
/// (b) flat ground keeps the ZMP farther from the polygon's edge than each staircase: per
/// controller, training run and staircase, a Wilcoxon signed-rank test of the mean ZMP margin on
/// episodes paired by seed (neither fell), Holm-corrected over those tests, must show flat larger.
fn zmp_claim(e: &EvaluationResult) -> Claim {
    let mut evidence = String::new();
    let mut inside = true;
    for kind in CONTESTANTS {
        for (t, _) in TERRAINS {
            let cell = e.cells.iter().find(|c| c.controller == kind.name() && c.terrain == t && c.scenario == NOMINAL);
            let m = cell.and_then(|c| c.medians.iter().find(|(k, _)| k == "zmp_inside_fraction")).map(|(_, i)| i);
            inside &= m.is_some_and(|i| i.lower >= INSIDE);
            if let Some(i) = m {
                let _ = write!(
                    evidence,
                    "{t} {}: median inside {:.1} % [{:.1}, {:.1}]; ",
                    kind.name(),
                    100.0 * i.estimate,
                    100.0 * i.lower,
                    100.0 * i.upper
                );
            }
        }
    }
    let tests = margin_tests(&e.rows);
    let p: Vec<f64> = tests.iter().map(|t| t.p_value).collect();
    let adjusted = holm_adjust(&p).unwrap_or_else(|_| vec![1.0; p.len()]);
    let mut shown = 0;
    for (t, p_holm) in tests.iter().zip(&adjusted) {
        let flat_larger = *p_holm <= ALPHA && t.effect > 0.0;
        shown += usize::from(flat_larger);
        let _ = write!(
            evidence,
            "{} run {} flat vs {}: median margin {:.1} vs {:.1} mm over {} pairs, effect {:+.2}, Holm p = {:.3}{}; ",
            t.controller,
            t.run + 1,
            t.stairs,
            1000.0 * t.flat_median,
            1000.0 * t.stairs_median,
            t.pairs,
            t.effect,
            p_holm,
            if flat_larger { "" } else { " (not shown)" }
        );
    }
    let centred = !tests.is_empty() && shown == tests.len();
    let _ = write!(
        evidence,
        "inside ≥ {:.0} % in every cell: {}; flat more centred than both stairs in every controller and training run: {} ({shown} of {} tests).",
        100.0 * INSIDE,
        yes(inside),
        yes(centred),
        tests.len()
    );
    Claim {
        figures: "Fig. 16",
        statement: "The ZMP stays inside the support polygon, closer to its centre on flat ground than on the stairs.",
        holds: inside && centred,
        evidence,
        incomplete: None,
    }
}

/// Flat ground against one staircase for one controller's training run: the mean ZMP margin on
/// nominal episodes paired by seed.
struct MarginTest {
    controller: String,
    run: usize,
    stairs: &'static str,
    pairs: usize,
    flat_median: f64,
    stairs_median: f64,
    /// Rank-biserial of flat − stairs: positive when flat has the larger margin.
    effect: f64,
    p_value: f64,
}

/// The [`MarginTest`]s of every contestant's training run against both staircases.
fn margin_tests(rows: &[EpisodeRow]) -> Vec<MarginTest> {
    let mut out = Vec::new();
    let mut seen: Vec<(&str, usize)> = Vec::new();
    for r in rows.iter().filter(|r| CONTESTANTS.iter().any(|k| k.name() == r.controller)) {
        if !seen.contains(&(r.controller.as_str(), r.run)) {
            seen.push((&r.controller, r.run));
        }
    }
    for (controller, run) in seen {
        let on = |t: &str| -> Vec<&EpisodeRow> {
            rows.iter()
                .filter(|r| r.controller == controller && r.run == run && r.terrain == t && r.scenario == NOMINAL)
                .filter(|r| !r.interrupted && !r.metrics.fell)
                .collect()
        };
        let flat = on("flat");
        for stairs in ["stairs-up", "stairs-down"] {
            let other = on(stairs);
            let pairs: Vec<(f64, f64)> = flat
                .iter()
                .filter_map(|f| {
                    other
                        .iter()
                        .find(|o| o.seed == f.seed)
                        .map(|o| (f.metrics.mean_zmp_margin_m, o.metrics.mean_zmp_margin_m))
                })
                .collect();
            let (x, y): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
            let Ok(test) = signed_rank_test(&x, &y) else { continue };
            out.push(MarginTest {
                controller: controller.to_owned(),
                run,
                stairs,
                pairs: pairs.len(),
                flat_median: median(&x),
                stairs_median: median(&y),
                effect: rank_biserial(&test),
                p_value: test.p_value,
            });
        }
    }
    out
}

/// "name median (p vs ISMA)" for each of the paper's optimisers' `values`, and whether ISMA's
/// median is the lowest of them: the paper's claims are about its five, so CMA-ES is left out
/// here (its line is [`ComparisonReport::versus_cmaes`]).
fn isma_lowest(
    report: &ComparisonReport,
    unit: &str,
    values: fn(&crate::train::OptimizerSummary) -> &[f64],
) -> (bool, String) {
    let paper: Vec<&crate::train::OptimizerSummary> = report.summaries.iter().filter(|s| s.in_paper()).collect();
    let isma = paper.iter().copied().find(|s| s.optimizer == "isma");
    let mut evidence = String::from("median over runs: ");
    for &s in &paper {
        let p = isma.filter(|i| i.optimizer != s.optimizer).and_then(|i| rank_sum_test(values(i), values(s)).ok());
        let p = p.map_or(String::new(), |t| format!(", rank-sum p vs ISMA = {:.3}", t.p_value));
        let falls: usize = s.falls_per_run.iter().sum();
        let _ = write!(evidence, "{} {:.4}{unit} ({falls} falls{p}); ", label_of(&s.optimizer), median(values(s)));
    }
    let lowest = paper.iter().copied().min_by(|a, b| median(values(a)).total_cmp(&median(values(b))));
    let holds = lowest.is_some_and(|s| s.optimizer == "isma");
    let _ = write!(evidence, "{} runs per optimiser.", report.runs);
    (holds, evidence)
}

/// The report's line on ISMA against CMA-ES (the comparison's [`ComparisonReport::versus_cmaes`]),
/// saying so when a run is missing (`incomplete`: what the comparison lacks) or either has none.
fn versus_cmaes(report: &ComparisonReport, incomplete: Option<&str>) -> String {
    let line =
        report.versus_cmaes.clone().unwrap_or_else(|| "ISMA or CMA-ES has no finished run: no comparison.".into());
    match incomplete {
        Some(what) => format!("{line} INCOMPLETE: {what}."),
        None => line,
    }
}

/// Each of the paper's section-6 claims against this run: the optimisers' from the comparison,
/// the controllers' from the held-out evaluation; `missing` marks those decided on part of
/// their units.
fn check_claims(report: &ComparisonReport, e: &EvaluationResult, missing: &Missing) -> Vec<Claim> {
    let (cost_holds, cost) = isma_lowest(report, "", |s| &s.best_costs);
    let (torque_holds, torque) = isma_lowest(report, " N·m", |s| &s.torque_per_run);
    let mut claims = vec![
        Claim {
            figures: "Fig. 7",
            statement: "ISMA reaches the lowest cost of the paper's five optimisers.",
            holds: cost_holds,
            evidence: format!("{cost} {}", report.verdict),
            incomplete: missing.runs.clone(),
        },
        Claim {
            figures: "Fig. 8",
            statement: "ISMA's controllers need the least joint torque (of the paper's five optimisers).",
            holds: torque_holds,
            evidence: torque,
            incomplete: missing.runs.clone(),
        },
        evaluated_claim(
            "Fig. 9",
            "ANFFOPID has lower joint errors than MCIWO-NN on every terrain.",
            "rms_leg_error_rad",
            "rad RMS leg error",
            e,
        ),
        evaluated_claim(
            "Fig. 10",
            "ANFFOPID needs less joint torque than MCIWO-NN on every terrain.",
            "mean_abs_leg_torque_nm",
            "N·m mean |τ| legs",
            e,
        ),
        evaluated_claim(
            "Figs. 12, 14, 15",
            "ANFFOPID's footsteps track the reference line better than MCIWO-NN's.",
            "mean_lateral_deviation_m",
            "m mean lateral deviation",
            e,
        ),
        zmp_claim(e),
    ];
    for c in &mut claims[2..] {
        c.incomplete = missing.evaluation.clone();
    }
    claims
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// One CSV row per (terrain, controller) episode.
fn metrics_csv(episodes: &[EpisodeMetrics]) -> String {
    let mut s = String::from(
        "terrain,controller,fell,fall_reason,sim_time_s,footsteps_completed,footsteps_planned,route_completed,\
         rms_leg_error_rad,mean_abs_leg_torque_nm,peak_torque_nm,zmp_inside_fraction,mean_zmp_margin_m,\
         min_zmp_margin_m,mean_lateral_deviation_m,mean_footstep_error_m\n",
    );
    for m in episodes {
        let reason = m.fall_reason.as_ref().map_or(String::new(), |r| r.to_string().replace('"', "'"));
        let _ = writeln!(
            s,
            "{},{},{},\"{reason}\",{},{},{},{},{},{},{},{},{},{},{},{}",
            m.terrain,
            m.controller,
            m.fell,
            m.sim_time_s,
            m.footsteps_completed,
            m.footsteps_planned,
            m.route_completed,
            m.rms_leg_error_rad,
            m.mean_abs_leg_torque_nm,
            m.peak_torque_nm,
            m.zmp_inside_fraction,
            m.mean_zmp_margin_m,
            m.min_zmp_margin_m,
            m.mean_lateral_deviation_m,
            m.mean_footstep_error_m
        );
    }
    s
}

/// `report.md`: every claim with its verdict and numbers, the metrics, and the figures `drawn`;
/// `interrupted` (finished units, all units) titles an interrupted run's report so.
#[allow(clippy::too_many_arguments)]
fn report_markdown(
    plan: &ReproducePlan,
    r: &ComparisonReport,
    episodes: &[EpisodeMetrics],
    claims: &[Claim],
    versus_cmaes: &str,
    e: &EvaluationResult,
    seconds: f64,
    drawn: &[&str],
    interrupted: Option<(usize, usize)>,
) -> String {
    let preset = plan.runs().preset();
    let spec = plan.evaluation().spec();
    let mut s = match interrupted {
        Some((done, total)) => format!(
            "# gaitlab reproduce — paper section 6 — INTERRUPTED\n\n**INCOMPLETE: this run was interrupted (Ctrl-C) \
             with {done} of its {total} units finished** (in `units/`; the same command with `--resume` continues \
             from them, `gaitlab merge` then writes the complete outputs). Below is what the finished units make; \
             every claim, section and figure that lacks units says so.\n\n"
        ),
        None => String::new(),
    };
    s += &format!(
        "# gaitlab reproduce — paper section 6\n\nPreset `{}`: {} runs per optimiser, population {} × {} iterations, seed {}. \
         The controller claims (Figs. 9–16) are decided by the held-out evaluation of `gaitlab evaluate --preset {}` \
         (its files are in `{EVALUATION_DIR}/`): {} training run(s) of each controller on {} paired nominal \
         episodes per terrain (seeds {}..), never by one episode; the one-episode walks with each contestant's first \
         run draw the trajectory figures. Compute time {seconds:.1} s (wall clock, summed over the units).\n\n## The paper's claims\n\n",
        preset.name(),
        r.runs,
        r.population,
        r.iterations,
        r.seed,
        preset.name(),
        spec.kinds().into_iter().map(|k| spec.runs_of(k)).max().unwrap_or(1),
        spec.scenarios.iter().find(|x| x.scenario.name == NOMINAL).map_or(0, |x| x.episodes),
        spec.first_seed,
    );
    let held = claims.iter().filter(|c| c.holds).count();
    let _ = writeln!(s, "{held} of {} claims are supported by this run.\n", claims.len());
    for c in claims {
        let verdict = match (c.holds, &c.incomplete) {
            (true, None) => "supported.".to_owned(),
            (false, None) => "NOT supported.".to_owned(),
            (true, Some(what)) => format!("supported so far — INCOMPLETE: {what}."),
            (false, Some(what)) => format!("NOT supported so far — INCOMPLETE: {what}."),
        };
        let _ = writeln!(s, "- **{}** — {} **{verdict}** {}\n", c.figures, c.statement, c.evidence);
    }
    s += &weights_section(plan.evaluation().weights_checks());
    // Its own section, after the claims and not counted in them: the paper never ran CMA-ES.
    let _ = writeln!(s, "## Beside the paper: ISMA against CMA-ES\n\n{versus_cmaes}\n");
    s += &claims_section(spec, &e.claims, &e.across_runs);
    s += &robustness_section(spec, &e.cells, &e.across_runs, &e.pooled_falls);
    s += "\n## Episodes of the figures (first training run, unperturbed pose)\n\n";
    for (t, _) in TERRAINS {
        let rows: Vec<&EpisodeMetrics> = episodes.iter().filter(|m| m.terrain == t).collect();
        if rows.is_empty() {
            let _ = writeln!(s, "### {t}\n\nINCOMPLETE: not walked (the run was interrupted before this unit).\n");
        } else {
            let _ = writeln!(s, "### {t}\n\n{}", metrics_markdown(&rows));
        }
    }
    s += "## Figures\n\n";
    let mut all: Vec<(u32, &str)> = SUMMARY_FIGURES.to_vec();
    all.extend(TRAJECTORY_FIGURES.iter().map(|f| (f.0, f.3)));
    all.push((16, ZMP_FIGURE));
    all.sort();
    for (n, f) in all {
        if drawn.contains(&f) {
            let _ = writeln!(s, "![Fig. {n}]({f})\n");
        } else {
            let _ = writeln!(s, "Fig. {n} (`{f}`): INCOMPLETE, not drawn: its units did not finish.\n");
        }
    }
    s += "Files: `metrics.json`, `metrics.csv` (one row per terrain × controller), `report.json`, `convergence.csv`, \
          `torque.csv`, `rank_sum.csv` (optimisers); recordings `optimizers.rrd` and one `.rrd` per terrain; the \
          evaluation's `evaluation.json`, `evaluation.csv`, `report.md`, figures and worst episodes in `evaluate/`.\n";
    s
}

/// The report's section on the weights files used: whether each one's fingerprint matches the
/// current code ([`super::weights_check`]), and what differs.
fn weights_section(checks: &[WeightsCheck]) -> String {
    let mut s = "## Weights files and the current code

"
    .to_owned();
    if checks.is_empty() {
        s += "No trained weights were used.

";
        return s;
    }
    let matching = checks.iter().filter(|c| c.matches()).count();
    let _ = writeln!(
        s,
        "{matching} of {} weights files were trained on the robot, servos, plant, plans, cost and controller of the \
         current code (their recorded fingerprint matches the one recomputed now):\n",
        checks.len()
    );
    for c in checks {
        let regenerate = if c.matches() { String::new() } else { format!("; regenerate with `{}`", c.regenerate) };
        let _ = writeln!(s, "- `{}`: {}{regenerate}", c.file, c.status());
    }
    s += "\n";
    s
}

fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write `{}`", path.display()))
}

/// The files of `dir`, sorted by name.
fn list_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).with_context(|| format!("cannot list `{}`", dir.display()))?;
    let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
    files.sort();
    Ok(files)
}

fn print_summary(dir: &Path, claims: &[Claim], versus_cmaes: &str, files: &[PathBuf], seconds: f64) {
    println!("\n== the paper's claims ==");
    for c in claims {
        let incomplete = c.incomplete.as_ref().map_or(String::new(), |what| format!(" (INCOMPLETE: {what})"));
        println!("  [{}] {:<17} {}{incomplete}", if c.holds { "holds" } else { "FAILS" }, c.figures, c.statement);
    }
    println!("\n== beside the paper ==\n  {versus_cmaes}");
    println!("\n{} files in {} ({seconds:.1} s):", files.len(), dir.display());
    for f in files {
        println!("  {}", f.display());
    }
    println!("\nRead {}/report.md; open the recordings with: rerun {}/*.rrd", dir.display(), dir.display());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::metrics::{MetricsAccumulator, MetricsHeader};

    fn episode(terrain: &str, controller: &str, rms: f64) -> EpisodeMetrics {
        let header = MetricsHeader {
            controller: controller.into(),
            terrain: terrain.into(),
            stairs: None,
            seed: None,
            interrupted: false,
            dt: 1e-3,
            fall_reason: None,
            diverged: false,
            footsteps_planned: 0,
            route_completed: true,
            plant: Default::default(),
            balance: true,
        };
        EpisodeMetrics { rms_leg_error_rad: rms, ..MetricsAccumulator::new(18).finish(header) }
    }

    fn row(terrain: &str, controller: &str, run: usize, seed: u64, margin: f64) -> EpisodeRow {
        let metrics = EpisodeMetrics { mean_zmp_margin_m: margin, ..episode(terrain, controller, 0.01) };
        EpisodeRow {
            controller: controller.into(),
            run,
            terrain: terrain.into(),
            scenario: NOMINAL.into(),
            episode: seed,
            seed,
            variation: crate::scenario::Variation::Nominal,
            interrupted: false,
            metrics,
        }
    }

    fn result(across_runs: Vec<crate::eval::AcrossRuns>, rows: Vec<EpisodeRow>) -> EvaluationResult {
        EvaluationResult {
            rows,
            cells: vec![],
            claims: vec![],
            across_runs,
            pooled_falls: vec![],
            curves: vec![],
            incomplete: vec![],
        }
    }

    #[test]
    fn a_controller_claim_holds_only_in_every_run_on_every_terrain() {
        let grouped = |terrain: &str, a_better| crate::eval::AcrossRuns {
            a: "anffopid".into(),
            b: "mciwo-nn".into(),
            terrain: terrain.into(),
            scenario: NOMINAL.into(),
            metric: "rms_leg_error_rad".into(),
            runs: 5,
            a_better,
            b_better: 0,
            median_effect: 0.6,
        };
        let claim = |r: &EvaluationResult| evaluated_claim("Fig. 9", "", "rms_leg_error_rad", "rad", r);
        let all: Vec<_> = TERRAINS.iter().map(|(t, _)| grouped(t, 5)).collect();
        assert!(claim(&result(all.clone(), vec![])).holds);
        let mut short = all.clone();
        short[2].a_better = 4;
        let c = claim(&result(short, vec![]));
        assert!(!c.holds);
        assert!(c.evidence.contains("stairs-down: holds in 4 of 5 runs"), "{}", c.evidence);
        // A terrain without pairs (every episode fell) decides nothing.
        assert!(!claim(&result(all[..2].to_vec(), vec![])).holds);
    }

    #[test]
    fn flat_ground_is_more_centred_only_when_the_paired_test_shows_it() {
        // 12 seeds; on the stairs the margin is flat's minus `gap(k)` for seed k.
        let rows = |gap: fn(u64) -> f64| -> Vec<EpisodeRow> {
            (0..12u64)
                .flat_map(|k| {
                    let m = 0.03 + k as f64 * 1e-3;
                    CONTESTANTS.into_iter().flat_map(move |c| {
                        [
                            row("flat", c.name(), 0, k, m),
                            row("stairs-up", c.name(), 0, k, m - gap(k)),
                            row("stairs-down", c.name(), 0, k, m - gap(k)),
                        ]
                    })
                })
                .collect()
        };
        // Flat larger in every pair, by distinct amounts: exact p = 2/2¹² for each of 4 tests.
        let tests = margin_tests(&rows(|k| 0.01 + k as f64 * 1e-4));
        assert_eq!(tests.len(), 4);
        assert!(tests.iter().all(|t| t.pairs == 12 && t.effect == 1.0 && (t.p_value - 2.0 / 4096.0).abs() < 1e-12));
        let c = zmp_claim(&result(vec![], rows(|k| 0.01 + k as f64 * 1e-4)));
        assert!(c.evidence.contains("(4 of 4 tests)"), "{}", c.evidence);
        // No cells: "inside" is not shown, so the claim fails even though flat is more centred.
        assert!(!c.holds);
        // Differences of alternating sign: nothing shown.
        let c = zmp_claim(&result(vec![], rows(|k| if k % 2 == 0 { 0.001 } else { -0.001 } * (1 + k) as f64)));
        assert!(!c.holds && c.evidence.contains("(0 of 4 tests)"), "{}", c.evidence);
    }
}
