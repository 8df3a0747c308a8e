//! Sizes no experiment needs, durations shorter than one simulation step and impossible robot
//! numbers get one line naming the option (and the limit) and a non-zero exit, before any work
//! or allocation: never an allocation abort (134), a "capacity overflow" panic (101) or the OOM
//! killer (137), and never a NaN robot or an empty episode reported as a result.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use common::scratch_dir;

/// Longest a refusal may take. Without the limits these runs abort, panic, or grow memory
/// until the OOM killer comes; the child is killed past this so that the test fails rather
/// than take the machine down.
const PATIENCE: Duration = Duration::from_secs(30);

/// Runs `gaitlab ARGS`, killed after [`PATIENCE`]: (its status, `None` if it had to be killed;
/// stdout; stderr).
fn gaitlab(args: &[&str]) -> (Option<ExitStatus>, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if t0.elapsed() > PATIENCE {
            child.kill().unwrap();
            child.wait().unwrap();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (mut out, mut err) = (String::new(), String::new());
    child.stdout.take().unwrap().read_to_string(&mut out).unwrap();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (status, out, err)
}

/// Fails with exit code 1 and exactly one stderr line that contains every `needle`.
fn fails_with(args: &[&str], needles: &[&str]) {
    let (status, _, err) = gaitlab(args);
    let status = status.unwrap_or_else(|| panic!("{args:?} still ran after {PATIENCE:?}: {err}"));
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    // An allocation abort is `signal: 6`, the OOM killer `signal: 9`.
    assert_eq!(status.code(), Some(1), "{args:?} ended with {status}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: `{}` lacks `{n}`", lines[0]);
    }
}

