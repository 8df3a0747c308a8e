//! `gaitlab slurm`: a batch command as a Slurm job array (task `i` computes shard `i/N` of the
//! units, with `--resume`, so a requeued or rerun task skips what is done) and a merge job that
//! runs when every task has succeeded (`--dependency=afterok`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use super::evaluate::EvaluateOptions;
use super::evaluate_units::{anchored, EvaluatePlan};
use super::inputs::PlantChoice;
use super::optimizer_runs::OptimizerRuns;
use super::optimizers::Preset;
use super::output::{check_writable_dir, count};
use super::reproduce_units::ReproducePlan;
use super::robot::{check_same_robot, RobotSource};
use super::train::CODE_VERSION;
use crate::batch::{Experiment, Plan, Shard, Store};

/// The largest `--cpus-per-task` taken: beyond any node's CPU count (each CPU becomes a
/// rayon thread of the task).
pub const MAX_CPUS_PER_TASK: usize = 4096;

/// The command a job array runs.
#[derive(Clone, Debug)]
pub enum SlurmJob {
    /// `gaitlab optimizers --preset P [--runs R] --seed S [robot]`.
    Optimizers {
        /// Size preset.
        preset: Preset,
        /// Runs per optimiser, overriding the preset's.
        runs: Option<usize>,
        /// First seed.
        seed: u64,
        /// The robot.
        robot: RobotSource,
    },
    /// `gaitlab reproduce --preset P --seed S --plant K --balance B [robot]`.
    Reproduce {
        /// Size preset.
        preset: Preset,
        /// First seed.
        seed: u64,
        /// Plant and stabiliser.
        plant: PlantChoice,
        /// The robot.
        robot: RobotSource,
        /// Weights files by contestant (`--weights C=FILE`).
        weights: Vec<(String, PathBuf)>,
    },
    /// `gaitlab evaluate [its options]` (its `out`, `sink` and `batch` are not used: the
    /// tasks write into [`SlurmOptions::out`]).
    Evaluate(Box<EvaluateOptions>),
}

/// Options of `gaitlab slurm`.
#[derive(Clone, Debug)]
pub struct SlurmOptions {
    /// What to run.
    pub job: SlurmJob,
    /// Output folder of the command (on a file system every node sees); the scripts and logs
    /// go to `out/slurm/`.
    pub out: PathBuf,
    /// Tasks of the array, one shard each.
    pub array_size: usize,
    /// `--partition`, if any (else the cluster's default).
    pub partition: Option<String>,
    /// `--time` limit of each task, `[D-]HH:MM:SS` (else the partition's default).
    pub time: Option<String>,
    /// CPUs of each task: its rayon threads.
    pub cpus_per_task: usize,
    /// Submit with `sbatch` instead of printing the command.
    pub submit: bool,
}

/// What `gaitlab slurm` wrote (and submitted).
#[derive(Clone, Debug)]
pub struct SlurmScripts {
    /// The job array's script.
    pub array: PathBuf,
    /// The merge job's script.
    pub merge: PathBuf,
    /// A script submitting both.
    pub submit: PathBuf,
    /// (array job id, merge job id) when submitted.
    pub jobs: Option<(String, String)>,
}

