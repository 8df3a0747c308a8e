//! The controller factory (flat parameter vector → controller, per [`ControllerKind`]) and
//! parameter files (JSON). The bounds and checks every controller uses are in
//! [`super::bounds`], below this module: controllers never import the factory.
//!
//! A parameter file records the controller kind, the parameter count, the values and free-form
//! provenance (optimiser, seed, budget, cost, code version, command, plus any extra keys):
//! ```json
//! { "controller": "anffopid", "param_count": 470, "values": [ ... ],
//!   "provenance": { "optimiser": "isma", "seed": 7, "cost": 0.42, "note": "any extra key" } }
//! ```
//! Loading rejects, with a message naming the file: unreadable files, malformed JSON or unknown
//! keys, a controller kind other than the expected one, a count that disagrees with the values
//! or with the controller, and non-finite values (JSON has no NaN/inf: they appear as `null`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::anffopid::Anffopid;
pub use super::bounds::ParamBounds;
use super::mciwo_nn::MciwoNn;
use super::pid::Pid;
use super::search::SearchSpace;
use super::{ControlError, Controller};

/// The three controllers compared in the experiments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Adaptive neuro-fuzzy FOPID (paper sections 3–4).
    Anffopid,
    /// Neural-network-scheduled PID of the paper's ref. \[15\].
    MciwoNn,
    /// Plain joint PID.
    Pid,
}

impl ControllerKind {
    /// All kinds.
    pub const ALL: [ControllerKind; 3] = [ControllerKind::Anffopid, ControllerKind::MciwoNn, ControllerKind::Pid];

    /// Name used in files and on the command line ("anffopid", "mciwo-nn", "pid").
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Anffopid => "anffopid",
            ControllerKind::MciwoNn => "mciwo-nn",
            ControllerKind::Pid => "pid",
        }
    }

    /// Bounds of the flat parameter vector (its length is the parameter count).
    pub fn bounds(self) -> ParamBounds {
        match self {
            ControllerKind::Anffopid => Anffopid::bounds(),
            ControllerKind::MciwoNn => MciwoNn::bounds(),
            ControllerKind::Pid => Pid::bounds(),
        }
    }

    /// The space the optimisers search for this controller: the logistic map of
    /// [`Self::bounds`] (see [`super::search`] for why not the box itself).
    pub fn search_space(self) -> SearchSpace {
        SearchSpace::logistic(self.bounds())
    }

    /// Number of parameters.
    pub fn param_count(self) -> usize {
        self.bounds().len()
    }

    /// Hand-set parameters giving a sensible (FO)PID with the group preset gains.
    pub fn preset(self) -> Vec<f64> {
        match self {
            ControllerKind::Anffopid => Anffopid::preset(),
            ControllerKind::MciwoNn => MciwoNn::preset(),
            ControllerKind::Pid => Pid::preset(),
        }
    }

    /// Builds the controller from a flat vector and 18 effort limits (N·m).
    pub fn build(self, x: &[f64], effort: &[f64]) -> Result<Box<dyn Controller>, ControlError> {
        Ok(match self {
            ControllerKind::Anffopid => Box::new(Anffopid::from_params(x, effort)?),
            ControllerKind::MciwoNn => Box::new(MciwoNn::from_params(x, effort)?),
            ControllerKind::Pid => Box::new(Pid::from_params(x, effort)?),
        })
    }
}

impl FromStr for ControllerKind {
    type Err = ControlError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ControllerKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| ControlError::UnknownController(s.to_owned()))
    }
}

/// Where a parameter vector came from (all fields optional; extra keys are kept).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Provenance {
    /// Optimiser name, e.g. "isma".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimiser: Option<String>,
    /// RNG seed of the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Evaluation budget.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<u64>,
    /// Best cost reached.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<f64>,
    /// Code version (e.g. git describe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub code_version: Option<String>,
    /// Command line that produced the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub command: Option<String>,
    /// Any other metadata.
    #[serde(flatten)]
    pub extra: BTreeMap<String, serde_json::Value>,
}

/// A saved parameter vector with its controller kind and provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamFile {
    /// Controller the values are for.
    pub controller: ControllerKind,
    /// The flat parameter vector.
    pub values: Vec<f64>,
    /// Where the values came from.
    pub provenance: Provenance,
}

/// On-disk layout; values may be `null` (how serde_json writes non-finite numbers).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParamFile {
    controller: ControllerKind,
    param_count: usize,
    values: Vec<Option<f64>>,
    #[serde(default)]
    provenance: Provenance,
}

