//! `gaitlab reproduce`: the paper's section 6 in one command — the optimiser comparison
//! (Figs. 7–8), both controllers on the three terrains (Figs. 9–16), metrics, and a report that
//! checks each of the paper's claims against this run's numbers.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;

use super::compare::CONTESTANTS;
use super::inputs::{controller_params, load_model, load_terrain, TERRAINS};
use super::interrupt::Interrupted;
use super::optimizers::{optimizers, OptimizersOptions, Preset};
use super::output::{check_writable_dir, metrics_markdown, write_json};
use super::progress::bar;
use super::simulate::{episode, open_recording, plan_for, root_of, RECORD_EVERY};
use crate::optim::stats::{median, rank_sum_test};
use crate::plot::figures::{self, Run, Walk};
use crate::plot::Trace;
use crate::record::Sink;
use crate::sim::{EpisodeConfig, EpisodeMetrics};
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
    /// Every (terrain, controller) episode, terrains in the paper's order.
    pub episodes: Vec<EpisodeMetrics>,
    /// Wall-clock time of the whole run (s).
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

/// `gaitlab reproduce`: runs everything, writes `out`, returns what was found.
///
/// Ctrl-C stops it as a whole: the optimiser run or episode in flight ends, the files written
/// so far are finished and say `interrupted`, `report.md` says what is missing (no claim is
/// checked, no figure drawn), nothing more runs, and it fails with [`Interrupted`].
pub fn reproduce(o: &ReproduceOptions) -> Result<ReproduceSummary> {
    let start = Instant::now();
    super::interrupt::interrupt_flag()?;
    check_writable_dir(&o.out)?;
    let live = o.live.clone().filter(|s| !matches!(s, Sink::File(_)));
    if let Some(sink) = &live {
        sink.check()?;
    }
    println!("== optimiser comparison (Figs. 7–8), preset {:?} ==", o.preset);
    let report = optimizers(&OptimizersOptions {
        preset: o.preset,
        runs: None,
        out: o.out.clone(),
        seed: o.seed,
        sink: live.clone(),
    })
    .map_err(|e| interrupted_report(&o.out, e, "during the optimiser comparison (Figs. 7–8); no episode ran"))?;
    println!("\n== ANFFOPID vs MCIWO-NN on the three terrains (Figs. 9–16) ==");
    let (walks, episodes) = run_walks(&o.out, live.as_ref())?;
    if episodes.iter().any(|m| m.interrupted) {
        write_json(&o.out.join("metrics.json"), &episodes)?;
        write_file(&o.out.join("metrics.csv"), &metrics_csv(&episodes))?;
        let what = format!(
            "during the episodes: {} of {} ran, the last one cut short (`metrics.json` says `interrupted`)",
            episodes.len(),
            TERRAINS.len() * CONTESTANTS.len()
        );
        let e = Interrupted(format!("`reproduce` stopped {what}"));
        return Err(interrupted_report(&o.out, e.into(), &what));
    }
    draw_figures(&o.out, &report, &walks)?;
    let claims = check_claims(&report, &episodes);
    write_json(&o.out.join("metrics.json"), &episodes)?;
    write_file(&o.out.join("metrics.csv"), &metrics_csv(&episodes))?;
    let seconds = start.elapsed().as_secs_f64();
    write_file(&o.out.join("report.md"), &report_markdown(o, &report, &episodes, &claims, seconds))?;
    let files = list_files(&o.out)?;
    print_summary(&o.out, &claims, &files, seconds);
    Ok(ReproduceSummary { out: o.out.clone(), files, claims, episodes, seconds })
}