/// Checks the options and the output folder, writes the scripts to `out/slurm/`, and prints the
/// submit command or submits. Nothing is written unless every check passes.
pub fn slurm(o: &SlurmOptions) -> Result<SlurmScripts> {
    if o.array_size == 0 {
        bail!("--array-size must be at least 1");
    }
    if o.cpus_per_task == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    if o.cpus_per_task > MAX_CPUS_PER_TASK {
        bail!("--cpus-per-task {}: at most {MAX_CPUS_PER_TASK} (more than any node has)", o.cpus_per_task);
    }
    if o.submit {
        // sbatch retries an unreadable configuration for a minute before it says so.
        if let Some(conf) = std::env::var_os("SLURM_CONF").filter(|c| !Path::new(c).is_file()) {
            bail!("SLURM_CONF `{}` is not a file: cannot submit", Path::new(&conf).display());
        }
    }
    if let Some(t) = &o.time {
        time_limit_seconds(t)?;
    }
    if let Some(p) = &o.partition {
        let ok = !p.is_empty() && p.bytes().all(|b| b.is_ascii_alphanumeric() || b"_-.,".contains(&b));
        if !ok {
            bail!("--partition `{p}`: expected a partition name (letters, digits, `_-.,`)");
        }
    }
    // Every check before any work or file: the array size against the units, and the folder
    // (the tasks would refuse one of another experiment; say so now, not in N log files).
    let check = |units: usize, experiment: &Experiment| -> Result<PathBuf> {
        if o.array_size > units {
            bail!(
                "--array-size {} exceeds the {} of `{experiment}`: use at most {}",
                o.array_size,
                count(units as u64, "unit"),
                count(units as u64, "task")
            );
        }
        let out = std::path::absolute(&o.out).with_context(|| format!("cannot resolve `{}`", o.out.display()))?;
        // `a/../b` is `b`: the scripts name the folder itself, not the way there.
        let out = without_dot_dots(&out);
        // `#SBATCH --output=` cannot quote: the log folder's path must be one word.
        if out.to_string_lossy().chars().any(char::is_whitespace) {
            bail!("--out `{}`: Slurm's #SBATCH lines cannot hold a path with spaces", out.display());
        }
        check_writable_dir(&out)?;
        let store = Store::create(&out)?;
        let found = store.scan()?.into_iter().next().map(|h| h.experiment);
        check_same_robot(store.dir(), found.as_ref(), experiment)?;
        store.finished(experiment, CODE_VERSION)?;
        Ok(out)
    };
    // Each unit's seconds on one core, for the per-task estimate.
    let (name, args, experiment, out, unit_seconds): (&str, Vec<String>, Experiment, PathBuf, Vec<f64>) = match &o.job {
        SlurmJob::Optimizers { preset, runs, seed, robot } => {
            let (preset, runs, seed) = (*preset, *runs, *seed);
            let plan = OptimizerRuns::new("optimizers", preset, runs, seed, PlantChoice::default(), robot)?;
            let out = check(plan.units().len(), plan.experiment())?;
            let mut args = vec!["optimizers".to_owned(), "--preset".into(), preset.name().into()];
            if let Some(r) = runs {
                args.extend(["--runs".into(), r.to_string()]);
            }
            args.extend(["--seed".into(), seed.to_string()]);
            // Its files absolute: the tasks run elsewhere.
            args.extend(robot.args());
            ("optimizers", args, plan.experiment().clone(), out, plan.unit_seconds())
        }
        SlurmJob::Reproduce { preset, seed, plant, robot, weights } => {
            let (preset, seed, plant) = (*preset, *seed, *plant);
            let plan = ReproducePlan::new(preset, seed, None, plant, robot, weights)?;
            let out = check(plan.units().len(), plan.experiment())?;
            let balance = if plant.balance { "on" } else { "off" };
            let args = [
                "reproduce",
                "--preset",
                preset.name(),
                "--seed",
                &seed.to_string(),
                "--plant",
                plant.plant.name(),
                "--balance",
                balance,
            ]
            .map(String::from)
            .to_vec();
            // The files absolute, as the plan records them: the tasks run elsewhere.
            let weights = weights.iter().flat_map(|(c, p)| {
                [
                    "--weights".to_owned(),
                    format!("{c}={}", std::path::absolute(p).unwrap_or_else(|_| p.clone()).display()),
                ]
            });
            let args = [args, robot.args(), weights.collect()].concat();
            let seconds = plan.unit_seconds()?;
            ("reproduce", args, plan.experiment().clone(), out, seconds)
        }
        SlurmJob::Evaluate(e) => {
            let plan = EvaluatePlan::new("evaluate", e)?;
            let out = check(plan.units().len(), plan.experiment())?;
            let seconds = plan.unit_seconds()?;
            // Files as absolute paths: the tasks and a later `bash submit.sh` run elsewhere.
            ("evaluate", anchored(e)?.args(), plan.experiment().clone(), out, seconds)
        }
    };
    let units = unit_seconds.len();
    let exe = std::env::current_exe().context("cannot find the gaitlab binary to run on the nodes")?;

    let dir = out.join("slurm");
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).with_context(|| format!("cannot create `{}`", logs.display()))?;
    let array = dir.join(format!("{name}-array.sbatch"));
    let merge = dir.join(format!("{name}-merge.sbatch"));
    let submit = dir.join("submit.sh");
    let mut task = args.iter().map(|a| quote(a)).collect::<Vec<_>>().join(" ");
    write!(task, " --out {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --resume", quote_path(&out), o.array_size)?;
    let header = |job: &str, log: &str| {
        let mut h = format!(
            "#!/bin/bash\n# Written by `gaitlab slurm` for `{experiment}` ({CODE_VERSION}).\n#SBATCH --job-name={job}\n\
             #SBATCH --cpus-per-task={}\n#SBATCH --output={}\n",
            o.cpus_per_task,
            logs.join(log).display()
        );
        if let Some(p) = &o.partition {
            let _ = writeln!(h, "#SBATCH --partition={p}");
        }
        if let Some(t) = &o.time {
            let _ = writeln!(h, "#SBATCH --time={t}");
        }
        h
    };
    let threads = "set -euo pipefail\n# Results do not depend on the thread count; the task's CPUs are its threads.\n\
                   export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n";
    let array_text = format!(
        "{}#SBATCH --array=0-{}\n{threads}exec {} {task}\n",
        header(&format!("gaitlab-{name}"), &format!("{name}-%A_%a.out")),
        o.array_size - 1,
        quote_path(&exe)
    );
    let merge_text = format!(
        "{}{threads}exec {} merge {}\n",
        header(&format!("gaitlab-{name}-merge"), &format!("{name}-merge-%j.out")),
        quote_path(&exe),
        quote_path(&out)
    );
    let submit_text = format!(
        "#!/bin/bash\n# Submits the array, then the merge to run when every task succeeded.\nset -euo pipefail\n\
         array=$(sbatch --parsable {})\narray=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes {})\n\
         echo \"submitted: array job $array, merge job ${{merge%%;*}}\"\n",
        quote_path(&array),
        quote_path(&merge)
    );
    for (path, text) in [(&array, &array_text), (&merge, &merge_text), (&submit, &submit_text)] {
        std::fs::write(path, text).with_context(|| format!("cannot write `{}`", path.display()))?;
    }

    let per_task = units.div_ceil(o.array_size);
    let task_seconds = (0..o.array_size)
        .map(|index| Shard { index, count: o.array_size }.select(&unit_seconds).into_iter().sum::<f64>())
        .fold(0.0, f64::max)
        / o.cpus_per_task as f64;
    println!(
        "{} of `{experiment}` on {} of {}: ≤ {} per task, about {} for the busiest task at this machine's \
         speed (the whole array takes that long when every task runs at once)",
        count(units as u64, "unit"),
        count(o.array_size as u64, "task"),
        count(o.cpus_per_task as u64, "CPU"),
        count(per_task as u64, "unit"),
        clock(task_seconds)
    );
    if let Some(t) = &o.time {
        if time_limit_seconds(t)? < task_seconds.ceil() as u64 {
            println!("note: --time {t} is below that estimate; a task stopped by it keeps its finished units, and rerunning the array resumes it");
        }
    }
    println!("wrote {}, {} and {}", array.display(), merge.display(), submit.display());
    let jobs = if o.submit {
        let array_id = sbatch(&[&array.to_string_lossy()])?;
        let dependency = format!("--dependency=afterok:{array_id}");
        let merge_id = sbatch(&[&dependency, "--kill-on-invalid-dep=yes", &merge.to_string_lossy()])?;
        println!("submitted: array job {array_id}, merge job {merge_id}");
        println!("follow with `squeue -j {array_id},{merge_id}`; logs in {}", logs.display());
        Some((array_id, merge_id))
    } else {
        println!("submit with: bash {}", quote_path(&submit));
        None
    };
    Ok(SlurmScripts { array, merge, submit, jobs })
}

