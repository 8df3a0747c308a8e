//! The stabiliser against a push, with the joint controllers unchanged.

use std::path::Path;

use gaitlab::app::inputs::{effort_limits, load_model, load_terrain};
use gaitlab::app::simulate::plan_for;
use gaitlab::control::params::ControllerKind;
use gaitlab::sim::{Episode, EpisodeConfig, EpisodeMetrics, Push};

fn pushed(balance: bool, force_y: f64) -> EpisodeMetrics {
    let model = load_model(None).unwrap();
    let terrain = load_terrain(Path::new("flat")).unwrap();
    let plan = plan_for(&terrain, &model).unwrap();
    let kind = ControllerKind::Pid;
    let mut c = kind.build(&kind.preset(), &effort_limits(&model)).unwrap();
    let push = Push { start_s: 0.3, duration_s: 0.1, force: [0.0, force_y, 0.0] };
    let config = EpisodeConfig { duration: Some(1.0), balance, push: Some(push), ..Default::default() };
    Episode::new(&model, &terrain, &plan, &config).unwrap().run(c.as_mut(), None, &mut (), None).unwrap()
}

/// A 15 N sideways push on the torso for 0.1 s while standing (PID preset, real plant): without
/// the stabiliser the robot survives by rolling onto its soles' edges (the support degenerates
/// to a line, so the ZMP is outside on ≈ 9 % of loaded steps); with it the ZMP stays inside.
#[test]
fn the_stabiliser_keeps_the_zmp_inside_after_a_lateral_push() {
    let off = pushed(false, 15.0);
    let on = pushed(true, 15.0);
    assert!(!off.fell && !on.fell, "off fell {:?}, on fell {:?}", off.fall_reason, on.fall_reason);
    assert!(off.zmp_inside_fraction < 0.95, "unstabilised: ZMP inside {}", off.zmp_inside_fraction);
    assert!(on.zmp_inside_fraction > 0.99, "stabilised: ZMP inside {}", on.zmp_inside_fraction);
    assert!(on.min_zmp_margin_m > 0.0, "stabilised: min margin {}", on.min_zmp_margin_m);
    // A push the unstabilised robot shrugs off leaves it fully inside too: the test's push is
    // the one that matters.
    assert!(pushed(false, 8.0).zmp_inside_fraction > 0.99);
}