/// Both controllers on every shipped terrain, each terrain recorded into `dir/<terrain>.rrd`
/// (or streamed to `live`).
fn run_walks(dir: &Path, live: Option<&Sink>) -> Result<(Vec<Walk>, Vec<EpisodeMetrics>)> {
    let model = load_model(None)?;
    let params: Vec<Vec<f64>> = CONTESTANTS.iter().map(|&k| controller_params(k, None)).collect::<Result<_>>()?;
    let mut walks = Vec::new();
    let mut episodes = Vec::new();
    for (name, _) in TERRAINS {
        let terrain = load_terrain(Path::new(name))?;
        let plan = plan_for(&terrain)?;
        let sink = live.cloned().unwrap_or_else(|| Sink::File(dir.join(format!("{name}.rrd"))));
        let mut rec = open_recording(&sink, &format!("reproduce {name}"), &model, &terrain, &CONTESTANTS)?;
        let mut runs = Vec::new();
        for (&kind, x) in CONTESTANTS.iter().zip(&params) {
            if episodes.iter().any(|m: &EpisodeMetrics| m.interrupted) {
                break;
            }
            let mut trace = Trace::new(&model, RECORD_EVERY)?;
            let m = episode(
                &model,
                &terrain,
                &plan,
                kind,
                x,
                &EpisodeConfig::default(),
                None,
                Some(&mut rec),
                true,
                Some(&mut trace),
            )?;
            runs.push(Run { root: root_of(kind), fell_at: m.fell.then_some(m.sim_time_s), trace });
            episodes.push(m);
        }
        rec.finish()?;
        walks.push(Walk { terrain, plan, runs });
        if episodes.iter().any(|m| m.interrupted) {
            break;
        }
    }
    Ok((walks, episodes))
}

/// For an [`Interrupted`] error `e`, writes a `report.md` into `dir` that says the run was
/// interrupted `when` and checks no claim; returns `e` either way.
fn interrupted_report(dir: &Path, e: anyhow::Error, when: &str) -> anyhow::Error {
    if !e.is::<Interrupted>() {
        return e;
    }
    let text = format!(
        "# gaitlab reproduce — INTERRUPTED\n\nThis run was interrupted (Ctrl-C) {when}. No claim was checked and \
         no figure drawn; the files in this folder are what had been written, complete as far as they go.\n"
    );
    match write_file(&dir.join("report.md"), &text) {
        Ok(()) => e,
        Err(w) => w.context(e.to_string()),
    }
}

/// Writes Figs. 7–16 into `dir`.
fn draw_figures(dir: &Path, report: &ComparisonReport, walks: &[Walk]) -> Result<()> {
    let pb = bar((SUMMARY_FIGURES.len() + TRAJECTORY_FIGURES.len() + 1) as u64, "figures", "PNGs");
    let [f7, f8, f9, f10] = SUMMARY_FIGURES.map(|(_, f)| dir.join(f));
    figures::fig07_convergence(&f7, report)?;
    figures::fig08_torque(&f8, report)?;
    figures::fig09_errors(&f9, walks)?;
    figures::fig10_torques(&f10, walks)?;
    pb.inc(4);
    for (n, terrain, view, file) in TRAJECTORY_FIGURES {
        let walk = walks
            .iter()
            .find(|w| w.terrain.name == terrain)
            .with_context(|| format!("no walk on terrain `{terrain}`"))?;
        match view {
            View::Side => figures::side_view(&dir.join(file), n, walk)?,
            View::Top => figures::top_view(&dir.join(file), n, walk)?,
        }
        pb.inc(1);
    }
    figures::fig16_zmp(&dir.join(ZMP_FIGURE), walks)?;
    pb.finish_and_clear();
    Ok(())
}

/// The episodes of the two contestants on each terrain: (terrain, ANFFOPID, MCIWO-NN).
fn pairs(episodes: &[EpisodeMetrics]) -> Vec<(&str, &EpisodeMetrics, &EpisodeMetrics)> {
    let [a, b] = CONTESTANTS.map(|k| k.name());
    let find = |t: &str, c: &str| episodes.iter().find(|m| m.terrain == t && m.controller == c);
    TERRAINS.iter().filter_map(|(t, _)| Some((*t, find(t, a)?, find(t, b)?))).collect()
}

/// "fell at 3.55 s (reason)" or "walked the whole plan".
fn fate(m: &EpisodeMetrics) -> String {
    match &m.fall_reason {
        Some(r) => format!("fell at {:.2} s ({r})", m.sim_time_s),
        None => format!("no fall, {}/{} footsteps", m.footsteps_completed, m.footsteps_planned),
    }
}

