//! The command line as a user meets it: bad input gets one line naming the problem and a
//! non-zero exit, never a panic.

use std::path::{Path, PathBuf};
use std::process::Command;

fn gaitlab(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs gaitlab in `dir`, failing the test unless it succeeds; returns its standard output.
fn gaitlab_in(dir: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).current_dir(dir).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Fails with exactly one stderr line that contains every `needle`.
fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let (ok, _, err) = gaitlab(args);
    assert!(!ok, "{args:?} succeeded");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: `{}` lacks `{n}`", lines[0]);
    }
}

#[test]
fn model_prints_the_joints_and_mass() {
    let (ok, out, _) = gaitlab(&["model", "--json"]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["actuated_dof"], 18);
    assert_eq!(v["base_dof"], 6);
    assert_eq!(v["joints"][3]["name"], "l_knee");
    assert!((v["total_mass_kg"].as_f64().unwrap() - 3.12).abs() < 0.01);
}

#[test]
fn missing_and_malformed_files() {
    fails_with(&["model", "--urdf", "no/such.urdf"], &["no/such.urdf"]);
    let bad = scratch("bad.urdf", "<robot name='x'><link name='a'>");
    fails_with(&["model", "--urdf", bad.to_str().unwrap()], &["malformed URDF", "bad.urdf"]);
    let no_inertia = scratch(
        "negative-mass.urdf",
        r#"<robot name="r"><link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <link name="arm"><inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link><joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    );
    fails_with(&["model", "--urdf", no_inertia.to_str().unwrap()], &["arm", "inertia"]);
    fails_with(&["simulate", "--terrain", "no/such.toml"], &["no/such.toml"]);
    let toml = scratch("bad.toml", "name = \"x\"\nfriction = [");
    fails_with(&["simulate", "--terrain", toml.to_str().unwrap()], &["bad.toml"]);
}

/// A stair terrain TOML with the given rise, tread, step count and route end x.
fn stairs_toml(rise: &str, tread: &str, count: &str, end: &str) -> String {
    format!("name = \"s\"\nfriction = 0.8\n[stairs]\nstart_x = 0.15\nrise = {rise}\ntread = {tread}\nwidth = 0.6\ncount = {count}\ndirection = \"up\"\n[route]\nstart = [0.0, 0.0]\nend = [{end}, 0.0]\n")
}

#[test]
fn impossible_terrains() {
    let stairs = |rise: &str, tread: &str| stairs_toml(rise, tread, "4", "0.75");
    let neg = scratch("neg.toml", &stairs("-0.02", "0.14"));
    fails_with(&["simulate", "--terrain", neg.to_str().unwrap()], &["rise"]);
    let zero = scratch("zero.toml", &stairs("0.02", "0.0"));
    fails_with(&["simulate", "--terrain", zero.to_str().unwrap()], &["tread"]);
    let high = scratch("high.toml", &stairs("0.2", "0.14"));
    fails_with(&["simulate", "--terrain", high.to_str().unwrap()], &["rise"]);
    let short = scratch("short.toml", &stairs("0.02", "0.10"));
    fails_with(&["simulate", "--terrain", short.to_str().unwrap()], &["tread"]);
}

#[test]
fn bad_parameters() {
    fails_with(&["simulate", "--controller", "lqr"], &["lqr"]);
    fails_with(&["simulate", "--duration", "0"], &["--duration"]);
    fails_with(&["simulate", "--duration", "-1"], &["--duration"]);
    fails_with(&["simulate", "--duration", "NaN"], &["--duration"]);
    fails_with(&["train", "--controller", "anffopid", "--optimizer", "de", "--out", "/tmp/x.json"], &["de"]);
    fails_with(&["train", "--controller", "anffopid", "--population", "0", "--out", "/tmp/x.json"], &["--population"]);
    fails_with(&["optimizers", "--preset", "huge"], &["huge"]);
}

#[test]
fn bad_weights_files() {
    let short = scratch("short.json", r#"{"controller": "anffopid", "param_count": 2, "values": [1.0, 2.0]}"#);
    fails_with(&["simulate", "--controller", "anffopid", "--weights", short.to_str().unwrap()], &["short.json", "470"]);
    let other = scratch("other.json", &std::fs::read_to_string("assets/weights/mciwo-nn.json").unwrap());
    fails_with(
        &["simulate", "--controller", "anffopid", "--weights", other.to_str().unwrap()],
        &["other.json", "mciwo-nn"],
    );
    let text = std::fs::read_to_string("assets/weights/anffopid.json").unwrap();
    let nan = scratch(
        "nan.json",
        &text.replacen("\"values\": [\n    ", "\"values\": [\n    null, ", 1).replacen(
            r#""param_count": 470"#,
            r#""param_count": 471"#,
            1,
        ),
    );
    fails_with(&["simulate", "--controller", "anffopid", "--weights", nan.to_str().unwrap()], &["nan.json"]);
    fails_with(&["simulate", "--controller", "anffopid", "--weights", "no/such.json"], &["no/such.json"]);
}

#[test]
fn unwritable_outputs_fail_before_simulating() {
    let t0 = std::time::Instant::now();
    fails_with(&["simulate", "--out", "/proc/no/such.rrd"], &["/proc/no/such.rrd"]);
    fails_with(&["simulate", "--metrics", "/proc/no/such.json"], &["/proc/no/such.json"]);
    fails_with(&["train", "--controller", "pid", "--out", "/proc/no/w.json"], &["/proc/no/w.json"]);
    assert!(t0.elapsed().as_secs_f64() < 5.0, "an output check came after the work");
}

#[test]
fn absurd_sizes_are_refused_not_crashed_on() {
    let stairs = |count: &str, end: &str| stairs_toml("0.02", "0.14", count, end);
    let many = scratch("many.toml", &stairs("1000000000000", "0.75"));
    fails_with(&["simulate", "--terrain", many.to_str().unwrap()], &["stairs.count"]);
    let far = scratch("far.toml", &stairs("4", "1e300"));
    fails_with(&["simulate", "--terrain", far.to_str().unwrap()], &["route.end"]);
    fails_with(&["simulate", "--duration", "1e300"], &["--duration"]);
}

#[test]
fn an_absent_viewer_fails_before_any_work() {
    // A port nobody listens on: bind one, note it, release it.
    let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    fails_with(&["simulate", "--connect", &url], &["cannot reach a Rerun viewer", &url]);
    fails_with(&["compare", "--connect", "http://not-a-viewer"], &["not a viewer URL"]);
    // The optimiser comparison records only at its end: the check must come first.
    let dir = std::env::temp_dir().join(format!("gaitlab-cli-viewer-{}", std::process::id()));
    let dir = dir.to_str().unwrap();
    let (ok, out, err) = gaitlab(&["optimizers", "--preset", "quick", "--out", dir, "--connect", &url]);
    assert!(!ok && err.contains("cannot reach a Rerun viewer"), "{err}");
    assert!(out.is_empty(), "work started before the viewer check: {out}");
    let (ok, out, err) = gaitlab(&["reproduce", "--preset", "quick", "--out", dir, "--connect", &url]);
    assert!(!ok && err.contains("cannot reach a Rerun viewer") && out.is_empty(), "{out}{err}");
}

#[test]
fn the_benchmark_table_has_every_optimiser_on_every_function_plain_and_shifted() {
    let tiny = ["optimizers", "--benchmark", "--dim", "2", "--runs", "1", "--population", "4", "--iterations", "3"];
    let (ok, out, err) = gaitlab(&tiny);
    assert!(ok, "{err}");
    let rows: Vec<Vec<&str>> = out.lines().skip(2).map(|l| l.split_whitespace().collect()).collect();
    // 13 functions, plain and shifted, each with the study's six optimisers in order.
    assert_eq!(rows.len(), 26 * 6, "{out}");
    for block in rows.chunks(6) {
        let names: Vec<&str> = block.iter().map(|r| r[1]).collect();
        assert_eq!(names, ["isma", "sma", "pso", "ga", "mciwo", "cmaes"], "{out}");
        assert!(block.iter().all(|r| r[0] == block[0][0] && r.len() == 6), "{out}");
    }
    assert_eq!(rows.iter().filter(|r| r[0].starts_with("shifted-")).count(), 13 * 6, "{out}");
}

#[test]
fn benchmark_mode_refuses_the_comparison_flags_instead_of_ignoring_them() {
    for flag in
        [&["--preset", "quick"][..], &["--out", "/tmp/x"], &["--rrd", "/tmp/x.rrd"], &["--spawn"], &["--connect"]]
    {
        let args: Vec<&str> = ["optimizers", "--benchmark"].iter().chain(flag).copied().collect();
        fails_with(&args, &["--benchmark", flag[0]]);
    }
    // And the benchmark's own flags need --benchmark.
    fails_with(&["optimizers", "--function", "sphere"], &["required", "--benchmark"]);
    fails_with(&["optimizers", "--dim", "5"], &["required", "--benchmark"]);
    // Also next to the comparison's options, which clap's `requires` had let them through with.
    for flag in ["--dim", "--population", "--iterations"] {
        fails_with(
            &["optimizers", "--preset", "quick", "--out", "/tmp/x", flag, "5"],
            &[flag, "--benchmark is required"],
        );
    }
}

#[test]
fn optimizers_takes_an_output_folder_and_a_recording_file_under_two_names() {
    let (ok, out, _) = gaitlab(&["optimizers", "--help"]);
    assert!(ok);
    assert_eq!(out.matches("--out <OUT>").count(), 1, "{out}");
    assert_eq!(out.matches("--rrd <RRD>").count(), 1, "{out}");
}

#[test]
fn compare_runs_from_any_folder_and_creates_its_recordings_folder() {
    let dir = std::env::temp_dir().join(format!("gaitlab-cli-elsewhere-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(dir.join("recordings")).ok();
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["compare", "--terrain", "flat"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("recordings/compare.rrd").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_os_error_is_printed_once() {
    // A folder given as a terrain file: it exists but cannot be read as one.
    let dir = std::env::temp_dir();
    let (ok, _, err) = gaitlab(&["simulate", "--terrain", dir.to_str().unwrap()]);
    assert!(!ok);
    assert_eq!(err.matches("os error").count(), 1, "{err}");
    let (ok, _, err) = gaitlab(&["model", "--urdf", "no/such.urdf"]);
    assert!(!ok);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
}

#[test]
fn an_impossible_inertia_loads_with_one_warning_line_naming_the_link() {
    let urdf = scratch(
        "impossible.urdf",
        r#"<robot name="r"><link name="slab"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="5" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#,
    );
    let (ok, out, err) = gaitlab(&["model", "--urdf", urdf.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("slab"), "{out}");
    let warning: Vec<&str> = err.lines().filter(|l| l.contains("triangle inequality")).collect();
    assert!(warning.len() == 1 && warning[0].starts_with("warning: ") && warning[0].contains("`slab`"), "{err}");
}

#[test]
fn bad_plant_inputs_name_the_field() {
    let shipped = include_str!("../assets/servos.toml");
    let torque = scratch("torque.toml", &shipped.replace("stall_torque_nm = 4.1", "stall_torque_nm = 0"));
    fails_with(&["simulate", "--servos", torque.to_str().unwrap()], &["servos.xm430-w350.stall_torque_nm"]);
    let speed = scratch("speed.toml", &shipped.replace("no_load_speed_rpm = 46.0", "no_load_speed_rpm = inf"));
    fails_with(&["simulate", "--servos", speed.to_str().unwrap()], &["no_load_speed_rpm"]);
    let unknown = scratch("unknown.toml", &format!("{shipped}l_tail = \"xm430-w350\"\n"));
    fails_with(&["simulate", "--servos", unknown.to_str().unwrap()], &["joints.l_tail"]);
    let missing = scratch("missing.toml", &shipped.replace("l_knee = \"xm430-w350\"\n", ""));
    fails_with(&["simulate", "--servos", missing.to_str().unwrap()], &["l_knee", "no entry"]);
    fails_with(&["simulate", "--servos", "/nonexistent/servos.toml"], &["/nonexistent/servos.toml"]);
    fails_with(&["simulate", "--latency", "-0.001"], &["latency", "≥ 0"]);
    fails_with(&["simulate", "--latency", "0.0005"], &["latency"]);
    fails_with(&["simulate", "--plant", "perfect"], &["--plant", "perfect"]);
    fails_with(&["compare", "--balance", "maybe"], &["--balance", "maybe"]);
}

/// A unit file of `optimizers --preset PRESET --seed 1` (2 runs) as the batch layer writes it.
fn unit_json(unit: &str, preset: &str, best_cost: f64) -> String {
    format!(
        r#"{{"format": "gaitlab-unit-1", "unit": "{unit}",
  "experiment": {{"command": "optimizers", "preset": "{preset}", "seed": 1, "settings": {{"runs": 2, "plant": "real", "balance": true}}}},
  "provenance": {{"code_version": "gaitlab 0.1.0", "threads": 1, "shard": "0/1", "host": "h", "started_unix_s": 0.0, "seconds": 1.0}},
  "artifacts": {{}}, "outcome": {{"best_cost": {best_cost}}}}}"#
    )
}

/// A folder `name` holding `files` (name, text) in its `units/`, and nothing else.
fn unit_folder(name: &str, files: &[(&str, String)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("units")).unwrap();
    for (f, text) in files {
        std::fs::write(dir.join("units").join(f), text).unwrap();
    }
    dir
}

/// Every file under `dir` with its bytes: to show that a refusal wrote nothing.
fn snapshot(dir: &std::path::Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut all = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                all.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    all.sort();
    all
}

#[test]
fn bad_shards_are_refused_before_anything_is_written() {
    let out = std::env::temp_dir().join(format!("gaitlab-cli-shard-{}", std::process::id()));
    let o = out.to_str().unwrap();
    for (shard, why) in [
        ("4/4", "less than N"),
        ("5/2", "less than N"),
        ("1/0", "at least 1"),
        ("x/2", "whole numbers"),
        ("3", "no `/`"),
    ] {
        fails_with(&["optimizers", "--preset", "quick", "--out", o, "--shard", shard], &["--shard", shard, why]);
        fails_with(&["reproduce", "--preset", "quick", "--out", o, "--shard", shard], &["--shard", shard, why]);
    }
    assert!(!out.exists(), "a refused --shard created {o}");
    fails_with(&["optimizers", "--benchmark", "--shard", "0/2"], &["--shard"]);
}

#[test]
fn merge_refuses_empty_foreign_and_inconsistent_folders_and_writes_nothing() {
    fails_with(&["merge", "/no/such/folder"], &["/no/such/folder"]);
    let empty = unit_folder("empty", &[]);
    fails_with(&["merge", empty.to_str().unwrap()], &["holds no gaitlab unit files"]);
    let foreign = unit_folder("foreign", &[("notes.json", "{\"title\": \"my notes\"}".into())]);
    fails_with(&["merge", foreign.to_str().unwrap()], &["notes.json", "is not a gaitlab unit file"]);
    let units = [("run-isma-000.shard-0-of-4.json", unit_json("run-isma-000", "quick", 1.5))];
    let missing = unit_folder("missing", &units);
    fails_with(&["merge", missing.to_str().unwrap()], &["lacks 11 of 12 units", "run-isma-001, run-sma-000"]);
    let mut mixed = units.to_vec();
    mixed.push(("run-sma-000.shard-1-of-4.json", unit_json("run-sma-000", "default", 1.5)));
    let mixed = unit_folder("mixed", &mixed);
    fails_with(
        &["merge", mixed.to_str().unwrap()],
        &["mixes units of two experiments", "--preset quick", "--preset default"],
    );
    let mut twice = units.to_vec();
    twice.push(("run-isma-000.shard-0-of-2.json", unit_json("run-isma-000", "quick", 1.25)));
    let twice = unit_folder("twice", &twice);
    std::fs::write(twice.join("report.json"), "earlier results").unwrap();
    let before = snapshot(&twice);
    fails_with(&["merge", twice.to_str().unwrap()], &["unit `run-isma-000` has two files that disagree"]);
    assert_eq!(snapshot(&twice), before, "a refused merge changed the folder");
}

#[test]
fn resume_refuses_a_folder_of_another_preset_and_writes_nothing() {
    let units = [("run-isma-000.shard-0-of-1.json", unit_json("run-isma-000", "default", 1.5))];
    let dir = unit_folder("resume", &units);
    std::fs::write(dir.join("report.json"), "earlier results").unwrap();
    let before = snapshot(&dir);
    let d = dir.to_str().unwrap();
    fails_with(
        &["optimizers", "--preset", "quick", "--out", d, "--resume"],
        &["holds units of", "--preset default", "not of"],
    );
    fails_with(&["optimizers", "--preset", "default", "--runs", "3", "--out", d, "--resume"], &["runs `2` ≠ `3`"]);
    fails_with(&["reproduce", "--preset", "quick", "--out", d, "--resume"], &["holds units of"]);
    assert_eq!(snapshot(&dir), before, "a refused --resume changed the folder");
}

#[test]
fn bad_slurm_jobs_are_refused_before_any_script_is_written() {
    let out = std::env::temp_dir().join(format!("gaitlab-cli-slurm-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let job = |extra: &[&'static str]| {
        let mut args = vec!["slurm", "optimizers", "--preset", "quick", "--out", o];
        args.extend_from_slice(extra);
        args
    };
    fails_with(&["slurm", "train", "--array-size", "4"], &["train"]);
    // evaluate's own checks: its options, and the array against its units (3 of them here).
    fails_with(&["slurm", "evaluate", "--scenario", "earthquake", "--array-size", "2", "--out", o], &["earthquake"]);
    let small = ["slurm", "evaluate", "--preset", "quick", "--scenario", "nominal", "--terrain", "flat"];
    fails_with(&[&small[..], &["--array-size", "4", "--out", o]].concat(), &["--array-size 4 exceeds the 3 units"]);
    fails_with(&job(&["--array-size", "0"]), &["--array-size must be at least 1"]);
    fails_with(&job(&["--array-size", "13"]), &["--array-size 13", "12 units"]);
    fails_with(&job(&[]), &["--array-size"]);
    for time in ["1h", "1:00", "00:61:00", "00:00:00", "x-01:00:00"] {
        fails_with(&job(&["--array-size", "4", "--time", time]), &["--time", time]);
    }
    fails_with(&job(&["--array-size", "4", "--partition", "a b"]), &["--partition"]);
    fails_with(&job(&["--array-size", "4", "--cpus-per-task", "0"]), &["--cpus-per-task"]);
    fails_with(&job(&["--array-size", "4", "--cpus-per-task", "99999999999"]), &["--cpus-per-task", "at most 4096"]);
    // A configuration that is not there fails at once, not after sbatch's minute of retries.
    let started = std::time::Instant::now();
    let submit = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(job(&["--array-size", "4", "--submit"]))
        .env("SLURM_CONF", "/no/such/slurm.conf")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&submit.stderr);
    assert!(!submit.status.success() && err.trim().lines().count() == 1, "{err}");
    assert!(err.contains("SLURM_CONF `/no/such/slurm.conf` is not a file"), "{err}");
    assert!(started.elapsed().as_secs() < 30, "took {:?}", started.elapsed());
    let spaced = std::env::temp_dir().join(format!("gaitlab cli slurm {}", std::process::id()));
    let spaced_args =
        ["slurm", "optimizers", "--preset", "quick", "--array-size", "4", "--out", spaced.to_str().unwrap()];
    fails_with(&spaced_args, &["--out", "spaces"]);
    assert!(!spaced.exists(), "a refused --out was created");
    assert!(!out.join("slurm").exists(), "a refused job wrote scripts");
}

#[test]
fn outputs_go_only_into_existing_folders_and_never_into_one_file_twice() {
    let missing = std::env::temp_dir().join(format!("gaitlab-cli-missing-{}", std::process::id()));
    let rrd = missing.join("deeper/c.rrd");
    fails_with(&["compare", "--terrain", "flat", "--out", rrd.to_str().unwrap()], &["c.rrd"]);
    assert!(!missing.exists(), "compare created the folder of a path the user named");
    let same = scratch("same.rrd", "").to_str().unwrap().to_owned();
    let args = ["simulate", "--duration", "0.01", "--metrics", &same, "--out", &same];
    fails_with(&args, &["--metrics and --out name the same file"]);
    let flat = scratch("my-flat.toml", &std::fs::read_to_string("terrains/flat.toml").unwrap());
    fails_with(&["compare", "--terrain", "flat", "--terrain", flat.to_str().unwrap()], &["both named `flat`"]);
}

#[test]
fn names_that_become_file_names_are_checked_when_read() {
    let flat = std::fs::read_to_string("terrains/flat.toml").unwrap();
    let slash = scratch("slash.toml", &flat.replacen("name = \"flat\"", "name = \"a/b\"", 1));
    fails_with(&["simulate", "--terrain", slash.to_str().unwrap()], &["terrain field `name`", "a/b"]);
    let nominal = std::fs::read_to_string("scenarios/nominal.toml").unwrap();
    let spaced = scratch("spaced.toml", &nominal.replacen("name = \"nominal\"", "name = \"a b\"", 1));
    fails_with(&["evaluate", "--preset", "quick", "--scenario", spaced.to_str().unwrap()], &["`name`", "a b"]);
}

#[test]
fn an_evaluation_refuses_options_given_twice() {
    let out = std::env::temp_dir().join(format!("gaitlab-cli-twice-{}", std::process::id()));
    let out = out.to_str().unwrap();
    let quick = ["evaluate", "--preset", "quick", "--out", out];
    let args = |more: &[&'static str]| quick.iter().copied().chain(more.iter().copied()).collect::<Vec<_>>();
    fails_with(&args(&["--controller", "pid", "--controller", "pid"]), &["--controller `pid` is given twice"]);
    fails_with(&args(&["--terrain", "flat", "--terrain", "terrains/flat.toml"]), &["--terrain `flat` is given twice"]);
    let w = "anffopid=assets/weights/anffopid.json";
    fails_with(&args(&["--weights", w, "--weights", w]), &["--weights for `anffopid` is given twice"]);
}

#[test]
fn a_shipped_terrain_name_means_the_shipped_terrain_in_any_folder() {
    let dir = std::env::temp_dir().join(format!("gaitlab-cli-cwd-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("flat")).unwrap();
    let out = gaitlab_in(&dir, &["simulate", "--terrain", "flat", "--duration", "0.01"]);
    assert!(out.contains("| terrain | flat"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn options_that_would_be_ignored_are_refused() {
    fails_with(&["simulate", "--plant", "ideal", "--latency", "0.005"], &["--latency", "--plant real"]);
    let shard = ["optimizers", "--preset", "quick", "--out", "/tmp/gaitlab-cli-never", "--shard", "0/2"];
    fails_with(&[&shard[..], &["--rrd", "/tmp/o.rrd"]].concat(), &["--rrd", "--shard", "gaitlab merge"]);
    assert!(!Path::new("/tmp/gaitlab-cli-never").exists());
    let out = std::env::temp_dir().join(format!("gaitlab-cli-seed-{}", std::process::id()));
    let seed = ["optimizers", "--preset", "quick", "--seed", "18446744073709551615", "--out", out.to_str().unwrap()];
    fails_with(&seed, &["--seed 18446744073709551615 + 2 runs overflows"]);
    std::fs::remove_dir_all(&out).ok();
    // A latency held in a delay line of one command per period: refused, not allocated.
    fails_with(&["simulate", "--latency", "1e9", "--duration", "0.01"], &["latency", "1 s accepted"]);
    // The system's reason, not a bare error kind's "entity not found".
    fails_with(&["merge", "/nonexistent-gaitlab-folder"], &["No such file or directory"]);
    fails_with(&["merge", "Cargo.toml"], &["Not a directory"]);
}

#[test]
fn outputs_are_not_overwritten_refusals_leave_no_folder_and_idle_options_are_errors() {
    let base = std::env::temp_dir().join(format!("gaitlab-cli-idle-{}", std::process::id()));
    std::fs::create_dir_all(&base).unwrap();
    let at = |name: &str| base.join(name).to_str().unwrap().to_owned();
    let quick = |out: &str, more: &[&str]| {
        let mut v = vec!["optimizers".to_owned(), "--preset".into(), "quick".into(), "--out".into(), out.into()];
        v.extend(more.iter().map(|s| s.to_string()));
        v
    };
    // The recording must not take the place of one of the folder's own files.
    let o5 = at("o5");
    let into_csv = format!("{o5}/convergence.csv");
    fails_with(&strs(&quick(&o5, &["--rrd", &into_csv])), &["--rrd and convergence.csv name the same file"]);
    // Refused before anything: no output folder is left behind.
    fails_with(&strs(&quick(&at("o6"), &["--rrd", "/proc/x.rrd"])), &["/proc/x.rrd"]);
    let seed = ["--seed", "18446744073709551615", "--shard", "0/10"];
    fails_with(&strs(&quick(&at("o10"), &seed)), &["--seed"]);
    let evaluate = ["evaluate", "--preset", "quick", "--shard", "0/2", "--connect", "--out", &at("ex2")];
    fails_with(&evaluate, &["do nothing with --shard"]);
    fails_with(&["reproduce", "--preset", "quick", "--shard", "0/2", "--spawn", "--out", &at("rx")], &["--shard"]);
    for folder in ["o5", "o6", "o10", "ex2", "rx"] {
        assert!(!base.join(folder).exists(), "a refused command left `{folder}`");
    }
    // Only the folder named is made, not a missing parent.
    fails_with(&strs(&quick(&at("nodir/o"), &["--shard", "0/10"])), &["nodir/o", "parent folder does not exist"]);
    assert!(!base.join("nodir").exists());
    // Options that would change nothing.
    let train = ["train", "--controller", "anffopid", "--terrain", "flat", "--terrain", "terrains/flat.toml"];
    fails_with(
        &[&train[..], &["--population", "2", "--iterations", "1", "--out", &at("a.json")]].concat(),
        &["--terrain `flat` is given twice"],
    );
    fails_with(&["simulate", "--plant", "ideal", "--servos", "assets/servos.toml"], &["--servos", "ideal plant"]);
    let pid_runs = ["evaluate", "--preset", "quick", "--controller", "pid", "--training-runs", "3", "--out", &at("e1")];
    fails_with(&pid_runs, &["--training-runs does nothing"]);
    // `slurm reproduce` takes reproduce's plant options.
    let (ok, out, err) = gaitlab(&[
        "slurm",
        "reproduce",
        "--preset",
        "quick",
        "--plant",
        "ideal",
        "--balance",
        "off",
        "--array-size",
        "2",
        "--out",
        &at("sr"),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("submit with"), "{out}");
    let array = std::fs::read_to_string(base.join("sr/slurm/reproduce-array.sbatch")).unwrap();
    assert!(array.contains("reproduce --preset quick --seed 1 --plant ideal --balance off"), "{array}");
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn default_output_folders_work_from_an_empty_folder() {
    let empty = std::env::temp_dir().join(format!("gaitlab-cli-empty-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    gaitlab_in(&empty, &["optimizers", "--preset", "quick", "--shard", "0/10"]);
    assert!(empty.join("recordings/optimizers/units").is_dir());
    std::fs::remove_dir_all(&empty).ok();
}
