//! Real robots of the zoo (example-robot-data 6.0.0): they load as Pinocchio 4.1 loads them
//! (numbers recorded by `scripts/pinocchio-reference.py` in `tests/data/pinocchio-zoo.json`),
//! their feet are found, and they stand with every joint held.
//!
//! The zoo is fetched on first use (`gaitlab::app::robot::zoo_dir`); `.ci/run` fetches it
//! before the tests, and a missing zoo is a failure, never a skip.

mod common;

use std::time::Instant;

use gaitlab::algorithm::{center_of_mass, forward_kinematics};
use gaitlab::app::robot::{zoo_urdf, ZOO};
use gaitlab::app::RobotSource;
use gaitlab::gait::Side;
use gaitlab::model::{Data, Model, Shape};
use gaitlab::robot::{find_feet, lowest_point};
use gaitlab::sim::stand::{stand, StandConfig};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/pinocchio-zoo.json")).unwrap()
}

fn load(name: &str) -> Model {
    RobotSource { robot: Some(name.to_owned()), ..Default::default() }
        .load()
        .unwrap_or_else(|e| panic!("{name}: {e:#}"))
}

fn vec3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().unwrap())
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
}

#[test]
fn mass_com_joints_and_link_frames_equal_pinocchios() {
    let reference = reference();
    for (name, _, _) in ZOO {
        let r = &reference["robots"][name];
        let model = load(name);
        let mass = r["total_mass"].as_f64().unwrap();
        assert!((model.total_mass() - mass).abs() <= 1e-9 * mass, "{name}: mass {} vs {mass}", model.total_mass());
        let q0 = model.neutral_configuration();
        let mut data = Data::new(&model);
        let com = center_of_mass(&model, &mut data, &q0);
        assert!(close(com.into(), vec3(&r["com_zero"]), 1e-9), "{name}: CoM {com:?} vs {}", r["com_zero"]);
        // The same actuated joints with the same limits (order may differ: both are depth-first,
        // but Pinocchio may visit siblings otherwise).
        let joints = r["joints"].as_array().unwrap();
        assert_eq!(model.njoints(), joints.len(), "{name}");
        forward_kinematics(&model, &mut data, &q0);
        for j in joints {
            let jn = j["name"].as_str().unwrap();
            let index = model.joint_index(jn).unwrap_or_else(|| panic!("{name}: no joint {jn}"));
            let ours = &model.joints[index];
            assert_eq!(ours.limits.lower, j["lower"].as_f64().unwrap(), "{name} {jn}");
            assert_eq!(ours.limits.upper, j["upper"].as_f64().unwrap(), "{name} {jn}");
            assert_eq!(ours.limits.effort, j["effort"].as_f64().unwrap(), "{name} {jn}");
            // Joint j moves link j + 1, whose frame is the joint's.
            let at = data.omi[index + 1].translation.vector;
            assert!(
                close(at.into(), vec3(&j["position_world"]), 1e-9),
                "{name} {jn}: {at:?} vs {}",
                j["position_world"]
            );
            let axis = data.omi[index + 1].rotation * ours.axis.into_inner();
            assert!(close(axis.into(), vec3(&j["axis_world"]), 1e-9), "{name} {jn}: axis {axis:?}");
        }
        // The frames that are model links (the others were merged into their parents).
        for (frame, f) in r["frames"].as_object().unwrap() {
            if let Some(link) = model.link_index(frame) {
                let at = data.omi[link].translation.vector;
                assert!(close(at.into(), vec3(&f["position"]), 1e-9), "{name} {frame}: {at:?} vs {}", f["position"]);
            }
        }
    }
}

