//! Helpers shared by the integration tests.

// Each test crate that includes this module uses a part of it.
#![allow(dead_code)]

use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gaitlab::record::read_back;

/// Runs the `rerun` CLI (`pip install rerun-sdk==0.36.3`) with `args`; see [`run_cli`]. CI is
/// recognised by the `CI` variable, which `.ci/run` and CI services set.
pub fn rerun_cli(args: &[&OsStr]) -> Option<Output> {
    run_cli("rerun", args, std::env::var_os("CI").is_some())
}

/// Runs `program` with `args`. If it cannot be started, a developer's run skips the check with
/// a note (`None`), but in CI (`ci`) the test fails: there a check must never pass silently.
pub fn run_cli(program: &str, args: &[&OsStr], ci: bool) -> Option<Output> {
    match Command::new(program).args(args).output() {
        Ok(out) => Some(out),
        Err(e) if ci => panic!("CI is set but `{program}` cannot be run ({e}): install rerun-sdk==0.36.3"),
        Err(_) => {
            eprintln!("note: `{program}` not on PATH, skipping `{program} {}`", args[0].to_string_lossy());
            None
        }
    }
}

/// Runs `gaitlab ARGS` with `env` added, asserts it succeeded, returns its stdout.
pub fn gaitlab(args: &[String], env: &[(&str, &str)]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).envs(env.iter().copied()).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "gaitlab {args:?} failed: {stdout}{stderr}");
    stdout.into_owned()
}

/// A new empty folder under the system's temporary folder.
pub fn scratch_dir(name: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!("gaitlab-batch-{name}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every file name in `dir/units`, sorted (none if it does not exist).
pub fn unit_files(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir.join("units")) else { return Vec::new() };
    let mut names: Vec<String> = entries.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Finished unit files in `dir/units`.
pub fn finished_units(dir: &Path) -> usize {
    unit_files(dir).iter().filter(|n| n.ends_with(".json") && !n.starts_with('.')).count()
}

/// The output files of `dir` and of its subfolders (but the batch layer's `units/` and
/// `slurm/`), as paths relative to `dir`, sorted.
fn outputs(dir: &Path) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for p in std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()) {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if p.is_file() {
            names.insert(name);
        } else if p.is_dir() && name != "units" && name != "slurm" {
            names.extend(outputs(&p).into_iter().map(|n| format!("{name}/{n}")));
        }
    }
    names
}

/// `a` and `b` hold the same outputs: the same names; the same bytes, except `report.md`'s
/// compute time (wall clock) and the recordings, whose content must be equal (decoded entities
/// and scalar series, and `rerun rrd compare` where the CLI is installed): the Rerun SDK writes
/// a few bytes differently each time.
pub fn assert_same_outputs(a: &Path, b: &Path) {
    let names = outputs(a);
    assert_eq!(names, outputs(b), "{} and {} hold different files", a.display(), b.display());
    assert!(names.contains("report.json") || names.contains("evaluation.json"), "{names:?}");
    for name in &names {
        let (pa, pb) = (a.join(name), b.join(name));
        if name.ends_with(".rrd") {
            let (ra, rb) = (read_back(&pa).unwrap(), read_back(&pb).unwrap());
            assert_eq!(ra.entity_paths, rb.entity_paths, "{name}: entities differ");
            assert_eq!(ra.has_blueprint, rb.has_blueprint, "{name}: blueprint");
            for e in &ra.entity_paths {
                assert_eq!(ra.scalar_rows(e), rb.scalar_rows(e), "{name}: {e} differs");
            }
            // All of the content, as Rerun itself compares it.
            if let Some(out) = rerun_cli(&[OsStr::new("rrd"), OsStr::new("compare"), pa.as_os_str(), pb.as_os_str()]) {
                assert!(out.status.success(), "rerun rrd compare {name}: {}", String::from_utf8_lossy(&out.stderr));
            }
        } else if name.ends_with("report.md") {
            let strip = |p: &Path| {
                let text = std::fs::read_to_string(p).unwrap();
                let re = text.find("Compute time ").map(|i| (i, text[i..].find(" s (").unwrap() + i));
                re.map_or(text.clone(), |(i, j)| format!("{}{}", &text[..i], &text[j..]))
            };
            assert_eq!(strip(&pa), strip(&pb), "{name} differs beyond its compute time");
        } else {
            assert!(std::fs::read(&pa).unwrap() == std::fs::read(&pb).unwrap(), "{name} differs");
        }
    }
}

/// Makes sure the robot zoo is in the cache before a test counts a command's stderr lines:
/// the first use of a zoo robot prints one progress line while pip fetches the wheel.
pub fn zoo_fetched() {
    static FETCHED: std::sync::Once = std::sync::Once::new();
    FETCHED.call_once(|| {
        gaitlab(&["model".to_owned(), "--robot".to_owned(), "g1".to_owned()], &[]);
    });
}
