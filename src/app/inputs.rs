//! Loading the user's inputs (robot, terrain, controller parameters) with one-line errors.
//!
//! The shipped robot and terrains are compiled into the binary, so `gaitlab` runs from any
//! directory; a terrain argument that is not an existing file is looked up by name among them.

use std::path::Path;

use anyhow::{bail, Result};

use super::robot::RobotSource;
use crate::control::params::{ControllerKind, ParamFile};
use crate::control::Controller;
use crate::model::Model;
use crate::servo::ServoTable;
use crate::shown::Shown;
use crate::sim::{EpisodeConfig, PlantKind};
use crate::terrain::Terrain;

/// The shipped biped, `assets/biped.urdf`.
pub const BIPED_URDF: &str = include_str!("../../assets/biped.urdf");

/// The shipped terrains by name, in the paper's order.
pub const TERRAINS: [(&str, &str); 3] = [
    ("flat", include_str!("../../terrains/flat.toml")),
    ("stairs-up", include_str!("../../terrains/stairs-up.toml")),
    ("stairs-down", include_str!("../../terrains/stairs-down.toml")),
];

/// The shipped unseen terrains (held-out evaluation, issue 11's "terrain" family): slopes,
/// an uneven floor and stairs other than the paper's. Not in the paper's default set of
/// `compare`/`reproduce`; every one is walked by the PID baseline (tests/terrains.rs).
pub const UNSEEN_TERRAINS: [(&str, &str); 8] = [
    ("slope-up-3", include_str!("../../terrains/slope-up-3.toml")),
    ("slope-up-5", include_str!("../../terrains/slope-up-5.toml")),
    ("slope-up-7", include_str!("../../terrains/slope-up-7.toml")),
    ("slope-down-5", include_str!("../../terrains/slope-down-5.toml")),
    ("uneven-4mm", include_str!("../../terrains/uneven-4mm.toml")),
    ("stairs-up-r20-t150", include_str!("../../terrains/stairs-up-r20-t150.toml")),
    ("stairs-up-r30-t140", include_str!("../../terrains/stairs-up-r30-t140.toml")),
    ("stairs-down-r20-t150", include_str!("../../terrains/stairs-down-r20-t150.toml")),
];

/// The shipped trained weights by controller (written by `gaitlab train`, see docs/decisions.md): the
/// training run of optimiser seed 1, what every command uses unless told otherwise.
pub const WEIGHTS: [(ControllerKind, &str, &str); 2] = [
    (ControllerKind::Anffopid, "assets/weights/anffopid.json", include_str!("../../assets/weights/anffopid.json")),
    (ControllerKind::MciwoNn, "assets/weights/mciwo-nn.json", include_str!("../../assets/weights/mciwo-nn.json")),
];

/// The same trainings with optimiser seeds 2–5 (`scripts/train-weights.sh`), which `evaluate`
/// runs beside [`WEIGHTS`] to tell a controller from the luck of one training run.
pub const MORE_TRAINING_RUNS: [(ControllerKind, &str, &str); 8] = {
    use ControllerKind::{Anffopid, MciwoNn};
    macro_rules! run {
        ($kind:expr, $file:literal) => {
            ($kind, concat!("assets/weights/", $file), include_str!(concat!("../../assets/weights/", $file)))
        };
    }
    [
        run!(Anffopid, "anffopid-seed2.json"),
        run!(Anffopid, "anffopid-seed3.json"),
        run!(Anffopid, "anffopid-seed4.json"),
        run!(Anffopid, "anffopid-seed5.json"),
        run!(MciwoNn, "mciwo-nn-seed2.json"),
        run!(MciwoNn, "mciwo-nn-seed3.json"),
        run!(MciwoNn, "mciwo-nn-seed4.json"),
        run!(MciwoNn, "mciwo-nn-seed5.json"),
    ]
};

/// Every shipped training run of `kind` as (path, JSON text), seed 1 first; empty for the PID.
pub fn shipped_runs(kind: ControllerKind) -> Vec<(&'static str, &'static str)> {
    WEIGHTS.iter().chain(&MORE_TRAINING_RUNS).filter(|(k, _, _)| *k == kind).map(|(_, p, t)| (*p, *t)).collect()
}