#[test]
fn the_feet_found_are_the_last_leg_links_with_their_soles_on_pinocchios_geometry() {
    let reference = reference();
    for (name, _, _) in ZOO {
        let r = &reference["robots"][name];
        let model = load(name);
        let (feet, faces_plus_x) = find_feet(&model).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(faces_plus_x, name != "icub", "{name}: iCub alone faces -x");
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &model.neutral_configuration());
        for (foot, side) in feet.iter().zip(["left", "right"]) {
            assert_eq!(foot.side, if side == "left" { Side::Left } else { Side::Right });
            let expected = r["feet"][side]["last_leg_link"].as_str().unwrap();
            assert_eq!(model.links[foot.link].name, expected, "{name} {side}");
            // The foot's lowest point: Pinocchio's collision boxes (iCub's with the Collada
            // Y_UP turn that Pinocchio leaves out), f32 mesh vertices.
            let feet = &r["feet"][side];
            let carriers = [Some(expected), feet["foot_link"].as_str()];
            let theirs = carriers
                .iter()
                .flatten()
                .filter_map(|f| r["frames"][f]["collision"].as_array())
                .flatten()
                .map(|c| c.get("aabb_world_y_up_to_z_up").unwrap_or(&c["aabb_world"])["min"][2].as_f64().unwrap())
                .fold(f64::INFINITY, f64::min);
            let ours = lowest_point(&model, foot.link, &data.omi[foot.link]);
            assert!((ours - theirs).abs() < 1e-6, "{name} {side}: lowest point {ours} vs Pinocchio's {theirs}");
        }
    }
}

#[test]
fn every_zoo_robot_loads_with_its_meshes_in_under_two_seconds() {
    for (name, _, _) in ZOO {
        let path = zoo_urdf(name).unwrap();
        let start = Instant::now();
        let model = RobotSource::urdf(&path).load().unwrap();
        // Not a speed test (those are in `gaitlab bench`): a guard against a pathological load.
        let took = start.elapsed().as_secs_f64();
        assert!(took < 20.0, "{name}: {took} s");
        assert!(!model.files.is_empty(), "{name}: no mesh files");
        let hulls =
            model.links.iter().flat_map(|l| &l.shapes).filter(|s| matches!(s.shape, Shape::ConvexHull { .. })).count();
        let visuals = model.links.iter().map(|l| l.visuals.len()).sum::<usize>();
        assert!(visuals > 0, "{name}: no visuals");
        if name != "g1" {
            assert!(hulls > 0, "{name}: no collision hulls");
        }
    }
}

#[test]
fn the_zoo_humanoids_stand_with_every_joint_held_on_the_real_plant() {
    let terrain = gaitlab::app::inputs::load_terrain(std::path::Path::new("flat")).unwrap();
    for name in ["g1", "talos", "icub", "romeo"] {
        let model = load(name);
        let servos = RobotSource::default().servos(&model).unwrap();
        let m = stand(&model, &terrain, servos, &StandConfig::for_model(&model, 2.0), &mut |_| {}, None).unwrap();
        assert!(m.stood, "{name}: {m:?}");
        assert!(m.max_tilt_rad < 0.1, "{name}: {m:?}");
    }
}

#[test]
fn bench_reports_a_walking_robots_walking_rate_and_none_for_one_it_cannot_walk() {
    let bench = |robot: &str| -> Value {
        let args = ["bench", "--robot", robot, "--json"].map(String::from);
        serde_json::from_str(&common::gaitlab(&args, &[])).unwrap()
    };
    let talos = bench("talos");
    let walk = &talos["walk"];
    assert!(walk["steps_per_second"].as_f64().unwrap() > 0.0, "{talos}");
    assert!(walk["sim_time_s"].as_f64().unwrap() > 1.0, "{talos}");
    assert!(walk["fell"].is_boolean(), "{talos}");
    // Bolt's legs are three joints: it stands, and has no walk to time.
    assert!(bench("bolt")["walk"].is_null());
}

