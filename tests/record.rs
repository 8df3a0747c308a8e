//! Round trip of a synthetic recording through Rerun's decoder and CLI.

mod common;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use gaitlab::record::{read_back, LinkShape, Recorder, Sink};
use gaitlab::terrain::TerrainBox;
use nalgebra::{Isometry3, Vector3};

const ROOTS: [&str; 2] = ["anffopid", "mciwo_nn"];
const LINKS: [&str; 2] = ["torso", "l_shank"];
const JOINTS: [&str; 2] = ["l_hip_pitch", "l_knee"];

fn out(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    dir.join(name)
}

/// Torque of joint `j` of controller `c` at frame `i` (not round in binary, so bit checks bite).
fn torque(c: usize, j: usize, i: usize) -> f64 {
    (0.1 * i as f64 + c as f64).sin() * (1.0 + j as f64) / 3.0
}

fn write_synthetic(path: &Path, with_blueprint: bool) {
    let mut rec = Recorder::new(Sink::File(path.to_owned()), "gaitlab test", "synthetic").unwrap();
    let boxes: Vec<_> = (0..3)
        .map(|k| {
            TerrainBox::axis_aligned(
                Vector3::new(0.16 * k as f64, 0.0, 0.015 * k as f64),
                Vector3::new(0.08, 0.3, 0.015 * (k + 1) as f64),
            )
        })
        .collect();
    rec.terrain(&boxes).unwrap();
    rec.reference_line(&[Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.6, 0.0, 0.0)]).unwrap();
    let shapes = vec![
        vec![LinkShape::Cuboid {
            local: Isometry3::translation(0.0, 0.0, 0.1),
            half_extents: Vector3::new(0.05, 0.08, 0.11),
        }],
        vec![
            LinkShape::Cylinder { local: Isometry3::translation(0.0, 0.0, -0.055), radius: 0.02, half_length: 0.055 },
            LinkShape::Sphere { local: Isometry3::identity(), radius: 0.025 },
        ],
    ];
    for (c, root) in ROOTS.iter().enumerate() {
        let mut ep = rec.episode(root, &LINKS, &shapes, &JOINTS).unwrap();
        let y = 0.05 * c as f64;
        for i in 0..100 {
            let t = 0.01 * i as f64;
            let x = 0.3 * t;
            let poses = [Isometry3::translation(x, y, 0.3), Isometry3::translation(x, y + 0.05, 0.12)];
            let poly = [
                Vector3::new(x - 0.06, y - 0.04, 0.0),
                Vector3::new(x + 0.06, y - 0.04, 0.0),
                Vector3::new(x + 0.06, y + 0.04, 0.0),
                Vector3::new(x - 0.06, y + 0.04, 0.0),
            ];
            let zmp = Vector3::new(x + 0.01, y, 0.0);
            ep.frame(t, &poses, &Vector3::new(x, y, 0.25), (i % 20 != 0).then_some(&zmp), &zmp, &poly).unwrap();
            let tau = [torque(c, 0, i), torque(c, 1, i)];
            ep.joints(t, &[0.01, -0.02], &tau).unwrap();
            ep.scalars(t, "schedule/firing", &["rule a", "rule b"], &[0.5 + 0.1 * c as f64, 0.5 - 0.1 * c as f64])
                .unwrap();
            if i % 25 == 0 {
                ep.foot_marker(t, &Vector3::new(x, y + 0.05, 0.0)).unwrap();
            }
        }
        ep.metrics_markdown(&format!("| metric | value |\n|---|---|\n| controller | {root} |\n| falls | 0 |")).unwrap();
        ep.finish().unwrap();
    }
    rec.optimizer_curve("isma", &[3.0, 2.0, 1.5, 1.2]).unwrap();
    rec.optimizer_curve("pso", &[3.0, 2.5, 2.2, 2.0]).unwrap();
    rec.torque_distributions(&[("isma", &[0.5, 0.7, 1.2, -0.4]), ("pso", &[0.9, 1.7, 2.2, -1.4])]).unwrap();
    if with_blueprint {
        rec.send_blueprint(&ROOTS, &JOINTS, true).unwrap();
    }
    rec.finish().unwrap();
}

#[test]
fn synthetic_recording_reads_back_bit_for_bit() {
    let path = out("synthetic.rrd");
    write_synthetic(&path, true);
    let back = read_back(&path).unwrap();
    // This file sends its layout last, after the episodes.
    assert!(back.has_blueprint && !back.blueprint_before_data);
    for entity in [
        "world/terrain",
        "world/reference_line",
        "anffopid/robot/torso",
        "mciwo_nn/robot/l_shank/shapes/1",
        "anffopid/feet/markers",
        "anffopid/zmp/x",
        "mciwo_nn/joints/l_knee/error",
        "mciwo_nn/metrics",
        "optimizers/isma/best_cost",
        "optimizers/pso/torque",
        "top/mciwo_nn/feet",
    ] {
        assert!(back.entity_paths.contains(entity), "{entity} missing from {:?}", back.entity_paths);
    }
    for (c, root) in ROOTS.iter().enumerate() {
        let samples = back.scalars(&format!("{root}/joints/l_knee/torque"));
        assert_eq!(samples.len(), 100);
        for (i, (t_ns, v)) in samples.iter().enumerate() {
            assert_eq!(*t_ns, (1e9 * 0.01 * i as f64).round() as i64);
            assert_eq!(v.to_bits(), torque(c, 1, i).to_bits(), "{root} sample {i}");
        }
    }
    // Flight frames (every 20th) have no ZMP, so Fig. 16's series skips them; each row holds
    // the ZMP's x and the polygon's x bounds.
    let zmp_x = back.scalar_rows("mciwo_nn/zmp/x");
    assert_eq!(zmp_x.len(), 95);
    let (t_ns, row) = &zmp_x[0];
    let x = 0.3 * (*t_ns as f64 * 1e-9);
    assert!(
        (row[0] - (x + 0.01)).abs() < 1e-12
            && (row[1] - (x - 0.06)).abs() < 1e-12
            && (row[2] - (x + 0.06)).abs() < 1e-12,
        "{row:?}"
    );
    assert!(back.scalar_rows("anffopid/joints/l_knee/error").iter().all(|(_, r)| r == &[-0.02]));
    assert_eq!(back.scalars("optimizers/isma/best_cost").iter().map(|s| s.1).collect::<Vec<_>>(), [3.0, 2.0, 1.5, 1.2]);
}

