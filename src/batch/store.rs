//! The unit folder `DIR/units/`: unit files written atomically, listed, checked and read back.
//!
//! A unit is stored as `units/<id>.<shard tag>.json` (e.g. `run-isma-007.shard-3-of-8.json`)
//! plus any artifacts as `units/<id>.<shard tag>.<role>` (e.g. `walk-flat.shard-0-of-1.rrd`).
//! Every file is written under a temporary dot-name (`.<id>.<shard tag>.<pid>.tmp.<role>`) and
//! renamed into place, artifacts first
//! and the JSON last, so a unit is either wholly present or absent whatever kills the process
//! and however many shards share the folder (rename is atomic on POSIX file systems, NFS and
//! Lustre included). The shard tag keeps two computations of one unit (say, the same folder
//! sharded 4 and then 8 ways) apart, so that a merge can check that they agree.

use std::collections::BTreeMap;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use serde::de::{DeserializeOwned, IgnoredAny};
use serde::Serialize;

use super::error::{BatchError, Clash};
use super::shard::Shard;
use super::unit::{Experiment, Provenance, UnitFile, UnitId, UNIT_FORMAT};

/// A unit file's header (everything but the outcome) and where it is.
#[derive(Clone, Debug)]
pub struct Header {
    /// The file.
    pub path: PathBuf,
    /// The unit.
    pub unit: UnitId,
    /// Its experiment.
    pub experiment: Experiment,
    /// Its provenance.
    pub provenance: Provenance,
}

/// A unit read back for merging.
#[derive(Clone, Debug)]
pub struct Finished<T> {
    /// The unit.
    pub unit: UnitId,
    /// Its provenance.
    pub provenance: Provenance,
    /// Its artifacts by role, as paths.
    pub artifacts: BTreeMap<String, PathBuf>,
    /// What it computed.
    pub outcome: T,
}

/// The unit folder of an output folder.
#[derive(Clone, Debug)]
pub struct Store {
    dir: PathBuf,
    units: PathBuf,
}

impl Store {
    /// The store of `dir`, creating `dir/units` if needed.
    pub fn create(dir: &Path) -> Result<Store, BatchError> {
        let store = Store { dir: dir.to_owned(), units: dir.join("units") };
        fs::create_dir_all(&store.units).map_err(BatchError::io("cannot create", &store.units))?;
        // Now, not after the first unit's minutes of work. A name of this process's own: shards
        // on several machines probe one folder at once.
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let probe = store.units.join(format!(".gaitlab-write-test.{}.{nanos}", std::process::id()));
        crate::writable::check_writable(&probe).map_err(|source| BatchError::Io {
            action: "cannot write in",
            path: store.units.clone(),
            source,
        })?;
        Ok(store)
    }

