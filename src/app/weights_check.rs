//! Whether a weights file was trained on what the current code would train it on: its recorded
//! fingerprint ([`Fingerprint`], written by `gaitlab train`) against the fingerprint of the
//! setting its provenance names (robot, servos, plant and stabiliser, terrains, duration),
//! recomputed with the current code.
//!
//! `simulate`, `compare` and `evaluate` print one warning line per weights file that does not
//! match ([`warn`]); `reproduce`'s report states it for every file it used; `tests/weights_provenance.rs`
//! fails on a shipped file that does not match.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{bail, Result};

use super::inputs::PlantChoice;
use super::robot::{
    RobotSource, JOINT_MAP_SETTING, PACKAGE_DIRS_SETTING, ROBOT_SETTING, SERVOS_SETTING, VISUAL_COLLISION_SETTING,
    ZOO_ROBOT_SETTING,
};
use super::train::Walks;
use crate::control::params::{ControllerKind, ParamFile, Provenance};
use crate::train::Fingerprint;

/// The provenance key of the fingerprint.
pub const FINGERPRINT_KEY: &str = "fingerprint";
/// The provenance key of the training duration (s), present when `--duration` shortened the
/// episodes.
pub const DURATION_KEY: &str = "duration";
/// The provenance key of the training terrains as given, files absolute, present when one of
/// them was a file.
pub const TERRAIN_FILES_KEY: &str = "terrain_files";
/// What regenerates the shipped weights (`assets/weights/`).
pub const REGENERATE_SHIPPED: &str = "scripts/train-weights.sh";

/// The outcome of checking a weights file's fingerprint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FingerprintCheck {
    /// The recorded fingerprint is the current code's.
    Matches,
    /// The file records no fingerprint (written before fingerprints, or by hand).
    NotRecorded,
    /// The components that differ ([`crate::train::fingerprint::COMPONENTS`], or `combined`).
    Differs(Vec<&'static str>),
    /// The recorded fingerprint is not one (why).
    Unreadable(String),
    /// The setting its provenance names cannot be rebuilt (why): a robot or terrain file gone.
    Unverifiable(String),
}

/// A weights file's fingerprint check.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WeightsCheck {
    /// The file as the command names it.
    pub file: String,
    /// What was found.
    pub check: FingerprintCheck,
    /// The command that makes matching weights.
    pub regenerate: String,
}

impl WeightsCheck {
    /// Whether the file's fingerprint matches the current code's.
    pub fn matches(&self) -> bool {
        self.check == FingerprintCheck::Matches
    }

    /// What was found, as a clause: `matches the current code`, `differs in plans, plant`, …
    pub fn status(&self) -> String {
        match &self.check {
            FingerprintCheck::Matches => "its fingerprint matches the current code".to_owned(),
            FingerprintCheck::NotRecorded => "no fingerprint recorded".to_owned(),
            FingerprintCheck::Differs(what) => format!("differs in {}", what.join(", ")),
            FingerprintCheck::Unreadable(why) => format!("its fingerprint is unreadable ({why})"),
            FingerprintCheck::Unverifiable(why) => format!("its training setting cannot be rebuilt ({why})"),
        }
    }

    /// The one-line warning of a file that does not match; `None` when it matches.
    pub fn warning(&self) -> Option<String> {
        (!self.matches()).then(|| {
            format!(
                "warning: weights {} may have been trained on another robot, plan, plant, cost or controller than the \
                 current code's: {}; regenerate with `{}`",
                self.file,
                self.status(),
                self.regenerate
            )
        })
    }
}

/// Prints [`WeightsCheck::warning`] of each check to stderr, one line per file that does not
/// match (a file checked twice is warned about once).
pub fn warn(checks: &[WeightsCheck]) {
    let mut seen: Vec<&str> = Vec::new();
    for c in checks {
        if seen.contains(&c.file.as_str()) {
            continue;
        }
        seen.push(&c.file);
        if let Some(w) = c.warning() {
            eprintln!("{w}");
        }
    }
}

/// The training setting a weights file's provenance names.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainedOn {
    /// Terrains (empty: the three shipped ones).
    pub terrains: Vec<PathBuf>,
    /// The robot, servos and joint map.
    pub robot: RobotSource,
    /// Plant and stabiliser.
    pub plant: PlantChoice,
    /// Training duration (`None`: the whole walk).
    pub duration: Option<f64>,
}