fn text(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn huge_training_budgets_are_refused_before_any_work() {
    let dir = scratch_dir("limits-train");
    let out = dir.join("w.json");
    let train = |population: &str, iterations: &str, needles: &[&str]| {
        let args = ["train", "--controller", "pid", "--population", population, "--iterations", iterations];
        fails_with(&[&args[..], &["--out", text(&out)]].concat(), needles);
        assert!(!out.exists(), "{population} × {iterations} wrote weights");
    };
    let over = ["--population × --iterations", "100000000"];
    train("99999999999", "1", &over);
    train("1", "99999999999", &over);
    train("100000", "100000", &over);
    train("3037000500", "3037000500", &over);
    // Within the evaluations but too many coordinates: 30 000 points × ANFFOPID's 470.
    fails_with(
        &["train", "--controller", "anffopid", "--population", "30000", "--iterations", "1", "--out", text(&out)],
        &["--population", "470", "10000000"],
    );
}

#[test]
fn huge_comparisons_and_benchmarks_are_refused_before_any_work() {
    let dir = scratch_dir("limits-optimizers");
    let out = dir.join("comparison");
    fails_with(&["optimizers", "--runs", "99999999999", "--out", text(&out)], &["--runs", "10000"]);
    fails_with(&["optimizers", "--runs", "10001", "--out", text(&out)], &["--runs", "10000"]);
    assert!(!out.exists(), "a refused comparison made its output folder");
    let slurm = dir.join("slurm");
    fails_with(
        &["slurm", "optimizers", "--runs", "99999999999", "--array-size", "2", "--out", text(&slurm)],
        &["--runs", "10000"],
    );
    assert!(!slurm.exists(), "a refused job array made its output folder");

    let bench = |extra: &[&str], needles: &[&str]| {
        fails_with(&[&["optimizers", "--benchmark", "--function", "sphere"][..], extra].concat(), needles)
    };
    bench(&["--dim", "99999999999"], &["--dim", "1000000"]);
    bench(&["--iterations", "99999999999"], &["--population × --iterations", "100000000"]);
    bench(&["--population", "99999999999"], &["--population × --iterations", "100000000"]);
    bench(&["--population", "100000", "--dim", "1000", "--iterations", "1"], &["--population × --dim", "10000000"]);
    bench(&["--runs", "99999999999"], &["--runs", "10000"]);
}

#[test]
fn huge_evaluations_are_refused_before_any_work() {
    let dir = scratch_dir("limits-evaluate");
    let out = dir.join("evaluation");
    let evaluate =
        ["evaluate", "--preset", "quick", "--controller", "pid", "--terrain", "flat", "--scenario", "nominal"];
    for n in ["99999999999", "10001"] {
        fails_with(&[&evaluate[..], &["--episodes", n, "--out", text(&out)]].concat(), &["--episodes", "10000"]);
    }
    assert!(!out.exists(), "a refused evaluation made its output folder");
    let slurm = dir.join("slurm");
    let args =
        [&["slurm"][..], &evaluate[..], &["--episodes", "99999999999", "--array-size", "2", "--out", text(&slurm)]];
    fails_with(&args.concat(), &["--episodes", "10000"]);
}

#[test]
fn a_duration_shorter_than_one_step_is_refused() {
    let dir = scratch_dir("limits-duration");
    for d in ["1e-9", "0.0005", "0.0009"] {
        fails_with(&["simulate", "--duration", d], &["--duration", "0.001"]);
        let out = dir.join("w.json");
        fails_with(&["train", "--controller", "pid", "--duration", d, "--out", text(&out)], &["--duration", "0.001"]);
        assert!(!out.exists(), "train --duration {d} wrote weights");
    }
    // One step is the shortest episode there is.
    let metrics = dir.join("one-step.json");
    let (status, _, err) = gaitlab(&["simulate", "--duration", "0.001", "--metrics", text(&metrics)]);
    assert!(status.is_some_and(|s| s.success()), "{err}");
    let m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(m["sim_steps"], 1, "{m}");
}

/// A two-link robot: `base` and `arm`, moved by revolute joint `elbow` with `joint` inside.
fn urdf(dir: &Path, name: &str, arm_origin: &str, joint: &str) -> PathBuf {
    let inertial = |origin: &str| {
        format!(
            r#"<inertial><origin xyz="{origin}"/><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>"#
        )
    };
    let text = format!(
        r#"<robot name="r"><link name="base">{}</link><link name="arm">{}</link>
        <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/>{joint}</joint></robot>"#,
        inertial("0 0 0"),
        inertial(arm_origin)
    );
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn impossible_robot_numbers_are_refused() {
    let dir = scratch_dir("limits-urdf");
    let joint = |origin: &str, limit: &str| format!(r#"<origin xyz="{origin}"/><axis xyz="0 1 0"/><limit {limit}/>"#);
    let ok_limit = r#"lower="-1" upper="1" effort="4" velocity="5""#;
    let model = |p: &Path, needles: &[&str]| fails_with(&["model", "--urdf", text(p)], needles);

    let good = urdf(&dir, "good.urdf", "0 0 0", &joint("0 0 0.1", ok_limit));
    let (status, _, err) = gaitlab(&["model", "--urdf", text(&good)]);
    assert!(status.is_some_and(|s| s.success()), "{err}");

    let nan_origin = urdf(&dir, "nan-origin.urdf", "0 0 0", &joint("nan 0 0", ok_limit));
    model(&nan_origin, &["nan-origin.urdf", "joint `elbow`", "<origin xyz>", "finite"]);
    let nan_effort = urdf(&dir, "nan-effort.urdf", "0 0 0", &joint("0 0 0.1", &ok_limit.replace("4", "nan")));
    model(&nan_effort, &["joint `elbow`", "<limit effort>"]);
    let inf_velocity = urdf(&dir, "inf-velocity.urdf", "0 0 0", &joint("0 0 0.1", &ok_limit.replace("5", "inf")));
    model(&inf_velocity, &["joint `elbow`", "<limit velocity>"]);
    let reversed =
        urdf(&dir, "reversed.urdf", "0 0 0", &joint("0 0 0.1", r#"lower="1" upper="-1" effort="4" velocity="5""#));
    model(&reversed, &["joint `elbow`", "<limit lower> 1", "<limit upper> -1"]);
    let com = urdf(&dir, "com.urdf", "0 nan 0", &joint("0 0 0.1", ok_limit));
    model(&com, &["link `arm`", "<inertial><origin xyz>"]);
}