    /// The store of an existing `dir` (for merging); no `dir/units` is [`BatchError::NoUnits`].
    pub fn existing(dir: &Path) -> Result<Store, BatchError> {
        let store = Store { dir: dir.to_owned(), units: dir.join("units") };
        if !dir.is_dir() {
            // The system's own reason: "No such file or directory", or for a file "Not a
            // directory" (a bare `ErrorKind` displays as "entity not found" either way).
            let source = match fs::read_dir(dir) {
                Err(e) => e,
                Ok(_) => std::io::Error::other("not a folder"),
            };
            return Err(BatchError::Io { action: "cannot read the folder", path: dir.to_owned(), source });
        }
        if !store.units.is_dir() {
            return Err(BatchError::NoUnits { dir: dir.to_owned() });
        }
        Ok(store)
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Every unit file's header, sorted by file name. Dot-files (a write in flight or cut
    /// short) and artifacts are skipped; any other `.json` that is not a unit file is an error.
    pub fn scan(&self) -> Result<Vec<Header>, BatchError> {
        let entries = fs::read_dir(&self.units).map_err(BatchError::io("cannot list", &self.units))?;
        let mut paths = Vec::new();
        for entry in entries {
            let path = entry.map_err(BatchError::io("cannot list", &self.units))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            if !name.starts_with('.') && name.ends_with(".json") {
                if !path.is_file() {
                    // It would block the unit of that name from ever being written.
                    let source = std::io::Error::other("named like a unit file, but not a file");
                    return Err(BatchError::Io { action: "cannot read", path, source });
                }
                paths.push(path);
            }
        }
        paths.sort();
        paths.iter().map(|p| header(p)).collect()
    }

    /// The finished units of `experiment` made by `code_version`, by id; an error if the folder
    /// holds units of anything else (another experiment, or another build of the code).
    pub fn finished(
        &self,
        experiment: &Experiment,
        code_version: &str,
    ) -> Result<BTreeMap<UnitId, PathBuf>, BatchError> {
        let mut done = BTreeMap::new();
        for h in self.scan()? {
            if h.experiment != *experiment || h.provenance.code_version != code_version {
                return Err(self.foreign(&h, experiment, code_version));
            }
            done.entry(h.unit).or_insert(h.path);
        }
        Ok(done)
    }

    /// The error for a unit file `h` that is not of `experiment` made by `code_version`.
    fn foreign(&self, h: &Header, experiment: &Experiment, code_version: &str) -> BatchError {
        let mut why = h.experiment.differences(experiment);
        if h.provenance.code_version != code_version {
            why.push(format!("code version `{}` ≠ `{code_version}`", h.provenance.code_version));
        }
        BatchError::Foreign(Box::new(Clash {
            dir: self.dir.clone(),
            a: format!("`{}` made by `{}`", h.experiment.short(), h.provenance.code_version),
            file_a: h.path.clone(),
            b: format!("`{}` made by `{code_version}` (they differ in {})", experiment.short(), why.join(", ")),
            file_b: self.units.clone(),
        }))
    }

    /// Removes what a killed run of `shard` left half-written for `units` (never another
    /// shard's files: those may be in flight right now).
    pub fn clean_temporaries(&self, units: &[&UnitId], shard: Shard) -> Result<(), BatchError> {
        let entries = fs::read_dir(&self.units).map_err(BatchError::io("cannot list", &self.units))?;
        let tag = shard.tag();
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let ours = units.iter().any(|u| name.starts_with(&format!(".{u}.{tag}.")));
            if ours && name.contains(".tmp.") {
                fs::remove_file(entry.path()).map_err(BatchError::io("cannot remove", entry.path()))?;
            }
        }
        Ok(())
    }