impl TrainedOn {
    /// The setting `p` records; what it does not record is the default (the shipped biped, the
    /// real plant with the stabiliser, the whole walk), as `train` writes no key for those.
    pub fn of(p: &Provenance) -> Result<TrainedOn> {
        let text = |key: &str| -> Result<Option<String>> {
            match p.extra.get(key) {
                None => Ok(None),
                Some(v) => match v.as_str() {
                    Some(s) => Ok(Some(s.to_owned())),
                    None => bail!("its `{key}` is not a string"),
                },
            }
        };
        let list = |key: &str| -> Result<Option<Vec<PathBuf>>> {
            match p.extra.get(key) {
                None => Ok(None),
                Some(v) => match serde_json::from_value::<Vec<PathBuf>>(v.clone()) {
                    Ok(l) => Ok(Some(l)),
                    Err(_) => bail!("its `{key}` is not a list of names"),
                },
            }
        };
        let terrains = match list(TERRAIN_FILES_KEY)? {
            Some(files) => files,
            None => list("terrains")?.unwrap_or_default(),
        };
        let robot = RobotSource {
            urdf: text(ROBOT_SETTING)?.map(PathBuf::from),
            robot: text(ZOO_ROBOT_SETTING)?,
            package_dirs: list(PACKAGE_DIRS_SETTING)?.unwrap_or_default(),
            servos: text(SERVOS_SETTING)?.map(PathBuf::from),
            joint_map: text(JOINT_MAP_SETTING)?.map(PathBuf::from),
            visual_collision: p.extra.get(VISUAL_COLLISION_SETTING).and_then(|v| v.as_bool()).unwrap_or(false),
        };
        let balance = match p.extra.get("balance") {
            None => "on",
            Some(v) => match v.as_bool() {
                Some(true) => "on",
                Some(false) => "off",
                None => bail!("its `balance` is not true or false"),
            },
        };
        let plant = PlantChoice::parse(text("plant")?.as_deref().unwrap_or("real"), balance)?;
        let duration = match p.extra.get(DURATION_KEY) {
            None => None,
            Some(v) => match v.as_f64() {
                Some(d) => Some(d),
                None => bail!("its `{DURATION_KEY}` is not a number"),
            },
        };
        Ok(TrainedOn { terrains, robot, plant, duration })
    }

    /// The fingerprint of training `kind` on this setting with the current code. A setting is
    /// loaded and planned once per process: `evaluate` checks ten files of two settings.
    pub fn fingerprint(&self, kind: ControllerKind) -> Result<Fingerprint> {
        static DONE: Mutex<Vec<(String, Fingerprint)>> = Mutex::new(Vec::new());
        let key = format!("{self:?}");
        let cached =
            DONE.lock().unwrap_or_else(std::sync::PoisonError::into_inner).iter().find(|(k, _)| *k == key).cloned();
        if let Some((_, f)) = cached {
            return Ok(f.for_controller(kind));
        }
        let walks = Walks::load_for(&self.terrains, &self.robot, self.plant)?;
        let f = walks.fingerprint(&self.robot, kind, self.duration, self.plant)?;
        DONE.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push((key, f.clone()));
        Ok(f)
    }
}

/// Checks `weights` (named `file`: a path, or a shipped file's `assets/weights/…` name) against
/// the current code.
pub fn check(file: &str, weights: &ParamFile) -> WeightsCheck {
    let shipped = Path::new(file).starts_with("assets/weights") || file.contains("/assets/weights/");
    let regenerate = match (&weights.provenance.command, shipped) {
        (_, true) => REGENERATE_SHIPPED.to_owned(),
        (Some(c), false) => c.clone(),
        (None, false) => format!("gaitlab train --controller {} --out {file}", weights.controller.name()),
    };
    let check = match weights.provenance.extra.get(FINGERPRINT_KEY) {
        None => FingerprintCheck::NotRecorded,
        Some(v) => match serde_json::from_value::<Fingerprint>(v.clone()) {
            Err(e) => FingerprintCheck::Unreadable(e.to_string()),
            Ok(recorded) => match TrainedOn::of(&weights.provenance).and_then(|s| s.fingerprint(weights.controller)) {
                Err(e) => FingerprintCheck::Unverifiable(super::error_line(&e)),
                Ok(now) => match now.differences(&recorded) {
                    d if d.is_empty() => FingerprintCheck::Matches,
                    d => FingerprintCheck::Differs(d),
                },
            },
        },
    };
    WeightsCheck { file: file.to_owned(), check, regenerate }
}
