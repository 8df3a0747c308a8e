//! The paper's section-6 figures (Figs. 7–16) from the optimiser comparison and episode traces.

use std::path::Path;

use plotters::prelude::*;

use super::boxplot::{box_plot, BoxGroup};
use super::chart::{color, padded, save, Area, DrawError, Panel, Series, Style};
use super::{PlotError, SupportBounds, Trace};
use crate::gait::GaitPlan;
use crate::record::style::{color_of, label_of, lighter, REFERENCE, TERRAIN};
use crate::terrain::Terrain;
use crate::train::ComparisonReport;

/// One controller's episode on a terrain.
#[derive(Clone, Debug)]
pub struct Run {
    /// Controller recording root (`anffopid`, `mciwo_nn`): picks colour and label.
    pub root: String,
    /// When the episode fell (s), if it did: every figure's legend says so, because a fallen
    /// walk's curves stop early.
    pub fell_at: Option<f64>,
    /// Its time series.
    pub trace: Trace,
}

/// A terrain, its plan and every controller's episode on it.
#[derive(Clone, Debug)]
pub struct Walk {
    /// The terrain.
    pub terrain: Terrain,
    /// The gait plan walked.
    pub plan: GaitPlan,
    /// One episode per controller.
    pub runs: Vec<Run>,
}

/// The leg joints of Figs. 9–10: the left leg's sagittal joints, which carry the walk.
pub const FIGURE_JOINTS: [(usize, &str); 3] = [(2, "left hip pitch"), (3, "left knee"), (4, "left ankle pitch")];

/// Pixels of a single-panel figure and of a grid figure.
const SINGLE: (u32, u32) = (1200, 700);
const GRID: (u32, u32) = (1600, 1200);

/// Secondary ink: the right ankle's path and the terrain boxes' outlines.
const GREY: RGBColor = RGBColor(90, 90, 90);
const OUTLINE: RGBColor = RGBColor(150, 150, 150);

/// A figure's caption: `title`, and what the figure lacks (`incomplete`) when the run that drew
/// it was cut short, so that a partial figure cannot pass for a whole one.
fn caption(title: &str, incomplete: Option<&str>) -> String {
    match incomplete {
        Some(what) => format!("{title} — INCOMPLETE: {what}"),
        None => title.to_owned(),
    }
}

/// Fig. 7: mean (solid) and median (dashed) best-so-far cost per iteration, per optimiser;
/// `incomplete` says what is missing from an interrupted comparison.
pub fn fig07_convergence(path: &Path, r: &ComparisonReport, incomplete: Option<&str>) -> Result<(), PlotError> {
    let panel = Panel {
        title: format!(
            "ANFFOPID trained by each optimiser, {} runs × population {}: solid = mean, dashed = median over runs",
            r.runs, r.population
        ),
        x_label: "iteration".into(),
        y_label: "best cost J so far (dimensionless)".into(),
        series: convergence_series(r),
        legend: true,
        ..Default::default()
    };
    save(path, SINGLE, &caption("Fig. 7 — average best cost vs iteration", incomplete), |a| panel.draw(a))
}

/// Fig. 7's curves: each optimiser of the comparison's mean (in the legend) and median.
fn convergence_series(r: &ComparisonReport) -> Vec<Series> {
    let mut series = Vec::new();
    for s in &r.summaries {
        let c = color(color_of(&s.optimizer));
        let curve = |v: &[f64]| v.iter().enumerate().map(|(i, &y)| ((i + 1) as f64, y)).collect();
        series.push(Series::new(Some(label_of(&s.optimizer)), c, Style::Line, curve(&s.mean_curve)));
        series.push(Series::new(None, c, Style::Dashed, curve(&s.median_curve)));
    }
    series
}

/// Fig. 8's boxes: one per optimiser of the comparison.
fn torque_groups(r: &ComparisonReport) -> Vec<BoxGroup> {
    r.summaries
        .iter()
        .map(|s| BoxGroup {
            label: label_of(&s.optimizer),
            color: color(color_of(&s.optimizer)),
            values: s.torque_per_run.clone(),
        })
        .collect()
}

