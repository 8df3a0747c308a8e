//! `gaitlab compare`: ANFFOPID against MCIWO-NN, shipped weights, on the paper's terrains.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use super::inputs::{load_terrain_for, weights_file, PlantChoice, TERRAINS};
use super::interrupt::Interrupted;
use super::output::{check_distinct, check_writable, metrics_markdown, write_json};
use super::robot::RobotSource;
use super::simulate::{episode, open_recording, plan_for};
use crate::control::params::{ControllerKind, ParamFile};
use crate::model::Model;
use crate::record::Sink;
use crate::sim::{Episode, EpisodeMetrics};

/// Where `gaitlab compare` records without `--out` (its folder is created, so the command runs
/// from any folder).
pub const DEFAULT_RECORDING: &str = "recordings/compare.rrd";

/// The two controllers the paper compares, in its order.
pub const CONTESTANTS: [ControllerKind; 2] = [ControllerKind::Anffopid, ControllerKind::MciwoNn];

/// Options of `gaitlab compare`.
#[derive(Clone, Debug, Default)]
pub struct CompareOptions {
    /// Terrains (files or built-in names); empty = the three shipped terrains.
    pub terrains: Vec<PathBuf>,
    /// Where the recordings go. With several terrains and a file sink `DIR/NAME.rrd`, one file
    /// per terrain is written as `DIR/NAME-<terrain>.rrd`.
    pub sink: Option<Sink>,
    /// Metrics JSON output (all episodes).
    pub metrics: Option<PathBuf>,
    /// Plant and stabiliser.
    pub plant: PlantChoice,
    /// The robot (default: the shipped biped).
    pub robot: RobotSource,
    /// Weights files by controller (`anffopid=FILE`), in place of the shipped weights: a robot
    /// other than the shipped biped needs its own ([`RobotSource::check_weights`]).
    pub weights: Vec<(String, PathBuf)>,
}

/// The contestants' parameters for `robot`: each from its `--weights C=FILE` when given, else
/// the shipped weights; a controller that is not a contestant, or given twice, is refused.
pub fn contestant_params(weights: &[(String, PathBuf)], robot: &RobotSource, model: &Model) -> Result<Vec<Vec<f64>>> {
    Ok(contestant_files(weights, robot, model)?
        .into_iter()
        .zip(CONTESTANTS)
        .map(|(f, k)| f.map_or_else(|| k.preset(), |(_, f)| f.values))
        .collect())
}

/// The weights files of [`contestant_params`], with their names ([`weights_file`]), in
/// [`CONTESTANTS`] order.
pub fn contestant_files(
    weights: &[(String, PathBuf)],
    robot: &RobotSource,
    model: &Model,
) -> Result<Vec<Option<(String, ParamFile)>>> {
    let names: Vec<&str> = CONTESTANTS.iter().map(|k| k.name()).collect();
    for (i, (name, _)) in weights.iter().enumerate() {
        if !names.contains(&name.as_str()) {
            bail!("--weights {name}=…: `{name}` is not one of the compared controllers ({})", names.join(", "));
        }
        if weights[..i].iter().any(|(n, _)| n == name) {
            bail!("--weights {name}=… is given twice");
        }
    }
    CONTESTANTS
        .iter()
        .map(|&k| {
            let file = weights.iter().find(|(n, _)| n == k.name()).map(|(_, p)| p.as_path());
            weights_file(k, file, robot, model)
        })
        .collect()
}

/// The file of terrain `name` when `base` is given for `n` terrains.
pub fn per_terrain_path(base: &Path, name: &str, n: usize) -> PathBuf {
    if n == 1 {
        return base.to_owned();
    }
    let stem = base.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "compare".into());
    base.with_file_name(format!("{stem}-{name}.rrd"))
}

