//! Recordings as a reviewer gets them: read back with Rerun's own decoder, checked against the
//! metrics file, valid for `rerun rrd verify`, and still valid after Ctrl-C.

mod common;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use gaitlab::app::{simulate, SimulateOptions, Sink};
use gaitlab::record::read_back;
use gaitlab::sim::EpisodeMetrics;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-rec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `rerun rrd verify` on `path` (see [`common::rerun_cli`] for when it is skipped).
fn verify_if_possible(path: &Path) {
    if let Some(out) = common::rerun_cli(&[OsStr::new("rrd"), OsStr::new("verify"), path.as_os_str()]) {
        let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && text.contains("verified without error"), "rerun rrd verify: {text}");
    }
}

#[test]
fn a_recording_reads_back_and_matches_its_metrics() {
    let (rrd, json) = (temp("walk.rrd"), temp("walk.json"));
    simulate(&SimulateOptions {
        terrain: "flat".into(),
        controller: "anffopid".into(),
        duration: Some(3.0),
        metrics: Some(json.clone()),
        sink: Some(Sink::File(rrd.clone())),
        ..Default::default()
    })
    .unwrap();
    let m: EpisodeMetrics = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let back = read_back(&rrd).unwrap();
    assert!(back.has_blueprint && back.blueprint_before_data, "the layout must come first");
    for e in [
        "world/terrain",
        "world/reference_line",
        "anffopid/robot/torso",
        "anffopid/robot/l_foot",
        "anffopid/feet/markers",
        "anffopid/zmp/measured",
        "anffopid/support_polygon",
        "anffopid/com",
        "anffopid/metrics",
    ] {
        assert!(back.entity_paths.contains(e), "missing {e}: {:?}", back.entity_paths);
    }
    // Joint signals at 50 Hz: 150 samples of 3 s; their peak cannot exceed the episode's.
    let tau_rows = (m.sim_steps / gaitlab::app::simulate::RECORD_EVERY) as usize;
    let mut peak: f64 = 0.0;
    for j in ["l_hip_pitch", "l_knee", "r_knee", "l_ankle_roll"] {
        let tau = back.scalars(&format!("anffopid/joints/{j}/torque"));
        assert_eq!(tau.len(), tau_rows, "{j}");
        peak = tau.iter().fold(peak, |p, (_, v)| p.max(v.abs()));
    }
    assert!(peak <= m.peak_torque_nm && peak > 0.5 * m.peak_torque_nm, "{peak} vs {}", m.peak_torque_nm);
    // The RMS of the logged knee error is the metric's, subsampled.
    let err = back.scalars("anffopid/joints/l_knee/error");
    let rms = (err.iter().map(|(_, e)| e * e).sum::<f64>() / err.len() as f64).sqrt();
    assert!(
        (rms - m.rms_joint_error_rad[3]).abs() < 0.1 * m.rms_joint_error_rad[3],
        "{rms} vs {}",
        m.rms_joint_error_rad[3]
    );
    // Gain schedule: 36 firing strengths summing to 1 in every row, 4 groups' gains.
    let firing = back.scalar_rows("anffopid/schedule/firing");
    assert_eq!(firing.len(), tau_rows, "one row per logged frame");
    for (t, w) in &firing {
        assert_eq!(w.len(), 36);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-6, "firing strengths at {t} sum to {}", w.iter().sum::<f64>());
    }
    for gain in ["kp", "ki", "kd"] {
        let rows = back.scalar_rows(&format!("anffopid/schedule/gains/{gain}"));
        assert!(rows.len() == tau_rows && rows.iter().all(|(_, g)| g.len() == 4), "{gain}");
    }
    verify_if_possible(&rrd);
}

#[test]
fn ctrl_c_leaves_a_valid_recording() {
    let (rrd, json) = (temp("interrupted.rrd"), temp("interrupted.json"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["simulate", "--terrain", "flat", "--duration", "600", "--out"])
        .arg(&rrd)
        .arg("--metrics")
        .arg(&json)
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "Ctrl-C must stop the command with status 130: {status:?}");
    let m: EpisodeMetrics = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(m.interrupted && m.sim_time_s < 600.0, "the metrics must say the episode was cut");
    let back = read_back(&rrd).unwrap();
    let knee = back.scalars("pid/joints/l_knee/torque");
    assert!(knee.len() > 100, "only {} samples survived", knee.len());
    let full = (600_000 / gaitlab::app::simulate::RECORD_EVERY) as usize;
    assert!(knee.len() < full, "the run was not interrupted ({} of {full} samples)", knee.len());
    verify_if_possible(&rrd);
}

#[test]
fn same_seed_same_metrics_and_recording() {
    let record = |name: &str| {
        let (rrd, json) = (temp(&format!("{name}.rrd")), temp(&format!("{name}.json")));
        simulate(&SimulateOptions {
            terrain: "stairs-up".into(),
            controller: "anffopid".into(),
            duration: Some(6.0),
            seed: Some(2),
            metrics: Some(json.clone()),
            sink: Some(Sink::File(rrd.clone())),
            ..Default::default()
        })
        .unwrap();
        (rrd, std::fs::read_to_string(json).unwrap())
    };
    let ((a, metrics_a), (b, metrics_b)) = (record("same_a"), record("same_b"));
    assert_eq!(metrics_a, metrics_b, "metrics differ bit for bit");
    let (ra, rb) = (read_back(&a).unwrap(), read_back(&b).unwrap());
    assert_eq!(ra.entity_paths, rb.entity_paths);
    for entity in &ra.entity_paths {
        assert_eq!(ra.scalar_rows(entity), rb.scalar_rows(entity), "{entity}");
    }
    // All of the content, transforms included, as Rerun itself compares it.
    if let Some(out) = common::rerun_cli(&[OsStr::new("rrd"), OsStr::new("compare"), a.as_os_str(), b.as_os_str()]) {
        assert!(out.status.success(), "rerun rrd compare: {}", String::from_utf8_lossy(&out.stderr));
    }
}
