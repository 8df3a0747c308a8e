//! The interface a batch command implements ([`Plan`]), and the loop that runs one shard of it.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::SystemTime;

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::error::BatchError;
use super::shard::Shard;
use super::store::{Finished, Pending, Store};
use super::unit::{Experiment, Provenance, UnitId};

/// A command's work cut into units: the experiment they share, their ids in canonical order,
/// and how to compute one. A unit must be a pure function of the experiment, its id and the
/// code (seeded, independent of the thread count and of the other units), so that any shard
/// can compute it and two computations agree bit for bit.
pub trait Plan {
    /// What a finished unit holds; written to, and read back from, its unit file exactly
    /// (use [`crate::batch::exact`] for fields that may be non-finite).
    type Outcome: Serialize + DeserializeOwned;
    /// Why computing a unit can fail.
    type Error: Into<Box<dyn std::error::Error + Send + Sync>>;

    /// The experiment (the same for every unit).
    fn experiment(&self) -> &Experiment;

    /// Every unit, in canonical order: the order in which the command's outputs list them.
    /// Shards take positions in it round-robin ([`Shard::select`]).
    fn units(&self) -> &[UnitId];

    /// Computes `unit`. Artifacts (files too big or too binary for the unit file, e.g. a
    /// recording) are written to paths from [`Pending::artifact`].
    fn run(&self, unit: &UnitId, work: &mut Pending<'_>) -> Result<Self::Outcome, Self::Error>;

    /// Whether an outcome read back from `unit`'s file fits the plan (lengths, indices): the
    /// outputs are built from it, so a damaged or hand-edited file must be refused, naming
    /// what does not fit, rather than trip an index later. Default: anything that parses.
    fn check(&self, unit: &UnitId, outcome: &Self::Outcome) -> Result<(), String> {
        let _ = (unit, outcome);
        Ok(())
    }
}

/// How to run a shard.
pub struct RunSettings<'a> {
    /// Which units.
    pub shard: Shard,
    /// Skip units already finished in the folder.
    pub resume: bool,
    /// The code version recorded in, and required of, every unit.
    pub code_version: &'a str,
    /// Set by Ctrl-C/SIGTERM: the run stops before the next unit.
    pub stop: Option<&'a AtomicBool>,
    /// Called once the folder is checked, with the units to compute and the number skipped
    /// as finished.
    pub on_start: &'a dyn Fn(&[&UnitId], usize),
    /// Called before each unit is computed, with (unit, position in this run).
    pub on_unit: &'a dyn Fn(&UnitId, usize),
}

/// What one shard did.
#[derive(Clone, Debug)]
pub struct ShardRun {
    /// The units this shard owns.
    pub owned: usize,
    /// Units it computed (and wrote), with their files.
    pub ran: Vec<(UnitId, PathBuf)>,
    /// Units it skipped because they were finished (`--resume`).
    pub skipped: Vec<UnitId>,
    /// Units of the whole experiment finished in the folder now, by any shard.
    pub finished_in_folder: usize,
    /// Units of the whole experiment.
    pub total: usize,
}

/// Runs `settings.shard`'s units of `plan` into `store`, one unit file each. Refuses (before
/// computing anything) a folder holding units of another experiment or code version.
pub fn run_shard<P: Plan>(plan: &P, store: &Store, settings: &RunSettings<'_>) -> Result<ShardRun, BatchError> {
    let experiment = plan.experiment();
    let finished = store.finished(experiment, settings.code_version)?;
    let owned = settings.shard.select(plan.units());
    let todo: Vec<&UnitId> =
        owned.iter().copied().filter(|u| !(settings.resume && finished.contains_key(*u))).collect();
    let skipped: Vec<UnitId> = owned.iter().filter(|u| !todo.contains(u)).map(|u| (*u).clone()).collect();
    store.clean_temporaries(&owned, settings.shard)?;
    (settings.on_start)(&todo, skipped.len());
    let mut ran = Vec::new();
    for (k, &unit) in todo.iter().enumerate() {
        if settings.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(BatchError::Interrupted { done: k, total: todo.len(), left: todo.len() - k });
        }
        (settings.on_unit)(unit, k);
        let started = SystemTime::now();
        let mut work = store.pending(unit, settings.shard);
        let outcome =
            plan.run(unit, &mut work).map_err(|e| BatchError::Unit { unit: unit.to_string(), source: e.into() })?;
        let provenance = Provenance::here(settings.code_version, settings.shard, started);
        ran.push((unit.clone(), work.commit(experiment, provenance, &outcome)?));
    }
    let finished_in_folder = store.finished(experiment, settings.code_version)?.len();
    Ok(ShardRun { owned: owned.len(), ran, skipped, finished_in_folder, total: plan.units().len() })
}

