//! Errors of the batch framework; each names the file, unit or argument at fault.

use std::path::PathBuf;

/// What can go wrong cutting, running, storing or merging units.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// `--shard` is not `I/N` with integers `0 ≤ I < N`.
    #[error("--shard `{given}`: {why} (expected I/N with 0 ≤ I < N, e.g. 0/4)")]
    BadShard {
        /// What the user wrote.
        given: String,
        /// What is wrong with it.
        why: &'static str,
    },
    /// A unit id with characters a file name should not have.
    #[error("unit id `{0}` is not made of lowercase letters, digits and `-`")]
    BadUnitId(String),
    /// Reading, writing or listing a file or folder failed.
    #[error("{action} `{}`: {source}", path.display())]
    Io {
        /// What was being done (`cannot write`, …).
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The system's reason.
        source: std::io::Error,
    },
    /// A file in `units/` that is not a gaitlab unit file.
    #[error("`{}` is not a gaitlab unit file: {message}", path.display())]
    NotAUnit {
        /// The file.
        path: PathBuf,
        /// Why it does not parse.
        message: String,
    },
    /// A unit file's outcome parses but does not fit the experiment (a curve of the wrong
    /// length, a block with too few episodes): an edited or damaged file.
    #[error(
        "unit `{unit}` does not fit its experiment: {message} (a damaged or edited unit file; delete it and --resume)"
    )]
    BadOutcome {
        /// The unit.
        unit: String,
        /// What does not fit.
        message: String,
    },
    /// A unit's outcome does not survive its own file (it would merge into something else).
    #[error("unit `{unit}` does not read back as it was written: {message}")]
    NotExact {
        /// The unit.
        unit: String,
        /// What differs.
        message: String,
    },
    /// The folder has no unit files at all.
    #[error("`{}` holds no gaitlab unit files (expected {}/units/*.json, written by a run with --shard or by any batch command)", dir.display(), dir.display())]
    NoUnits {
        /// The folder.
        dir: PathBuf,
    },
    /// Units of two experiments (command, preset, seed or settings) in one folder.
    #[error("`{}` mixes units of two experiments: `{}` ({}) and `{}` ({}); use one folder per experiment", .0.dir.display(), .0.a, .0.file_a.display(), .0.b, .0.file_b.display())]
    MixedExperiments(Box<Clash>),
    /// Units made by two code versions in one folder.
    #[error("`{}` mixes units of two code versions: `{}` ({}) and `{}` ({}); rerun those units with one build", .0.dir.display(), .0.a, .0.file_a.display(), .0.b, .0.file_b.display())]
    MixedVersions(Box<Clash>),
    /// The folder holds units of another experiment or code version than the one asked for
    /// (`--resume`, a new run into a used folder, a merge): `a` is what was found, in `file_a`;
    /// `b` what was wanted; `file_b` the unit folder to remove to start afresh.
    #[error("`{}` holds units of {} ({}), not of {}: use another --out, or remove {}", .0.dir.display(), .0.a, .0.file_a.display(), .0.b, .0.file_b.display())]
    Foreign(Box<Clash>),
    /// A unit file whose id the experiment does not have.
    #[error("`{}` is unit `{unit}`, which experiment `{experiment}` does not have", file.display())]
    UnknownUnit {
        /// The file.
        file: PathBuf,
        /// Its unit id.
        unit: String,
        /// The experiment.
        experiment: String,
    },
    /// Units not finished yet.
    #[error("`{}` lacks {count} of {total} units of `{experiment}`: {names}; run the shards that own them (or the command with --resume)", dir.display())]
    Missing {
        /// The folder.
        dir: PathBuf,
        /// The experiment.
        experiment: String,
        /// How many are missing.
        count: usize,
        /// How many it has in all.
        total: usize,
        /// The first missing ids, comma-separated.
        names: String,
    },
    /// Two files of the same unit with different outcomes.
    #[error("unit `{unit}` has two files that disagree: `{}` and `{}`", a.display(), b.display())]
    Disagree {
        /// The unit.
        unit: String,
        /// One file.
        a: PathBuf,
        /// The other.
        b: PathBuf,
    },
    /// A unit file names an artifact that is not there.
    #[error("unit `{unit}` lists the file `{}`, which is missing", path.display())]
    MissingArtifact {
        /// The unit.
        unit: String,
        /// The artifact's path.
        path: PathBuf,
    },
    /// Computing a unit failed.
    #[error("unit `{unit}`: {source}")]
    Unit {
        /// The unit.
        unit: String,
        /// Why.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// Ctrl-C or SIGTERM stopped the run between units.
    #[error("interrupted: {done} of {total} units of this run finished and saved, {left} left (rerun with --resume to continue)")]
    Interrupted {
        /// Units finished by this run.
        done: usize,
        /// Units this run had to do.
        total: usize,
        /// Units not done.
        left: usize,
    },
}

/// Two things in one folder that must not meet, and where each was seen.
#[derive(Debug)]
pub struct Clash {
    /// The output folder.
    pub dir: PathBuf,
    /// The first thing.
    pub a: String,
    /// Where it was seen.
    pub file_a: PathBuf,
    /// The second thing.
    pub b: String,
    /// Where it was seen.
    pub file_b: PathBuf,
}

impl BatchError {
    /// An [`BatchError::Io`] error.
    pub(crate) fn io(action: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| BatchError::Io { action, path, source }
    }
}
