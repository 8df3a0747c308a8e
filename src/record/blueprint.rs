//! The viewer layout reviewers open: one tab per group of the paper's figures.

use nalgebra::Vector3;
use rerun::blueprint::components::{Eye3DKind, ViewClass};
use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintActivation, ContainerLike, Grid, Horizontal, Spatial2DView, Spatial3DView, Tabs,
    TextDocumentView, TimeSeriesView, Vertical,
};
use rerun::components::Name;
use rerun::external::re_log_types::{BlueprintActivationCommand, LogMsg};
use rerun::external::re_sdk_types::blueprint::archetypes::{EyeControls3D, ViewBlueprint};
use rerun::log::{Chunk, RowId};
use rerun::{RecordingStream, RecordingStreamBuilder, StoreKind, TimePoint, Timeline};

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
    ///
    /// The walk tab's 3D views follow their robot: each view's eye tracks its root's centre of
    /// mass (`<root>/com`), starting [`EYE_OFFSET`] from the course's start (the reference
    /// line's first point, when it was logged before). Rerun 0.36's Rust blueprint API cannot
    /// set a view's eye, so the eyes are added to the blueprint's messages ([`with_eyes`]). The
    /// whole course, both robots in one view framed by the viewer, is the next tab.
    pub fn send_blueprint(&self, roots: &[&str], joints: &[&str], include_optimizers: bool) -> Result<()> {
        let mut tabs: Vec<ContainerLike> = Vec::new();
        let start = self.route_start.get().copied();
        let eyes: Vec<(String, EyeControls3D)> =
            roots.iter().map(|r| (label_of(r), eye_following(r, start, self.scale))).collect();
        if !roots.is_empty() {
            tabs.push(walk_tab(roots, &self.hidden));
            tabs.push(course_tab(roots, &self.hidden));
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
            let (messages, activation) = with_eyes(&blueprint, e.rec(), &eyes)?;
            e.rec().send_blueprint(messages, activation);
            // The SDK sends the blueprint's messages past its chunk batcher, so chunks sent next
            // could overtake them; waiting here keeps the file's order the call order.
            e.rec().flush_blocking().map_err(RecordError::rerun)
        }))
    }
}

/// Where a walk view's eye starts, from the tracked centre of mass (m): a little ahead of the
/// robot, to its right and above, 0.86 m away, so that the 0.3 m robot fills most of the height
/// of a view half the width of a 1600 × 900 window (the whole course framed it at ~80 px).
const EYE_OFFSET: [f64; 3] = [0.2, -0.8, 0.25];
/// Height of the centre of mass above the course's start when the walk begins (m).
const COM_HEIGHT: f64 = 0.2;

/// The eye of `root`'s walk view: orbiting, tracking `<root>/com`, starting at [`EYE_OFFSET`]
/// (times the robot's `scale` relative to the shipped biped) from the course's `start`
/// (without it, where the viewer puts it).
fn eye_following(root: &str, start: Option<Vector3<f64>>, scale: f64) -> EyeControls3D {
    let eye = EyeControls3D::new().with_kind(Eye3DKind::Orbital).with_tracking_entity(format!("{root}/com"));
    match start {
        Some(s) => {
            let target = s + Vector3::z() * COM_HEIGHT * scale;
            let position = target + Vector3::from(EYE_OFFSET) * scale;
            let f = |v: Vector3<f64>| [v.x as f32, v.y as f32, v.z as f32];
            eye.with_look_target(f(target)).with_position(f(position))
        }
        None => eye,
    }
}

