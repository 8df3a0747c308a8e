//! Integration tests of the controllers part: parameter files, saturation, reset, timing.

use std::path::PathBuf;
use std::time::Instant;

use gaitlab::control::params::{ControllerKind, ParamError, ParamFile, Provenance};
use gaitlab::control::{ControlInput, Controller, NUM_JOINTS};

const EFFORT: [f64; NUM_JOINTS] = [4.1; NUM_JOINTS];

fn temp_file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-ctrl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A smooth pseudo-gait: desired and actual joint trajectories that differ by up to ~0.15 rad.
fn run(c: &mut dyn Controller, steps: usize, amplitude: f64) -> Vec<[f64; NUM_JOINTS]> {
    let h = 1e-3;
    (0..steps)
        .map(|n| {
            let t = n as f64 * h;
            let q_des: [f64; NUM_JOINTS] = std::array::from_fn(|i| 0.3 * (6.0 * t + i as f64).sin());
            let v_des: [f64; NUM_JOINTS] = std::array::from_fn(|i| 1.8 * (6.0 * t + i as f64).cos());
            let q: [f64; NUM_JOINTS] = std::array::from_fn(|i| q_des[i] - amplitude * (9.0 * t + 0.5 * i as f64).sin());
            let v = [0.0; NUM_JOINTS];
            let mut tau = [0.0; NUM_JOINTS];
            c.torques(&ControlInput { d_scale: &[], t, dt: h, q: &q, v: &v, q_des: &q_des, v_des: &v_des }, &mut tau);
            tau
        })
        .collect()
}

#[test]
fn params_round_trip_through_the_file() {
    for kind in ControllerKind::ALL {
        let mut values = kind.preset();
        values[0] += 0.123_456_789_012_345_6; // a value that needs all 17 digits
        let mut provenance = Provenance {
            optimiser: Some("isma".into()),
            seed: Some(7),
            budget: Some(3000),
            cost: Some(0.4213),
            code_version: Some("v0.1.0-3-gabc".into()),
            command: Some("gaitlab train --controller anffopid".into()),
            ..Default::default()
        };
        provenance.extra.insert("terrain".into(), serde_json::json!("flat"));
        let file = ParamFile { controller: kind, values, provenance };
        let path = temp_file(&format!("{}.json", kind.name()));
        file.save(&path).unwrap();
        let back = ParamFile::load_expecting(&path, kind).unwrap();
        assert_eq!(back, file);
        // the loaded vector builds a controller whose params are the same numbers
        kind.build(&back.values, &EFFORT).unwrap();
    }
}

fn load_err(name: &str, json: &str) -> String {
    let path = temp_file(name);
    std::fs::write(&path, json).unwrap();
    let err = ParamFile::load_expecting(&path, ControllerKind::Pid).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains(name), "message does not name the file: {msg}");
    msg
}