/// Why a parameter file could not be read or written.
#[derive(Debug, Error)]
pub enum ParamError {
    /// Reading or writing failed.
    #[error("parameter file {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// Not valid JSON or not the expected layout.
    #[error("parameter file {}: malformed JSON: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Underlying error.
        source: serde_json::Error,
    },
    /// The file is for another controller.
    #[error("parameter file {}: holds `{}` parameters, expected `{}`", path.display(), found.name(), expected.name())]
    WrongKind {
        /// The file.
        path: PathBuf,
        /// Controller asked for.
        expected: ControllerKind,
        /// Controller in the file.
        found: ControllerKind,
    },
    /// The number of values is not what the controller (or the file's own count) needs.
    #[error("parameter file {}: `{}` needs {expected} values, found {found}", path.display(), kind.name())]
    WrongLength {
        /// The file.
        path: PathBuf,
        /// Controller in the file.
        kind: ControllerKind,
        /// Required count (the controller's, or the file's `param_count`).
        expected: usize,
        /// Count found.
        found: usize,
    },
    /// A value is NaN, infinite or null.
    #[error("parameter file {}: value {index} is not a finite number", path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Index in `values`.
        index: usize,
    },
}

impl ParamFile {
    /// Writes pretty JSON; refuses non-finite values or a wrong count (they could not be loaded).
    pub fn save(&self, path: &Path) -> Result<(), ParamError> {
        self.validate(path, self.values.len())?;
        let raw = RawParamFile {
            controller: self.controller,
            param_count: self.values.len(),
            values: self.values.iter().copied().map(Some).collect(),
            provenance: self.provenance.clone(),
        };
        let json =
            serde_json::to_string_pretty(&raw).map_err(|source| ParamError::Json { path: path.to_owned(), source })?;
        std::fs::write(path, json + "\n").map_err(|source| ParamError::Io { path: path.to_owned(), source })
    }

    /// Reads and validates a file for any controller kind.
    pub fn load(path: &Path) -> Result<ParamFile, ParamError> {
        let text = std::fs::read_to_string(path).map_err(|source| ParamError::Io { path: path.to_owned(), source })?;
        ParamFile::parse(path, &text)
    }

    /// Parses and validates the JSON text of a parameter file; `path` names it in errors
    /// (shipped weights compiled into the binary are parsed this way).
    pub fn parse(path: &Path, text: &str) -> Result<ParamFile, ParamError> {
        let raw: RawParamFile =
            serde_json::from_str(text).map_err(|source| ParamError::Json { path: path.to_owned(), source })?;
        let values = raw
            .values
            .iter()
            .enumerate()
            .map(|(index, v)| v.filter(|x| x.is_finite()).ok_or(ParamError::NonFinite { path: path.to_owned(), index }))
            .collect::<Result<Vec<f64>, _>>()?;
        let file = ParamFile { controller: raw.controller, values, provenance: raw.provenance };
        file.validate(path, raw.param_count)?;
        Ok(file)
    }

    /// Reads a file that must hold parameters of `expected`.
    pub fn load_expecting(path: &Path, expected: ControllerKind) -> Result<ParamFile, ParamError> {
        ParamFile::load(path)?.expecting(path, expected)
    }

    /// `self` if it holds parameters of `expected`, else a [`ParamError::WrongKind`] naming `path`.
    pub fn expecting(self, path: &Path, expected: ControllerKind) -> Result<ParamFile, ParamError> {
        let file = self;
        if file.controller != expected {
            return Err(ParamError::WrongKind { path: path.to_owned(), expected, found: file.controller });
        }
        Ok(file)
    }

    /// Checks the values against the declared count, the controller's count and finiteness.
    fn validate(&self, path: &Path, declared: usize) -> Result<(), ParamError> {
        let (kind, found) = (self.controller, self.values.len());
        for expected in [declared, kind.param_count()] {
            if found != expected {
                return Err(ParamError::WrongLength { path: path.to_owned(), kind, expected, found });
            }
        }
        match self.values.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(ParamError::NonFinite { path: path.to_owned(), index }),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_presets_lie_within_bounds() {
        assert_eq!(ControllerKind::Anffopid.param_count(), 470);
        assert_eq!(ControllerKind::MciwoNn.param_count(), 462);
        assert_eq!(ControllerKind::Pid.param_count(), 36);
        for kind in ControllerKind::ALL {
            let b = kind.bounds();
            assert!(b.contains(&kind.preset()), "{kind:?} preset out of bounds");
            assert!(b.lower.iter().zip(&b.upper).all(|(l, u)| l < u));
            assert_eq!(kind.name().parse::<ControllerKind>(), Ok(kind));
        }
        assert_eq!("fopid".parse::<ControllerKind>(), Err(ControlError::UnknownController("fopid".into())));
    }
}
