//! Ctrl-C as a user presses it: SIGINT to the real binary stops the whole command, finishes the
//! files in flight (they read back), marks what is incomplete and exits with status 130.

mod common;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

use gaitlab::control::params::ParamFile;
use gaitlab::record::read_back;
use gaitlab::sim::EpisodeMetrics;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-int-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The file reads back and, where the `rerun` CLI is installed, passes `rerun rrd verify`
/// (which wants the chunk index a finished file ends with).
fn finished_recording(path: &Path) {
    read_back(path).unwrap();
    if let Some(out) = common::rerun_cli(&[OsStr::new("rrd"), OsStr::new("verify"), path.as_os_str()]) {
        assert!(out.status.success(), "rerun rrd verify {}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
    }
}

/// Starts `gaitlab args` in `dir`.
fn start(args: &[&str], dir: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).current_dir(dir).spawn().unwrap()
}

/// Sends SIGINT after `after`, then returns the exit code, which must be 130 within 60 s.
fn interrupt(mut child: Child, after: Duration) -> i32 {
    std::thread::sleep(after);
    assert!(child.try_wait().unwrap().is_none(), "the command ended before Ctrl-C: make it longer");
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let code = status.code().expect("killed by the signal instead of stopping");
            assert_eq!(code, 130, "exit status after Ctrl-C");
            return code;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "still running 60 s after Ctrl-C");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn ctrl_c_stops_compare_marks_its_metrics_and_exits_130() {
    let dir = temp("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let child = start(&["compare", "--metrics", "m.json", "--out", "c.rrd"], &dir);
    // The first recording opens just before the first episode: Ctrl-C soon after, in any load.
    let t0 = Instant::now();
    while !dir.join("c-flat.rrd").exists() {
        assert!(t0.elapsed() < Duration::from_secs(60), "compare never started recording");
        std::thread::sleep(Duration::from_millis(10));
    }
    interrupt(child, Duration::from_millis(200));
    let metrics: Vec<EpisodeMetrics> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("m.json")).unwrap()).unwrap();
    assert!(!metrics.is_empty() && metrics.len() <= 6, "{} episodes", metrics.len());
    let last = metrics.last().unwrap();
    assert!(last.interrupted && !last.route_completed, "the cut episode must say so");
    assert!(metrics[..metrics.len() - 1].iter().all(|m| !m.interrupted));
    // The episodes before were whole walks, not runs of 0 s after a sticky flag.
    assert!(metrics[..metrics.len() - 1].iter().all(|m| m.sim_time_s > 5.0));
    // Only the terrains that started have files, each one finished and readable.
    let files: Vec<PathBuf> = ["flat", "stairs-up", "stairs-down"]
        .iter()
        .map(|t| dir.join(format!("c-{t}.rrd")))
        .filter(|p| p.exists())
        .collect();
    assert_eq!(files.len(), metrics.len().div_ceil(2));
    for f in files {
        finished_recording(&f);
    }
}

#[test]
fn ctrl_c_stops_train_writes_the_best_weights_so_far_and_exits_130() {
    let dir = temp("train");
    std::fs::create_dir_all(&dir).unwrap();
    let args = [
        "train",
        "--controller",
        "pid",
        "--optimizer",
        "pso",
        "--terrain",
        "flat",
        "--population",
        "4",
        "--iterations",
        "100000",
        "--duration",
        "0.5",
        "--out",
        "w.json",
    ];
    interrupt(start(&args, &dir), Duration::from_millis(2000));
    let file = ParamFile::load(&dir.join("w.json")).unwrap();
    let p = &file.provenance;
    assert_eq!(p.extra.get("interrupted"), Some(&serde_json::json!(true)), "{p:?}");
    let done = p.extra["iterations_completed"].as_u64().unwrap();
    assert!((1..100_000).contains(&done), "{done} iterations");
    assert!(p.cost.unwrap().is_finite());
    assert!(p.code_version.as_deref().unwrap().contains("(git "), "{p:?}");
}

/// Runs `command --preset quick --out DIR` and interrupts it after 2.5 s; returns DIR.
fn interrupted_quick(command: &str) -> PathBuf {
    let dir = temp(command);
    let out = dir.join("out");
    std::fs::create_dir_all(&dir).unwrap();
    interrupt(
        start(&[command, "--preset", "quick", "--out", out.to_str().unwrap()], &dir),
        Duration::from_millis(2500),
    );
    out
}

#[test]
fn ctrl_c_stops_the_optimiser_comparison_with_a_report_that_says_so() {
    let out = interrupted_quick("optimizers");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["interrupted"], true);
    let runs: usize =
        report["summaries"].as_array().unwrap().iter().map(|s| s["best_costs"].as_array().unwrap().len()).sum();
    assert!(runs < 12, "{runs} runs of 12 completed after Ctrl-C");
    finished_recording(&out.join("optimizers.rrd"));
}

#[test]
fn ctrl_c_stops_reproduce_and_its_report_says_what_is_missing() {
    let out = interrupted_quick("reproduce");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.starts_with("# gaitlab reproduce — paper section 6 — INTERRUPTED"), "{report}");
    // The stop came before the walks and the evaluation: their claims and figures say so,
    // and the metrics of what finished are written.
    assert!(report.contains("so far — INCOMPLETE: ") && report.contains(" cells incomplete."), "{report}");
    assert!(report.contains("(`fig09_errors.png`): INCOMPLETE, not drawn"), "{report}");
    assert!(!out.join("fig09_errors.png").exists());
    let walks: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert!(walks["episodes"].as_array().unwrap().is_empty());
    assert_eq!(walks["interrupted"], true);
    let incomplete = walks["incomplete"].as_array().unwrap();
    assert!(incomplete.iter().any(|p| p.as_str().unwrap().ends_with(" terrains walked")), "{incomplete:?}");
    let evaluation: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("evaluate/evaluation.json")).unwrap()).unwrap();
    assert_eq!(evaluation["interrupted"], true);
}

#[test]
fn ctrl_c_stops_evaluate_with_files_that_name_the_incomplete_cells() {
    let out = interrupted_quick("evaluate");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("evaluation.json")).unwrap()).unwrap();
    assert_eq!(json["interrupted"], true);
    let incomplete = json["incomplete_cells"].as_array().unwrap();
    assert!(!incomplete.is_empty(), "no incomplete cell after Ctrl-C");
    assert!(incomplete[0].as_str().unwrap().contains(" episodes"), "{incomplete:?}");
    // Only whole blocks: no episode in the files is a cut one.
    let rows = json["episodes"].as_array().unwrap();
    assert!(rows.iter().all(|r| r["interrupted"] == false), "a cut episode was kept");
    let csv = std::fs::read_to_string(out.join("evaluation.csv")).unwrap();
    assert_eq!(csv.lines().count(), rows.len() + 1);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Incomplete (interrupted)"), "{report}");
    // No worst-episode recording of a partial evaluation.
    assert!(!out.join("worst-pid-nominal.rrd").exists());
}