#[test]
fn bad_files_are_rejected_with_the_right_message() {
    let ones = |n: usize| vec!["1.0"; n].join(",");
    let msg = load_err("malformed.json", "{ \"controller\": \"pid\", ");
    assert!(msg.contains("malformed JSON"), "{msg}");
    let msg = load_err(
        "unknown-key.json",
        &format!(r#"{{"controller":"pid","param_count":36,"values":[{}],"gains":1}}"#, ones(36)),
    );
    assert!(msg.contains("unknown field `gains`"), "{msg}");
    let msg =
        load_err("kind.json", &format!(r#"{{"controller":"mciwo-nn","param_count":462,"values":[{}]}}"#, ones(462)));
    assert!(msg.contains("holds `mciwo-nn` parameters, expected `pid`"), "{msg}");
    let msg = load_err("short.json", &format!(r#"{{"controller":"pid","param_count":35,"values":[{}]}}"#, ones(35)));
    assert!(msg.contains("`pid` needs 36 values, found 35"), "{msg}");
    let msg = load_err("count.json", &format!(r#"{{"controller":"pid","param_count":37,"values":[{}]}}"#, ones(36)));
    assert!(msg.contains("needs 37 values, found 36"), "{msg}");
    let msg =
        load_err("null.json", &format!(r#"{{"controller":"pid","param_count":36,"values":[{},null]}}"#, ones(35)));
    assert!(msg.contains("value 35 is not a finite number"), "{msg}");
    let msg =
        load_err("huge.json", &format!(r#"{{"controller":"pid","param_count":36,"values":[{},1e999]}}"#, ones(35)));
    assert!(msg.contains("malformed JSON") && msg.contains("out of range"), "{msg}");
    let missing = temp_file("missing.json");
    let err = ParamFile::load(&missing).unwrap_err();
    assert!(matches!(err, ParamError::Io { .. }) && err.to_string().contains("missing.json"));
}

#[test]
fn saving_non_finite_values_is_refused() {
    let mut values = ControllerKind::Pid.preset();
    values[4] = f64::NAN;
    let file = ParamFile { controller: ControllerKind::Pid, values, provenance: Provenance::default() };
    let path = temp_file("nan.json");
    let msg = file.save(&path).unwrap_err().to_string();
    assert!(msg.contains("value 4 is not a finite number") && msg.contains("nan.json"), "{msg}");
}

#[test]
fn saturation_is_respected_by_every_controller() {
    let mut effort = EFFORT;
    effort[3] = 2.0; // a weaker knee
    for kind in ControllerKind::ALL {
        let mut c = kind.build(&kind.preset(), &effort).unwrap();
        let mut hit = [false; NUM_JOINTS];
        for tau in run(c.as_mut(), 300, 1.5) {
            for i in 0..NUM_JOINTS {
                assert!(tau[i].abs() <= effort[i], "{} joint {i}: {}", kind.name(), tau[i]);
                hit[i] |= tau[i].abs() == effort[i];
            }
        }
        assert!(hit.iter().all(|h| *h), "{}: some joint never saturated: {hit:?}", kind.name());
    }
}

#[test]
fn reset_gives_the_same_output_as_a_fresh_controller() {
    for kind in ControllerKind::ALL {
        let mut fresh = kind.build(&kind.preset(), &EFFORT).unwrap();
        let want = run(fresh.as_mut(), 500, 0.1);
        let mut used = kind.build(&kind.preset(), &EFFORT).unwrap();
        let before = run(used.as_mut(), 700, 0.05);
        assert_ne!(before[..500], want[..], "{}: the history should matter", kind.name());
        used.reset();
        assert_eq!(run(used.as_mut(), 500, 0.1), want, "{}", kind.name());
    }
}

#[test]
fn arms_get_the_same_pd_from_every_controller() {
    let outputs: Vec<_> =
        ControllerKind::ALL.iter().map(|k| run(k.build(&k.preset(), &EFFORT).unwrap().as_mut(), 50, 0.1)).collect();
    for o in &outputs[1..] {
        for (a, b) in o.iter().zip(&outputs[0]) {
            assert_eq!(a[12..], b[12..]);
        }
    }
}

/// `cargo test --release --test controllers -- --ignored --nocapture timing`
#[test]
#[ignore]
fn timing_per_step() {
    for kind in ControllerKind::ALL {
        let mut c = kind.build(&kind.preset(), &EFFORT).unwrap();
        let h = 1e-3;
        let steps = 200_000;
        let q_des: Vec<[f64; NUM_JOINTS]> =
            (0..1000).map(|n| std::array::from_fn(|i| 0.1 * (n as f64 * 0.01 + i as f64).sin())).collect();
        let (q, v, v_des) = ([0.0; NUM_JOINTS], [0.0; NUM_JOINTS], [0.0; NUM_JOINTS]);
        let mut tau = [0.0; NUM_JOINTS];
        let mut checksum = 0.0;
        let start = Instant::now();
        for n in 0..steps {
            let input = ControlInput {
                d_scale: &[],
                t: n as f64 * h,
                dt: h,
                q: &q,
                v: &v,
                q_des: &q_des[n % 1000],
                v_des: &v_des,
            };
            c.torques(&input, &mut tau);
            checksum += tau[3];
        }
        let us = start.elapsed().as_secs_f64() * 1e6 / steps as f64;
        println!("{:>9}: {us:.3} µs/step (checksum {checksum:.3})", kind.name());
    }
}