#[test]
#[ignore = "known: rerun 0.36.3's rrd footer (chunk manifest) differs between runs; the chunk data before it is identical"]
fn same_inputs_give_identical_bytes() {
    let (a, b) = (out("det_a.rrd"), out("det_b.rrd"));
    write_synthetic(&a, false);
    write_synthetic(&b, false);
    assert!(std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(), "recording data differs between runs");
}

#[test]
fn unwritable_path_fails_at_creation_naming_it() {
    let under_file = out("plain_file");
    std::fs::write(&under_file, b"x").unwrap();
    for path in [PathBuf::from("/proc/x/y.rrd"), under_file.join("y.rrd")] {
        let err = Recorder::new(Sink::File(path.clone()), "gaitlab", "x").err().expect("must fail");
        assert!(err.to_string().contains(&*path.to_string_lossy()), "{err}");
        let err = Sink::File(path.clone()).check().unwrap_err();
        assert!(err.to_string().contains(&*path.to_string_lossy()), "{err}");
    }
}

#[test]
#[should_panic(expected = "CI is set")]
fn in_ci_a_missing_cli_fails_the_test_instead_of_skipping_it() {
    common::run_cli("gaitlab-no-such-cli", &[OsStr::new("rrd")], true);
}

#[test]
fn outside_ci_a_missing_cli_is_skipped() {
    assert!(common::run_cli("gaitlab-no-such-cli", &[OsStr::new("rrd")], false).is_none());
}

#[test]
fn rerun_cli_verifies_the_file() {
    let path = out("verify.rrd");
    write_synthetic(&path, true);
    if let Some(o) = common::rerun_cli(&[OsStr::new("rrd"), OsStr::new("verify"), path.as_os_str()]) {
        assert!(
            o.status.success(),
            "rerun rrd verify: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

#[test]
#[ignore = "benchmark: cargo test --release -- --ignored --nocapture"]
fn bench_frame_and_joints() {
    let path = out("bench.rrd");
    let mut rec = Recorder::new(Sink::File(path), "gaitlab bench", "bench").unwrap();
    let names: Vec<String> = (0..19).map(|i| format!("link{i}")).collect();
    let links: Vec<&str> = names.iter().map(String::as_str).collect();
    let jn: Vec<String> = (0..18).map(|i| format!("j{i}")).collect();
    let joints: Vec<&str> = jn.iter().map(String::as_str).collect();
    let shapes = vec![Vec::new(); 19];
    let mut ep = rec.episode("anffopid", &links, &shapes, &joints).unwrap();
    let poses = vec![Isometry3::translation(0.1, 0.2, 0.3); 19];
    let poly = [Vector3::zeros(), Vector3::x(), Vector3::y()];
    let n = 20_000;
    let start = std::time::Instant::now();
    for i in 0..n {
        let t = 0.001 * i as f64;
        ep.frame(t, &poses, &Vector3::zeros(), Some(&Vector3::zeros()), &Vector3::zeros(), &poly).unwrap();
    }
    let frame_us = start.elapsed().as_secs_f64() * 1e6 / n as f64;
    let v = [0.1; 18];
    let start = std::time::Instant::now();
    for i in 0..n {
        ep.joints(20.0 + 0.001 * i as f64, &v, &v).unwrap();
    }
    let joints_us = start.elapsed().as_secs_f64() * 1e6 / n as f64;
    ep.finish().unwrap();
    rec.finish().unwrap();
    println!("frame (19 links): {frame_us:.2} µs/call, joints (18 joints): {joints_us:.2} µs/call (incl. periodic bulk sends)");
}

#[test]
fn sinks_are_checked_before_use() {
    // A listening socket is all `--connect` needs up front; a closed port is refused.
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let url = format!("rerun+http://127.0.0.1:{}/proxy", listener.local_addr().unwrap().port());
    Sink::Connect(Some(url.clone())).check().unwrap();
    drop(listener);
    let err = Sink::Connect(Some(url.clone())).check().unwrap_err().to_string();
    assert!(err.contains("cannot reach a Rerun viewer") && err.contains(&url), "{err}");
    let err = Sink::Connect(Some("rerun+http://[::1/proxy".into())).check().unwrap_err().to_string();
    assert!(err.contains("not a viewer URL"), "{err}");
    Sink::File(out("check.rrd")).check().unwrap();
    assert!(!out("check.rrd").exists(), "the check must not leave a file behind");
    assert!(Sink::File(PathBuf::from("/proc/x/y.rrd")).check().is_err());
}