/// `path` with its `..` components applied to what precedes them (lexically: `std::path::absolute`
/// keeps them, and a symbolic link before one is taken as the folder it names).
fn without_dot_dots(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// Runs `sbatch --parsable ARGS` and returns the job id.
fn sbatch(args: &[&str]) -> Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .context("cannot run `sbatch` (is Slurm installed and on PATH?)")?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        bail!("sbatch failed: {}", stderr.lines().find(|l| !l.trim().is_empty()).unwrap_or("no message"));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout.trim().split(';').next().unwrap_or_default().to_owned();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        bail!("sbatch printed `{}`, not a job id", stdout.trim());
    }
    Ok(id)
}

/// Seconds of a Slurm time limit `[D-]HH:MM:SS` (hours of any length, minutes and seconds of
/// two digits below 60, more than zero in all).
pub fn time_limit_seconds(t: &str) -> Result<u64> {
    let bad = || anyhow::anyhow!("--time `{t}`: expected HH:MM:SS or D-HH:MM:SS, e.g. 02:00:00");
    let (days, hms) = match t.split_once('-') {
        Some((d, rest)) => (digits(d).ok_or_else(bad)?, rest),
        None => (0, t),
    };
    let parts: Vec<&str> = hms.split(':').collect();
    let [h, m, s] = parts[..] else { return Err(bad()) };
    let (h, m, s) = (digits(h).ok_or_else(bad)?, digits(m).ok_or_else(bad)?, digits(s).ok_or_else(bad)?);
    if parts[1].len() != 2 || parts[2].len() != 2 || m >= 60 || s >= 60 {
        return Err(bad());
    }
    let total = ((days * 24 + h) * 60 + m) * 60 + s;
    if total == 0 {
        bail!("--time `{t}`: a task needs more than no time");
    }
    Ok(total)
}