/// Fig. 8: distribution over runs of the mean |τ| of the leg joints of each run's best controller.
pub fn fig08_torque(path: &Path, r: &ComparisonReport, incomplete: Option<&str>) -> Result<(), PlotError> {
    let groups = torque_groups(r);
    let title = format!("best controller of each run ({} runs per optimiser)", r.runs);
    save(path, SINGLE, &caption("Fig. 8 — required joint torque per optimiser", incomplete), |a| {
        box_plot(a, &title, "mean |τ| of the leg joints (N·m)", &groups)
    })
}

impl Run {
    /// Legend label: the paper's controller name, and when it fell.
    pub fn label(&self) -> String {
        match self.fell_at {
            Some(t) => format!("{} (fell at {t:.1} s)", label_of(&self.root)),
            None => label_of(&self.root),
        }
    }
}

/// One series per run of `walk`, `value(trace, sample)` against time.
fn per_run(walk: &Walk, value: impl Fn(&Trace, usize) -> f64) -> Vec<Series> {
    walk.runs
        .iter()
        .map(|r| {
            Series::new(Some(r.label()), color(color_of(&r.root)), Style::Line, r.trace.series(|k| value(&r.trace, k)))
        })
        .collect()
}

/// A terrain × joint grid of `value(trace, sample, joint)` for Figs. 9–10.
fn joint_grid(
    path: &Path,
    title: &str,
    y_label: &str,
    walks: &[Walk],
    value: fn(&Trace, usize, usize) -> f64,
    incomplete: Option<&str>,
) -> Result<(), PlotError> {
    save(path, GRID, &caption(title, incomplete), |area| {
        let cells = area.split_evenly((walks.len(), FIGURE_JOINTS.len()));
        for (row, walk) in walks.iter().enumerate() {
            for (col, &(j, name)) in FIGURE_JOINTS.iter().enumerate() {
                let panel = Panel {
                    title: format!("{} — {name}", walk.terrain.name),
                    x_label: "time (s)".into(),
                    y_label: y_label.into(),
                    series: per_run(walk, |t, k| value(t, k, j)),
                    legend: col == 0,
                    ..Default::default()
                };
                panel.draw(&cells[row * FIGURE_JOINTS.len() + col])?;
            }
        }
        Ok(())
    })
}

/// Fig. 9: joint tracking errors q_des − q over time, one row per walk of `walks`.
pub fn fig09_errors(path: &Path, walks: &[Walk], incomplete: Option<&str>) -> Result<(), PlotError> {
    let title = "Fig. 9 — joint angle errors q_des − q";
    joint_grid(path, title, "error (rad)", walks, |t, k, j| t.error[k][j], incomplete)
}

/// Fig. 10: joint torques over time, one row per walk of `walks`.
pub fn fig10_torques(path: &Path, walks: &[Walk], incomplete: Option<&str>) -> Result<(), PlotError> {
    joint_grid(path, "Fig. 10 — joint torques", "torque τ (N·m)", walks, |t, k, j| t.torque[k][j], incomplete)
}

/// Terrain height along the reference line as a filled x–z profile over `x`.
fn terrain_profile(t: &Terrain, x: std::ops::Range<f64>, floor: f64) -> Series {
    let y = t.route.start.y;
    let n = 600;
    let mut pts = vec![(x.start, floor)];
    pts.extend((0..=n).map(|i| {
        let xi = x.start + (x.end - x.start) * i as f64 / n as f64;
        let h = t.height_at(xi, y);
        (xi, if h.is_finite() { h } else { floor })
    }));
    pts.push((x.end, floor));
    Series::new(Some("terrain".into()), color(TERRAIN), Style::Fill, pts)
}

