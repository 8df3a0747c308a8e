//! `gaitlab evaluate` as batch units: shards merged, a run killed (SIGKILL) and resumed, give the
//! files of one uninterrupted process (the same JSON, CSV, report and figure bytes; recordings
//! with the same content); bad `--shard` and a `--resume` on another evaluation's folder are
//! refused with one line, writing nothing.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{assert_same_outputs, finished_units, gaitlab, scratch_dir, unit_files};

/// A small evaluation of 12 units: 2 scenarios × 1 terrain × 2 blocks of 6 episodes × 3
/// controllers (the quick preset's one training run each).
fn small(out: &Path) -> Vec<String> {
    let args = ["evaluate", "--preset", "quick", "--scenario", "nominal", "--scenario", "push", "--terrain", "flat"];
    let mut v: Vec<String> = args.map(String::from).to_vec();
    v.extend(["--episodes".into(), "12".into(), "--out".into(), out.to_str().unwrap().into()]);
    v
}

const UNITS: usize = 12;

#[test]
fn sharded_merged_killed_and_resumed_evaluations_write_the_one_process_files() {
    let (whole, shards, merged, killed) =
        (scratch_dir("ev-whole"), scratch_dir("ev-shards"), scratch_dir("ev-merged"), scratch_dir("ev-killed"));
    let out = gaitlab(&small(&whole), &[("RAYON_NUM_THREADS", "2")]);
    assert!(out.contains("12 units to compute, about "), "no estimate: {out}");
    assert_eq!(finished_units(&whole), UNITS, "{out}");
    for f in ["evaluation.json", "evaluation.csv", "report.md", "worst-anffopid-push.rrd"] {
        assert!(whole.join(f).is_file(), "{f} missing");
    }

    // Four shards on one thread each into one folder, merged into another.
    for i in 0..4 {
        let mut args = small(&shards);
        args.extend(["--shard".into(), format!("{i}/4")]);
        let out = gaitlab(&args, &[("RAYON_NUM_THREADS", "1")]);
        assert!(out.contains(&format!("shard {i}/4")), "{out}");
        assert!(!shards.join("evaluation.json").exists(), "a shard wrote the outputs");
    }
    let out = gaitlab(&["merge", shards.to_str().unwrap(), "--out", merged.to_str().unwrap()].map(String::from), &[]);
    assert!(out.contains(&format!("merged {UNITS} units of `evaluate --preset quick")), "{out}");
    assert_same_outputs(&whole, &merged);
    let unit = std::fs::read_to_string(shards.join("units/ep-push-flat-mciwo-nn-001.shard-3-of-4.json")).unwrap();
    for field in ["\"threads\": 1", "\"shard\": \"3/4\"", "\"command\": \"evaluate\"", "\"weights_sha256\": \""] {
        assert!(unit.contains(field), "unit file lacks {field}: {unit}");
    }

    // SIGKILL after two units, then --resume.
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(small(&killed))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while finished_units(&killed) < 2 {
        assert!(t0.elapsed() < Duration::from_secs(300), "no units after 300 s");
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it was killed");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let left = finished_units(&killed);
    assert!((2..UNITS).contains(&left), "{left} units at the kill");
    assert!(!killed.join("evaluation.json").exists());
    let mut args = small(&killed);
    args.push("--resume".into());
    let out = gaitlab(&args, &[]);
    assert!(out.contains(&format!("({left} finished ones skipped)")), "{out}");
    assert_same_outputs(&whole, &killed);
    assert!(unit_files(&killed).iter().all(|f| !f.starts_with('.')), "temporary files left behind");

    for d in [whole, shards, merged, killed] {
        std::fs::remove_dir_all(d).ok();
    }
}

/// `gaitlab ARGS` fails with one stderr line holding every needle.
fn fails_with(args: &[String], needles: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: `{}` lacks `{n}`", lines[0]);
    }
}

#[test]
fn bad_shards_and_a_resume_of_another_evaluation_are_refused_writing_nothing() {
    let dir = scratch_dir("ev-bad");
    let with = |extra: &[&str]| -> Vec<String> {
        let mut a = small(&dir);
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    fails_with(&with(&["--shard", "4/4"]), &["--shard `4/4`", "less than N"]);
    fails_with(&with(&["--shard", "0/0"]), &["--shard `0/0`", "at least 1"]);
    fails_with(&with(&["--shard", "one/2"]), &["--shard `one/2`", "whole numbers"]);
    assert_eq!(finished_units(&dir), 0, "a refused shard wrote units");

    // One shard of the small evaluation, then a --resume of other settings into its folder.
    gaitlab(&with(&["--shard", "0/6"]), &[]);
    let before: Vec<(String, Vec<u8>)> =
        unit_files(&dir).into_iter().map(|f| (f.clone(), std::fs::read(dir.join("units").join(&f)).unwrap())).collect();
    assert_eq!(before.iter().filter(|(f, _)| f.ends_with(".json")).count(), 2);
    let other = |from: &str, to: &str| -> Vec<String> {
        let mut a = with(&["--resume"]);
        let k = a.iter().position(|x| x == from).unwrap();
        a[k] = to.into();
        a
    };
    fails_with(&other("quick", "default"), &["holds units of `evaluate --preset quick", "preset `quick` ≠ `default`"]);
    fails_with(&other("12", "14"), &["they differ in episodes `[12,12]` ≠ `[14,14]`"]);
    fails_with(&with(&["--resume", "--seed", "2000"]), &["seed `1000` ≠ `2000`"]);
    fails_with(&with(&["--resume", "--plant", "ideal"]), &["plant `\"real\"` ≠ `\"ideal\"`"]);
    let after: Vec<(String, Vec<u8>)> =
        unit_files(&dir).into_iter().map(|f| (f.clone(), std::fs::read(dir.join("units").join(&f)).unwrap())).collect();
    assert_eq!(before, after, "a refused run changed the unit folder");
    assert!(!dir.join("evaluation.json").exists());

    // A merge of the incomplete folder names what is missing.
    fails_with(&["merge".into(), dir.to_str().unwrap().into()], &["lacks 10 of 12 units", "ep-nominal-flat-"]);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_folder_made_with_relative_file_arguments_merges_from_another_folder() {
    let work = scratch_dir("ev-relative");
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(manifest.join("assets/weights/anffopid.json"), work.join("w.json")).unwrap();
    std::fs::copy(manifest.join("terrains/flat.toml"), work.join("my-flat.toml")).unwrap();
    let args = [
        "evaluate",
        "--preset",
        "quick",
        "--controller",
        "anffopid",
        "--controller",
        "pid",
        "--weights",
        "anffopid=w.json",
        "--scenario",
        "nominal",
        "--terrain",
        "my-flat.toml",
        "--episodes",
        "2",
        "--out",
        "ev",
    ];
    let ran = Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).current_dir(&work).output().unwrap();
    assert!(ran.status.success(), "{}", String::from_utf8_lossy(&ran.stderr));
    // Elsewhere, the relative names would point at nothing: the folder records absolute paths.
    let merged = work.join("merged");
    let merge = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["merge", work.join("ev").to_str().unwrap(), "--out", merged.to_str().unwrap()])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    assert!(merge.status.success(), "{}", String::from_utf8_lossy(&merge.stderr));
    let a = std::fs::read_to_string(work.join("ev/evaluation.csv")).unwrap();
    assert_eq!(a, std::fs::read_to_string(merged.join("evaluation.csv")).unwrap());
}