/// The messages of `blueprint` for `rec` and its activation command, with `eyes` added: each
/// `(name, eye)` goes to the 3D view of that display name. The SDK's builder makes the
/// messages into a memory stream; the eyes join them as view properties of the blueprint's
/// store (`view/<id>/EyeControls3D`), before the activation command.
fn with_eyes(
    blueprint: &Blueprint,
    rec: &RecordingStream,
    eyes: &[(String, EyeControls3D)],
) -> Result<(Vec<LogMsg>, BlueprintActivationCommand)> {
    let app =
        rec.store_info().map(|i| i.application_id().clone()).ok_or_else(|| RecordError::rerun("no store info"))?;
    let (memory, storage) = RecordingStreamBuilder::new(app).memory().map_err(RecordError::rerun)?;
    blueprint
        .send(&memory, BlueprintActivation { make_active: true, make_default: true })
        .map_err(RecordError::rerun)?;
    memory.flush_blocking().map_err(RecordError::rerun)?;
    let mut messages = Vec::new();
    let mut activation = None;
    let mut views = Vec::new();
    for msg in storage.take() {
        match msg {
            LogMsg::BlueprintActivationCommand(cmd) => activation = Some(cmd),
            LogMsg::ArrowMsg(ref store, ref arrow) if store.kind() == StoreKind::Blueprint => {
                let chunk = Chunk::from_arrow_msg(arrow).map_err(RecordError::rerun)?;
                if let Some(name) = spatial_3d_view_name(&chunk) {
                    views.push((name, chunk.entity_path().clone(), store.clone()));
                }
                messages.push(msg);
            }
            LogMsg::SetStoreInfo(ref info) if info.info.store_id.kind() == StoreKind::Blueprint => messages.push(msg),
            // The memory stream's own recording (its store info and properties).
            _ => {}
        }
    }
    let activation = activation.ok_or_else(|| RecordError::rerun("the blueprint has no activation command"))?;
    let time = TimePoint::default().with(Timeline::new_sequence("blueprint"), 0);
    for (name, eye) in eyes {
        let (_, view, store) = views
            .iter()
            .find(|(n, _, _)| n == name)
            .ok_or_else(|| RecordError::rerun(format!("the blueprint has no 3D view `{name}`")))?;
        let chunk = Chunk::builder(format!("{view}/EyeControls3D"))
            .with_archetype(RowId::new(), time.clone(), eye)
            .build()
            .map_err(RecordError::rerun)?;
        messages.push(LogMsg::ArrowMsg(store.clone(), chunk.to_arrow_msg().map_err(RecordError::rerun)?));
    }
    Ok((messages, activation))
}

/// The display name of the 3D view that `chunk` describes (a `ViewBlueprint` of class `3D`).
fn spatial_3d_view_name(chunk: &Chunk) -> Option<String> {
    let class = chunk.component_mono::<ViewClass>(ViewBlueprint::descriptor_class_identifier().component, 0)?.ok()?;
    if class.0.as_str() != "3D" {
        return None;
    }
    let name = chunk.component_mono::<Name>(ViewBlueprint::descriptor_display_name().component, 0)?.ok()?;
    Some(name.0.to_string())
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

/// The whole course with every root's robot in one 3D view, framed by the viewer.
fn course_tab(roots: &[&str], hidden: &[String]) -> ContainerLike {
    let mut contents = vec!["+ world/**".to_owned()];
    for root in roots {
        contents.extend([
            format!("+ {root}/**"),
            format!("- {root}/joints/**"),
            format!("- {root}/schedule/**"),
            format!("- {root}/stabilizer/**"),
            format!("- {root}/metrics"),
        ]);
    }
    contents.extend(hidden.iter().cloned());
    let view = Spatial3DView::new("the whole course").with_origin("/").with_contents(contents);
    Horizontal::new([view.into()]).with_name("course").into()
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
        BarChartView::new(format!("{} |τ| histogram (mN·m)", super::style::label_of(name)))
            .with_origin(paths::torque(name))
            .into()
    });
    // One histogram above the other, in three quarters of the tab's width: the viewer labels a
    // bar chart's x axis only at powers of ten at least ~60 px apart (and at whole numbers only,
    // hence mN·m); in a 2-column grid (≈ 230 px each) the axis got one label and none of the
    // bins' values, at ≈ 800 px the 100 mN·m marks are labelled.
    Horizontal::new([curves.into(), Vertical::new(bars).with_name("torque distribution").into()])
        .with_column_shares([1.0, 3.0])
        .with_name("optimisers")
        .into()
}