/// The robot from `urdf`, or the shipped biped ([`super::RobotSource::load`] with neither
/// `--robot` nor `--package-dir`).
pub fn load_model(urdf: Option<&Path>) -> Result<Model> {
    super::RobotSource { urdf: urdf.map(Path::to_path_buf), ..Default::default() }.load()
}

/// A shipped terrain by name ([`TERRAINS`] and [`UNSEEN_TERRAINS`]), or a terrain from a TOML
/// file.
///
/// A bare shipped name (`flat`) always means the shipped terrain, whatever the current folder
/// holds: a folder or file called `flat` there must not change what `--terrain flat` runs. A
/// path that does not exist but names a shipped terrain the repository's way
/// (`terrains/flat.toml`) is that terrain, so those paths work from any folder.
pub fn load_terrain(arg: &Path) -> Result<Terrain> {
    let name = arg.to_string_lossy();
    let bare = TERRAINS.iter().chain(&UNSEEN_TERRAINS).find(|(n, _)| *n == name);
    if let Some((_, text)) = bare {
        return Ok(Terrain::from_toml_str(text)?);
    }
    if arg.exists() {
        return Ok(Terrain::from_toml_file(arg)?);
    }
    let stem = name.strip_prefix("terrains/").unwrap_or(&name).trim_end_matches(".toml");
    let mut shipped = TERRAINS.iter().chain(&UNSEEN_TERRAINS);
    match shipped.find(|(n, _)| *n == stem) {
        Some((_, text)) => Ok(Terrain::from_toml_str(text)?),
        None => {
            let names: Vec<&str> = TERRAINS.iter().chain(&UNSEEN_TERRAINS).map(|(n, _)| *n).collect();
            bail!("terrain `{name}`: no such file, and not a built-in terrain ({})", names.join(", "))
        }
    }
}

/// [`load_terrain`] for `model`: a built-in terrain given by its bare name (`stairs-up`) is
/// sized for the robot ([`crate::robot::Walker::terrain`]: the biped's as shipped); a file is
/// used as written.
pub fn load_terrain_for(arg: &Path, model: &Model) -> Result<Terrain> {
    let name = arg.to_string_lossy();
    let bare = TERRAINS.iter().chain(&UNSEEN_TERRAINS).find(|(n, _)| *n == name);
    match (bare, crate::robot::Walker::find(model)) {
        (Some((_, text)), Ok(walker)) => Ok(walker.terrain(model, text)?),
        _ => load_terrain(arg),
    }
}

/// Refuses an option given twice with the same value (`--controller pid --controller pid`): an
/// evaluation's cells, and a training's walks, are named by these values, and a second one
/// would either collide, be silently dropped or count twice.
pub(crate) fn given_once<'a>(option: &str, values: impl IntoIterator<Item = &'a str>) -> Result<()> {
    let mut seen: Vec<&str> = Vec::new();
    for v in values {
        if seen.contains(&v) {
            bail!("{option} `{v}` is given twice");
        }
        seen.push(v);
    }
    Ok(())
}

/// Parses a controller name.
pub fn controller_kind(name: &str) -> Result<ControllerKind> {
    Ok(name.parse::<ControllerKind>()?)
}

/// A controller's parameters for `robot` (`model` its loaded model): from `weights`, else the
/// shipped trained weights, else (PID) the hand-set preset. Weights trained for another robot
/// are refused ([`RobotSource::check_weights`]).
pub fn controller_params(
    kind: ControllerKind,
    weights: Option<&Path>,
    robot: &RobotSource,
    model: &Model,
) -> Result<Vec<f64>> {
    Ok(weights_file(kind, weights, robot, model)?.map_or_else(|| kind.preset(), |(_, f)| f.values))
}