    /// Starts writing `unit` as computed by `shard`.
    pub fn pending(&self, unit: &UnitId, shard: Shard) -> Pending<'_> {
        Pending { store: self, stem: format!("{unit}.{}", shard.tag()), unit: unit.clone(), artifacts: BTreeMap::new() }
    }

    /// Reads back every unit of `units` (canonical order) of `experiment` — the merge's check:
    /// one experiment and one code version in the folder, no unit it does not know, none
    /// missing, and duplicates that agree. Nothing is written.
    pub fn collect<T: DeserializeOwned>(
        &self,
        experiment: &Experiment,
        units: &[UnitId],
    ) -> Result<Vec<Finished<T>>, BatchError> {
        self.read_back(experiment, units, true)
    }

    /// The units of `units` that are finished, in canonical order, after the checks of
    /// [`Store::collect`] but the one for missing units: what an interrupted run has.
    pub fn collect_finished<T: DeserializeOwned>(
        &self,
        experiment: &Experiment,
        units: &[UnitId],
    ) -> Result<Vec<Finished<T>>, BatchError> {
        self.read_back(experiment, units, false)
    }

    fn read_back<T: DeserializeOwned>(
        &self,
        experiment: &Experiment,
        units: &[UnitId],
        complete: bool,
    ) -> Result<Vec<Finished<T>>, BatchError> {
        let headers = self.scan()?;
        let Some(first) = headers.first() else {
            return if complete { Err(BatchError::NoUnits { dir: self.dir.clone() }) } else { Ok(Vec::new()) };
        };
        for h in &headers {
            let clash = |a: String, b: String| {
                Box::new(Clash { dir: self.dir.clone(), a, file_a: first.path.clone(), b, file_b: h.path.clone() })
            };
            if h.experiment != first.experiment {
                return Err(BatchError::MixedExperiments(clash(
                    first.experiment.to_string(),
                    h.experiment.to_string(),
                )));
            }
            if h.provenance.code_version != first.provenance.code_version {
                let (a, b) = (first.provenance.code_version.clone(), h.provenance.code_version.clone());
                return Err(BatchError::MixedVersions(clash(a, b)));
            }
        }
        if first.experiment != *experiment {
            return Err(self.foreign(first, experiment, &first.provenance.code_version));
        }
        let mut by_unit: BTreeMap<&UnitId, Vec<&Path>> = BTreeMap::new();
        for h in &headers {
            if !units.contains(&h.unit) {
                return Err(BatchError::UnknownUnit {
                    file: h.path.clone(),
                    unit: h.unit.to_string(),
                    experiment: experiment.to_string(),
                });
            }
            by_unit.entry(&h.unit).or_default().push(&h.path);
        }
        // Disagreeing duplicates first: they mean a unit is not a function of its inputs, which
        // is worse news than units not computed yet.
        for (unit, files) in by_unit.iter().filter(|(_, f)| f.len() > 1) {
            agree(unit, files)?;
        }
        let missing: Vec<&UnitId> = units.iter().filter(|u| !by_unit.contains_key(u)).collect();
        if complete && !missing.is_empty() {
            const SHOWN: usize = 8;
            let mut names = missing.iter().take(SHOWN).map(|u| u.as_str()).collect::<Vec<_>>().join(", ");
            if missing.len() > SHOWN {
                names += &format!(" and {} more", missing.len() - SHOWN);
            }
            return Err(BatchError::Missing {
                dir: self.dir.clone(),
                experiment: experiment.to_string(),
                count: missing.len(),
                total: units.len(),
                names,
            });
        }
        units.iter().filter_map(|u| by_unit.get(u).map(|files| self.read_unit(u, files))).collect()
    }

    /// Reads the first file of a unit (its duplicates agree with it).
    fn read_unit<T: DeserializeOwned>(&self, unit: &UnitId, files: &[&Path]) -> Result<Finished<T>, BatchError> {
        let first = read_any(files[0])?;
        let outcome = serde_json::from_value(first.outcome)
            .map_err(|e| BatchError::NotAUnit { path: files[0].to_owned(), message: format!("its outcome: {e}") })?;
        let mut artifacts = BTreeMap::new();
        for (role, name) in first.artifacts {
            let path = self.units.join(&name);
            if name.contains('/') || !path.is_file() {
                return Err(BatchError::MissingArtifact { unit: unit.to_string(), path });
            }
            artifacts.insert(role, path);
        }
        Ok(Finished { unit: unit.clone(), provenance: first.provenance, artifacts, outcome })
    }
}

/// A unit file with its outcome as JSON.
fn read_any(path: &Path) -> Result<UnitFile<serde_json::Value>, BatchError> {
    let text = fs::read_to_string(path).map_err(BatchError::io("cannot read", path))?;
    serde_json::from_str(&text).map_err(|e| BatchError::NotAUnit { path: path.to_owned(), message: e.to_string() })
}

