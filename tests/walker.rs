//! The gait, terrains and plans sized for a robot from its map ([`gaitlab::robot::Walker`]):
//! the rule gives the biped's own numbers on the biped; on the zoo robots the stairs are sized
//! by the rule, the planner's numeric leg IK puts the soles where the plan says to 1e-9, the
//! torso follows the whole body's CoM, and a robot facing −x walks forward with its base turned.

mod common;

use common::zoo_fetched;
use gaitlab::app::inputs::{load_terrain_for, BIPED_URDF};
use gaitlab::app::RobotSource;
use gaitlab::gait::preview::PREVIEW_DT;
use gaitlab::gait::{GaitParams, Legs, Side};
use gaitlab::model::{Model, ModelOptions};
use gaitlab::robot::walker::{sized_gait, Walker};
use std::path::Path;

fn load(robot: &str) -> Model {
    RobotSource { robot: Some(robot.to_owned()), ..Default::default() }.load().unwrap()
}

#[test]
fn the_rule_gives_the_bipeds_numbers_on_the_biped() {
    let biped = Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap();
    let walker = Walker::find(&biped).unwrap();
    assert!(walker.scale.is_unit() && walker.legs.is_closed_form() && walker.unit_torques());
    assert_eq!(gaitlab::robot::walker::leg_gain_factor(&walker.torque_scale, walker.scale), 1.0);
    assert_eq!(walker.gait, GaitParams::default());
    // The formula itself, applied to the biped's legs at scale 1, is the shipped numbers.
    let rule = sized_gait(&Legs::biped(), 1.0);
    let d = GaitParams::default();
    for (name, a, b) in [
        ("step_length", rule.step_length, d.step_length),
        ("step_width", rule.step_width, d.step_width),
        ("step_height", rule.step_height, d.step_height),
        ("ascent_step_height", rule.ascent_step_height, d.ascent_step_height),
        ("step_duration", rule.step_duration, d.step_duration),
        ("stair_step_duration", rule.stair_step_duration, d.stair_step_duration),
        ("com_height", rule.com_height, d.com_height),
        ("nose_clearance", rule.nose_clearance, d.nose_clearance),
        ("descent_heel_gap", rule.descent_heel_gap, d.descent_heel_gap),
        ("stand_duration", rule.stand_duration, d.stand_duration),
    ] {
        assert!((a - b).abs() < 1e-12, "{name}: {a} vs {b}");
    }
    // Twice the legs: lengths double, times grow by √2.
    let twice = sized_gait(&Legs::biped(), 2.0);
    assert!((twice.step_length - 2.0 * d.step_length).abs() < 1e-12);
    assert!((twice.step_duration - 2f64.sqrt() * d.step_duration).abs() < 1e-12);
    // The biped's terrains are the shipped ones.
    let stairs = load_terrain_for(Path::new("stairs-up"), &biped).unwrap().stairs.unwrap();
    assert_eq!((stairs.rise, stairs.tread), (0.025, 0.14));
}

#[test]
fn the_damping_scale_is_one_on_the_biped_and_follows_the_joint_inertias_elsewhere() {
    let biped = Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap();
    assert_eq!(Walker::find(&biped).unwrap().damping_scale, [1.0; 18]);
    zoo_fetched();
    // Each paper joint's CRBA diagonal at the zero pose, the robot's over the biped's, ÷ √s ÷
    // the torque scale, × √g on the legs (g the leg gain factor, which multiplies their torque
    // scale: the damping ratio kept): computed here from the two mass matrices.
    let inertias = |model: &Model, walker: &Walker| -> Vec<f64> {
        let mut data = gaitlab::model::Data::new(model);
        let m = gaitlab::algorithm::crba(model, &mut data, &model.neutral_configuration());
        let b = model.base_nv();
        walker.layout.paper.iter().map(|p| p.map_or(f64::NAN, |p| m[(b + p.joint, b + p.joint)])).collect()
    };
    let reference = inertias(&biped, &Walker::find(&biped).unwrap());
    let g1 = load("g1");
    let walker = Walker::find(&g1).unwrap();
    let own = inertias(&g1, &walker);
    let biped_efforts =
        gaitlab::robot::JointLayout::of(&biped, &gaitlab::robot::RobotMap::find(&biped).unwrap()).efforts(&biped);
    let efforts = walker.layout.efforts(&g1);
    let ankle = |k: usize| efforts[k].unwrap() / biped_efforts[k].unwrap();
    let g = walker.scale.mass * walker.scale.length / ankle(4).min(ankle(10));
    assert!((g - 3.65).abs() < 0.01, "the G1's leg gain factor {g}");
    for k in 0..18 {
        let stiffened = if k < 12 { g.sqrt() } else { 1.0 };
        let expected = own[k] / reference[k] / walker.scale.time() / walker.torque_scale[k] * stiffened;
        let got = walker.damping_scale[k];
        assert!((got - expected).abs() <= 1e-12 * expected.abs(), "joint {k}: {got} vs {expected}");
        assert!(got.is_finite() && got > 0.0, "joint {k}: {got}");
    }
    // The G1's ankles: their effort grew far more than their inertia, so their damping is cut.
    for k in [4, 5, 10, 11] {
        assert!(walker.damping_scale[k] < 0.5, "ankle {k}: {}", walker.damping_scale[k]);
    }
}