/// Figs. 11 and 13: side view (x–z) of the walk: terrain, torso and feet, one panel per run.
pub fn side_view(path: &Path, figure: u32, walk: &Walk) -> Result<(), PlotError> {
    let title = format!("Fig. {figure} — {}: side view of the walk (x–z)", walk.terrain.name);
    save(path, GRID, &title, |area| {
        let cells = area.split_evenly((walk.runs.len(), 1));
        let all = walk.runs.iter().flat_map(|r| r.trace.torso.iter().chain(r.trace.feet.iter().flatten()));
        let xr = padded(all.clone().map(|p| p.x));
        let zr = padded(all.map(|p| p.z).chain([walk.terrain.height_at(xr.start, walk.terrain.route.start.y)]));
        for (run, cell) in walk.runs.iter().zip(&cells) {
            let c = color(color_of(&run.root));
            let xz = |v: &[nalgebra::Vector3<f64>]| v.iter().map(|p| (p.x, p.z)).collect::<Vec<_>>();
            let touch = run.trace.touchdowns.iter().map(|(_, _, p)| (p.x, p.z)).collect();
            let panel = Panel {
                title: run.label(),
                x_label: "x, walking direction (m)".into(),
                y_label: "z, height (m)".into(),
                series: vec![
                    terrain_profile(&walk.terrain, xr.clone(), zr.start),
                    Series::new(Some("torso".into()), c, Style::Line, xz(&run.trace.torso)),
                    Series::new(
                        Some("left ankle".into()),
                        color(lighter(color_of(&run.root))),
                        Style::Line,
                        xz(&run.trace.feet[0]),
                    ),
                    Series::new(Some("right ankle".into()), GREY, Style::Dashed, xz(&run.trace.feet[1])),
                    Series::new(Some("touchdown (sole)".into()), c, Style::Dots, touch),
                ],
                x_range: Some(xr.clone()),
                y_range: Some(zr.clone()),
                legend: true,
            };
            panel.draw(cell)?;
        }
        Ok(())
    })
}

/// The terrain boxes' top-face outlines in the top view, clipped to `x` × `y`.
fn box_outlines(t: &Terrain, x: &std::ops::Range<f64>, y: &std::ops::Range<f64>) -> Vec<Series> {
    let cx = |v: f64| v.clamp(x.start, x.end);
    let cy = |v: f64| v.clamp(y.start, y.end);
    t.boxes
        .iter()
        .map(|b| {
            let c = b.top_corners();
            Series::new(
                None,
                OUTLINE,
                Style::Thin,
                [c[0], c[1], c[2], c[3], c[0]].iter().map(|p| (cx(p.x), cy(p.y))).collect(),
            )
        })
        .collect()
}

/// Figs. 12, 14 and 15: top view (x–y): reference line, terrain outline, planned footsteps and
/// each controller's foot markers (touchdowns).
pub fn top_view(path: &Path, figure: u32, walk: &Walk) -> Result<(), PlotError> {
    let t = &walk.terrain;
    let planned: Vec<(f64, f64)> =
        walk.plan.footsteps().iter().map(|s| (s.pose.translation.x, s.pose.translation.y)).collect();
    let feet = walk.runs.iter().flat_map(|r| r.trace.touchdowns.iter().map(|(_, _, p)| (p.x, p.y)));
    let xs = planned.iter().copied().chain(feet.clone()).map(|p| p.0).chain([t.route.start.x, t.route.end.x]);
    let xr = padded(xs);
    // Wide enough for the stairs' full width, as in the paper's top views.
    let stairs = t.stairs.as_ref().map_or(0.0, |s| s.width / 2.0);
    let half = planned.iter().copied().chain(feet).map(|p| (p.1 - t.route.start.y).abs()).fold(stairs, f64::max) + 0.05;
    let yr = t.route.start.y - half..t.route.start.y + half;
    let mut series = box_outlines(t, &xr, &yr);
    let route = vec![(t.route.start.x, t.route.start.y), (t.route.end.x, t.route.end.y)];
    series.push(Series::new(Some("reference line".into()), color(REFERENCE), Style::Line, route));
    series.push(Series::new(Some("planned footsteps".into()), BLACK, Style::Squares, planned));
    for (run, marker) in walk.runs.iter().zip([Style::Dots, Style::Crosses]) {
        let pts = run.trace.touchdowns.iter().map(|(_, _, p)| (p.x, p.y)).collect();
        series.push(Series::new(Some(format!("{} feet", run.label())), color(color_of(&run.root)), marker, pts));
    }
    let panel = Panel {
        title: "foot markers at touchdown (grey: terrain boxes; y axis stretched)".into(),
        x_label: "x, walking direction (m)".into(),
        y_label: "y, left (m)".into(),
        series,
        x_range: Some(xr),
        y_range: Some(yr),
        legend: true,
    };
    save(path, SINGLE, &format!("Fig. {figure} — {}: top view of the line tracking", t.name), |a| panel.draw(a))
}