/// Checks that the files of one unit hold the same outcome.
fn agree(unit: &UnitId, files: &[&Path]) -> Result<(), BatchError> {
    let first = read_any(files[0])?.outcome;
    for other in &files[1..] {
        if read_any(other)?.outcome != first {
            return Err(BatchError::Disagree {
                unit: unit.to_string(),
                a: files[0].to_owned(),
                b: other.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// Reads a unit file's header and checks that its name is its unit's.
fn header(path: &Path) -> Result<Header, BatchError> {
    let not_unit = |message: String| BatchError::NotAUnit { path: path.to_owned(), message };
    let text = fs::read_to_string(path).map_err(BatchError::io("cannot read", path))?;
    let file: UnitFile<IgnoredAny> = serde_json::from_str(&text).map_err(|e| not_unit(e.to_string()))?;
    if file.format != UNIT_FORMAT {
        return Err(not_unit(format!("format `{}`, expected `{UNIT_FORMAT}`", file.format)));
    }
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
    if name.split('.').next() != Some(file.unit.as_str()) {
        return Err(not_unit(format!("it holds unit `{}` under another name", file.unit)));
    }
    Ok(Header { path: path.to_owned(), unit: file.unit, experiment: file.experiment, provenance: file.provenance })
}

/// A unit being written: its artifacts go to temporary paths, and [`Pending::commit`] moves
/// them and the unit file into place.
pub struct Pending<'a> {
    store: &'a Store,
    /// `<id>.<shard tag>`: the start of every file name of this unit.
    stem: String,
    unit: UnitId,
    /// role → (temporary path, final file name).
    artifacts: BTreeMap<String, (PathBuf, String)>,
}

impl Pending<'_> {
    /// Where to write the artifact `role` (e.g. `rrd`; letters and digits); it becomes part of
    /// the unit when the unit is committed.
    pub fn artifact(&mut self, role: &str) -> PathBuf {
        let name = format!("{}.{role}", self.stem);
        let temp = self.store.units.join(format!(".{}.{}.tmp.{role}", self.stem, std::process::id()));
        self.artifacts.insert(role.to_owned(), (temp.clone(), name));
        temp
    }

    /// Writes the unit: artifacts renamed into place, then the unit file (temporary, synced,
    /// renamed). The outcome is read back from the written text first, so a value JSON cannot
    /// hold exactly fails here rather than at the merge.
    pub fn commit<T: Serialize + DeserializeOwned>(
        self,
        experiment: &Experiment,
        provenance: Provenance,
        outcome: &T,
    ) -> Result<PathBuf, BatchError> {
        let units = &self.store.units;
        let mut names = BTreeMap::new();
        for (role, (temp, name)) in &self.artifacts {
            let path = units.join(name);
            fs::rename(temp, &path).map_err(BatchError::io("cannot move into place", &path))?;
            names.insert(role.clone(), name.clone());
        }
        let file = UnitFile {
            format: UNIT_FORMAT.to_owned(),
            unit: self.unit.clone(),
            experiment: experiment.clone(),
            provenance,
            artifacts: names,
            outcome,
        };
        let not_exact = |message: String| BatchError::NotExact { unit: self.unit.to_string(), message };
        let text = serde_json::to_string_pretty(&file).map_err(|e| not_exact(e.to_string()))? + "\n";
        let back: UnitFile<T> = serde_json::from_str(&text).map_err(|e| not_exact(e.to_string()))?;
        let again = serde_json::to_string_pretty(&back.outcome).map_err(|e| not_exact(e.to_string()))?;
        if again != serde_json::to_string_pretty(outcome).map_err(|e| not_exact(e.to_string()))? {
            return Err(not_exact("its outcome changes when read back".into()));
        }
        let path = units.join(format!("{}.json", self.stem));
        let temp = units.join(format!(".{}.{}.tmp.json", self.stem, std::process::id()));
        let write = || -> std::io::Result<()> {
            let mut f = fs::File::create(&temp)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()
        };
        write().map_err(BatchError::io("cannot write", &temp))?;
        fs::rename(&temp, &path).map_err(BatchError::io("cannot move into place", &path))?;
        Ok(path)
    }
}

impl Drop for Pending<'_> {
    /// A unit abandoned (its computation failed) leaves no temporary artifacts behind; after
    /// a commit the temporaries have been renamed and this finds none.
    fn drop(&mut self) {
        for (temp, _) in self.artifacts.values() {
            let _ = fs::remove_file(temp);
        }
    }
}
