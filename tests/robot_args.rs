//! `--urdf`, `--robot` and `--package-dir` on every command that builds a plant: the shipped
//! biped given as a file gives the default's results; a batch records its robot (absolute URDF
//! path and a digest of its files), so shards merge from another folder, a folder of another
//! robot (or of a changed file) is refused naming both, and Slurm tasks name the robot
//! absolutely; a robot the walking commands cannot walk is refused in one line before any work;
//! the metrics name the stairs as sized for the robot.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{assert_same_outputs, gaitlab, scratch_dir, zoo_fetched};
use gaitlab::app::inputs::load_terrain_for;
use gaitlab::app::RobotSource;
use gaitlab::record::read_back;

const MANIFEST: &str = env!("CARGO_MANIFEST_DIR");

/// Runs gaitlab in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).current_dir(dir).output().unwrap()
}

/// Runs gaitlab in `dir`, failing the test unless it succeeds; returns its standard output.
fn ok_in(dir: &Path, args: &[&str]) -> String {
    let out = run_in(dir, args);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{args:?} failed: {stdout}{stderr}");
    stdout.into_owned()
}

/// Runs gaitlab in `dir`, which must fail with one stderr line holding every needle and no
/// panic; returns the line.
fn refused_in(dir: &Path, args: &[&str], needles: &[&str]) -> String {
    refused_with_output(dir, args, needles).0
}

/// [`refused_in`], also returning what the command printed on stdout.
fn refused_with_output(dir: &Path, args: &[&str], needles: &[&str]) -> (String, String) {
    let out = run_in(dir, args);
    let (stdout, err) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(!out.status.success(), "{args:?} succeeded: {stdout}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: `{}` lacks `{n}`", lines[0]);
    }
    (lines[0].to_owned(), stdout.into_owned())
}

/// [`refused_in`] before any work: nothing printed on stdout.
fn refused_first(dir: &Path, args: &[&str], needles: &[&str]) {
    let (_, stdout) = refused_with_output(dir, args, needles);
    assert!(stdout.trim().is_empty(), "{args:?}: work started before the refusal: {stdout}");
}

fn manifest() -> &'static Path {
    Path::new(MANIFEST)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))).unwrap()
}

/// A copy of the shipped biped at `dir/name`.
fn biped_copy(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::copy(manifest().join("assets/biped.urdf"), &p).unwrap();
    p
}

/// Two recordings with the same entities and scalar series.
fn same_recording(a: &Path, b: &Path) {
    let (ra, rb) = (read_back(a).unwrap(), read_back(b).unwrap());
    assert_eq!(ra.entity_paths, rb.entity_paths, "{} and {}: entities differ", a.display(), b.display());
    for e in &ra.entity_paths {
        assert_eq!(ra.scalar_rows(e), rb.scalar_rows(e), "{e} differs");
    }
}