#[test]
fn on_the_zoo_robots_the_stairs_are_sized_and_the_plans_hold_to_the_model() {
    zoo_fetched();
    for robot in ["g1", "icub"] {
        let model = load(robot);
        let walker = Walker::find(&model).unwrap();
        let s = walker.scale.length;
        assert!(s > 1.5, "{robot}: {s}");
        let g = walker.legs.geometry();
        for name in ["flat", "stairs-up", "stairs-down"] {
            let terrain = load_terrain_for(Path::new(name), &model).unwrap();
            if let Some(st) = &terrain.stairs {
                assert!(
                    st.rise <= 0.025 * s + 1e-12 && st.rise >= gaitlab::robot::MIN_SHRINK * 0.025 * s - 1e-12,
                    "{robot} {name}: rise {}",
                    st.rise
                );
                println!("{robot} {name}: rise {:.4} m, tread {:.4} m (s = {s:.3})", st.rise, st.tread);
                // Longer than the foot as the biped's, no longer than the biped's scaled by s.
                assert!(st.tread >= 0.14 / 0.127 * g.foot_length - 1e-12, "{robot} {name}: tread {}", st.tread);
                assert!(st.tread <= 0.14 * s + 1e-12, "{robot} {name}: tread {}", st.tread);
            }
            let plan = walker.plan(&model, &terrain).unwrap_or_else(|e| panic!("{robot} {name}: {e}"));
            let mut worst_sole: f64 = 0.0;
            let mut worst_com: f64 = 0.0;
            let rows = (plan.duration() / PREVIEW_DT) as usize;
            for i in (0..rows).step_by(7) {
                let sample = plan.sample(i as f64 * PREVIEW_DT);
                for (side, sole) in [(Side::Left, sample.left_foot), (Side::Right, sample.right_foot)] {
                    let o = side.leg_offset();
                    let q: [f64; 6] = sample.q_des[o..o + 6].try_into().unwrap();
                    let fk = walker.legs.fk(side, &sample.torso, &q);
                    worst_sole = worst_sole.max((fk.translation.vector - sole.translation.vector).norm());
                    worst_sole = worst_sole.max(fk.rotation.angle_to(&sole.rotation));
                }
                // Every leg joint inside its limits: the planner checks them on the plan's rows,
                // not on the iterates before (the iCub's stairs-up asks −0.773 rad of its
                // −0.733 rad ankle in the point-mass first guess, −0.715 in the plan).
                for (k, m) in walker.layout.paper.iter().enumerate().take(12) {
                    let Some(m) = m else { continue };
                    let (limits, q) = (&model.joints[m.joint].limits, m.sign * sample.q_des[k]);
                    assert!((limits.lower..=limits.upper).contains(&q), "{robot} {name}: joint {k} at {q}");
                }
                let com = walker.body_com(&model, &sample.torso, &sample.q_des);
                worst_com = worst_com.max((com - sample.com).xy().norm());
            }
            assert!(worst_sole < 1e-9, "{robot} {name}: sole {worst_sole}");
            // The whole body's CoM is the preview's, to the rounds' residual.
            assert!(worst_com < 5e-4, "{robot} {name}: CoM {worst_com}");
        }
    }
}

