//! The viewer layout reviewers open: one tab per group of the paper's figures.

use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintActivation, ContainerLike, Grid, Horizontal, Spatial2DView, Spatial3DView, Tabs,
    TextDocumentView, TimeSeriesView, Vertical,
};

use super::error::{RecordError, Result};
use super::paths;
use super::recorder::Recorder;
use super::style::label_of;

/// Joints per plot tab (one leg, or both arms, in the joint order).
const JOINTS_PER_TAB: usize = 6;

impl Recorder {
    /// Sends the layout: tab "walk" (the roots' 3D views side by side, the top view and the
    /// metrics; Figs. 11–15), joint error and torque tabs overlaying the roots (Figs. 9–10),
    /// "ZMP" (Fig. 16), "gain schedule" (ANFFOPID's firing
    /// strengths, both controllers' gains), and with `include_optimizers` the convergence curves
    /// and torque histograms (Figs. 7–8), whose bars are those logged before this call.
    /// `joints` names the joints of the roots' episodes (one tab per six). A recording without
    /// episodes (`roots` empty) gets only the optimiser tab.
    ///
    /// Send it before the episodes: a live viewer is laid out from the start, and a file cut
    /// short by a crash still opens laid out.
    pub fn send_blueprint(&self, roots: &[&str], joints: &[&str], include_optimizers: bool) -> Result<()> {
        let mut tabs: Vec<ContainerLike> = Vec::new();
        if !roots.is_empty() {
            tabs.push(walk_tab(roots, &self.hidden));
            for kind in ["error", "torque"] {
                for group in joints.chunks(JOINTS_PER_TAB) {
                    tabs.push(joint_tab(roots, group, kind));
                }
            }
            tabs.push(zmp_tab(roots));
            tabs.push(internals_tab(roots));
        }
        if include_optimizers {
            tabs.push(optimizer_tab(&self.optimizers));
        }
        let blueprint = Blueprint::new(Tabs::new(tabs)).with_auto_views(false);
        self.out.post(Box::new(move |e| {
            blueprint
                .send(e.rec(), BlueprintActivation { make_active: true, make_default: true })
                .map_err(RecordError::rerun)?;
            // The SDK sends the blueprint's messages past its chunk batcher, so chunks sent next
            // could overtake them; waiting here keeps the file's order the call order.
            e.rec().flush_blocking().map_err(RecordError::rerun)
        }))
    }
}

/// `+ <root>/<suffix>` for every root.
fn per_root(roots: &[&str], suffixes: &[&str]) -> Vec<String> {
    roots.iter().flat_map(|r| suffixes.iter().map(move |s| format!("+ {r}/{s}"))).collect()
}

fn walk_tab(roots: &[&str], hidden: &[String]) -> ContainerLike {
    let views_3d = roots.iter().map(|root| {
        let mine = format!("- {root}/");
        let hide = hidden.iter().filter(|h| h.starts_with(&mine)).cloned();
        Spatial3DView::new(label_of(root))
            .with_origin("/")
            .with_contents(
                [
                    "+ world/**".to_owned(),
                    format!("+ {root}/**"),
                    format!("- {root}/joints/**"),
                    format!("- {root}/schedule/**"),
                    format!("- {root}/stabilizer/**"),
                    format!("- {root}/metrics"),
                ]
                .into_iter()
                .chain(hide),
            )
            .into()
    });
    let mut top_contents = vec![format!("+ {}", paths::TOP_TERRAIN), format!("+ {}", paths::TOP_REFERENCE_LINE)];
    top_contents.extend(roots.iter().map(|r| format!("+ {}", paths::top_feet(r))));
    let top =
        Spatial2DView::new("top view: reference line and foot markers").with_origin("/top").with_contents(top_contents);
    let metrics = roots.iter().map(|root| {
        TextDocumentView::new(format!("{} metrics", label_of(root))).with_origin(format!("{root}/metrics")).into()
    });
    let bottom = Horizontal::new(std::iter::once(top.into()).chain(metrics));
    Vertical::new([Horizontal::new(views_3d).into(), bottom.into()]).with_name("walk").into()
}

fn joint_tab(roots: &[&str], joints: &[&str], kind: &str) -> ContainerLike {
    let views = joints.iter().map(|joint| {
        let suffix = format!("joints/{joint}/{kind}");
        TimeSeriesView::new(format!("{joint} {kind}"))
            .with_origin("/")
            .with_contents(per_root(roots, &[&suffix]))
            .into()
    });
    let name = format!("{kind}s {}..{}", joints[0], joints[joints.len() - 1]);
    Grid::new(views).with_grid_columns(2).with_name(name).into()
}

fn zmp_tab(roots: &[&str]) -> ContainerLike {
    let axis_view = |axis: &str| {
        TimeSeriesView::new(format!("ZMP {axis} and support bounds"))
            .with_origin("/")
            .with_contents(per_root(roots, &[&format!("zmp/{axis}")]))
            .into()
    };
    let stabilizer = |title: &str, suffix: &str| {
        TimeSeriesView::new(title.to_owned()).with_origin("/").with_contents(per_root(roots, &[suffix])).into()
    };
    let corrections = Horizontal::new([
        stabilizer("stabiliser: torso reference shift (m)", paths::STABILIZER_TORSO),
        stabilizer("stabiliser: its measured ZMP (m)", paths::STABILIZER_ZMP),
    ]);
    Vertical::new([axis_view("x"), axis_view("y"), corrections.into()]).with_name("ZMP").into()
}

fn internals_tab(roots: &[&str]) -> ContainerLike {
    let firing = TimeSeriesView::new("ANFFOPID rule firing strengths (eq. 17)")
        .with_origin("/")
        .with_contents(per_root(roots, &["schedule/firing"]));
    let gains = ["kp", "ki", "kd"].map(|gain| {
        TimeSeriesView::new(format!("scheduled {gain} per joint group"))
            .with_origin("/")
            .with_contents(per_root(roots, &[&format!("schedule/gains/{gain}")]))
            .into()
    });
    Horizontal::new([firing.into(), Vertical::new(gains).into()]).with_name("gain schedule").into()
}

fn optimizer_tab(optimizers: &[String]) -> ContainerLike {
    let curves = TimeSeriesView::new("mean best cost vs iteration")
        .with_origin(paths::OPTIMIZERS)
        .with_contents([format!("+ {}/**", paths::OPTIMIZERS)]);
    let bars = optimizers.iter().map(|name| {
        BarChartView::new(format!("{} |τ| histogram (N·m)", name.to_uppercase()))
            .with_origin(paths::torque(name))
            .into()
    });
    Horizontal::new([curves.into(), Grid::new(bars).with_name("torque distribution").into()])
        .with_name("optimisers")
        .into()
}