/// A claim that ANFFOPID has a lower `metric` than MCIWO-NN on every terrain.
fn lower_on_every_terrain(
    figures: &'static str,
    statement: &'static str,
    episodes: &[EpisodeMetrics],
    unit: &str,
    metric: fn(&EpisodeMetrics) -> f64,
) -> Claim {
    let mut holds = true;
    let mut evidence = String::new();
    for (t, a, b) in pairs(episodes) {
        let (x, y) = (metric(a), metric(b));
        holds &= x < y;
        let _ = write!(
            evidence,
            "{t}: ANFFOPID {x:.4} vs MCIWO-NN {y:.4} {unit} ({}); ",
            if x < y { "lower" } else { "NOT lower" }
        );
    }
    evidence.push_str(
        "one unperturbed episode per pair, so no significance test; an episode that fell averages over a shorter walk.",
    );
    Claim { figures, statement, holds, evidence }
}

/// "name median (p vs ISMA)" for each optimiser's `values`, and whether ISMA's median is lowest.
fn isma_lowest(
    report: &ComparisonReport,
    unit: &str,
    values: fn(&crate::train::OptimizerSummary) -> &[f64],
) -> (bool, String) {
    let isma = report.summaries.iter().find(|s| s.optimizer == "isma");
    let mut evidence = String::from("median over runs: ");
    for s in &report.summaries {
        let p = isma.filter(|i| i.optimizer != s.optimizer).and_then(|i| rank_sum_test(values(i), values(s)).ok());
        let p = p.map_or(String::new(), |t| format!(", rank-sum p vs ISMA = {:.3}", t.p_value));
        let falls: usize = s.falls_per_run.iter().sum();
        let _ = write!(evidence, "{} {:.4}{unit} ({falls} falls{p}); ", s.optimizer.to_uppercase(), median(values(s)));
    }
    let lowest = report.summaries.iter().min_by(|a, b| median(values(a)).total_cmp(&median(values(b))));
    let holds = lowest.is_some_and(|s| s.optimizer == "isma");
    let _ = write!(evidence, "{} runs per optimiser.", report.runs);
    (holds, evidence)
}

/// Each of the paper's section-6 claims against this run.
fn check_claims(report: &ComparisonReport, episodes: &[EpisodeMetrics]) -> Vec<Claim> {
    let (cost_holds, cost) = isma_lowest(report, "", |s| &s.best_costs);
    let (torque_holds, torque) = isma_lowest(report, " N·m", |s| &s.torque_per_run);
    vec![
        Claim {
            figures: "Fig. 7",
            statement: "ISMA reaches the lowest cost of the five optimisers.",
            holds: cost_holds,
            evidence: format!("{cost} {}", report.verdict),
        },
        Claim {
            figures: "Fig. 8",
            statement: "ISMA's controllers need the least joint torque.",
            holds: torque_holds,
            evidence: torque,
        },
        lower_on_every_terrain(
            "Fig. 9",
            "ANFFOPID has lower joint errors than MCIWO-NN on every terrain.",
            episodes,
            "rad RMS leg error",
            |m| m.rms_leg_error_rad,
        ),
        lower_on_every_terrain(
            "Fig. 10",
            "ANFFOPID needs less joint torque than MCIWO-NN on every terrain.",
            episodes,
            "N·m mean |τ| legs",
            |m| m.mean_abs_leg_torque_nm,
        ),
        lower_on_every_terrain(
            "Figs. 12, 14, 15",
            "ANFFOPID's footsteps track the reference line better than MCIWO-NN's.",
            episodes,
            "m mean lateral deviation",
            |m| m.mean_lateral_deviation_m,
        ),
        zmp_claim(episodes),
    ]
}

