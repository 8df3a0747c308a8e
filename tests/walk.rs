//! The walks of the paper's three terrains complete, for the PID baseline with perturbed
//! initial poses and for the hand-set presets and shipped weights of both trained controllers.

use std::path::Path;

use gaitlab::app::inputs::{controller_params, effort_limits, load_model, load_terrain};
use gaitlab::app::simulate::plan_for;
use gaitlab::control::params::ControllerKind;
use gaitlab::model::Model;
use gaitlab::sim::{run_episode, EpisodeConfig, EpisodeMetrics};

const TERRAINS: [&str; 3] = ["flat", "stairs-up", "stairs-down"];

fn walk(model: &Model, terrain: &str, kind: ControllerKind, params: &[f64], seed: Option<u64>) -> EpisodeMetrics {
    let terrain = load_terrain(Path::new(terrain)).unwrap();
    let plan = plan_for(&terrain).unwrap();
    let mut c = kind.build(params, &effort_limits(model)).unwrap();
    run_episode(model, &terrain, &plan, c.as_mut(), &EpisodeConfig::default(), seed, None, None).unwrap()
}

fn assert_completes(m: &EpisodeMetrics) {
    assert!(
        !m.fell && m.route_completed && m.footsteps_completed == m.footsteps_planned,
        "{} on {} (seed {:?}): fell {:?}, {} of {} footsteps, route completed {}",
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
        for seed in std::iter::once(None).chain((1..=5).map(Some)) {
            let m = walk(&model, terrain, kind, &kind.preset(), seed);
            assert_completes(&m);
            // Measured: 0.74–0.94 of loaded steps (README); a drop below 0.7 is a regression.
            assert!(m.zmp_inside_fraction > 0.7, "{terrain} seed {seed:?}: ZMP inside {}", m.zmp_inside_fraction);
        }
    }
}

#[test]
fn hand_set_presets_walk_the_flat_route() {
    let model = load_model(None).unwrap();
    for kind in [ControllerKind::Anffopid, ControllerKind::MciwoNn] {
        assert_completes(&walk(&model, "flat", kind, &kind.preset(), None));
    }
}

#[test]
fn shipped_weights_walk_every_terrain() {
    let model = load_model(None).unwrap();
    for kind in [ControllerKind::Anffopid, ControllerKind::MciwoNn] {
        let params = controller_params(kind, None).unwrap();
        for terrain in TERRAINS {
            assert_completes(&walk(&model, terrain, kind, &params, None));
        }
    }
}

#[test]
fn the_anffopid_preset_with_a_fractional_derivative_falls_on_flat_ground() {
    // Why the preset's μ is 1 (control::anffopid::PRESET_MU): D^μ with μ < 1 remembers a
    // second of past errors and lags the swing phase's error changes.
    let model = load_model(None).unwrap();
    let kind = ControllerKind::Anffopid;
    let mut params = kind.preset();
    let mu = params.len() - 1;
    for order in [0.9, 0.95] {
        params[mu] = order;
        let m = walk(&model, "flat", kind, &params, None);
        assert!(m.fell, "μ = {order}: {} of {} footsteps, no fall", m.footsteps_completed, m.footsteps_planned);
    }
}
