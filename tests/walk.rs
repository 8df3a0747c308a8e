//! The walks of the paper's three terrains complete, for the PID baseline with perturbed
//! initial poses and for the hand-set presets and shipped weights of both trained controllers.

use std::path::Path;

use gaitlab::app::inputs::{controller_params, effort_limits, load_model, load_terrain};
use gaitlab::app::simulate::plan_for;
use gaitlab::control::params::ControllerKind;
use gaitlab::model::Model;
use gaitlab::sim::{run_episode, EpisodeConfig, EpisodeMetrics};

const TERRAINS: [&str; 3] = ["flat", "stairs-up", "stairs-down"];

fn walk(model: &Model, terrain: &str, kind: ControllerKind, params: &[f64], seed: u64) -> EpisodeMetrics {
    let terrain = load_terrain(Path::new(terrain)).unwrap();
    let plan = plan_for(&terrain).unwrap();
    let mut c = kind.build(params, &effort_limits(model)).unwrap();
    run_episode(model, &terrain, &plan, c.as_mut(), &EpisodeConfig::default(), seed, None, None).unwrap()
}

fn assert_completes(m: &EpisodeMetrics) {
    assert!(
        !m.fell && m.route_completed && m.footsteps_completed == m.footsteps_planned,
        "{} on {} (seed {}): fell {:?}, {} of {} footsteps, route completed {}",
        m.controller,
        m.terrain,
        m.seed,
        m.fall_reason,
        m.footsteps_completed,
        m.footsteps_planned,
        m.route_completed
    );
}

#[test]
fn pid_walks_every_terrain_with_perturbed_starts() {
    let model = load_model(None).unwrap();
    let kind = ControllerKind::Pid;
    for terrain in TERRAINS {
        for seed in 0..=5 {
            let m = walk(&model, terrain, kind, &kind.preset(), seed);
            assert_completes(&m);
            // Measured: 0.74–0.94 of loaded steps (README); a drop below 0.7 is a regression.
            assert!(m.zmp_inside_fraction > 0.7, "{terrain} seed {seed}: ZMP inside {}", m.zmp_inside_fraction);
        }
    }
}

#[test]
fn hand_set_presets_walk_the_flat_route() {
    let model = load_model(None).unwrap();
    for kind in [ControllerKind::Anffopid, ControllerKind::MciwoNn] {
        assert_completes(&walk(&model, "flat", kind, &kind.preset(), 0));
    }
}

#[test]
fn shipped_weights_walk_every_terrain() {
    let model = load_model(None).unwrap();
    for kind in [ControllerKind::Anffopid, ControllerKind::MciwoNn] {
        let params = controller_params(kind, None).unwrap();
        for terrain in TERRAINS {
            assert_completes(&walk(&model, terrain, kind, &params, 0));
        }
    }
}

/// Largest relative difference between two metric records (every number; booleans, counts and
/// names must be equal).
fn max_relative_difference(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> f64 {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if x == y {
                0.0
            } else {
                (x - y).abs() / x.abs().max(y.abs())
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).map(|(x, y)| max_relative_difference(x, y, path)).fold(0.0, f64::max)
        }
        (Value::Object(x), Value::Object(y)) => {
            x.iter().map(|(k, v)| max_relative_difference(v, &y[k], &format!("{path}.{k}"))).fold(0.0, f64::max)
        }
        _ => {
            assert_eq!(a, b, "{path}");
            0.0
        }
    }
}

#[test]
fn shipped_anffopid_walks_the_same_with_the_exact_gl_sum() {
    // The sum-of-exponentials fractional operators (the default) against the exact 1024-term
    // GL sums: every metric of the three shipped walks agrees to 4 significant digits.
    use gaitlab::control::anffopid::Anffopid;
    use gaitlab::control::fractional::{GlMemory, GlMethod, DEFAULT_MEMORY};
    use gaitlab::control::gain::NonlinearGain;
    let model = load_model(None).unwrap();
    let params = controller_params(ControllerKind::Anffopid, None).unwrap();
    let mut worst: f64 = 0.0;
    for terrain_name in TERRAINS {
        let terrain = load_terrain(Path::new(terrain_name)).unwrap();
        let plan = plan_for(&terrain).unwrap();
        let metrics = |method| {
            let memory = GlMemory { samples: DEFAULT_MEMORY, method };
            let mut c = Anffopid::new(&params, &effort_limits(&model), NonlinearGain::default(), memory).unwrap();
            let m = run_episode(&model, &terrain, &plan, &mut c, &EpisodeConfig::default(), 0, None, None).unwrap();
            serde_json::to_value(m).unwrap()
        };
        let d = max_relative_difference(&metrics(GlMethod::Exact), &metrics(GlMethod::ExponentialSum), terrain_name);
        eprintln!("{terrain_name}: largest relative difference of a metric {d:e}");
        worst = worst.max(d);
    }
    assert!(worst < 5e-5, "a metric moved in its 4th significant digit: {worst:e}");
}
