//! `gaitlab simulate`: one episode of one controller on one terrain.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};

use super::inputs::{controller_kind, duration, load_terrain, load_terrain_for, weights_file, PlantChoice};
use super::interrupt::{interrupt_flag, Interrupted};
use super::output::{check_distinct, check_writable, metrics_markdown, write_json};
use super::progress::{bar, EpisodeProgress};
use super::robot::RobotSource;
use crate::control::params::ControllerKind;
use crate::control::NUM_LEG_JOINTS;
use crate::gait::GaitPlan;
use crate::model::Model;
use crate::record::{collision_shapes, link_shapes, EpisodeObserver, Recorder, Sink};
use crate::sim::stand::{stand, StandConfig, StandFrame, StandMetrics};
use crate::sim::{Episode, EpisodeMetrics, Observer, PlantKind};
use crate::terrain::Terrain;

/// Options of `gaitlab simulate`.
#[derive(Clone, Debug, Default)]
pub struct SimulateOptions {
    /// Terrain file or built-in name.
    pub terrain: PathBuf,
    /// Controller name.
    pub controller: String,
    /// Parameter file (default: shipped weights or preset).
    pub weights: Option<PathBuf>,
    /// Simulated seconds (default: the whole plan).
    pub duration: Option<f64>,
    /// Initial-pose perturbation seed (`None`: the plan's exact pose).
    pub seed: Option<u64>,
    /// Metrics JSON output.
    pub metrics: Option<PathBuf>,
    /// Recording output.
    pub sink: Option<Sink>,
    /// Plant and stabiliser.
    pub plant: PlantChoice,
    /// Sensing-to-actuation latency (s) of the real plant (default: one 1 ms control period).
    pub latency: Option<f64>,
    /// The robot (default: the shipped biped).
    pub robot: RobotSource,
}

/// The controller name that stands the robot with every joint held ([`crate::sim::stand`]).
pub const HOLD: &str = "hold";

/// Simulated seconds of a `hold` run without `--duration`.
pub const HOLD_DURATION_S: f64 = 2.0;

/// `gaitlab simulate --controller hold`: the robot stands with every joint held
/// ([`crate::sim::stand`]); the recording shows it with its own look.
fn simulate_hold(o: &SimulateOptions) -> Result<()> {
    if o.weights.is_some() || o.seed.is_some() || o.latency.is_some() {
        bail!("--controller hold takes no --weights, --seed or --latency (it holds every joint at its zero pose)");
    }
    let model = o.robot.load()?;
    let terrain = load_terrain(&o.terrain)?;
    outputs_checked(o)?;
    let mut config = StandConfig::for_model(&model, o.duration.unwrap_or(HOLD_DURATION_S));
    config.real = o.plant.plant == PlantKind::Real;
    let servos = o.robot.plant_servos(&model, o.plant)?;
    let name = format!("simulate hold {} {}", model.name, terrain.name);
    let mut rec =
        o.sink.as_ref().map(|s| open_roots(s, &name, &model, &terrain, &[HOLD], &model.joint_names())).transpose()?;
    let mut ep = rec
        .as_mut()
        .map(|r| r.episode(HOLD, &link_names(&model), &link_shapes(&model), &model.joint_names()))
        .transpose()?;
    if let Some(e) = ep.as_ref().filter(|_| model.links.iter().any(|l| !l.visuals.is_empty())) {
        e.collision(&link_names(&model), &collision_shapes(&model))?;
    }
    let stop = interrupt_flag()?;
    let steps = (config.duration / config.dt).round() as u64;
    let progress = bar(steps, &format!("hold {}", terrain.name), "steps");
    let mut error = None;
    let mut step = 0u64;
    let m = stand(
        &model,
        &terrain,
        servos,
        &config,
        &mut |f: &StandFrame| {
            step += 1;
            progress.inc(1);
            if step % RECORD_EVERY != 1 {
                return;
            }
            if let (Some(e), None) = (ep.as_mut(), &error) {
                if let Err(err) = log_stand_frame(e, &model, f) {
                    error = Some(err);
                }
            }
        },
        Some(&stop),
    )?;
    progress.finish_and_clear();
    let report = stand_markdown(&m);
    if let Some(e) = ep {
        if let Some(err) = error {
            return Err(err.into());
        }
        e.metrics_markdown(&report)?;
        e.finish()?;
    }
    if let Some(r) = rec {
        r.finish()?;
    }
    print!("{report}");
    finish_outputs(o, &m)?;
    if m.interrupted {
        return Err(Interrupted(format!(
            "standing was cut at {:.2} s simulated; its files cover that part",
            m.duration_s
        ))
        .into());
    }
    Ok(())
}

