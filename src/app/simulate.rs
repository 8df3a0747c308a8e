//! `gaitlab simulate`: one episode of one controller on one terrain.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};

use super::inputs::{
    build_controller, controller_kind, controller_params, duration, load_model, load_servos, load_terrain, PlantChoice,
};
use super::interrupt::{interrupt_flag, Interrupted};
use super::output::{check_distinct, check_writable, metrics_markdown, write_json};
use super::progress::{bar, EpisodeProgress};
use crate::control::params::ControllerKind;
use crate::control::NUM_LEG_JOINTS;
use crate::gait::{plan, GaitParams, GaitPlan, LegGeometry};
use crate::model::Model;
use crate::record::{EpisodeObserver, Recorder, Sink};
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
    /// Servo table file (default: the shipped `assets/servos.toml`).
    pub servos: Option<PathBuf>,
    /// Sensing-to-actuation latency (s) of the real plant (default: one 1 ms control period).
    pub latency: Option<f64>,
}

/// Poses and joint signals are recorded every this many steps: 50 Hz at 1 ms, 30 samples of a
/// 0.6 s step; 100 Hz doubled the recording's cost for no visible gain in the viewer.
pub const RECORD_EVERY: u64 = 20;

/// The gait plan of a terrain with the default gait parameters.
pub fn plan_for(terrain: &Terrain) -> Result<GaitPlan> {
    plan(terrain, &GaitParams::default(), &LegGeometry::default())
        .with_context(|| format!("planning the walk on terrain `{}`", terrain.name))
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
    let rec = Recorder::new(sink.clone(), "gaitlab", name)?;
    log_world(&rec, terrain)?;
    let roots: Vec<String> = kinds.iter().map(|&k| root_of(k)).collect();
    let roots: Vec<&str> = roots.iter().map(String::as_str).collect();
    // Tabs for the leg joints, the ones whose signals `EpisodeObserver` logs.
    let joints = model.joint_names();
    rec.send_blueprint(&roots, &joints[..NUM_LEG_JOINTS.min(joints.len())], false)?;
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
    let mut controller = build_controller(model, kind, params)?;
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
    let kind = controller_kind(&o.controller)?;
    if let Some(d) = o.duration {
        duration("--duration", d, o.plant.config(None).dt)?;
    }
    let model = load_model(None)?;
    let terrain = load_terrain(&o.terrain)?;
    let params = controller_params(kind, o.weights.as_deref())?;
    let gait = plan_for(&terrain)?;
    if let (Some(m), Some(Sink::File(r))) = (&o.metrics, &o.sink) {
        check_distinct(&[("--metrics", m), ("--out", r)])?;
    }
    if let Some(p) = &o.metrics {
        check_writable(p)?;
    }
    if let Some(sink) = &o.sink {
        sink.check()?;
    }
    let mut config = o.plant.config(o.duration);
    if let Some(l) = o.latency {
        if o.plant.plant == PlantKind::Ideal {
            bail!(
                "--latency is the real plant's servo bus; the ideal plant applies torques at once (use --plant real)"
            );
        }
        config.plant.timing.latency_s = l;
    }
    if o.servos.is_some() && o.plant.plant == PlantKind::Ideal {
        bail!("--servos is the real plant's actuators; the ideal plant has none (use --plant real)");
    }
    let servos = load_servos(o.servos.as_deref())?;
    let ep = Episode::new(&model, &terrain, &gait, &config)?.with_servo_table(&servos).with_context(|| {
        o.servos.as_ref().map_or_else(|| "the shipped servo table".to_owned(), |p| format!("`{}`", p.display()))
    })?;
    let seed = o.seed.map_or("unperturbed".to_string(), |s| format!("seed {s}"));
    let name = format!("simulate {} {} {seed}", kind.name(), terrain.name);
    let mut rec = o.sink.as_ref().map(|s| open_recording(s, &name, &model, &terrain, &[kind])).transpose()?;
    let m = episode(&ep, kind, &params, o.seed, rec.as_mut(), true, None)?;
    if let Some(r) = rec {
        r.finish()?;
    }
    print!("{}", metrics_markdown(&[&m]));
    if let Some(p) = &o.metrics {
        write_json(p, &m)?;
        println!("metrics written to {}", p.display());
    }
    if let Some(Sink::File(p)) = &o.sink {
        println!("recording written to {} (open it with `rerun {}`)", p.display(), p.display());
    }
    if m.interrupted {
        return Err(Interrupted(format!(
            "the episode was cut at {:.2} s simulated; its files cover that part",
            m.sim_time_s
        ))
        .into());
    }
    Ok(())
}
