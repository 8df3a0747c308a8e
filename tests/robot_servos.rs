//! `--servos FILE` wherever a robot is named: the shipped table given as a file gives the
//! default's results; a weaker table changes what `compare`, `train` and `evaluate` measure; a
//! batch records it (Slurm tasks name it absolutely); it is refused on the ideal plant and when
//! it does not fit the robot.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::scratch_dir;

const MANIFEST: &str = env!("CARGO_MANIFEST_DIR");

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).current_dir(MANIFEST).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{args:?} failed: {stdout}{stderr}");
    stdout.into_owned()
}

fn refused(args: &[&str], needle: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && !err.contains("panicked"), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(lines.len() == 1 && lines[0].contains(needle), "{args:?}: {err}");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_servo_table_reaches_every_command() {
    let dir = scratch_dir("servos");
    let shipped = std::fs::read_to_string(Path::new(MANIFEST).join("assets/servos.toml")).unwrap();
    let weak = dir.join("weak.toml");
    // 0.8 N·m: weak enough that the 1 s training walk feels it (with the foot force difference
    // control the walk's first second stays within 1.5 N·m, the value this test used before).
    std::fs::write(&weak, shipped.replace("stall_torque_nm = 4.1", "stall_torque_nm = 0.8")).unwrap();
    let same = dir.join("same.toml");
    std::fs::write(&same, &shipped).unwrap();
    let metrics = |tag: &str, servos: Option<&Path>| {
        let (m, rrd) = (dir.join(format!("{tag}.json")), dir.join(format!("{tag}.rrd")));
        let mut args = vec!["compare", "--terrain", "flat", "--metrics", s(&m), "--out", s(&rrd)];
        if let Some(t) = servos {
            args.extend(["--servos", s(t)]);
        }
        ok(&args);
        std::fs::read_to_string(m).unwrap()
    };
    let default = metrics("default", None);
    assert_eq!(metrics("same", Some(&same)), default, "the shipped table as a file changed compare");
    assert_ne!(metrics("weak", Some(&weak)), default, "a weaker table changed nothing in compare");

    let train = |tag: &str, servos: &Path| {
        let out = dir.join(format!("{tag}-w.json"));
        let args = ["train", "--controller", "pid", "--terrain", "flat", "--population", "3", "--iterations", "1"];
        ok(&[&args[..], &["--duration", "1.0", "--servos", s(servos), "--out", s(&out)]].concat());
        let w: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
        w["provenance"].clone()
    };
    let (p_same, p_weak) = (train("same", &same), train("weak", &weak));
    assert_eq!(p_weak["servos"], s(&std::path::absolute(&weak).unwrap()), "{p_weak}");
    assert_ne!(p_same["cost"], p_weak["cost"], "the training cost ignored the servo table");

    let evaluate = |tag: &str, servos: &Path| {
        let out = dir.join(format!("eval-{tag}"));
        let args =
            ["evaluate", "--preset", "quick", "--scenario", "nominal", "--terrain", "flat", "--controller", "pid"];
        ok(&[&args[..], &["--episodes", "2", "--servos", s(servos), "--out", s(&out)]].concat());
        let e: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("evaluation.json")).unwrap()).unwrap();
        e["cells"].clone()
    };
    assert_ne!(evaluate("same", &same), evaluate("weak", &weak), "evaluate ignored the servo table");

    // Slurm tasks name the table absolutely.
    let out = dir.join("slurm");
    ok(&["slurm", "optimizers", "--preset", "quick", "--servos", s(&weak), "--array-size", "2", "--out", s(&out)]);
    let script = std::fs::read_to_string(out.join("slurm/optimizers-array.sbatch")).unwrap();
    assert!(script.contains(&format!("--servos {}", s(&std::path::absolute(&weak).unwrap()))), "{script}");

    refused(&["compare", "--plant", "ideal", "--servos", s(&weak), "--out", s(&dir.join("x.rrd"))], "ideal plant");
    refused(
        &["train", "--controller", "pid", "--plant", "ideal", "--servos", s(&weak), "--out", s(&dir.join("x.json"))],
        "ideal plant",
    );
    let short = dir.join("short.toml");
    std::fs::write(&short, shipped.replace("r_elbow = \"xm430-w350\"\n", "")).unwrap();
    refused(&["compare", "--servos", s(&short), "--out", s(&dir.join("x.rrd"))], "r_elbow");
    refused(&["model", "--servos", s(&short)], "r_elbow");
    std::fs::remove_dir_all(&dir).ok();
}