/// Reads back every unit of `plan` from `store`, in canonical order, after the checks of
/// [`Store::collect`].
pub fn collect<P: Plan>(plan: &P, store: &Store) -> Result<Vec<Finished<P::Outcome>>, BatchError> {
    checked(plan, store.collect(plan.experiment(), plan.units())?)
}

/// The finished units of `plan` in `store`, in canonical order, after the checks of
/// [`Store::collect_finished`]: what an interrupted run has.
pub fn collect_finished<P: Plan>(plan: &P, store: &Store) -> Result<Vec<Finished<P::Outcome>>, BatchError> {
    checked(plan, store.collect_finished(plan.experiment(), plan.units())?)
}

fn checked<P: Plan>(plan: &P, finished: Vec<Finished<P::Outcome>>) -> Result<Vec<Finished<P::Outcome>>, BatchError> {
    for f in &finished {
        plan.check(&f.unit, &f.outcome)
            .map_err(|message| BatchError::BadOutcome { unit: f.unit.to_string(), message })?;
    }
    Ok(finished)
}

/// The experiment and code version of the units in `store`: what a merge rebuilds its plan
/// from. The full consistency checks come with [`collect`].
pub fn experiment_of(store: &Store) -> Result<(Experiment, String), BatchError> {
    let headers = store.scan()?;
    let first = headers.first().ok_or_else(|| BatchError::NoUnits { dir: store.dir().to_owned() })?;
    Ok((first.experiment.clone(), first.provenance.code_version.clone()))
}

#[cfg(test)]
mod tests {
    use std::path::Path;
    use std::sync::atomic::AtomicUsize;

    use serde::{Deserialize, Serialize};

    use super::*;

    /// The smallest real plan: unit k squares k (and can write k as an artifact).
    struct Squares {
        experiment: Experiment,
        units: Vec<UnitId>,
        calls: AtomicUsize,
        value: fn(usize) -> f64,
    }

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Square {
        #[serde(with = "crate::batch::exact")]
        x: f64,
    }

    impl Squares {
        fn new(n: usize, preset: &str) -> Self {
            Squares {
                experiment: Experiment {
                    command: "squares".into(),
                    preset: preset.into(),
                    seed: 1,
                    settings: Default::default(),
                },
                units: (0..n).map(|k| UnitId::new(format!("square-{k}")).unwrap()).collect(),
                calls: AtomicUsize::new(0),
                value: |k| (k * k) as f64,
            }
        }
    }

    impl Plan for Squares {
        type Outcome = Square;
        type Error = std::io::Error;
        fn experiment(&self) -> &Experiment {
            &self.experiment
        }
        fn units(&self) -> &[UnitId] {
            &self.units
        }
        fn run(&self, unit: &UnitId, work: &mut Pending<'_>) -> Result<Square, std::io::Error> {
            self.calls.fetch_add(1, Ordering::SeqCst);
            let k = self.units.iter().position(|u| u == unit).unwrap();
            std::fs::write(work.artifact("txt"), k.to_string())?;
            Ok(Square { x: (self.value)(k) })
        }
    }