fn link_names(model: &Model) -> Vec<&str> {
    model.links.iter().map(|l| l.name.as_str()).collect()
}

/// One frame of a standing run: poses, CoM, ZMP against the CoM's ground projection (the ZMP
/// of a robot at rest), support polygon, joint errors and torques.
fn log_stand_frame(e: &mut crate::record::EpisodeRecorder, model: &Model, f: &StandFrame) -> crate::record::Result<()> {
    let com = crate::algorithm::center_of_mass_at(model, f.link_poses);
    let z = f.balance.zmp.map_or(0.0, |p| p.z);
    let polygon: Vec<_> = f.balance.polygon.iter().map(|p| nalgebra::Vector3::new(p.x, p.y, z)).collect();
    let rest = nalgebra::Vector3::new(com.x, com.y, z);
    e.frame(f.t, f.link_poses, &com, f.balance.zmp.as_ref(), &rest, &polygon)?;
    e.joints(f.t, f.error, f.tau)
}

/// The standing verdict as markdown (printed, and the recording's metrics document).
pub fn stand_markdown(m: &StandMetrics) -> String {
    let verdict = match (&m.fall, m.stood) {
        (Some(fall), _) => format!("fell: {fall}"),
        (None, true) => "stood".to_owned(),
        (None, false) => "did not carry its weight on both feet".to_owned(),
    };
    format!(
        "| robot | feet | simulated | verdict | max tilt | torso height start → end | foot forces (L, R) / weight |\n\
         |---|---|---|---|---|---|---|\n\
         | {} | {}, {} | {:.2} s | {verdict} | {:.1}° | {:.3} → {:.3} m | {:.0}, {:.0} / {:.0} N |\n",
        m.robot,
        m.feet[0],
        m.feet[1],
        m.duration_s,
        m.max_tilt_rad.to_degrees(),
        m.base_height_m[0],
        m.base_height_m[1],
        m.foot_force_n[0],
        m.foot_force_n[1],
        m.weight_n
    )
}

/// Refuses outputs that cannot be written, before any work.
fn outputs_checked(o: &SimulateOptions) -> Result<()> {
    if let (Some(m), Some(Sink::File(r))) = (&o.metrics, &o.sink) {
        check_distinct(&[("--metrics", m), ("--out", r)])?;
    }
    if let Some(p) = &o.metrics {
        check_writable(p)?;
    }
    if let Some(sink) = &o.sink {
        sink.check()?;
    }
    Ok(())
}

/// Writes the metrics JSON and says where the files went.
fn finish_outputs(o: &SimulateOptions, metrics: &impl serde::Serialize) -> Result<()> {
    if let Some(p) = &o.metrics {
        write_json(p, metrics)?;
        println!("metrics written to {}", p.display());
    }
    if let Some(Sink::File(p)) = &o.sink {
        println!("recording written to {} (open it with `rerun {}`)", p.display(), p.display());
    }
    Ok(())
}

/// Poses and joint signals are recorded every this many steps: 50 Hz at 1 ms, 30 samples of a
/// 0.6 s step; 100 Hz doubled the recording's cost for no visible gain in the viewer.
pub const RECORD_EVERY: u64 = 20;

/// The gait plan of `model` walking `terrain`, with the gait sized for it
/// ([`crate::robot::Walker`]).
pub fn plan_for(terrain: &Terrain, model: &Model) -> Result<GaitPlan> {
    let walker = crate::robot::Walker::find(model).with_context(|| format!("walking `{}`", model.name))?;
    walker.plan(model, terrain).with_context(|| format!("planning the walk on terrain `{}`", terrain.name))
}

/// The recording root of a controller (`anffopid`, `mciwo_nn`, `pid`).
pub fn root_of(kind: ControllerKind) -> String {
    kind.name().replace('-', "_")
}

/// Opens a recording named `name` for episodes of `kinds` on `terrain`: the terrain and its
/// reference line (static) and the blueprint, first, so the file or viewer is laid out even
/// if the run is cut short.
pub fn open_recording(
    sink: &Sink,
    name: &str,
    model: &Model,
    terrain: &Terrain,
    kinds: &[ControllerKind],
) -> Result<Recorder> {
    let roots: Vec<String> = kinds.iter().map(|&k| root_of(k)).collect();
    let roots: Vec<&str> = roots.iter().map(String::as_str).collect();
    // Tabs for the leg joints, the ones whose signals `EpisodeObserver` logs.
    let joints = crate::robot::layout::paper_joint_names(model);
    open_roots(sink, name, model, terrain, &roots, &joints[..NUM_LEG_JOINTS.min(joints.len())])
}

