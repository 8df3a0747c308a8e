//! `gaitlab slurm` against a real scheduler: 4-task job arrays of `optimizers --preset quick`
//! and of a small `evaluate`, each with its merge job, on the one-node cluster of
//! `scripts/slurm-local.sh`, compared with one process. Uses a running cluster (`SLURM_CONF`, or the script's folder), else starts one and
//! stops it after. Without Slurm installed the test is skipped, except in CI (`CI=true`), where
//! that is a failure.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::{assert_same_outputs, gaitlab, scratch_dir};

const TASKS: usize = 4;

/// The cluster the test uses; stops it on drop if the test started it.
struct Cluster {
    conf: PathBuf,
    started: bool,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        if self.started {
            let _ = Command::new(script()).arg("stop").status();
        }
    }
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-local.sh")
}

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Whether `program` runs (is installed and on PATH).
fn runs(program: &str, arg: &str) -> bool {
    Command::new(program).arg(arg).output().is_ok()
}

/// `program ARGS` with the cluster's configuration, its stdout when it succeeds.
fn slurm_cmd(conf: &Path, program: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).env("SLURM_CONF", conf).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

fn idle(conf: &Path) -> bool {
    slurm_cmd(conf, "sinfo", &["-h", "-o", "%T"]).is_some_and(|s| s.lines().any(|l| l.trim() == "idle"))
}

/// A usable cluster, or `None` (skip) outside CI when Slurm is not installed or cannot start.
fn cluster() -> Option<Cluster> {
    let skip = |why: &str| {
        assert!(!in_ci(), "CI=true but {why}: install slurm-wlm and munge (.ci/run does)");
        eprintln!("note: skipping the Slurm test: {why}");
        None
    };
    if !runs("sbatch", "--version") {
        return skip("sbatch is not installed");
    }
    let dir = std::env::var("GAITLAB_SLURM_DIR").unwrap_or_else(|_| "/tmp/gaitlab-slurm".into());
    let conf = std::env::var("SLURM_CONF").map_or_else(|_| Path::new(&dir).join("slurm.conf"), PathBuf::from);
    if conf.is_file() && idle(&conf) {
        return Some(Cluster { conf, started: false });
    }
    let out = Command::new(script()).arg("start").env("GAITLAB_SLURM_DIR", &dir).output().unwrap();
    let conf = Path::new(&dir).join("slurm.conf");
    if !out.status.success() || !idle(&conf) {
        let text = String::from_utf8_lossy(&out.stderr).into_owned();
        return skip(&format!("scripts/slurm-local.sh start failed: {}", text.trim()));
    }
    Some(Cluster { conf, started: true })
}

/// `JobState` of a job (`PENDING`, `RUNNING`, `COMPLETED`, `FAILED`, …), as `scontrol` says.
fn job_state(conf: &Path, job: &str) -> String {
    let text = slurm_cmd(conf, "scontrol", &["show", "job", job]).unwrap_or_default();
    let state = text.split_whitespace().find_map(|w| w.strip_prefix("JobState="));
    state.unwrap_or("UNKNOWN").to_owned()
}

/// Submits `slurm <command> ARGS --array-size 4 --submit`, runs `<command> ARGS` here
/// meanwhile, waits for the merge job and compares the two folders; returns the array job id
/// and the Slurm folder.
fn on_slurm_and_here(cluster: &Cluster, command: &str, args: &[&str]) -> (String, PathBuf) {
    let (on_slurm, here) = (scratch_dir(&format!("slurm-{command}")), scratch_dir(&format!("slurm-{command}-ref")));
    let conf = cluster.conf.to_str().unwrap();
    let mut submit: Vec<String> = ["slurm", command].map(String::from).to_vec();
    submit.extend(args.iter().map(|a| a.to_string()));
    submit.extend(["--array-size", "4", "--cpus-per-task", "1", "--time", "00:10:00"].map(String::from));
    submit.extend(["--out".into(), on_slurm.to_str().unwrap().into(), "--submit".into()]);
    let out = gaitlab(&submit, &[("SLURM_CONF", conf)]);
    let line = out.lines().find_map(|l| l.strip_prefix("submitted: array job ")).unwrap_or_else(|| panic!("{out}"));
    let (array, merge) = line.split_once(", merge job ").unwrap_or_else(|| panic!("{line}"));
    let script = std::fs::read_to_string(on_slurm.join(format!("slurm/{command}-array.sbatch"))).unwrap();
    assert!(
        script.contains("#SBATCH --array=0-3") && script.contains("RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK"),
        "{script}"
    );

    // The reference, in this process's machine share, while the array runs.
    let mut reference: Vec<String> = [command].map(String::from).to_vec();
    reference.extend(args.iter().map(|a| a.to_string()));
    reference.extend(["--out".into(), here.to_str().unwrap().into()]);
    gaitlab(&reference, &[]);

    let t0 = Instant::now();
    let final_state = loop {
        let state = job_state(&cluster.conf, merge);
        if !["PENDING", "RUNNING", "CONFIGURING", "COMPLETING"].contains(&state.as_str()) {
            break state;
        }
        assert!(t0.elapsed() < Duration::from_secs(600), "merge job {merge} still {state} after 600 s");
        std::thread::sleep(Duration::from_millis(500));
    };
    let logs = on_slurm.join("slurm/logs");
    let log_text = || {
        let mut s = String::new();
        for e in std::fs::read_dir(&logs).unwrap() {
            let p = e.unwrap().path();
            s += &format!("--- {}\n{}\n", p.display(), std::fs::read_to_string(&p).unwrap_or_default());
        }
        s
    };
    assert_eq!(final_state, "COMPLETED", "merge job {merge} (array {array}): {}", log_text());
    for task in 0..TASKS {
        assert_eq!(job_state(&cluster.conf, &format!("{array}_{task}")), "COMPLETED", "task {task}: {}", log_text());
    }
    assert_same_outputs(&here, &on_slurm);
    std::fs::remove_dir_all(here).ok();
    (array.to_owned(), on_slurm)
}

/// One test for both commands: the test that starts the cluster stops it when it ends.
#[test]
fn job_arrays_and_their_merge_jobs_give_the_one_process_results() {
    let Some(cluster) = cluster() else { return };
    let (array, dir) = on_slurm_and_here(&cluster, "optimizers", &["--preset", "quick"]);
    let unit = std::fs::read_to_string(dir.join("units/run-isma-001.shard-1-of-4.json")).unwrap();
    assert!(unit.contains("\"threads\": 1") && unit.contains(&format!("\"slurm_job\": \"{array}_1\"")), "{unit}");
    std::fs::remove_dir_all(dir).ok();

    // 6 units (2 blocks × 3 controllers) over 4 tasks.
    let evaluate = ["--preset", "quick", "--scenario", "nominal", "--terrain", "flat", "--episodes", "20"];
    let (array, dir) = on_slurm_and_here(&cluster, "evaluate", &evaluate);
    let unit = std::fs::read_to_string(dir.join("units/ep-nominal-flat-pid-001.shard-3-of-4.json")).unwrap();
    assert!(unit.contains(&format!("\"slurm_job\": \"{array}_3\"")), "{unit}");
    let script = std::fs::read_to_string(dir.join("slurm/evaluate-array.sbatch")).unwrap();
    assert!(
        script.contains(
            "evaluate --preset quick --terrain flat --scenario nominal --episodes 20 --seed 1000 --plant real"
        ),
        "{script}"
    );
    std::fs::remove_dir_all(dir).ok();
}
