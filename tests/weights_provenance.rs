//! Weights provenance that cannot drift (issue 25): every shipped weights file's fingerprint is
//! the one the current code computes for the setting it names, a freshly trained file matches,
//! and a file that does not match makes `simulate` warn in one line and still run.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use gaitlab::app::weights_check::{check, FingerprintCheck, FINGERPRINT_KEY, REGENERATE_SHIPPED};
use gaitlab::control::params::ParamFile;

fn shipped_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/weights");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_weights_file_was_trained_on_the_current_code() {
    let files = shipped_files();
    assert!(files.len() >= 10, "{files:?}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mismatches: Vec<String> = files
        .iter()
        .filter_map(|p| {
            let name = p.strip_prefix(root).unwrap().display().to_string();
            let c = check(&name, &ParamFile::load(p).unwrap());
            assert_eq!(c.regenerate, REGENERATE_SHIPPED, "{name}");
            (!c.matches()).then(|| format!("{name}: {}", c.status()))
        })
        .collect();
    assert!(
        mismatches.is_empty(),
        "{} of {} shipped weights files do not match the current code; regenerate them with `{REGENERATE_SHIPPED}`:\n{}",
        mismatches.len(),
        files.len(),
        mismatches.join("\n")
    );
}

/// Trains a tiny ANFFOPID (4 × 1 evaluations of 50 ms on the flat floor) into `dir`.
fn train_tiny(dir: &Path) -> PathBuf {
    let out = dir.join("tiny.json");
    let args: Vec<String> = [
        "train",
        "--controller",
        "anffopid",
        "--terrain",
        "flat",
        "--population",
        "4",
        "--iterations",
        "1",
        "--duration",
        "0.05",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect();
    common::gaitlab(&args, &[]);
    out
}

fn simulate(weights: &Path) -> (String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["simulate", "--controller", "anffopid", "--duration", "0.05", "--weights"])
        .arg(weights)
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "simulate failed: {stdout}{stderr}");
    (stdout.into_owned(), stderr.into_owned())
}

#[test]
fn a_freshly_trained_file_matches_and_a_tampered_one_warns_once_and_still_runs() {
    let dir = common::scratch_dir("weights-provenance");
    let fresh = train_tiny(&dir);
    let file = ParamFile::load(&fresh).unwrap();
    let c = check(&fresh.display().to_string(), &file);
    assert_eq!(c.check, FingerprintCheck::Matches, "{c:?}");
    assert_eq!(c.warning(), None);
    // Matching weights: silent.
    let (stdout, stderr) = simulate(&fresh);
    assert!(stdout.contains("RMS"), "{stdout}");
    assert!(!stderr.contains("warning"), "{stderr}");

    // Another plan recorded: one warning line naming the file, what differs and the command.
    let mut tampered = file.clone();
    tampered.provenance.extra.get_mut(FINGERPRINT_KEY).unwrap()["plans"] = serde_json::json!("0".repeat(64));
    let path = dir.join("tampered.json");
    tampered.save(&path).unwrap();
    let c = check(&path.display().to_string(), &tampered);
    assert_eq!(c.check, FingerprintCheck::Differs(vec!["plans"]));
    let (stdout, stderr) = simulate(&path);
    assert!(stdout.contains("RMS"), "the episode still runs: {stdout}");
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.contains("warning")).collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    let w = warnings[0];
    assert!(w.starts_with(&format!("warning: weights {}", path.display())), "{w}");
    assert!(w.contains("differs in plans;"), "{w}");
    assert!(w.contains("regenerate with `") && w.contains("gaitlab train --controller anffopid"), "{w}");

    // No fingerprint at all: said so.
    let mut old = file;
    old.provenance.extra.remove(FINGERPRINT_KEY);
    assert_eq!(check("old.json", &old).check, FingerprintCheck::NotRecorded);
    std::fs::remove_dir_all(&dir).ok();
}
