//! The robot map found from the model: legs with their joint roles and signs, arms, held
//! joints and sizes, on the shipped biped and the zoo robots; legs that are not six joints are
//! refused naming the leg and its joints.

mod common;

use gaitlab::app::inputs::BIPED_URDF;
use gaitlab::app::RobotSource;
use gaitlab::gait::{LegGeometry, LEG_JOINT_NAMES};
use gaitlab::model::{Model, ModelOptions};
use gaitlab::robot::{RobotError, RobotMap};

fn names(model: &Model, joints: impl IntoIterator<Item = usize>) -> Vec<String> {
    joints.into_iter().map(|j| model.joints[j].name.clone()).collect()
}

fn zoo(name: &str) -> Model {
    RobotSource { robot: Some(name.to_owned()), ..Default::default() }.load().unwrap()
}

#[test]
fn the_biped_map_is_its_documented_joint_order_and_leg_geometry() {
    let model = Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap();
    let map = RobotMap::find(&model).unwrap();
    // The paper's order is the model's order: legs 0–11, arms 12–17.
    assert_eq!(map.paper_order(), (0..18).collect::<Vec<_>>());
    for (leg, expected) in map.legs.iter().zip(LEG_JOINT_NAMES) {
        assert_eq!(names(&model, leg.joints.iter().map(|m| m.joint)), expected);
        assert!(leg.joints.iter().all(|m| m.sign == 1.0));
        let g = LegGeometry::default();
        assert!((leg.thigh - g.thigh).abs() < 1e-12 && (leg.shank - g.shank).abs() < 1e-12, "{leg:?}");
        assert!((leg.sole_depth - g.sole_depth).abs() < 1e-12, "{leg:?}");
        assert!(
            (leg.foot.sole.length - g.foot_length).abs() < 1e-12 && (leg.foot.sole.width - g.foot_width).abs() < 1e-12
        );
    }
    assert!((map.hip_width - 2.0 * LegGeometry::default().hip_offset_y).abs() < 1e-12);
    assert!(map.faces_plus_x && map.held.is_empty());
}

