//! `gaitlab evaluate`: the held-out evaluation's files, determinism, statistics wiring and bad
//! input.

use std::path::{Path, PathBuf};
use std::process::Command;

use gaitlab::app::inputs::{controller_params, load_model, load_terrain};
use gaitlab::app::{evaluate, EvaluateOptions, Preset, RobotSource};
use gaitlab::control::params::ControllerKind;
use gaitlab::eval::{run, Contestant, EvalSpec, ScenarioRun};
use gaitlab::scenario::Scenario;
use gaitlab::sim::EpisodeConfig;
use serde_json::Value;

#[path = "common/rounding.rs"]
mod rounding;
use rounding::round;

/// A scratch folder, removed when the test ends (pass or fail).
struct Temp(PathBuf);

impl std::ops::Deref for Temp {
    type Target = PathBuf;
    fn deref(&self) -> &PathBuf {
        &self.0
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

fn temp(name: &str) -> Temp {
    let d = std::env::temp_dir().join(format!("gaitlab-eval-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    Temp(d)
}

fn gaitlab(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Fails with one stderr line containing every needle.
fn fails_with(args: &[&str], needles: &[&str]) {
    let (ok, err) = gaitlab(args);
    assert!(!ok, "{args:?} succeeded");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: `{}` lacks `{n}`", lines[0]);
    }
}

/// The quick preset end to end: every file, one CSV row per episode, the JSON's cells and
/// push curves as a snapshot.
#[test]
fn quick_evaluation_writes_its_files_and_matches_its_snapshot() {
    let out = temp("quick");
    let o = EvaluateOptions { preset: Preset::Quick, out: out.clone(), ..Default::default() };
    let r = evaluate(&o).unwrap().expect("a run without --shard writes the outputs");
    let (cells, claims) = (r.cells, r.claims);
    let json: Value = serde_json::from_str(&std::fs::read_to_string(out.join("evaluation.json")).unwrap()).unwrap();
    let rows = json["episodes"].as_array().unwrap().len();
    // 3 controllers × (3 paper terrains × (4 nominal + 8 push + 4 × 2) + 8 unseen × 2).
    assert_eq!(rows, 3 * (3 * (4 + 8 + 4 * 2) + 8 * 2));
    let csv = std::fs::read_to_string(out.join("evaluation.csv")).unwrap();
    assert_eq!(csv.lines().count(), rows + 1);
    assert_eq!(json["interrupted"], false);
    assert!(json["incomplete_cells"].as_array().unwrap().is_empty());
    assert_eq!(cells.len(), 3 * (3 * 6 + 8));
    assert!(claims.iter().all(|c| c.p_holm >= c.p_value && c.p_holm <= 1.0));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for section in ["## Cells", "## The paper's controller claims", "## Robustness", "## Push recovery"] {
        assert!(report.contains(section), "report lacks {section}");
    }
    // The scenario's ANFFOPID-vs-MCIWO-NN columns are on ANFFOPID's row, not on PID's.
    let row = |c: &str| report.lines().find(|l| l.starts_with(&format!("| nominal | {c} |"))).unwrap().to_owned();
    assert!(row("anffopid").contains(" pairs, p = "), "{}", row("anffopid"));
    assert!(row("pid").ends_with("|  |  |"), "{}", row("pid"));
    for png in ["eval-rms_leg_error_rad.png", "eval-push-recovery.png"] {
        assert!(std::fs::metadata(out.join(png)).unwrap().len() > 10_000, "{png}");
    }
    for c in ["pid", "anffopid", "mciwo-nn"] {
        for s in ["nominal", "push", "payload", "model-error", "friction", "sensing", "terrain"] {
            assert!(out.join(format!("worst-{c}-{s}.rrd")).exists(), "worst-{c}-{s}.rrd");
        }
    }
    // The push shows as an arrow in the push episodes' recordings, and only there.
    let entities = |s: &str| gaitlab::record::read_back(&out.join(format!("worst-pid-{s}.rrd"))).unwrap().entity_paths;
    assert!(entities("push").contains("pid/push"), "no push arrow");
    assert!(!entities("nominal").contains("pid/push"));
    insta::assert_json_snapshot!(round(serde_json::json!({
        "cells": json["cells"],
        "push_recovery": json["push_recovery"],
    })));
}

/// The same rows whatever the thread count.
#[test]
fn evaluation_rows_do_not_depend_on_the_thread_count() {
    let model = load_model(None).unwrap();
    let spec = EvalSpec {
        contestants: [ControllerKind::Pid, ControllerKind::MciwoNn]
            .map(|kind| Contestant {
                kind,
                run: 0,
                params: controller_params(kind, None, &RobotSource::biped(), &model).unwrap(),
                source: "shipped".into(),
                training_seed: None,
            })
            .to_vec(),
        terrains: vec![load_terrain(Path::new("flat")).unwrap()],
        scenarios: ["push", "payload"]
            .map(|n| ScenarioRun { scenario: Scenario::load(n).unwrap(), episodes: 3, terrains: vec![0] })
            .to_vec(),
        first_seed: 5000,
        config: EpisodeConfig { duration: Some(4.0), ..Default::default() },
        servos: RobotSource::biped().servos(&model).unwrap(),
    };
    let with = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(&model, &spec, None, &|| {}))
    };
    let one = with(1).unwrap();
    let two = with(2).unwrap();
    assert_eq!(one.len(), 2 * 2 * 3);
    assert_eq!(serde_json::to_string(&one).unwrap(), serde_json::to_string(&two).unwrap());
    // Paired: both controllers saw the same variation for each seed.
    for pair in one.chunks(2) {
        assert_eq!(pair[0].seed, pair[1].seed);
        assert_eq!(pair[0].variation, pair[1].variation);
    }
}

#[test]
fn bad_evaluate_input_gets_one_line() {
    let dir = temp("bad");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    fails_with(&["evaluate", "--scenario", "earthquake", "--out", out], &["unknown scenario `earthquake`"]);
    fails_with(&["evaluate", "--controller", "lqr", "--out", out], &["lqr"]);
    fails_with(&["evaluate", "--episodes", "0", "--out", out], &["--episodes"]);
    fails_with(&["evaluate", "--preset", "huge", "--out", out], &["huge"]);
    fails_with(&["evaluate", "--training-runs", "0", "--out", out], &["--training-runs", "1 to 5"]);
    fails_with(&["evaluate", "--training-runs", "6", "--out", out], &["--training-runs", "got 6"]);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\ndescription = \"d\"\n[friction]\nmu = [0.3, 9.0]\n").unwrap();
    fails_with(&["evaluate", "--scenario", bad.to_str().unwrap(), "--out", out], &["friction.mu", "bad.toml"]);
    std::fs::write(
        &bad,
        "name = \"x\"\ndescription = \"d\"\n[payload]\nmass_fraction = [0.0, inf]\ncom_offset_m = [0, 0]\n",
    )
    .unwrap();
    fails_with(&["evaluate", "--scenario", bad.to_str().unwrap(), "--out", out], &["payload.mass_fraction", "finite"]);
    // Weights of the wrong controller, and weights for a controller not evaluated.
    let anffopid = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/weights/anffopid.json");
    let wrong = format!("mciwo-nn={anffopid}");
    fails_with(&["evaluate", "--weights", &wrong, "--out", out], &["anffopid"]);
    let absent = format!("anffopid={anffopid}");
    fails_with(&["evaluate", "--controller", "pid", "--weights", &absent, "--out", out], &["not one of the evaluated"]);
    fails_with(&["evaluate", "--weights", "anffopid", "--out", out], &["CONTROLLER=FILE"]);
    assert!(!Path::new(out).join("evaluation.json").exists(), "bad input wrote output");
}

/// A weights file whose training episodes used seeds 1000–1009 refuses an evaluation that
/// would reuse any of them, and accepts one past them.
#[test]
fn evaluation_seeds_must_not_overlap_training_seeds() {
    let dir = temp("overlap");
    let shipped: Value =
        serde_json::from_str(include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/weights/mciwo-nn.json")))
            .unwrap();
    let mut trained = shipped.clone();
    trained["provenance"]["training_seeds"] = serde_json::json!((1000..1010).collect::<Vec<u64>>());
    let file = dir.join("mciwo-nn.json");
    std::fs::write(&file, serde_json::to_string(&trained).unwrap()).unwrap();
    let weights = format!("mciwo-nn={}", file.display());
    let out = dir.join("out");
    let base =
        ["evaluate", "--controller", "mciwo-nn", "--weights", &weights, "--scenario", "nominal", "--terrain", "flat"];
    let out = out.to_str().unwrap();
    let with = |extra: &[&'static str]| -> Vec<&str> { [&base[..], extra, &["--out", out]].concat() };
    fails_with(&with(&["--seed", "1005", "--episodes", "2"]), &["overlap", "training seed 1005"]);
    fails_with(&with(&["--seed", "990", "--episodes", "20"]), &["overlap", "1000"]);
    let (ok, err) = gaitlab(&with(&["--seed", "1010", "--episodes", "1"]));
    assert!(ok, "{err}");
    // The episodes `gaitlab train` records count too: one trained from seed 1012.
    let mut trained = shipped;
    trained["provenance"]["training_episodes"][0]["seed"] = serde_json::json!(1012);
    std::fs::write(&file, serde_json::to_string(&trained).unwrap()).unwrap();
    fails_with(&with(&["--seed", "1010", "--episodes", "3"]), &["overlap", "training seed 1012"]);
}

/// Each trained controller enters once per shipped training run; claims pair run k with run k
/// (and the PID with every run), and `across_runs` counts them per claim.
#[test]
fn training_runs_are_evaluated_and_compared_run_by_run() {
    let out = temp("runs");
    let o = EvaluateOptions {
        preset: Preset::Quick,
        training_runs: Some(2),
        terrains: vec!["flat".into()],
        scenarios: vec!["nominal".into()],
        episodes: Some(3),
        out: out.clone(),
        ..Default::default()
    };
    let r = evaluate(&o).unwrap().expect("a run without --shard writes the outputs");
    let (cells, claims) = (r.cells, r.claims);
    let json: Value = serde_json::from_str(&std::fs::read_to_string(out.join("evaluation.json")).unwrap()).unwrap();
    let listed: Vec<(String, u64, Option<u64>)> = json["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["controller"].as_str().unwrap().into(), c["run"].as_u64().unwrap(), c["training_seed"].as_u64()))
        .collect();
    let names: Vec<(&str, u64)> = listed.iter().map(|(c, r, _)| (c.as_str(), *r)).collect();
    assert_eq!(names, [("pid", 0), ("anffopid", 0), ("anffopid", 1), ("mciwo-nn", 0), ("mciwo-nn", 1)]);
    assert_eq!(listed[0].2, None);
    assert_eq!((listed[1].2, listed[2].2, listed[4].2), (Some(1), Some(2), Some(2)));
    assert_eq!(json["episodes"].as_array().unwrap().len(), 5 * 3);
    // Cells pool the runs: 6 episodes for a trained controller, 3 for the PID.
    let n = |c: &str| cells.iter().find(|x| x.controller == c).unwrap().episodes;
    assert_eq!((n("pid"), n("anffopid"), n("mciwo-nn")), (3, 6, 6));
    let paper: Vec<_> = claims.iter().filter(|c| c.a == "anffopid" && c.b == "mciwo-nn").collect();
    assert!(!paper.is_empty() && paper.iter().all(|c| c.a_run == c.b_run));
    assert!(claims.iter().any(|c| c.a == "pid" && c.b == "anffopid" && c.b_run == 1));
    let across = json["across_runs"].as_array().unwrap();
    assert!(across.iter().all(|x| x["runs"] == 2), "{across:?}");
    assert!(std::fs::read_to_string(out.join("report.md")).unwrap().contains("pairs per run"));
}

/// An evaluation of one controller has no claims: its report says so instead of printing empty
/// claim tables and "Holm-corrected over all 0 claims".
#[test]
fn a_single_controller_report_says_no_claims_were_tested() {
    let out = temp("single");
    let o = EvaluateOptions {
        preset: Preset::Quick,
        controllers: vec!["pid".into()],
        terrains: vec!["flat".into()],
        scenarios: vec!["nominal".into()],
        episodes: Some(2),
        out: out.to_path_buf(),
        ..Default::default()
    };
    evaluate(&o).unwrap().expect("a run without --shard writes the outputs");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("no claims are tested") && !report.contains("over all 0 claims"), "{report}");
    assert!(report.contains("Not tested: they compare ANFFOPID with MCIWO-NN, and this evaluation has pid."));
    assert!(report.contains("| nominal | pid | 0 / 2 |") && report.contains("| — | — |"), "{report}");
}