/// Fig. 16: the ZMP stays inside the support polygon, and closer to its centre (a larger mean
/// margin to the polygon's edge) on flat ground than on the stairs.
fn zmp_claim(episodes: &[EpisodeMetrics]) -> Claim {
    // "Stays inside" allows 1 % of loaded steps outside: the measured ZMP jumps at every impact.
    let inside = episodes.iter().all(|m| m.zmp_inside_fraction >= 0.99);
    let margin =
        |t: &str, c: &str| episodes.iter().find(|m| m.terrain == t && m.controller == c).map(|m| m.mean_zmp_margin_m);
    let centred = CONTESTANTS.iter().all(|k| {
        let flat = margin("flat", k.name()).unwrap_or(f64::NEG_INFINITY);
        ["stairs-up", "stairs-down"].iter().all(|t| margin(t, k.name()).is_some_and(|m| flat > m))
    });
    let mut evidence = String::new();
    for m in episodes {
        let _ = write!(
            evidence,
            "{} {}: inside {:.1} % of loaded steps, mean margin {:.1} mm, {}; ",
            m.terrain,
            m.controller,
            100.0 * m.zmp_inside_fraction,
            1000.0 * m.mean_zmp_margin_m,
            fate(m)
        );
    }
    let _ = write!(
        evidence,
        "inside ≥ 99 % everywhere: {}; flat more centred than both stairs for both controllers: {}.",
        yes(inside),
        yes(centred)
    );
    Claim {
        figures: "Fig. 16",
        statement: "The ZMP stays inside the support polygon, closer to its centre on flat ground than on the stairs.",
        holds: inside && centred,
        evidence,
    }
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

/// `report.md`: every claim with its verdict and numbers, the metrics, and the figures.
fn report_markdown(
    o: &ReproduceOptions,
    r: &ComparisonReport,
    episodes: &[EpisodeMetrics],
    claims: &[Claim],
    seconds: f64,
) -> String {
    let mut s = format!(
        "# gaitlab reproduce — paper section 6\n\nPreset `{:?}`: {} runs per optimiser, population {} × {} iterations, seed {}; \
         the controllers use the shipped weights on the whole walks. Wall-clock time {seconds:.1} s.\n\n## The paper's claims\n\n",
        o.preset, r.runs, r.population, r.iterations, r.seed
    );
    let held = claims.iter().filter(|c| c.holds).count();
    let _ = writeln!(s, "{held} of {} claims are supported by this run.\n", claims.len());
    for c in claims {
        let verdict = if c.holds { "supported" } else { "NOT supported" };
        let _ = writeln!(s, "- **{}** — {} **{verdict}.** {}\n", c.figures, c.statement, c.evidence);
    }
    s += "## Episodes (shipped weights)\n\n";
    for (t, _) in TERRAINS {
        let rows: Vec<&EpisodeMetrics> = episodes.iter().filter(|m| m.terrain == t).collect();
        let _ = writeln!(s, "### {t}\n\n{}", metrics_markdown(&rows));
    }
    s += "## Figures\n\n";
    let mut all: Vec<(u32, &str)> = SUMMARY_FIGURES.to_vec();
    all.extend(TRAJECTORY_FIGURES.iter().map(|f| (f.0, f.3)));
    all.push((16, ZMP_FIGURE));
    all.sort();
    for (n, f) in all {
        let _ = writeln!(s, "![Fig. {n}]({f})\n");
    }
    s += "Files: `metrics.json`, `metrics.csv` (one row per terrain × controller), `report.json`, `convergence.csv`, \
          `torque.csv`, `rank_sum.csv` (optimisers); recordings `optimizers.rrd` and one `.rrd` per terrain.\n";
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

fn print_summary(dir: &Path, claims: &[Claim], files: &[PathBuf], seconds: f64) {
    println!("\n== the paper's claims ==");
    for c in claims {
        println!("  [{}] {:<17} {}", if c.holds { "holds" } else { "FAILS" }, c.figures, c.statement);
    }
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
            seed: None,
            interrupted: false,
            dt: 1e-3,
            fall_reason: None,
            diverged: false,
            footsteps_planned: 0,
            route_completed: true,
        };
        EpisodeMetrics { rms_leg_error_rad: rms, ..MetricsAccumulator::new(18).finish(header) }
    }

    #[test]
    fn a_claim_on_every_terrain_fails_when_one_terrain_contradicts_it() {
        let mut eps: Vec<EpisodeMetrics> =
            TERRAINS.iter().flat_map(|(t, _)| [episode(t, "anffopid", 0.01), episode(t, "mciwo-nn", 0.02)]).collect();
        let claim = |e: &[EpisodeMetrics]| lower_on_every_terrain("Fig. 9", "", e, "rad", |m| m.rms_leg_error_rad);
        assert!(claim(&eps).holds);
        eps[4].rms_leg_error_rad = 0.03; // ANFFOPID on stairs-down
        let c = claim(&eps);
        assert!(!c.holds);
        assert!(
            c.evidence.contains("stairs-down: ANFFOPID 0.0300 vs MCIWO-NN 0.0200 rad (NOT lower)"),
            "{}",
            c.evidence
        );
    }
}
