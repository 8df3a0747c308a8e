//! A unit's identity and the file that holds it: its experiment, provenance and outcome.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use super::error::BatchError;
use super::shard::Shard;

/// The `format` field of every unit file; bumped when the layout changes.
pub const UNIT_FORMAT: &str = "gaitlab-unit-1";

/// A unit's id: derived from what it computes (`run-isma-007`, `walk-stairs-up`), so the same
/// experiment always has the same ids; lowercase letters, digits and `-`, so it is a file name.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct UnitId(String);

impl UnitId {
    /// A checked id.
    pub fn new(id: impl Into<String>) -> Result<Self, BatchError> {
        let id = id.into();
        let ok = !id.is_empty()
            && !id.starts_with('-')
            && id.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-');
        if ok {
            Ok(UnitId(id))
        } else {
            Err(BatchError::BadUnitId(id))
        }
    }

    /// The id as text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl TryFrom<String> for UnitId {
    type Error = BatchError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        UnitId::new(s)
    }
}

impl From<UnitId> for String {
    fn from(id: UnitId) -> String {
        id.0
    }
}

impl fmt::Display for UnitId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// What all units of one result share, and what decides their outcomes besides the code: the
/// command, its preset and seed, and any other setting that changes the units (`runs` when it
/// overrides the preset's). A folder holds the units of one experiment.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Experiment {
    /// The command (`optimizers`, `reproduce`, later `evaluate`).
    pub command: String,
    /// Its size preset (`quick`, `default`, `paper`).
    pub preset: String,
    /// Its first seed.
    pub seed: u64,
    /// Other settings that change the units, by name.
    pub settings: BTreeMap<String, serde_json::Value>,
}

impl fmt::Display for Experiment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} --preset {} --seed {}", self.command, self.preset, self.seed)?;
        for (k, v) in &self.settings {
            write!(f, " {k}={v}")?;
        }
        Ok(())
    }
}

/// Characters of a setting's value that [`Experiment::differences`] shows.
const SHOWN_CHARS: usize = 60;

impl Experiment {
    /// The command, preset and seed, without the settings: what names an experiment in a
    /// message that lists the differing settings on its own.
    pub fn short(&self) -> String {
        format!("{} --preset {} --seed {}", self.command, self.preset, self.seed)
    }

    /// What differs between `self` (found) and `wanted`, e.g. `preset `quick` ≠ `default``,
    /// `seed`, or a setting by name; empty when they are the same.
    pub fn differences(&self, wanted: &Experiment) -> Vec<String> {
        let mut out = Vec::new();
        let mut differ = |what: &str, a: String, b: String| {
            if a != b {
                out.push(format!("{what} `{a}` ≠ `{b}`"));
            }
        };
        differ("command", self.command.clone(), wanted.command.clone());
        differ("preset", self.preset.clone(), wanted.preset.clone());
        differ("seed", self.seed.to_string(), wanted.seed.to_string());
        let keys: std::collections::BTreeSet<&String> = self.settings.keys().chain(wanted.settings.keys()).collect();
        // A setting can be a long list (weights files, digests): enough of it to tell them apart.
        let shown = |v: Option<&serde_json::Value>| {
            let text = v.map_or("(none)".to_owned(), |v| v.to_string());
            match text.char_indices().nth(SHOWN_CHARS) {
                Some((cut, _)) => format!("{}…", &text[..cut]),
                None => text,
            }
        };
        for k in keys {
            differ(k, shown(self.settings.get(k)), shown(wanted.settings.get(k)));
        }
        out
    }
}

/// Where, when and by what a unit was computed. Only `code_version` must agree between the
/// units of one result; the rest is for the record (the thread count does not change a
/// result, by design).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The code: the git commit it was built from (`-dirty` with uncommitted changes), or the
    /// crate version outside a checkout.
    pub code_version: String,
    /// Threads of the process's rayon pool.
    pub threads: usize,
    /// The shard that computed it, `I/N`.
    pub shard: String,
    /// The machine (`hostname`).
    pub host: String,
    /// The Slurm job (`SLURM_ARRAY_JOB_ID_SLURM_ARRAY_TASK_ID` or `SLURM_JOB_ID`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slurm_job: Option<String>,
    /// Wall clock: when the unit started, seconds since the Unix epoch.
    pub started_unix_s: f64,
    /// Wall clock: how long it took (s).
    pub seconds: f64,
}

impl Provenance {
    /// The provenance of a unit that `shard` of this process started at `started` and
    /// finished now.
    pub fn here(code_version: &str, shard: Shard, started: std::time::SystemTime) -> Self {
        let since_epoch =
            |t: std::time::SystemTime| t.duration_since(std::time::UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64());
        let var = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
        let slurm_job = match (var("SLURM_ARRAY_JOB_ID"), var("SLURM_ARRAY_TASK_ID")) {
            (Some(job), Some(task)) => Some(format!("{job}_{task}")),
            _ => var("SLURM_JOB_ID"),
        };
        Provenance {
            code_version: code_version.to_owned(),
            threads: rayon::current_num_threads(),
            shard: shard.to_string(),
            host: hostname(),
            slurm_job,
            started_unix_s: since_epoch(started),
            seconds: started.elapsed().map_or(0.0, |d| d.as_secs_f64()),
        }
    }
}

/// This machine's name, `unknown` if the system will not say.
fn hostname() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: the buffer is valid for its length; gethostname NUL-terminates within it or
    // truncates, and we stop at the first NUL or the end.
    let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    if rc == 0 && end > 0 {
        String::from_utf8_lossy(&buf[..end]).into_owned()
    } else {
        "unknown".into()
    }
}

/// One finished unit as stored in `units/<id>.<shard tag>.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct UnitFile<T> {
    /// Always [`UNIT_FORMAT`].
    pub format: String,
    /// The unit.
    pub unit: UnitId,
    /// Its experiment.
    pub experiment: Experiment,
    /// Who computed it, where and when.
    pub provenance: Provenance,
    /// Files beside this one that belong to the unit (e.g. a recording), by role.
    #[serde(default)]
    pub artifacts: BTreeMap<String, String>,
    /// What it computed.
    pub outcome: T,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_file_names() {
        assert!(UnitId::new("run-isma-007").is_ok());
        assert!(UnitId::new("walk-stairs-up").is_ok());
        for bad in ["", "Run", "a/b", "a.b", "-x", "a b", "é"] {
            assert!(UnitId::new(bad).is_err(), "{bad:?}");
        }
        assert!(serde_json::from_str::<UnitId>("\"../x\"").is_err());
    }

    #[test]
    fn an_experiment_reads_like_its_command_line() {
        let e = Experiment {
            command: "optimizers".into(),
            preset: "quick".into(),
            seed: 3,
            settings: [("runs".to_owned(), serde_json::json!(2))].into(),
        };
        assert_eq!(e.to_string(), "optimizers --preset quick --seed 3 runs=2");
    }
}