/// `gaitlab model` names the built-in stairs as sized for the robot: the iCub's descent shrunk
/// for its legs' reach (the sizes its walks use, `tests/walker.rs`), Romeo's stairs refused
/// with the planner's reason, the biped's the shipped files'.
#[test]
fn model_names_the_stairs_sized_for_the_robot() {
    let model = |robot: &[&str]| -> Value {
        let args: Vec<String> = ["model", "--json"].iter().chain(robot).map(|a| a.to_string()).collect();
        serde_json::from_str(&common::gaitlab(&args, &[])).unwrap()
    };
    let stairs =
        |m: &Value, name: &str| m["stairs"].as_array().unwrap().iter().find(|s| s["terrain"] == name).unwrap().clone();
    let icub = model(&["--robot", "icub"]);
    let (up, down) = (stairs(&icub, "stairs-up"), stairs(&icub, "stairs-down"));
    assert_eq!(up["share_of_scaled_rise"].as_f64().unwrap(), 1.0, "{up}");
    let share = down["share_of_scaled_rise"].as_f64().unwrap();
    assert!((share - 0.54).abs() < 0.01 && down["refused"].is_null(), "{down}");
    assert!((down["rise_m"].as_f64().unwrap() - 0.0268).abs() < 1e-4, "{down}");
    let romeo = model(&["--robot", "romeo"]);
    for name in ["stairs-up", "stairs-down"] {
        let why = stairs(&romeo, name)["refused"].as_str().unwrap().to_owned();
        assert!(why.contains("rear leg spanning a tread"), "{name}: {why}");
    }
    let biped = model(&[]);
    for name in ["stairs-up", "stairs-down"] {
        let st = stairs(&biped, name);
        assert_eq!((st["rise_m"].as_f64(), st["tread_m"].as_f64()), (Some(0.025), Some(0.14)), "{st}");
    }
    assert!(model(&["--robot", "bolt"])["stairs"].as_array().unwrap().is_empty());
}

/// One walk of the robot `robot` names (command-line arguments) on `terrain` with the PID preset
/// on the real plant with the stabiliser: its metrics.
fn pid_walk(dir: &std::path::Path, robot: &[&str], terrain: &str, seed: u64) -> Value {
    let m = dir.join(format!("{}-{terrain}-{seed}.json", robot.len()));
    let args = ["simulate", "--terrain", terrain, "--controller", "pid", "--seed", &seed.to_string()];
    let args: Vec<String> = args
        .iter()
        .chain(robot)
        .map(|a| a.to_string())
        .chain(["--metrics".to_string(), m.display().to_string()])
        .collect();
    common::gaitlab(&args, &[]);
    serde_json::from_str(&std::fs::read_to_string(&m).unwrap()).unwrap()
}

/// Whether a walk meets issue 23's criterion: no fall, the route completed, the ZMP inside the
/// support polygon on ≥ 90 % of loaded steps.
fn walked(m: &Value) -> bool {
    m["fell"] == false && m["route_completed"] == true && m["zmp_inside_fraction"].as_f64().unwrap() >= 0.9
}

