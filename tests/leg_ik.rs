//! The numeric leg IK ([`gaitlab::gait::LegChain`]) on every zoo robot with legs and on the
//! shipped biped: random leg poses within the joint limits, sent through the model's own forward
//! kinematics, come back to the same sole pose to 1e-9; the refusals are named.

use gaitlab::algorithm::forward_kinematics;
use gaitlab::app::RobotSource;
use gaitlab::gait::{IkError, LegChain};
use gaitlab::model::{Data, Model};
use gaitlab::robot::RobotMap;
use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion};
use rand::{RngExt, SeedableRng};

fn load(robot: Option<&str>) -> Model {
    RobotSource { robot: robot.map(str::to_owned), ..Default::default() }.load().unwrap()
}

/// The world pose of the sole of `leg` by the whole model's forward kinematics, for the leg's
/// angles `q` (role order) and every other joint at zero, base at `base`.
fn model_sole(
    model: &Model,
    map: &RobotMap,
    leg: usize,
    base: &Isometry3<f64>,
    q: &[f64; 6],
    chain: &LegChain,
) -> Isometry3<f64> {
    let mut config = model.neutral_configuration();
    config.fixed_rows_mut::<3>(0).copy_from(&base.translation.vector);
    let quat = base.rotation.quaternion();
    config.fixed_rows_mut::<4>(3).copy_from(&DVector::from_column_slice(&[quat.i, quat.j, quat.k, quat.w]));
    for (m, &angle) in map.legs[leg].joints.iter().zip(q) {
        config[model.base_nq() + m.joint] = angle;
    }
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &config);
    let foot = data.omi[map.legs[leg].foot.link];
    // The chain's sole frame in the foot link frame, read off at the zero pose.
    let zero = chain.sole_pose(&Isometry3::identity(), &[0.0; 6]);
    let mut data0 = Data::new(model);
    forward_kinematics(model, &mut data0, &model.neutral_configuration());
    foot * (data0.omi[map.legs[leg].foot.link].inverse() * zero)
}

/// The angle between two poses' rotations, by atan2 (acos loses half the digits near zero).
fn angle(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let d = a.rotation * b.rotation.inverse();
    2.0 * d.imag().norm().atan2(d.w.abs())
}

#[test]
fn the_numeric_ik_inverts_the_models_kinematics_on_every_legged_robot() {
    for robot in [None, Some("g1"), Some("talos"), Some("icub"), Some("romeo")] {
        let model = load(robot);
        let map = RobotMap::find(&model).unwrap();
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        for (l, leg) in map.legs.iter().enumerate() {
            let chain = LegChain::new(&model, leg);
            for trial in 0..200 {
                // A pose within the middle half of every joint's range, the knee bent forward.
                let q: [f64; 6] = std::array::from_fn(|k| {
                    let limits = &model.joints[leg.joints[k].joint].limits;
                    let (lo, hi) = (limits.lower.max(-1.5), limits.upper.min(1.5));
                    let mid = 0.5 * (lo + hi);
                    mid + 0.25 * (hi - lo) * rng.random_range(-1.0..1.0)
                });
                let base = Isometry3::from_parts(
                    Translation3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 1.0),
                    UnitQuaternion::from_euler_angles(
                        0.1 * rng.random_range(-1.0..1.0),
                        0.1 * rng.random_range(-1.0..1.0),
                        rng.random_range(-3.0..3.0),
                    ),
                );
                let target = model_sole(&model, &map, l, &base, &q, &chain);
                let ours = chain.sole_pose(&base, &q);
                assert!(
                    (ours.translation.vector - target.translation.vector).norm() < 1e-12,
                    "{robot:?} leg {l}: chain FK differs"
                );
                assert!(angle(&ours, &target) < 1e-12);
                // Warm-started near the answer, as the gait does from its last pose.
                let warm = q.map(|x| x + 0.15 * rng.random_range(-1.0..1.0));
                let found = chain
                    .solve(&base, &target, &warm)
                    .unwrap_or_else(|e| panic!("{robot:?} leg {l} trial {trial}: {e}"));
                let back = model_sole(&model, &map, l, &base, &found, &chain);
                let dp = (back.translation.vector - target.translation.vector).norm();
                let dr = angle(&back, &target);
                assert!(dp < 1e-9 && dr < 1e-9, "{robot:?} leg {l} trial {trial}: error {dp:e} m, {dr:e} rad");
            }
        }
    }
}

#[test]
fn out_of_reach_and_joint_limits_are_refused_on_the_g1() {
    let model = load(Some("g1"));
    let map = RobotMap::find(&model).unwrap();
    let leg = &map.legs[0];
    let chain = LegChain::new(&model, leg);
    let base = Isometry3::translation(0.0, 0.0, 0.8);
    let far = Isometry3::translation(0.0, 0.1, -1.0);
    match chain.solve(&base, &far, &[0.0; 6]) {
        Err(IkError::OutOfReach { distance, max }) => {
            assert!(distance > max && max > 0.6 && max < 1.2, "{distance} {max}")
        }
        other => panic!("{other:?}"),
    }
    // A knee bent past its upper limit: the solution is refused naming the knee.
    let knee = leg.joints
        [gaitlab::robot::LegRole::ALL.iter().position(|r| *r == gaitlab::robot::LegRole::Knee).unwrap()]
    .joint;
    let upper = model.joints[knee].limits.upper;
    let mut q = [0.0, 0.0, -0.4, 0.0, 0.0, 0.0];
    q[3] = upper + 0.2;
    let sole = chain.sole_pose(&base, &q);
    match chain.solve(&base, &sole, &q) {
        Err(IkError::JointLimit { joint, value, .. }) => {
            assert_eq!(joint, model.joints[knee].name);
            assert!((value - q[3]).abs() < 1e-6, "{value}");
        }
        other => panic!("{other:?}"),
    }
}

/// A target just past the straight leg but inside the segments' sum (the iCub's ankle is
/// offset, so its straight leg reaches 2 mm less than that bound): the iteration stops with the
/// knee straight, and the refusal says out of reach, with what the straight leg reaches.
#[test]
fn a_target_past_the_straight_leg_is_out_of_reach_on_the_icub() {
    let model = load(Some("icub"));
    let map = RobotMap::find(&model).unwrap();
    let chain = LegChain::new(&model, &map.legs[0]);
    let base = Isometry3::translation(0.0, 0.0, 0.6);
    let straight = chain.sole_pose(&base, &[0.0; 6]);
    let down = Isometry3::translation(0.0, 0.0, -0.001) * straight;
    match chain.solve(&base, &down, &[0.0, 0.0, -0.2, 0.4, -0.2, 0.0]) {
        Err(IkError::OutOfReach { distance, max }) => {
            assert!(distance > max && distance - max < 0.0011 && max > 0.45, "{distance} {max}")
        }
        other => panic!("{other:?}"),
    }
    // 1 mm short of it is solved.
    let up = Isometry3::translation(0.0, 0.0, 0.001) * straight;
    assert!(chain.solve(&base, &up, &[0.0, 0.0, -0.2, 0.4, -0.2, 0.0]).is_ok());
}
