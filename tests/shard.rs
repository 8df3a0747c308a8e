//! Sharded, merged, killed and resumed runs of `gaitlab optimizers --preset quick` give the
//! files of one uninterrupted process: the same JSON and CSV bytes, recordings with the same
//! content (the Rerun SDK's files differ in a few bytes between any two writes).

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{assert_same_outputs, finished_units, gaitlab, scratch_dir, unit_files};

#[test]
fn sharded_merged_killed_and_resumed_runs_write_the_one_process_files() {
    let (whole, shards, merged, killed) =
        (scratch_dir("whole"), scratch_dir("shards"), scratch_dir("merged"), scratch_dir("killed"));
    let quick = |out: &Path| -> Vec<String> {
        ["optimizers", "--preset", "quick", "--out", out.to_str().unwrap()].map(String::from).to_vec()
    };
    let out = gaitlab(&quick(&whole), &[("RAYON_NUM_THREADS", "2")]);
    assert_eq!(finished_units(&whole), 12, "{out}");

    // Three shards on one thread each into one folder, merged into another.
    for i in 0..3 {
        let mut args = quick(&shards);
        args.extend(["--shard".into(), format!("{i}/3")]);
        let out = gaitlab(&args, &[("RAYON_NUM_THREADS", "1")]);
        assert!(out.contains(&format!("shard {i}/3")), "{out}");
        assert!(!shards.join("report.json").exists(), "a shard wrote the outputs");
    }
    gaitlab(&["merge", shards.to_str().unwrap(), "--out", merged.to_str().unwrap()].map(String::from), &[]);
    assert_same_outputs(&whole, &merged);
    let unit = std::fs::read_to_string(shards.join("units/run-pso-001.shard-2-of-3.json")).unwrap();
    for field in ["\"threads\": 1", "\"shard\": \"2/3\"", "\"code_version\": \"gaitlab ", "\"command\": \"optimizers\""]
    {
        assert!(unit.contains(field), "provenance lacks {field}: {unit}");
    }
    // The run's work: 6 × 4 evaluations and the best point's, one flat walk of ≤ 3000 steps each.
    let outcome: serde_json::Value = serde_json::from_str(&unit).unwrap();
    let steps = outcome["outcome"]["simulated_steps"].as_u64().unwrap();
    assert!(steps > 0 && steps <= 25 * 3000, "simulated_steps = {steps}");

    // SIGKILL after two units, then --resume.
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(quick(&killed))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while finished_units(&killed) < 2 {
        assert!(t0.elapsed() < Duration::from_secs(300), "no units after 300 s");
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it was killed");
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let left = finished_units(&killed);
    assert!((2..12).contains(&left), "{left} units at the kill");
    assert!(!killed.join("report.json").exists());
    let mut args = quick(&killed);
    args.push("--resume".into());
    let out = gaitlab(&args, &[]);
    assert!(out.contains(&format!("({left} finished ones skipped)")), "{out}");
    assert_same_outputs(&whole, &killed);
    assert!(unit_files(&killed).iter().all(|f| !f.starts_with('.')), "temporary files left behind");

    // A damaged or hand-edited unit is refused in one line naming it, not tripped over.
    let damaged = shards.join("units/run-pso-001.shard-2-of-3.json");
    let intact: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&damaged).unwrap()).unwrap();
    let remerged = scratch_dir("remerged");
    let edits: [(&str, serde_json::Value, &str); 5] = [
        ("best_per_iteration", serde_json::json!([]), "has 0 values, not 4"),
        ("best_per_iteration", serde_json::json!([1.0, 2.0, 2.0, 2.0]), "not a best-so-far curve"),
        ("best_cost", serde_json::json!(-1e300), "is not its curve's last value"),
        ("best_x", serde_json::json!([1.0, 2.0]), "its best point has 2 values"),
        ("torque", serde_json::json!(-1.0), "mean |τ| -1"),
    ];
    for (field, value, why) in edits {
        let mut v = intact.clone();
        v["outcome"][field] = value;
        std::fs::write(&damaged, serde_json::to_string(&v).unwrap()).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
            .args(["merge", shards.to_str().unwrap(), "--out", remerged.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && !err.contains("panicked"), "{field}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("unit `run-pso-001` does not fit") && err.contains(why), "{field}: {err}");
    }

    std::fs::write(&damaged, serde_json::to_string(&intact).unwrap()).unwrap();
    let refused = |out: &Path, why: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
            .args(["merge", shards.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.trim().lines().count() == 1 && err.contains(why), "{err}");
    };
    // Outputs inside the unit folder would read as foreign units ever after.
    refused(&shards.join("units"), "is inside the unit folder");
    // A folder named like a unit file would block that unit for good.
    let squatter = shards.join("units/run-isma-009.shard-0-of-1.json");
    std::fs::create_dir(&squatter).unwrap();
    refused(&remerged, "named like a unit file, but not a file");
    std::fs::remove_dir(&squatter).unwrap();

    for d in [whole, shards, merged, killed, remerged] {
        std::fs::remove_dir_all(d).ok();
    }
}