#[test]
fn compare_and_train_on_the_biped_urdf_give_the_default_results() {
    let dir = scratch_dir("robot-compare");
    let at = |n: &str| dir.join(n).to_str().unwrap().to_owned();
    let compare = |extra: &[&str], tag: &str| {
        let (metrics, rrd) = (at(&format!("{tag}.json")), at(&format!("{tag}.rrd")));
        let mut args = vec!["compare", "--terrain", "flat", "--metrics", &metrics, "--out", &rrd];
        args.extend_from_slice(extra);
        ok_in(manifest(), &args)
    };
    let plain = compare(&[], "plain");
    let file = compare(&["--urdf", "assets/biped.urdf"], "file");
    assert_eq!(plain.replace("plain.rrd", "X"), file.replace("file.rrd", "X"), "the tables differ");
    assert!(
        std::fs::read(dir.join("plain.json")).unwrap() == std::fs::read(dir.join("file.json")).unwrap(),
        "compare --urdf assets/biped.urdf wrote other metrics"
    );
    same_recording(&dir.join("plain.rrd"), &dir.join("file.rrd"));

    let train = |extra: &[&str], tag: &str| {
        let out = at(&format!("{tag}-weights.json"));
        let mut args = vec!["train", "--controller", "pid", "--terrain", "flat", "--population", "2"];
        args.extend_from_slice(&["--iterations", "1", "--duration", "0.3", "--out", &out]);
        args.extend_from_slice(extra);
        ok_in(manifest(), &args);
        json(Path::new(&out))
    };
    let (plain, file) = (train(&[], "plain"), train(&["--urdf", "assets/biped.urdf"], "file"));
    assert_eq!(plain["values"], file["values"]);
    assert_eq!(plain["provenance"]["cost"], file["provenance"]["cost"]);
    // The weights file says which robot they were trained on; the default's stays as it was.
    let biped = manifest().join("assets/biped.urdf");
    assert!(plain["provenance"].get("robot").is_none(), "{plain}");
    assert_eq!(file["provenance"]["robot"], serde_json::json!(s(&biped)), "{file}");
    assert_eq!(file["provenance"]["robot_sha256"].as_str().map(str::len), Some(16), "{file}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn evaluate_and_reproduce_on_the_biped_urdf_give_the_default_results() {
    let dir = scratch_dir("robot-evaluate");
    let evaluate = |extra: &[&str], out: &Path| {
        let mut args = vec!["evaluate", "--preset", "quick", "--scenario", "nominal", "--terrain", "flat"];
        args.extend_from_slice(&["--controller", "pid", "--episodes", "2", "--out", s(out)]);
        args.extend_from_slice(extra);
        ok_in(manifest(), &args);
    };
    let (plain, file) = (dir.join("plain"), dir.join("file"));
    evaluate(&[], &plain);
    evaluate(&["--urdf", "assets/biped.urdf"], &file);
    assert_same_outputs(&plain, &file);

    // reproduce's walk on flat (unit 12, after the 12 optimiser runs), alone as a shard.
    let walk = |extra: &[&str], out: &Path| {
        let mut args = vec!["reproduce", "--preset", "quick", "--shard", "12/1000", "--out", s(out)];
        args.extend_from_slice(extra);
        ok_in(manifest(), &args);
        json(&out.join("units/walk-flat.shard-12-of-1000.json"))
    };
    let (plain_walk, file_walk) =
        (walk(&[], &dir.join("rplain")), walk(&["--urdf", "assets/biped.urdf"], &dir.join("rfile")));
    assert_eq!(plain_walk["outcome"], file_walk["outcome"], "reproduce's walk differs on the biped's file");
    assert!(plain_walk["experiment"]["settings"].get("robot").is_none());
    let biped = manifest().join("assets/biped.urdf");
    assert_eq!(file_walk["experiment"]["settings"]["robot"], serde_json::json!(s(&biped)));
    // Its evaluation half records the robot too.
    assert_eq!(file_walk["experiment"]["settings"]["evaluation"]["settings"]["robot"], serde_json::json!(s(&biped)));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shards_on_a_urdf_merge_from_another_folder_and_another_robot_is_refused_naming_both() {
    let root = scratch_dir("robot-shards");
    let (here, elsewhere) = (root.join("here"), root.join("elsewhere"));
    std::fs::create_dir_all(&elsewhere).unwrap();
    let urdf = biped_copy(&here, "robot/biped.urdf");
    let other = biped_copy(&here, "other/biped.urdf");
    let (whole, shards, merged) = (root.join("whole"), root.join("shards"), root.join("merged"));
    let quick = |out: &Path, extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["optimizers", "--preset", "quick", "--runs", "1", "--out"].map(String::from).to_vec();
        v.push(s(out).to_owned());
        v.extend(extra.iter().map(|e| e.to_string()));
        v
    };
    gaitlab(&quick(&whole, &[]), &[]);
    // The robot given relative to the shards' folder: the units record it absolute.
    for i in 0..2 {
        let shard = format!("{i}/2");
        let a = quick(&shards, &["--urdf", "robot/biped.urdf", "--shard", &shard]);
        ok_in(&here, &a.iter().map(String::as_str).collect::<Vec<_>>());
    }
    let unit = json(&shards.join("units/run-isma-000.shard-0-of-2.json"));
    assert_eq!(unit["experiment"]["settings"]["robot"], serde_json::json!(s(&urdf)), "{unit}");
    ok_in(&elsewhere, &["merge", s(&shards), "--out", s(&merged)]);
    assert_same_outputs(&whole, &merged);

    // --resume (or another shard) with another robot: refused, naming both, nothing run.
    let refused = |extra: &[&str], needles: &[&str]| {
        let a = quick(&shards, &[&["--resume"][..], extra].concat());
        refused_in(&here, &a.iter().map(String::as_str).collect::<Vec<_>>(), needles)
    };
    let line = refused(&[], &["holds units made with robot `", s(&urdf), "not with the shipped biped"]);
    assert!(line.contains("use another --out, or remove"), "{line}");
    refused(&["--urdf", s(&other)], &[s(&urdf), s(&other), "not with robot"]);
    // The same robot, named from another folder, resumes: every unit is skipped.
    let a = quick(&shards, &["--resume", "--urdf", s(&urdf)]);
    let out = ok_in(&elsewhere, &a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.contains("(6 finished ones skipped)"), "{out}");

    // Visuals that collide make another robot too, and the refusal says which.
    refused(&["--urdf", s(&urdf), "--visual-collision"], &["holds units made with robot", "visuals colliding"]);

    // A changed URDF is another robot: merge and --resume refuse it.
    let text = std::fs::read_to_string(&urdf).unwrap();
    std::fs::write(&urdf, format!("{text}<!-- edited -->\n")).unwrap();
    let remerged = root.join("remerged");
    refused_in(&elsewhere, &["merge", s(&shards), "--out", s(&remerged)], &[s(&urdf), "changed since they were made"]);
    refused(&["--urdf", s(&urdf)], &["holds units made with robot", s(&urdf), "sha256"]);
    // A URDF that is gone is named as the units' robot.
    std::fs::remove_file(&urdf).unwrap();
    refused_in(&elsewhere, &["merge", s(&shards), "--out", s(&remerged)], &[s(&urdf), "the robot the units in"]);
    assert!(!remerged.exists(), "a refused merge wrote outputs");
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn slurm_tasks_name_the_robot_by_its_absolute_path() {
    let dir = scratch_dir("robot-slurm");
    let biped = manifest().join("assets/biped.urdf");
    let packages = manifest().join("assets");
    let robot = ["--urdf", "assets/biped.urdf", "--package-dir", "assets", "--array-size", "2"];
    let evaluate =
        ["--preset", "quick", "--scenario", "nominal", "--terrain", "flat", "--controller", "pid", "--episodes", "20"];
    for (command, extra) in
        [("optimizers", &["--preset", "quick"][..]), ("reproduce", &["--preset", "quick"]), ("evaluate", &evaluate)]
    {
        let out = dir.join(command);
        let mut args = vec!["slurm", command];
        args.extend_from_slice(extra);
        args.extend_from_slice(&robot);
        args.extend_from_slice(&["--out", s(&out)]);
        ok_in(manifest(), &args);
        let script = std::fs::read_to_string(out.join(format!("slurm/{command}-array.sbatch"))).unwrap();
        let wanted = format!("--urdf {} --package-dir {}", s(&biped), s(&packages));
        assert!(script.contains(&wanted), "{command}: {script}");
    }
    // A folder of another robot's units is refused before any script is written.
    let shards = dir.join("shards");
    ok_in(manifest(), &["optimizers", "--preset", "quick", "--runs", "1", "--shard", "0/5", "--out", s(&shards)]);
    let args = ["slurm", "optimizers", "--preset", "quick", "--runs", "1", "--urdf", "assets/biped.urdf"];
    let line = refused_in(
        manifest(),
        &[&args[..], &["--array-size", "2", "--out", s(&shards)]].concat(),
        &["holds units made with the shipped biped", s(&biped)],
    );
    assert!(!shards.join("slurm").exists(), "{line}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn robots_the_walking_commands_cannot_walk_are_refused_in_one_line_before_any_work() {
    // Other names, orders, signs, extra joints (tests/robot_layout.rs) and sizes (the gait is
    // sized from the robot map) walk, and so does a robot without arms; one without six-joint
    // legs does not.
    zoo_fetched();
    let dir = scratch_dir("robot-refused");
    let out = dir.join("out");
    let o = s(&out);
    let weights = dir.join("w.json");
    let slurm = ["--array-size", "2", "--out", o];
    let commands: [Vec<&str>; 8] = [
        vec!["compare", "--terrain", "flat", "--out", o],
        vec!["train", "--controller", "pid", "--population", "2", "--iterations", "1", "--out", s(&weights)],
        vec!["optimizers", "--preset", "quick", "--out", o],
        vec!["evaluate", "--preset", "quick", "--out", o],
        vec!["reproduce", "--preset", "quick", "--out", o],
        [&["slurm", "optimizers", "--preset", "quick"][..], &slurm].concat(),
        [&["slurm", "reproduce", "--preset", "quick"][..], &slurm].concat(),
        [&["slurm", "evaluate", "--preset", "quick"][..], &slurm].concat(),
    ];
    for command in &commands {
        // Bolt's legs are three joints each: the refusal names the leg and its joints.
        refused_first(
            manifest(),
            &[&command[..], &["--robot", "bolt"]].concat(),
            &["Left leg", "fl_kfe", "3 actuated"],
        );
    }
    assert!(!out.exists() && !weights.exists(), "a refused command wrote something");
    // `gaitlab model` says the same before anyone tries, and that the G1, Talos (no mapped arms:
    // it walks with none) and a biped with longer shanks (another size) are taken.
    let model = ok_in(manifest(), &["model", "--robot", "bolt"]);
    assert!(model.contains("\nwalking: no: robot `bolt`"), "{model}");
    let long = dir.join("long.urdf");
    let mut text = std::fs::read_to_string(manifest().join("assets/biped.urdf")).unwrap();
    for joint in ["l_ankle_pitch", "r_ankle_pitch"] {
        let ankle = text.find(&format!(r#"<joint name="{joint}""#)).unwrap();
        let origin = ankle + text[ankle..].find(r#"<origin xyz="0 0 -0.11""#).unwrap();
        text = format!("{}{}{}", &text[..origin], r#"<origin xyz="0 0 -0.13""#, &text[origin + 23..]);
    }
    std::fs::write(&long, text).unwrap();
    for robot in [vec!["--robot", "g1"], vec!["--robot", "talos"], vec!["--urdf", s(&long)]] {
        let model = ok_in(manifest(), &[&["model"][..], &robot].concat());
        assert!(model.contains("\nwalking: the walking commands take it"), "{robot:?}: {model}");
    }
    // The benchmark functions have no robot.
    refused_in(manifest(), &["optimizers", "--benchmark", "--urdf", "assets/biped.urdf"], &["--benchmark", "--urdf"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn weights_are_the_robots_they_were_trained_for() {
    let dir = scratch_dir("robot-weights");
    let at = |n: &str| dir.join(n).to_str().unwrap().to_owned();
    // Another robot of the biped's layout: its torso 10 % heavier.
    let heavy = dir.join("heavy.urdf");
    let text = std::fs::read_to_string(manifest().join("assets/biped.urdf")).unwrap();
    let torso = text.find(r#"<link name="torso">"#).unwrap();
    let mass = torso + text[torso..].find(r#"<mass value=""#).unwrap() + r#"<mass value=""#.len();
    let end = mass + text[mass..].find('"').unwrap();
    let m: f64 = text[mass..end].parse().unwrap();
    std::fs::write(&heavy, format!("{}{}{}", &text[..mass], m * 1.1, &text[end..])).unwrap();
    let h = s(&heavy);
    // The shipped weights are the shipped biped's: refused on it, naming both and the remedy.
    let needles = [
        "weights `assets/weights/anffopid.json` were trained for the shipped biped (sha256 ",
        &format!("not for `{h}`"),
        &format!("`gaitlab train --urdf {h} --controller anffopid --out FILE`"),
    ];
    let flat = ["--terrain", "flat", "--out", &at("c.rrd")];
    refused_first(manifest(), &[&["compare", "--urdf", h][..], &flat].concat(), &needles);
    refused_first(manifest(), &["simulate", "--urdf", h, "--controller", "anffopid", "--out", &at("s.rrd")], &needles);
    refused_first(manifest(), &["evaluate", "--preset", "quick", "--urdf", h, "--out", &at("e")], &needles);
    // Its own weights (tiny trainings) run, and are refused on the shipped biped.
    let trained: Vec<String> = ["anffopid", "mciwo-nn"]
        .iter()
        .map(|c| {
            let out = at(&format!("{c}.json"));
            let args = ["train", "--controller", c, "--terrain", "flat", "--population", "2", "--iterations", "1"];
            ok_in(manifest(), &[&args[..], &["--duration", "0.3", "--urdf", h, "--out", &out]].concat());
            assert_eq!(json(Path::new(&out))["provenance"]["robot"], s(&std::path::absolute(&heavy).unwrap()));
            format!("{c}={out}")
        })
        .collect();
    let weights = ["--weights", &trained[0], "--weights", &trained[1]];
    let table = ok_in(manifest(), &[&["compare", "--urdf", h][..], &flat, &weights].concat());
    assert!(table.contains("anffopid") && table.contains("mciwo-nn"), "{table}");
    let biped_needles =
        [&format!("were trained for robot `{}`", s(&std::path::absolute(&heavy).unwrap()))[..], "not for `biped`"];
    refused_first(manifest(), &[&["compare"][..], &flat, &weights].concat(), &biped_needles);
    let pid = format!("pid={}", &trained[0][9..]);
    refused_first(
        manifest(),
        &[&["compare"][..], &flat, &["--weights", &pid]].concat(),
        &["`pid` is not one of the compared controllers"],
    );
    // `reproduce` takes them too: its Slurm tasks name them, and the shipped ones are refused.
    let out = at("slurm");
    let reproduce = ["reproduce", "--preset", "quick", "--urdf", h, "--array-size", "2", "--out", &out];
    refused_first(manifest(), &[&["slurm"][..], &reproduce].concat(), &needles);
    ok_in(manifest(), &[&["slurm"][..], &reproduce, &weights].concat());
    let script = std::fs::read_to_string(Path::new(&out).join("slurm/reproduce-array.sbatch")).unwrap();
    assert!(script.contains(&format!("--weights {} --weights {}", trained[0], trained[1])), "{script}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_joint_map_is_taken_by_the_walking_commands_and_a_bad_one_refused_in_one_line() {
    zoo_fetched();
    let dir = scratch_dir("robot-joint-map");
    let map = dir.join("icub.toml");
    ok_in(manifest(), &["model", "--robot", "icub", "--write-joint-map", s(&map)]);
    // The found map, given back, walks as the found one does.
    let with = ok_in(manifest(), &["simulate", "--robot", "icub", "--joint-map", s(&map), "--duration", "0.3"]);
    let without = ok_in(manifest(), &["simulate", "--robot", "icub", "--duration", "0.3"]);
    assert_eq!(with, without);
    // A joint the model does not have, or a joint given two roles, is refused before any work.
    let text = std::fs::read_to_string(&map).unwrap();
    let unknown = dir.join("unknown.toml");
    std::fs::write(&unknown, text.replace("\"l_knee\"", "\"l_kneee\"")).unwrap();
    let twice = dir.join("twice.toml");
    std::fs::write(&twice, text.replace("\"l_knee\"", "\"l_hip_pitch\"")).unwrap();
    let weights = dir.join("w.json");
    let train = vec!["train", "--controller", "pid", "--population", "2", "--iterations", "1", "--out", s(&weights)];
    for command in [vec!["simulate"], vec!["compare", "--terrain", "flat"], train] {
        refused_first(
            manifest(),
            &[&command[..], &["--robot", "icub", "--joint-map", s(&unknown)]].concat(),
            &["joint map", "no joint `l_kneee`"],
        );
        refused_first(
            manifest(),
            &[&command[..], &["--robot", "icub", "--joint-map", s(&twice)]].concat(),
            &["joint map", "l_hip_pitch"],
        );
    }
    assert!(!weights.exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_whole_study_runs_on_the_g1_with_its_own_weights() {
    // Small budgets: what is checked is that train, compare and evaluate take the G1 end to end
    // (its walks are sized for it, docs/robots.md), and refuse the biped's weights.
    zoo_fetched();
    let dir = scratch_dir("robot-g1-study");
    let (a, m) = (dir.join("a.json"), dir.join("m.json"));
    for (kind, file) in [("anffopid", &a), ("mciwo-nn", &m)] {
        let args = ["train", "--robot", "g1", "--controller", kind, "--population", "2", "--iterations", "1"];
        ok_in(manifest(), &[&args[..], &["--out", s(file)]].concat());
    }
    // A zoo robot is recorded by its name, not by the path of this machine's cache, so the
    // weights (and a batch's units) are the same robot on a machine whose cache is elsewhere.
    let file: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&a).unwrap()).unwrap();
    assert_eq!(file["provenance"]["zoo_robot"], "g1", "{}", file["provenance"]);
    assert!(file["provenance"].get("robot").is_none(), "a cache path is recorded: {}", file["provenance"]);
    assert_eq!(file["provenance"]["robot_sha256"].as_str().map(str::len), Some(16));
    let weights = ["--weights", &format!("anffopid={}", s(&a)), "--weights", &format!("mciwo-nn={}", s(&m))]
        .map(|x| x.to_owned());
    let weights: Vec<&str> = weights.iter().map(String::as_str).collect();
    let metrics = dir.join("compare.json");
    let compare = ["compare", "--robot", "g1", "--terrain", "flat", "--metrics", s(&metrics)];
    ok_in(manifest(), &[&compare[..], &weights, &["--out", s(&dir.join("c.rrd"))]].concat());
    let rows: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(rows.as_array().map(Vec::len), Some(2), "{rows}");
    let out = dir.join("ev");
    ok_in(
        manifest(),
        &[&["evaluate", "--robot", "g1", "--preset", "quick"][..], &weights, &["--out", s(&out)]].concat(),
    );
    assert!(out.join("evaluation.json").is_file());
    // The shipped weights are the biped's.
    refused_first(
        manifest(),
        &["compare", "--robot", "g1", "--terrain", "flat"],
        &["trained for the shipped biped", "`g1`"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_metrics_name_the_stairs_as_sized_for_the_robot() {
    // The built-in stairs are sized for the G1 (longer legs, longer feet); a terrain file is as
    // written, and off stairs the field is absent.
    zoo_fetched();
    let dir = scratch_dir("robot-stair-sizes");
    let metrics = |args: &[&str], name: &str| {
        let file = dir.join(name);
        ok_in(manifest(), &[&["simulate", "--duration", "0.2"][..], args, &["--metrics", s(&file)]].concat());
        json(&file)
    };
    let model = RobotSource { robot: Some("g1".to_owned()), ..Default::default() }.load().unwrap();
    for name in ["stairs-up", "stairs-down"] {
        let sized = load_terrain_for(Path::new(name), &model).unwrap().stairs.unwrap();
        let m = metrics(&["--robot", "g1", "--terrain", name], &format!("g1-{name}.json"));
        let st = &m["stairs"];
        assert_eq!(st["rise_m"].as_f64(), Some(sized.rise), "{name}: {m}");
        assert_eq!(st["tread_m"].as_f64(), Some(sized.tread), "{name}: {m}");
        assert_eq!(st["count"].as_u64(), Some(sized.count as u64), "{name}: {m}");
        assert_eq!(st["direction"].as_str(), Some(if name == "stairs-up" { "up" } else { "down" }));
        assert!(sized.rise > 0.03 && sized.tread > 0.2, "{name}: not the biped's {sized:?}");
        let biped = metrics(&["--terrain", name], &format!("biped-{name}.json"));
        assert_eq!(biped["stairs"]["rise_m"].as_f64(), Some(0.025), "{biped}");
    }
    assert!(metrics(&["--robot", "g1", "--terrain", "flat"], "flat.json").get("stairs").is_none());
    std::fs::remove_dir_all(&dir).ok();
}