/// [`open_recording`] for recording roots `roots` whose joint signals are those of `joints`.
fn open_roots(
    sink: &Sink,
    name: &str,
    model: &Model,
    terrain: &Terrain,
    roots: &[&str],
    joints: &[&str],
) -> Result<Recorder> {
    let mut rec = Recorder::new(sink.clone(), "gaitlab", name)?;
    log_world(&rec, terrain)?;
    rec.hide_collision(roots, model);
    rec.send_blueprint(roots, joints, false)?;
    Ok(rec)
}

/// Logs the terrain and its reference line (static) into `rec`.
fn log_world(rec: &Recorder, terrain: &Terrain) -> Result<()> {
    rec.terrain(&terrain.boxes)?;
    // 2 mm above the surface so the line is not hidden in it.
    let line: Vec<_> = terrain.route_profile(50).into_iter().map(|p| p + nalgebra::Vector3::z() * 0.002).collect();
    rec.reference_line(&line)?;
    Ok(())
}

/// Runs `ep` with controller `kind` of parameters `params`, optionally recorded under `rec`,
/// with a progress bar, and fed to `extra` (e.g. the figures' trace). Ctrl-C ends it early,
/// with [`EpisodeMetrics::interrupted`] set: the caller finishes its files and stops.
pub fn episode(
    ep: &Episode,
    kind: ControllerKind,
    params: &[f64],
    seed: Option<u64>,
    rec: Option<&mut Recorder>,
    show_progress: bool,
    extra: Option<&mut dyn Observer>,
) -> Result<EpisodeMetrics> {
    let model = ep.model();
    let mut controller = kind.build(params, &ep.controller_efforts())?;
    let stop = interrupt_flag()?;
    let label = format!("{} {}", kind.name(), ep.terrain().name);
    let progress = show_progress.then(|| EpisodeProgress(bar(ep.steps(), &label, "steps")));
    let mut recorder = match rec {
        Some(r) => Some(
            EpisodeObserver::new(r, &root_of(kind), model, RECORD_EVERY)?.ending_at(ep.steps() as f64 * ep.config().dt),
        ),
        None => None,
    };
    let metrics = {
        let mut obs = (&mut recorder, (progress, extra));
        let m = ep.run(controller.as_mut(), seed, &mut obs, Some(&stop))?;
        if let Some(p) = &(obs.1).0 {
            p.0.finish_and_clear();
        }
        m
    };
    if let Some(r) = recorder {
        r.finish(&metrics_markdown(&[&metrics]))?;
    }
    Ok(metrics)
}

/// `gaitlab simulate`. Ctrl-C: the recording and metrics of the part that ran are written
/// (the metrics say `interrupted`), then it fails with [`Interrupted`].
pub fn simulate(o: &SimulateOptions) -> Result<()> {
    interrupt_flag()?;
    if let Some(d) = o.duration {
        duration("--duration", d, o.plant.config(None).dt)?;
    }
    if o.controller == HOLD {
        return simulate_hold(o);
    }
    let kind = controller_kind(&o.controller)?;
    let model = o.robot.load_walking()?;
    let terrain = load_terrain_for(&o.terrain, &model)?;
    let weights = weights_file(kind, o.weights.as_deref(), &o.robot, &model)?;
    if let Some((name, file)) = &weights {
        super::weights_check::warn(&[super::weights_check::check(name, file)]);
    }
    let params = weights.map_or_else(|| kind.preset(), |(_, f)| f.values);
    let gait = plan_for(&terrain, &model)?;
    outputs_checked(o)?;
    let mut config = o.plant.config(o.duration);
    if let Some(l) = o.latency {
        if o.plant.plant == PlantKind::Ideal {
            bail!(
                "--latency is the real plant's servo bus; the ideal plant applies torques at once (use --plant real)"
            );
        }
        config.plant.timing.latency_s = l;
    }
    let ep = Episode::new(&model, &terrain, &gait, &config)?.with_servos(o.robot.plant_servos(&model, o.plant)?);
    let seed = o.seed.map_or("unperturbed".to_string(), |s| format!("seed {s}"));
    let name = format!("simulate {} {} {seed}", kind.name(), terrain.name);
    let mut rec = o.sink.as_ref().map(|s| open_recording(s, &name, &model, &terrain, &[kind])).transpose()?;
    let m = episode(&ep, kind, &params, o.seed, rec.as_mut(), true, None)?;
    if let Some(r) = rec {
        r.finish()?;
    }
    print!("{}", metrics_markdown(&[&m]));
    finish_outputs(o, &m)?;
    if m.interrupted {
        return Err(Interrupted(format!(
            "the episode was cut at {:.2} s simulated; its files cover that part",
            m.sim_time_s
        ))
        .into());
    }
    Ok(())
}