    fn folder(name: &str) -> Store {
        let dir = std::env::temp_dir().join(format!("gaitlab-batch-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        Store::create(&dir).unwrap()
    }

    fn run(plan: &Squares, store: &Store, shard: Shard, resume: bool, version: &str) -> Result<ShardRun, BatchError> {
        let settings =
            RunSettings { shard, resume, code_version: version, stop: None, on_start: &|_, _| {}, on_unit: &|_, _| {} };
        run_shard(plan, store, &settings)
    }

    fn values(plan: &Squares, store: &Store) -> Vec<f64> {
        collect(plan, store).unwrap().into_iter().map(|f| f.outcome.x).collect()
    }

    fn unit_files(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir.join("units"))
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn shards_in_one_folder_merge_into_the_whole_run() {
        let plan = Squares::new(7, "quick");
        let (whole, sharded) = (folder("whole"), folder("sharded"));
        run(&plan, &whole, Shard::ALL, false, "v1").unwrap();
        for index in 0..3 {
            let r = run(&plan, &sharded, Shard { index, count: 3 }, false, "v1").unwrap();
            assert_eq!(r.ran.len(), [3, 2, 2][index]);
            assert_eq!(r.finished_in_folder, [3, 5, 7][index]);
        }
        assert_eq!(values(&plan, &whole), [0.0, 1.0, 4.0, 9.0, 16.0, 25.0, 36.0]);
        assert_eq!(values(&plan, &whole), values(&plan, &sharded));
        let f = collect(&plan, &sharded).unwrap();
        assert_eq!(std::fs::read_to_string(&f[5].artifacts["txt"]).unwrap(), "5");
        assert_eq!(f[5].provenance.shard, "2/3");
        // Sharding the same folder again another way adds duplicates, which agree.
        run(&plan, &sharded, Shard { index: 0, count: 2 }, false, "v1").unwrap();
        assert_eq!(values(&plan, &whole), values(&plan, &sharded));
        assert_eq!(unit_files(sharded.dir()).iter().filter(|n| n.starts_with("square-0.")).count(), 4);
    }

    #[test]
    fn resume_skips_finished_units_and_nothing_else() {
        let plan = Squares::new(5, "quick");
        let store = folder("resume");
        run(&plan, &store, Shard { index: 0, count: 2 }, false, "v1").unwrap();
        assert_eq!(plan.calls.load(Ordering::SeqCst), 3);
        // A temporary file left by a kill of this shard goes; another shard's stays.
        let units = store.dir().join("units");
        std::fs::write(units.join(".square-3.shard-0-of-1.999.tmp.json"), "{").unwrap();
        std::fs::write(units.join(".square-3.shard-1-of-2.999.tmp.json"), "{").unwrap();
        let r = run(&plan, &store, Shard::ALL, true, "v1").unwrap();
        assert_eq!((r.ran.len(), r.skipped.len()), (2, 3));
        assert_eq!(plan.calls.load(Ordering::SeqCst), 5);
        assert!(!units.join(".square-3.shard-0-of-1.999.tmp.json").exists());
        assert!(units.join(".square-3.shard-1-of-2.999.tmp.json").exists());
        // Without --resume, a shard computes its units again.
        run(&plan, &store, Shard::ALL, false, "v1").unwrap();
        assert_eq!(plan.calls.load(Ordering::SeqCst), 10);
        assert_eq!(values(&plan, &store), [0.0, 1.0, 4.0, 9.0, 16.0]);
    }

    #[test]
    fn a_folder_of_another_experiment_or_build_is_refused_before_any_work() {
        let store = folder("foreign");
        run(&Squares::new(3, "paper"), &store, Shard::ALL, false, "v1").unwrap();
        let before = unit_files(store.dir());
        let quick = Squares::new(3, "quick");
        for (resume, version) in [(true, "v1"), (false, "v1"), (true, "v2")] {
            let e = run(&quick, &store, Shard::ALL, resume, version).unwrap_err();
            assert!(matches!(e, BatchError::Foreign(_)), "{e}");
            assert!(e.to_string().contains("they differ in preset `paper` ≠ `quick`"), "{e}");
        }
        let e = run(&Squares::new(3, "paper"), &store, Shard::ALL, true, "v2").unwrap_err().to_string();
        assert!(
            e.contains("made by `v1`")
                && e.contains("not of `squares --preset paper --seed 1` made by `v2`")
                && e.contains("they differ in code version `v1` ≠ `v2`"),
            "{e}"
        );
        assert_eq!(quick.calls.load(Ordering::SeqCst), 0);
        assert_eq!(unit_files(store.dir()), before);
    }

    #[test]
    fn a_merge_refuses_missing_mixed_unknown_and_disagreeing_units() {
        let plan = Squares::new(12, "quick");
        let store = folder("refuse");
        assert!(matches!(collect(&plan, &store), Err(BatchError::NoUnits { .. })));
        run(&plan, &store, Shard { index: 0, count: 12 }, false, "v1").unwrap();
        let e = collect(&plan, &store).unwrap_err().to_string();
        assert!(
            e.contains("lacks 11 of 12 units") && e.contains("square-1, square-2") && e.contains("and 3 more"),
            "{e}"
        );
        for index in 1..12 {
            run(&plan, &store, Shard { index, count: 12 }, false, "v1").unwrap();
        }
        assert_eq!(values(&plan, &store).len(), 12);
        let units = store.dir().join("units");

        // Two builds' units, or two experiments' units, copied into one folder (a run refuses
        // to make such a folder).
        let copy = units.join("square-5.copied.json");
        let text = std::fs::read_to_string(units.join("square-5.shard-5-of-12.json")).unwrap();
        std::fs::write(&copy, text.replace("\"code_version\": \"v1\"", "\"code_version\": \"v2\"")).unwrap();
        let e = collect(&plan, &store).unwrap_err().to_string();
        assert!(e.contains("two code versions: `v1`") && e.contains("`v2` (") && e.contains("copied.json"), "{e}");
        std::fs::write(&copy, text.replace("\"preset\": \"quick\"", "\"preset\": \"paper\"")).unwrap();
        let e = collect(&plan, &store).unwrap_err().to_string();
        assert!(e.contains("mixes units of two experiments") && e.contains("--preset paper"), "{e}");
        std::fs::remove_file(&copy).unwrap();

        // A duplicate that disagrees, named by the unit.
        let text = std::fs::read_to_string(units.join("square-3.shard-3-of-12.json")).unwrap();
        std::fs::write(units.join("square-3.copy.json"), text.replace("\"x\": 9.0", "\"x\": 9.5")).unwrap();
        let e = collect(&plan, &store).unwrap_err().to_string();
        assert!(e.contains("unit `square-3` has two files that disagree"), "{e}");
        std::fs::remove_file(units.join("square-3.copy.json")).unwrap();

        // A unit the experiment does not have, and a file that is no unit at all.
        let text = std::fs::read_to_string(units.join("square-3.shard-3-of-12.json")).unwrap();
        std::fs::write(units.join("square-40.x.json"), text.replace("square-3", "square-40")).unwrap();
        assert!(matches!(collect(&plan, &store), Err(BatchError::UnknownUnit { .. })));
        std::fs::write(units.join("square-40.x.json"), "[1, 2]").unwrap();
        let e = collect(&plan, &store).unwrap_err().to_string();
        assert!(e.contains("square-40.x.json` is not a gaitlab unit file"), "{e}");
        std::fs::remove_file(units.join("square-40.x.json")).unwrap();

        // A lost artifact.
        std::fs::remove_file(units.join("square-7.shard-7-of-12.txt")).unwrap();
        let e = collect(&plan, &store).unwrap_err().to_string();
        assert!(e.contains("unit `square-7` lists the file") && e.contains("missing"), "{e}");
    }

    #[test]
    fn outcomes_survive_their_files_exactly_or_fail_at_once() {
        let mut plan = Squares::new(2, "quick");
        plan.value = |k| if k == 0 { f64::INFINITY } else { 0.1 + 0.2 };
        let store = folder("exact");
        run(&plan, &store, Shard::ALL, false, "v1").unwrap();
        assert_eq!(values(&plan, &store), [f64::INFINITY, 0.1 + 0.2]);

        /// A plain `f64` field (no `exact`): NaN would become null.
        #[derive(Debug, Serialize, Deserialize)]
        struct Plain {
            x: f64,
        }
        let e =
            store.pending(&plan.units[0], Shard::ALL).commit(&plan.experiment, provenance(), &Plain { x: f64::NAN });
        assert!(matches!(e, Err(BatchError::NotExact { .. })), "{e:?}");
    }

    fn provenance() -> Provenance {
        Provenance::here("v1", Shard::ALL, SystemTime::now())
    }

    #[test]
    fn an_interrupt_stops_between_units_and_keeps_the_finished_ones() {
        let plan = Squares::new(4, "quick");
        let store = folder("interrupt");
        let stop = AtomicBool::new(false);
        let on_unit = |_: &UnitId, k: usize| {
            if k == 1 {
                stop.store(true, Ordering::SeqCst);
            }
        };
        let settings = RunSettings {
            shard: Shard::ALL,
            resume: false,
            code_version: "v1",
            stop: Some(&stop),
            on_start: &|_, _| {},
            on_unit: &on_unit,
        };
        let e = run_shard(&plan, &store, &settings).unwrap_err();
        assert!(matches!(e, BatchError::Interrupted { done: 2, total: 4, left: 2 }), "{e}");
        assert_eq!(store.finished(&plan.experiment, "v1").unwrap().len(), 2);
    }
}