/// `gaitlab compare`: returns the metrics of every (terrain, controller) episode.
///
/// Ctrl-C stops the whole comparison: the episode in flight ends (its metrics say
/// `interrupted`), its recording is finished, the metrics of the episodes run so far are
/// written, no later episode runs, and it fails with [`Interrupted`].
pub fn compare(o: &CompareOptions) -> Result<Vec<EpisodeMetrics>> {
    super::interrupt::interrupt_flag()?;
    let model = o.robot.load_walking()?;
    let terrains = if o.terrains.is_empty() {
        TERRAINS.iter().map(|(n, _)| load_terrain_for(Path::new(n), &model)).collect::<Result<Vec<_>>>()?
    } else {
        o.terrains.iter().map(|p| load_terrain_for(p, &model)).collect::<Result<Vec<_>>>()?
    };
    let files = contestant_files(&o.weights, &o.robot, &model)?;
    let checks: Vec<_> = files.iter().flatten().map(|(name, f)| super::weights_check::check(name, f)).collect();
    super::weights_check::warn(&checks);
    let params: Vec<Vec<f64>> =
        files.into_iter().zip(CONTESTANTS).map(|(f, k)| f.map_or_else(|| k.preset(), |(_, f)| f.values)).collect();
    let servos = o.robot.plant_servos(&model, o.plant)?;
    let sinks: Vec<Option<Sink>> = terrains
        .iter()
        .map(|t| match &o.sink {
            Some(Sink::File(p)) => Some(Sink::File(per_terrain_path(p, &t.name, terrains.len()))),
            other => other.clone(),
        })
        .collect();
    for (i, t) in terrains.iter().enumerate() {
        if let Some(same) = terrains[..i].iter().position(|u| u.name == t.name) {
            bail!(
                "terrains {} and {} are both named `{}`: their results would share one file; rename one",
                same + 1,
                i + 1,
                t.name
            );
        }
    }
    // Before the default folder is made: a refused command leaves nothing behind.
    if let Some(p) = &o.metrics {
        let mut outputs = vec![("--metrics", p.as_path())];
        outputs.extend(sinks.iter().flatten().filter_map(|s| match s {
            Sink::File(f) => Some(("a recording", f.as_path())),
            _ => None,
        }));
        check_distinct(&outputs)?;
        check_writable(p)?;
    }
    let default_dir = Path::new(DEFAULT_RECORDING).parent();
    for s in sinks.iter().flatten() {
        if let Sink::File(p) = s {
            // The default folder is created so that a bare `gaitlab compare` runs anywhere; a
            // folder the user names must exist, as for every other output.
            if let Some(dir) = p.parent().filter(|d| Some(*d) == default_dir) {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("cannot create output folder `{}`", dir.display()))?;
            }
        }
        s.check()?;
    }
    let config = o.plant.config(None);
    let mut all = Vec::new();
    for (terrain, sink) in terrains.iter().zip(sinks) {
        let gait = plan_for(terrain, &model)?;
        let ep = Episode::new(&model, terrain, &gait, &config).map_err(anyhow::Error::msg)?.with_servos(servos.clone());
        let name = format!("compare {}", terrain.name);
        let mut rec = sink.as_ref().map(|s| open_recording(s, &name, &model, terrain, &CONTESTANTS)).transpose()?;
        let mut rows = Vec::new();
        for (&kind, x) in CONTESTANTS.iter().zip(&params) {
            rows.push(episode(&ep, kind, x, None, rec.as_mut(), true, None)?);
            if rows.iter().any(|m| m.interrupted) {
                break;
            }
        }
        if let Some(r) = rec {
            r.finish()?;
        }
        println!("\n## {}\n", terrain.name);
        print!("{}", metrics_markdown(&rows.iter().collect::<Vec<_>>()));
        if let Some(Sink::File(p)) = &sink {
            println!("recording: {} (open it with `rerun {}`)", p.display(), p.display());
        }
        all.extend(rows);
        if all.iter().any(|m| m.interrupted) {
            break;
        }
    }
    if let Some(p) = &o.metrics {
        write_json(p, &all)?;
    }
    if all.iter().any(|m| m.interrupted) {
        let planned = terrains.len() * CONTESTANTS.len();
        return Err(Interrupted(format!(
            "{} of {planned} episodes ran, the last one cut short; the files written say `interrupted`",
            all.len()
        ))
        .into());
    }
    Ok(all)
}

/// `gaitlab` with no subcommand: the default comparison into `recordings/`.
pub fn default_run() -> Result<()> {
    let dir = Path::new("recordings");
    super::output::check_writable_dir(dir)?;
    compare(&CompareOptions {
        terrains: Vec::new(),
        sink: Some(Sink::File(dir.join("compare.rrd"))),
        metrics: Some(dir.join("compare-metrics.json")),
        plant: PlantChoice::default(),
        robot: RobotSource::biped(),
        weights: Vec::new(),
    })?;
    println!("\nOpen all three together: rerun recordings/compare-*.rrd");
    Ok(())
}