/// Picks one bound out of the support polygon's bounds.
type Bound = fn(&SupportBounds) -> f64;

/// One ZMP component against its support-polygon bounds for every run of `walk`.
fn zmp_panel(walk: &Walk, axis: usize, legend: bool) -> Panel {
    let mut series = Vec::new();
    for run in &walk.runs {
        let (c, tr) = (color_of(&run.root), &run.trace);
        let bound = |f: Bound| tr.t.iter().zip(&tr.support).map(move |(&t, b)| b.as_ref().map(|b| (t, f(b))));
        let [lo, hi]: [Bound; 2] = if axis == 0 { [|b| b.x_min, |b| b.x_max] } else { [|b| b.y_min, |b| b.y_max] };
        series.push(Series::with_gaps(
            Some(format!("{} support bounds", label_of(&run.root))),
            color(lighter(c)),
            Style::Thin,
            bound(lo),
        ));
        series.push(Series::with_gaps(None, color(lighter(c)), Style::Thin, bound(hi)));
        let zmp = tr.t.iter().zip(&tr.zmp).map(|(&t, z)| z.map(|z| (t, z[axis])));
        series.push(Series::with_gaps(Some(format!("{} ZMP", run.label())), color(c), Style::Line, zmp));
    }
    let name = ["x", "y"][axis];
    Panel {
        title: format!("{} — ZMP {name}", walk.terrain.name),
        x_label: "time (s)".into(),
        y_label: format!("{name} (m)"),
        series,
        legend,
        ..Default::default()
    }
}

/// Fig. 16: measured ZMP x and y over time against the support polygon's bounds, per terrain.
pub fn fig16_zmp(path: &Path, walks: &[Walk], incomplete: Option<&str>) -> Result<(), PlotError> {
    let title = caption("Fig. 16 — ZMP in x and y against the support polygon", incomplete);
    save(path, GRID, &title, |area: &Area| -> Result<(), DrawError> {
        let cells = area.split_evenly((walks.len(), 2));
        for (row, walk) in walks.iter().enumerate() {
            for axis in 0..2 {
                zmp_panel(walk, axis, axis == 0).draw(&cells[2 * row + axis])?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::{Budget, OptimizerKind};
    use crate::train::{summarise, RunOutcome};

    #[test]
    fn figs_7_and_8_show_every_optimiser_of_the_study_cmaes_included() {
        let outcomes: Vec<RunOutcome> = OptimizerKind::ALL
            .iter()
            .enumerate()
            .map(|(k, &optimizer)| RunOutcome {
                optimizer,
                run: 0,
                best_cost: 1.0 + k as f64,
                best_per_iteration: vec![2.0 + k as f64, 1.0 + k as f64],
                best_x: vec![0.0],
                torque: 0.5,
                falls: 0,
                simulated_steps: 0,
            })
            .collect();
        let r = summarise("anffopid", &OptimizerKind::ALL, Budget { population: 2, iterations: 2 }, 1, 1, &outcomes)
            .unwrap();
        let legend: Vec<String> = convergence_series(&r).into_iter().filter_map(|s| s.label).collect();
        assert_eq!(legend, ["ISMA", "SMA", "PSO", "GA", "MCIWO", "CMA-ES"]);
        let boxes: Vec<String> = torque_groups(&r).into_iter().map(|g| g.label).collect();
        assert_eq!(boxes, legend);
    }
}