/// The descent dip is planned only where it is needed: the G1's, Talos's and the iCub's stairs
/// down, sized with it (the G1 at 0.86 of its scaled rise, Talos at the full one, the iCub at
/// 0.54), are out of the lead leg's reach without it, and their flat floors and stairs up plan
/// the same with or without (a gait with a dip of its own, here the smallest positive one,
/// which moves nothing, is planned as given: no fallback).
#[test]
fn the_descent_dip_is_what_lets_the_zoo_descents_plan() {
    zoo_fetched();
    for (robot, share) in [("g1", 0.857), ("talos", 1.0), ("icub", 0.54)] {
        let model = load(robot);
        let walker = Walker::find(&model).unwrap();
        assert_eq!(walker.gait.descent_dip, 0.0, "{robot}: no dip of its own");
        let plain =
            Walker { gait: GaitParams { descent_dip: f64::MIN_POSITIVE, ..walker.gait.clone() }, ..walker.clone() };
        for name in ["flat", "stairs-up", "stairs-down"] {
            let terrain = load_terrain_for(Path::new(name), &model).unwrap();
            let dipped = walker.plan(&model, &terrain);
            let undipped = plain.plan(&model, &terrain);
            if name == "stairs-down" {
                let st = terrain.stairs.as_ref().unwrap();
                let sized = st.rise / (0.025 * walker.scale.length);
                assert!((sized - share).abs() < 0.01, "{robot}: descent at {sized:.3} of its scaled rise");
                assert!(dipped.is_ok(), "{robot}: {:?}", dipped.err());
                let err = undipped.unwrap_err().to_string();
                assert!(err.contains("out of reach"), "{robot}: {err}");
            } else {
                let (a, b) = (dipped.unwrap(), undipped.unwrap());
                let t = 0.5 * a.duration();
                assert_eq!(a.sample(t).q_des, b.sample(t).q_des, "{robot} {name}");
            }
        }
    }
    // The biped's walker never plans with a dip: its descent reaches at the upper tread's height.
    let biped = Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap();
    let walker = Walker::find(&biped).unwrap();
    let terrain = load_terrain_for(Path::new("stairs-down"), &biped).unwrap();
    let plan = walker.plan(&biped, &terrain).unwrap();
    let shipped = gaitlab::gait::plan(&terrain, &GaitParams::default(), &Legs::biped()).unwrap();
    assert_eq!(plan.sample(3.3).q_des, shipped.sample(3.3).q_des);
}

/// Known limit: Romeo stands tall (its ankle pitches to −0.52 rad), so its rear leg spans
/// 0.2035 m at its crouch, less than the 0.207 m tread its 0.186 m foot needs: its stairs are
/// refused by the planner's reach check, in one line (docs/robots.md).
#[test]
fn romeos_stairs_are_refused_by_the_reach_check() {
    zoo_fetched();
    let model = load("romeo");
    let walker = Walker::find(&model).unwrap();
    for name in ["stairs-up", "stairs-down"] {
        let terrain = load_terrain_for(Path::new(name), &model).unwrap();
        let err = walker.plan(&model, &terrain).unwrap_err().to_string();
        assert!(
            err.contains("stair tread") && err.contains("rear leg spanning a tread") && !err.contains('\n'),
            "{err}"
        );
    }
}

#[test]
fn a_robot_facing_minus_x_walks_forward_with_its_base_turned() {
    zoo_fetched();
    let model = load("icub");
    let walker = Walker::find(&model).unwrap();
    let turn = walker.legs.turn();
    assert!((turn.angle() - std::f64::consts::PI).abs() < 1e-12);
    let terrain = load_terrain_for(Path::new("flat"), &model).unwrap();
    let plan = walker.plan(&model, &terrain).unwrap();
    let q = plan.initial_q();
    let base = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
    // The base is the torso turned a half turn; the route goes along +x.
    assert!(base.angle_to(&(plan.sample(0.0).torso.rotation * turn)) < 1e-12);
    let last = plan.footsteps().last().unwrap().pose.translation.x;
    assert!(last > 0.5 * terrain.route.end.x, "{last}");
}

/// The legs' torque factor by hand: m·s over the ankle pitch's limit ratio, × every leg joint's
/// scale and none of the arms' (the derivative terms' √g: the damping test above).
#[test]
fn the_legs_are_stiffened_until_the_ankle_pitch_has_similaritys_torque_scale() {
    let biped = Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap();
    let biped_efforts =
        gaitlab::robot::JointLayout::of(&biped, &gaitlab::robot::RobotMap::find(&biped).unwrap()).efforts(&biped);
    let model = load("g1");
    let walker = Walker::find(&model).unwrap();
    let efforts = walker.layout.efforts(&model);
    let ratio = |k: usize| efforts[k].unwrap() / biped_efforts[k].unwrap();
    let g = walker.scale.mass * walker.scale.length / ratio(4).min(ratio(10));
    assert!((g - 3.65).abs() < 0.01, "{g}");
    for k in 0..12 {
        assert!((walker.torque_scale[k] - g * ratio(k)).abs() < 1e-9 * g * ratio(k), "leg joint {k}");
    }
    for k in 12..18 {
        assert!((walker.torque_scale[k] - ratio(k)).abs() < 1e-12 * ratio(k), "arm joint {k}");
    }
    // Saturation at the true limits in the controllers' units.
    let limits = walker.controller_efforts(&model);
    for k in 0..18 {
        assert!((limits[k] * walker.torque_scale[k] - efforts[k].unwrap()).abs() < 1e-9, "joint {k}");
    }
}