/// The weights file [`controller_params`] takes `kind`'s parameters from, with its name (the
/// path given, or the shipped file's `assets/weights/…`); `None` for the PID's preset.
pub fn weights_file(
    kind: ControllerKind,
    weights: Option<&Path>,
    robot: &RobotSource,
    model: &Model,
) -> Result<Option<(String, ParamFile)>> {
    let (path, file) = match (weights, WEIGHTS.iter().find(|(k, _, _)| *k == kind)) {
        (Some(p), _) => (p, ParamFile::load_expecting(p, kind)?),
        (None, Some((_, path, text))) => {
            let path = Path::new(path);
            (path, ParamFile::parse(path, text)?.expecting(path, kind)?)
        }
        (None, None) => return Ok(None),
    };
    robot.check_weights(model, kind, path, &file.provenance)?;
    Ok(Some((path.display().to_string(), file)))
}

/// Builds a controller for `model`'s effort limits.
pub fn build_controller(model: &Model, kind: ControllerKind, params: &[f64]) -> Result<Box<dyn Controller>> {
    Ok(kind.build(params, &effort_limits(model))?)
}

/// The effort limits (N·m) the controllers saturate at: the paper's 18 joints', in its order
/// ([`crate::robot::JointLayout::efforts`]); a robot without that layout (walking refuses it)
/// gets its joints' in joint order.
pub fn effort_limits(model: &Model) -> Vec<f64> {
    crate::robot::layout::controller_efforts(model)
}

/// Longest simulated duration accepted (s): an hour of walking, about a minute of wall time.
pub const MAX_DURATION_S: f64 = 3600.0;

/// A simulated duration from one simulation step `dt` to [`MAX_DURATION_S`], or an error
/// naming `what`: a shorter one would run no step at all and report an empty episode as a
/// result.
pub fn duration(what: &str, x: f64, dt: f64) -> Result<f64> {
    // `!(x >= dt)` also rejects NaN.
    if !(x.is_finite() && x >= dt && x <= MAX_DURATION_S) {
        bail!(
            "{what} must be a number of seconds from one simulation step ({dt} s) to {MAX_DURATION_S} s, got {}",
            Shown(x)
        );
    }
    Ok(x)
}

/// The plant and stabiliser chosen on the command line (`--plant real|ideal`,
/// `--balance on|off`); default: the real plant with the stabiliser on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlantChoice {
    /// Real or ideal plant.
    pub plant: PlantKind,
    /// Whether the stabiliser is on.
    pub balance: bool,
}

impl Default for PlantChoice {
    fn default() -> Self {
        Self { plant: PlantKind::Real, balance: true }
    }
}

impl PlantChoice {
    /// Parses `--plant` and `--balance` values.
    pub fn parse(plant: &str, balance: &str) -> Result<Self> {
        let plant = plant.parse::<PlantKind>().map_err(|e| anyhow::anyhow!("--plant: {e}"))?;
        let balance = match balance {
            "on" => true,
            "off" => false,
            other => bail!("--balance: unknown value `{other}` (expected on or off)"),
        };
        Ok(Self { plant, balance })
    }

    /// The default episode settings with this plant and stabiliser, and `duration`.
    pub fn config(self, duration: Option<f64>) -> EpisodeConfig {
        let mut config = EpisodeConfig { duration, balance: self.balance, ..Default::default() };
        config.plant.kind = self.plant;
        config
    }

    /// Its entries in a weights file's provenance.
    pub fn provenance(self) -> [(String, serde_json::Value); 2] {
        [
            ("plant".to_string(), serde_json::json!(self.plant.name())),
            ("balance".to_string(), serde_json::json!(self.balance)),
        ]
    }
}

/// A servo table from `path`, or the shipped one (`assets/servos.toml`).
pub fn load_servos(path: Option<&Path>) -> Result<ServoTable> {
    Ok(match path {
        // A read error names the file itself; the others get it as context.
        Some(p) => ServoTable::from_toml_file(p).map_err(|e| match e {
            e @ crate::servo::ServoError::Read { .. } => anyhow::Error::new(e),
            e => anyhow::Error::new(e).context(format!("`{}`", p.display())),
        })?,
        None => ServoTable::shipped(),
    })
}