/// A non-empty string of ASCII digits as a number (no sign, no spaces).
fn digits(s: &str) -> Option<u64> {
    (!s.is_empty() && s.len() <= 9 && s.bytes().all(|b| b.is_ascii_digit())).then(|| s.parse().ok()).flatten()
}

/// `HH:MM:SS` of a duration, rounded up to the second.
fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).ceil() as u64;
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// `s` quoted for bash.
fn quote(s: &str) -> String {
    if !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b"-_./=:,".contains(&b)) {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn quote_path(p: &Path) -> String {
    quote(&p.to_string_lossy())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_dots_are_applied_lexically() {
        assert_eq!(without_dot_dots(Path::new("/tmp/a b/../sev")), Path::new("/tmp/sev"));
        assert_eq!(without_dot_dots(Path::new("/x/./y/../../z")), Path::new("/z"));
        assert_eq!(without_dot_dots(Path::new("/..")), Path::new("/"));
    }

    #[test]
    fn time_limits_in_slurms_format() {
        assert_eq!(time_limit_seconds("02:00:00").unwrap(), 7200);
        assert_eq!(time_limit_seconds("100:30:05").unwrap(), 361_805);
        assert_eq!(time_limit_seconds("1-00:00:01").unwrap(), 86_401);
        for bad in [
            "",
            "1h",
            "60",
            "1:2:3",
            "00:60:00",
            "00:00:60",
            "-1:00:00",
            "a-01:00:00",
            "01:00",
            "00:00:00",
            "1:00:00:00",
        ] {
            assert!(time_limit_seconds(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn arguments_are_quoted_for_bash() {
        assert_eq!(quote("--preset"), "--preset");
        assert_eq!(quote("/data/my runs"), "'/data/my runs'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(clock(3661.2), "01:01:02");
    }
}