#[test]
fn the_zoo_maps_name_each_role_whatever_the_order_names_and_signs() {
    let g1 = zoo("g1");
    let map = RobotMap::find(&g1).unwrap();
    let roles = ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"];
    for (leg, side) in map.legs.iter().zip(["left", "right"]) {
        let expected: Vec<String> = roles.iter().map(|r| format!("{side}_{r}_joint")).collect();
        assert_eq!(names(&g1, leg.joints.iter().map(|m| m.joint)), expected);
    }
    let arms = map.arms.as_ref().unwrap();
    assert_eq!(
        names(&g1, arms[0].joints.iter().map(|m| m.joint)),
        ["left_shoulder_pitch_joint", "left_shoulder_roll_joint", "left_elbow_joint"]
    );
    assert_eq!(map.held.len(), 29 - 18);
    // G1's hip order is pitch–roll–yaw; the map puts yaw first all the same.
    assert_eq!(map.legs[0].joints[0].joint, 2);

    let talos = zoo("talos");
    let map = RobotMap::find(&talos).unwrap();
    assert_eq!(
        names(&talos, map.legs[1].joints.iter().map(|m| m.joint)),
        (1..=6).map(|i| format!("leg_right_{i}_joint")).collect::<Vec<_>>()
    );
    // Talos's shoulder turns about up and forward only at its zero pose: no arms mapped.
    assert!(map.arms.is_none() && map.held.len() == 32 - 12);

    // iCub faces −x: its left leg is at −y, and its axes point every which way.
    let icub = zoo("icub");
    let map = RobotMap::find(&icub).unwrap();
    assert!(!map.faces_plus_x);
    let left: Vec<String> = names(&icub, map.legs[0].joints.iter().map(|m| m.joint));
    assert_eq!(left, ["l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll"]);
    assert!(map.legs[0].joints[3].sign < 0.0, "iCub's knee axis points against the robot's left");
    // Romeo (Aldebaran's names; its shoulder "yaw" turns about the arm at the zero pose and its
    // elbow "roll" bends it, so no shoulder roll is found by axes): legs by role, arms held.
    let romeo = zoo("romeo");
    let romeo_map = RobotMap::find(&romeo).unwrap();
    assert!(romeo_map.faces_plus_x && romeo_map.arms.is_none() && romeo_map.held.len() == 31 - 12);
    for (leg, side) in romeo_map.legs.iter().zip(["L", "R"]) {
        let expected: Vec<String> = ["HipYaw", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"]
            .map(|r| format!("{side}{r}"))
            .into();
        assert_eq!(names(&romeo, leg.joints.iter().map(|m| m.joint)), expected);
    }
    // With its sign, a knee's flexion (toward its larger limit) is a positive angle on every
    // robot, as on the biped.
    for model in [
        zoo("g1"),
        zoo("talos"),
        icub.clone(),
        romeo,
        Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap(),
    ] {
        for leg in RobotMap::find(&model).unwrap().legs {
            let (knee, limits) = (leg.joints[3], model.joints[leg.joints[3].joint].limits);
            let flexion = if limits.upper.abs() >= limits.lower.abs() { limits.upper } else { limits.lower };
            assert!(knee.sign * flexion > 0.0, "{}: {knee:?} {limits:?}", model.name);
        }
    }
    assert!(map.legs.iter().all(|l| (l.thigh - 0.2236).abs() < 1e-3), "{:?}", map.legs[0].thigh);
}

#[test]
fn legs_that_are_not_six_joints_are_refused_naming_the_leg_and_its_joints() {
    let err = RobotMap::find(&zoo("bolt")).unwrap_err();
    assert!(matches!(err, RobotError::Leg { .. }), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("Left leg") && text.contains("fl_haa") && text.contains("fl_kfe") && text.contains("3 actuated"),
        "{text}"
    );

    let five = BIPED_URDF
        .replace(r#"<joint name="l_ankle_roll" type="revolute">"#, r#"<joint name="l_ankle_roll" type="fixed">"#);
    let err = RobotMap::find(&Model::from_urdf_str(&five, &ModelOptions::default()).unwrap()).unwrap_err().to_string();
    assert!(err.contains("Left leg") && err.contains("5 actuated") && err.contains("l_ankle_pitch"), "{err}");

    let (a, b) = (
        BIPED_URDF.find(r#"<joint name="r_hip_yaw""#).unwrap(),
        BIPED_URDF.find(r#"<joint name="l_shoulder_pitch""#).unwrap(),
    );
    let one_leg = format!("{}{}", &BIPED_URDF[..a], &BIPED_URDF[b..]);
    let err =
        RobotMap::find(&Model::from_urdf_str(&one_leg, &ModelOptions::default()).unwrap()).unwrap_err().to_string();
    assert!(err.contains("two feet") && err.contains("l_foot") && err.contains("l_knee"), "{err}");
}

#[test]
fn a_joint_map_overrides_roles_and_refuses_unknown_joints_and_double_roles() {
    use gaitlab::robot::{ArmRoles, JointMapFile, LegRoles, Sides};
    let g1 = zoo("g1");
    let found = RobotMap::find(&g1).unwrap();
    // The found map written out and read back is the same map.
    let file = found.to_file(&g1);
    let text = toml::to_string(&file).unwrap();
    let back: JointMapFile = toml::from_str(&text).unwrap();
    assert_eq!(RobotMap::with_overrides(&g1, &back).unwrap(), found);
    // Naming the wrist pitch as the left elbow moves the elbow to the held joints.
    let arms = Sides {
        left: Some(ArmRoles { elbow: Some("left_wrist_pitch_joint".into()), ..Default::default() }),
        right: None,
    };
    let map = RobotMap::with_overrides(&g1, &JointMapFile { arms, ..Default::default() }).unwrap();
    let elbow = g1.joint_index("left_elbow_joint").unwrap();
    assert_eq!(map.arms.as_ref().unwrap()[0].joints[2].joint, g1.joint_index("left_wrist_pitch_joint").unwrap());
    assert!(map.held.contains(&elbow));
    let legs = |roles: LegRoles| JointMapFile { legs: Sides { left: Some(roles), right: None }, ..Default::default() };
    let unknown = legs(LegRoles { knee: Some("left_knee".into()), ..Default::default() });
    let err = RobotMap::with_overrides(&g1, &unknown).unwrap_err().to_string();
    assert!(err.contains("no joint `left_knee`"), "{err}");
    let twice = legs(LegRoles { hip_yaw: Some("left_knee_joint".into()), ..Default::default() });
    let err = RobotMap::with_overrides(&g1, &twice).unwrap_err().to_string();
    assert!(
        err.contains("`left_knee_joint` is given two roles") && err.contains("HipYaw") && err.contains("Knee"),
        "{err}"
    );
}

#[test]
fn model_writes_the_joint_map_and_reads_it_back() {
    let dir = std::env::temp_dir().join(format!("gaitlab-joint-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("g1.toml");
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).output().unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let f = file.to_str().unwrap();
    let (ok, first, err) = run(&["model", "--robot", "g1", "--write-joint-map", f]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("[legs.left]") && text.contains("knee = \"left_knee_joint\""), "{text}");
    let (ok, again, err) = run(&["model", "--robot", "g1", "--joint-map", f]);
    assert!(ok, "{err}");
    let map = |s: &str| s.split("robot map").nth(1).map(|m| m.split("\nfiles").next().unwrap_or("").to_owned());
    assert_eq!(map(&again), map(&first));
    std::fs::write(&file, text.replace("knee = \"left_knee_joint\"", "knee = \"nope\"")).unwrap();
    let (ok, _, err) = run(&["model", "--robot", "g1", "--joint-map", f]);
    assert!(!ok && err.lines().count() == 1 && err.contains("no joint `nope`"), "{err}");
    std::fs::write(&file, "[legs.middle]\n").unwrap();
    let (ok, _, err) = run(&["model", "--robot", "g1", "--joint-map", f]);
    assert!(!ok && err.lines().count() == 1 && err.contains("g1.toml") && err.contains("line 1"), "{err}");
}

#[test]
fn model_prints_each_joints_axis_in_the_base_frame_where_the_map_reads_its_role() {
    // Yaw about up (z), roll about forward (x), the pitch joints about left (y): in the base
    // frame at the zero pose, whatever the child frames (iCub's knee turns about its child z;
    // iCub faces −x, which flips signs, not components).
    let expected = [2, 0, 1, 1, 1, 0];
    for robot in ["g1", "talos", "icub", "romeo"] {
        let args = ["model", "--robot", robot, "--json"].map(String::from);
        let v: serde_json::Value = serde_json::from_str(&common::gaitlab(&args, &[])).unwrap();
        let map = RobotMap::find(&zoo(robot)).unwrap();
        for leg in &map.legs {
            for (m, &k) in leg.joints.iter().zip(&expected) {
                let j = &v["joints"][m.joint];
                let axis: Vec<f64> = (0..3).map(|i| j["axis_in_base"][i].as_f64().unwrap()).collect();
                let largest = (0..3).max_by(|&a, &b| axis[a].abs().total_cmp(&axis[b].abs())).unwrap();
                assert_eq!(largest, k, "{robot} {}: {axis:?}", j["name"]);
                assert!((axis.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12, "{robot} {}", j["name"]);
            }
        }
    }
    // iCub's left knee: about its child frame's z, about the base's y.
    let args = ["model", "--robot", "icub", "--json"].map(String::from);
    let v: serde_json::Value = serde_json::from_str(&common::gaitlab(&args, &[])).unwrap();
    let knee = v["joints"].as_array().unwrap().iter().find(|j| j["name"] == "l_knee").unwrap();
    assert!(knee["axis"][2].as_f64().unwrap().abs() > 0.99 && knee["axis_in_base"][1].as_f64().unwrap().abs() > 0.99);
}
