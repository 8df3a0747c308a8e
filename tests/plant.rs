//! The plant on its own: contacts, standing, resting.

use gaitlab::app::inputs::{effort_limits, load_model, load_terrain};
use gaitlab::contact::ContactParams;
use gaitlab::control::params::ControllerKind;
use gaitlab::control::ControlInput;
use gaitlab::gait::{plan, GaitParams, Legs};
use gaitlab::model::{Model, ModelOptions};
use gaitlab::sim::plant::{base_tilt, FEET};
use gaitlab::sim::Plant;
use nalgebra::DVector;
use std::path::Path;

const BOX_URDF: &str = r#"<robot name="box"><link name="box">
  <inertial><mass value="1.0"/><inertia ixx="0.00104" iyy="0.00104" ixy="0" ixz="0" iyz="0" izz="0.00167"/></inertial>
  <collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
</link></robot>"#;

#[test]
fn a_dropped_box_comes_to_rest_at_the_right_height() {
    let model = Model::from_urdf_str(BOX_URDF, &ModelOptions::default()).unwrap();
    let terrain = load_terrain(Path::new("flat")).unwrap();
    let params = ContactParams::default();
    let mut plant = Plant::new(&model, &terrain, params, 1e-3, &["box"]).unwrap();
    let mut q = model.neutral_configuration();
    q[2] = 0.10; // bottom face 7.5 cm above the floor
    let mut state = plant.state_at(q);
    for _ in 0..3000 {
        plant.step(&mut state, &[]);
    }
    // Four corner contacts share the weight: static sink m g / (4 k).
    let expected = 0.025 - 9.81 / (4.0 * params.stiffness);
    assert!((state.q[2] - expected).abs() < 2e-4, "rest height {} vs {expected}", state.q[2]);
    assert!(state.v.norm() < 1e-3, "still moving: {}", state.v.norm());
    assert!(base_tilt(&state.q) < 1e-3);
}

/// Holds the plan's initial pose with the PID preset for `seconds`, starting `dx`, `dz` away
/// from the plan's start; returns (max sink, torso drift, final tilt, min torso height change).
fn stand(terrain_name: &str, dx: f64, dz: f64, seconds: f64) -> (f64, f64, f64, f64) {
    let model = load_model(None).unwrap();
    let terrain = load_terrain(Path::new(terrain_name)).unwrap();
    let gait = plan(&terrain, &GaitParams::default(), &Legs::biped()).unwrap();
    let mut q = DVector::from_row_slice(&gait.initial_q());
    q[0] += dx;
    q[2] += dz;
    let q0 = q.clone();
    let kind = ControllerKind::Pid;
    let mut ctl = kind.build(&kind.preset(), &effort_limits(&model)).unwrap();
    let mut plant = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &FEET).unwrap();
    let mut state = plant.state_at(q);
    let q_des: Vec<f64> = q0.as_slice()[7..].to_vec();
    let zeros = vec![0.0; 18];
    let mut tau = vec![0.0; 18];
    let mut sink: f64 = 0.0;
    let mut lowest: f64 = 0.0;
    for _ in 0..(seconds * 1000.0) as usize {
        let input = ControlInput {
            d_scale: &[],
            t: state.t,
            dt: 1e-3,
            q: &state.q.as_slice()[7..],
            v: &state.v.as_slice()[6..],
            q_des: &q_des,
            v_des: &zeros,
        };
        ctl.torques(&input, &mut tau);
        plant.step(&mut state, &tau);
        sink = plant.contacts().iter().map(|c| c.depth).fold(sink, f64::max);
        lowest = lowest.min(state.q[2] - q0[2]);
        assert!(plant.non_foot_touch(&state.q).is_none());
    }
    let drift = ((state.q[0] - q0[0]).powi(2) + (state.q[1] - q0[1]).powi(2)).sqrt();
    (sink, drift, base_tilt(&state.q), lowest)
}

#[test]
fn the_robot_stands_five_seconds_on_flat_ground() {
    let (sink, drift, tilt, lowest) = stand("flat", 0.0, 0.0, 5.0);
    assert!(sink < 3e-3, "feet sink {sink} m");
    assert!(drift < 5e-3, "torso drifted {drift} m");
    assert!(tilt < 0.05, "torso tilted {tilt} rad");
    assert!(lowest > -0.02, "torso sagged {lowest} m");
}

#[test]
fn the_robot_stands_five_seconds_on_a_stair_tread() {
    let terrain = load_terrain(Path::new("stairs-up")).unwrap();
    let tread = terrain.stairs.as_ref().unwrap().tread(2).unwrap();
    // The plan starts with both soles centred at x = 0 on the floor.
    let (sink, drift, tilt, lowest) = stand("stairs-up", tread.x_mid(), tread.z, 5.0);
    assert!(sink < 3e-3, "feet sink {sink} m");
    assert!(drift < 5e-3, "torso drifted {drift} m");
    assert!(tilt < 0.05, "torso tilted {tilt} rad");
    assert!(lowest > -0.02, "torso sagged {lowest} m");
}

/// A push changes linear momentum by exactly its impulse: a free box high above the floor (no
/// contact), pushed for 0.1 s, gains `ι` of horizontal momentum. The biped, whose joints flop
/// under the same push, gains it to within the drift of a multibody's momentum under
/// semi-implicit Euler (the momentum is updated at `q_k` and measured at `q_{k+1}`): 1 %.
#[test]
fn a_push_in_free_flight_changes_momentum_by_its_impulse() {
    use gaitlab::algorithm::momentum;
    use gaitlab::model::Data;
    let terrain = load_terrain(Path::new("flat")).unwrap();
    let impulse = nalgebra::Vector3::new(0.9, -0.6, 0.0);
    let pushed = |model: &Model, feet: &[&str]| {
        let mut plant = Plant::new(model, &terrain, ContactParams::default(), 1e-3, feet).unwrap();
        let mut q = model.neutral_configuration();
        q[2] = 5.0;
        let mut state = plant.state_at(q);
        let tau = vec![0.0; model.njoints()];
        // 0.1 s of ι/0.1 s from step 20 on.
        for k in 0..200 {
            plant.set_push((20..120).contains(&k).then(|| impulse / 0.1));
            plant.step(&mut state, &tau);
        }
        assert!(plant.contacts().is_empty());
        momentum(model, &mut Data::new(model), &state.q, &state.v).linear
    };
    let block = Model::from_urdf_str(BOX_URDF, &ModelOptions::default()).unwrap();
    let h = pushed(&block, &["box"]);
    // Gravity acts along z only; the horizontal momentum is the push's.
    assert!((h.xy() - impulse.xy()).norm() < 1e-12, "{h}");
    let biped = load_model(None).unwrap();
    let h = pushed(&biped, &FEET);
    assert!((h.xy() - impulse.xy()).norm() < 0.01 * impulse.norm(), "{h}");
}