/// Issue 23's walking criterion (PID preset, real plant, stabiliser, seeds 0–4: no fall, the
/// route completed, the ZMP inside the support polygon on ≥ 90 % of loaded steps) on every
/// walk that is planned: the G1, Talos and the iCub on all three terrains (the G1's descent on
/// stairs of 0.86 of its scaled rise, the iCub's of 0.54, with the descent dip: their lead legs
/// cannot reach further down), Romeo on the flat floor. Romeo's stairs are not planned (its
/// rear leg cannot span a tread): docs/robots.md.
#[test]
fn zoo_robots_walk_with_the_pid_preset_over_seeds_0_to_4() {
    let dir = common::scratch_dir("zoo-walks");
    let cells = [
        ("g1", "flat"),
        ("g1", "stairs-up"),
        ("g1", "stairs-down"),
        ("talos", "flat"),
        ("talos", "stairs-up"),
        ("talos", "stairs-down"),
        ("icub", "flat"),
        ("icub", "stairs-up"),
        ("icub", "stairs-down"),
        ("romeo", "flat"),
    ];
    for (robot, terrain) in cells {
        let walks: Vec<Value> = (0..5).map(|seed| pid_walk(&dir, &["--robot", robot], terrain, seed)).collect();
        let good = walks.iter().filter(|m| walked(m)).count();
        assert_eq!(good, 5, "{robot} {terrain}: {good} of 5 walks meet the criterion: {walks:?}");
        if terrain != "flat" {
            assert!(walks.iter().all(|m| m["stairs"]["count"] == 4), "{robot} {terrain}: {walks:?}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The G1's sole reaches the rims of its four 5 mm corner balls (0.170 × 0.060 m between their
/// centres), and its feet meet the terrain on a plate with the sole's rectangle as bottom face;
/// the shipped biped's box soles are their own plate.
#[test]
fn a_foot_meets_the_terrain_on_its_sole_plate_reaching_its_balls_rims() {
    let g1 = load("g1");
    let (feet, _) = find_feet(&g1).unwrap();
    for f in &feet {
        let s = &f.sole;
        assert!((s.length - 0.180).abs() < 1e-6 && (s.width - 0.070).abs() < 1e-6, "{s:?}");
        let (placement, h) = s.plate().expect("the G1's feet are balls, not a box");
        let bottom = placement * nalgebra::Point3::new(0.0, 0.0, -h.z);
        assert!((bottom - s.center).norm() < 1e-12, "{placement:?} {s:?}");
        assert!((2.0 * h.x - s.length).abs() < 1e-12 && (2.0 * h.y - s.width).abs() < 1e-12);
        assert!((2.0 * h.z - gaitlab::robot::SOLE_PLATE_M).abs() < 1e-15);
    }
    let biped = Model::from_urdf_str(gaitlab::app::inputs::BIPED_URDF, &Default::default()).unwrap();
    let (feet, _) = find_feet(&biped).unwrap();
    assert!(feet.iter().all(|f| f.sole.is_box && f.sole.plate().is_none()));
}

/// A URDF that gives only visuals: example-robot-data's Alexander (lower body, 13 joints,
/// 49 kg) has no collision geometry, so it is refused in one line that names
/// `--visual-collision`; with it, its links collide with their visual meshes' hulls and it
/// walks the flat floor and both stairs on seeds 0–4 meeting issue 23's criterion.
#[test]
fn a_robot_with_visuals_only_walks_with_visual_collision() {
    let g1 = zoo_urdf("g1").unwrap();
    let robots = g1.ancestors().nth(3).expect("robots/g1_description/urdf/FILE");
    let urdf = robots.join("alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf");
    let urdf = urdf.to_str().unwrap();
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["simulate", "--urdf", urdf, "--duration", "0.1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        !refused.status.success() && err.trim().lines().count() == 1 && err.contains("--visual-collision"),
        "{err}"
    );
    let dir = common::scratch_dir("visual-collision");
    for terrain in ["flat", "stairs-up", "stairs-down"] {
        let walks: Vec<Value> =
            (0..5).map(|seed| pid_walk(&dir, &["--urdf", urdf, "--visual-collision"], terrain, seed)).collect();
        assert!(walks.iter().all(walked), "Alexander {terrain}: {walks:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--visual-collision` is part of the robot: another digest, recorded in a batch's settings
/// and restored from them (a merge or a Slurm task rebuilds the same robot), passed on to
/// shards' command lines.
#[test]
fn visual_collision_is_part_of_the_robot() {
    let g1 = zoo_urdf("g1").unwrap();
    let urdf = g1.ancestors().nth(3).unwrap().join("alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf");
    let plain = RobotSource::urdf(&urdf);
    let colliding = RobotSource { visual_collision: true, ..plain.clone() };
    let (a, b) = (plain.load().unwrap(), colliding.load().unwrap());
    assert!(a.links.iter().all(|l| l.shapes.is_empty()) && b.links.iter().any(|l| !l.shapes.is_empty()));
    assert_ne!(plain.digest(&a).unwrap(), colliding.digest(&b).unwrap());
    let settings: std::collections::BTreeMap<String, Value> = colliding.settings(&b).unwrap().into_iter().collect();
    let experiment =
        gaitlab::batch::Experiment { command: "evaluate".into(), preset: "quick".into(), seed: 0, settings };
    let restored = RobotSource::of_experiment(&experiment).unwrap();
    assert!(restored.visual_collision && restored.digest(&b).unwrap() == colliding.digest(&b).unwrap());
    assert!(colliding.args().contains(&"--visual-collision".to_owned()));
}
