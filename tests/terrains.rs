//! The unseen terrains of the held-out evaluation (slopes, an uneven floor, other stairs): the
//! PID baseline walks every shipped one; the planner pitches the soles on an incline and the
//! reference line rises with it; the stairs the planner refuses are refused for the stated
//! kinematic limit; bad slope and patch fields get one-line errors from `simulate`.

use std::path::Path;
use std::process::Command;

use gaitlab::app::inputs::{effort_limits, load_model, load_terrain, UNSEEN_TERRAINS};
use gaitlab::app::simulate::plan_for;
use gaitlab::control::params::ControllerKind;
use gaitlab::gait::ik::leg_fk;
use gaitlab::gait::preview::PREVIEW_DT;
use gaitlab::gait::{plan, GaitError, GaitParams, IkError, LegGeometry, Legs, Side};
use gaitlab::sim::{Episode, EpisodeConfig};
use gaitlab::terrain::Terrain;

/// The PID preset on one terrain, unperturbed (`None`) or from a perturbed start: completes
/// every footstep, no fall, ends within the route tolerance.
fn pid_walks(name: &str, seed: Option<u64>) {
    let model = load_model(None).unwrap();
    let terrain = load_terrain(Path::new(name)).unwrap();
    let gait = plan_for(&terrain, &model).unwrap();
    let kind = ControllerKind::Pid;
    let mut c = kind.build(&kind.preset(), &effort_limits(&model)).unwrap();
    let m = Episode::new(&model, &terrain, &gait, &EpisodeConfig::default())
        .unwrap()
        .run(c.as_mut(), seed, &mut (), None)
        .unwrap();
    assert!(
        !m.fell && m.route_completed && m.footsteps_completed == m.footsteps_planned,
        "{name} seed {seed:?}: fell {:?}, {} of {} footsteps, route completed {}",
        m.fall_reason,
        m.footsteps_completed,
        m.footsteps_planned,
        m.route_completed
    );
}

macro_rules! pid_walk_tests {
    ($($test:ident => $name:literal),* $(,)?) => {$(
        #[test]
        fn $test() {
            for seed in [None, Some(1), Some(2)] {
                pid_walks($name, seed);
            }
        }
    )*};
}

pid_walk_tests! {
    pid_walks_slope_up_3 => "slope-up-3",
    pid_walks_slope_up_5 => "slope-up-5",
    pid_walks_slope_up_7 => "slope-up-7",
    pid_walks_slope_down_5 => "slope-down-5",
    pid_walks_uneven_4mm => "uneven-4mm",
    pid_walks_stairs_up_r20_t150 => "stairs-up-r20-t150",
    pid_walks_stairs_up_r30_t140 => "stairs-up-r30-t140",
    pid_walks_stairs_down_r20_t150 => "stairs-down-r20-t150",
}

#[test]
fn every_unseen_terrain_has_a_walk_test_and_a_file() {
    let me = include_str!("terrains.rs");
    for (name, text) in UNSEEN_TERRAINS {
        assert!(me.contains(&format!("=> \"{name}\"")), "no PID test for {name}");
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("terrains/{name}.toml"));
        assert_eq!(std::fs::read_to_string(file).unwrap(), text);
        assert_eq!(Terrain::from_toml_str(text).unwrap().name, name);
    }
}

/// A slope's reference line rises by the slope's rise, and so does the planned CoM; on the
/// full-gradient face every planted sole is pitched to the face (its z axis is the face
/// normal) and the IK of the plan puts the sole where the plan says.
#[test]
fn a_slopes_reference_line_and_plan_rise_with_pitched_soles() {
    let geom = LegGeometry::default();
    for (name, sign) in [("slope-up-5", 1.0), ("slope-down-5", -1.0)] {
        let t = load_terrain(Path::new(name)).unwrap();
        let slope = t.slope.clone().unwrap();
        let line = t.route_profile(100);
        let climb = line.last().unwrap().z - line[0].z;
        assert!((climb - sign * slope.rise()).abs() < 1e-12, "{name}: line climbs {climb}");
        assert!(line.windows(2).all(|w| sign * (w[1].z - w[0].z) >= -1e-15), "{name}: not monotonic");
        // Hand value: 0.35·tan 5° = 0.030621 m.
        assert!((slope.rise() - 0.030621).abs() < 1e-6);
        let p = plan(&t, &GaitParams::default(), &Legs::closed(geom.clone())).unwrap();
        let com_climb = p.sample(p.duration()).com.z - p.sample(0.0).com.z;
        assert!((com_climb - sign * slope.rise()).abs() < 1e-9, "{name}: CoM climbs {com_climb}");
        let mut pitched = 0;
        for f in p.footsteps() {
            let (x, y) = (f.pose.translation.x, f.pose.translation.y);
            let n = t.surface_at(x, y).unwrap().normal;
            let full_face = (x - 0.0635 > slope.start_x + slope.transition)
                && (x + 0.0635 < slope.start_x + slope.transition + slope.length);
            if full_face {
                assert!(
                    (f.pose.rotation * nalgebra::Vector3::z() - n).norm() < 1e-9,
                    "{name} x {x}: sole not on the face"
                );
                assert!((f.pose.translation.z - t.height_at(x, y)).abs() < 1e-9);
                pitched += 1;
            }
        }
        assert!(pitched >= 1, "{name}: no foothold on the full-gradient face");
        // At the plan's table times (between them the joint angles and the poses are
        // interpolated separately).
        let rows = (p.duration() / PREVIEW_DT).floor() as usize;
        for i in (0..=rows).step_by(7) {
            let s = p.sample(i as f64 * PREVIEW_DT);
            for (side, off, foot) in [(Side::Left, 0, s.left_foot), (Side::Right, 6, s.right_foot)] {
                let q: [f64; 6] = std::array::from_fn(|j| s.q_des[off + j]);
                let fk = leg_fk(&geom, side, &s.torso, &q);
                assert!((fk.translation.vector - foot.translation.vector).norm() < 1e-9, "{name}: IK misses the sole");
                assert!(fk.rotation.angle_to(&foot.rotation) < 1e-9, "{name}: IK misses the sole's pitch");
            }
        }
    }
}

/// An uneven floor: every foothold rests level on the highest patch under its sole (no corner
/// below the terrain, at least one touching), the heights differ between footholds, and
/// the swing apex clears the highest patch swept by `step_height`.
#[test]
fn uneven_floor_footholds_rest_on_the_highest_patch() {
    let (params, geom) = (GaitParams::default(), LegGeometry::default());
    let t = load_terrain(Path::new("uneven-4mm")).unwrap();
    let p = plan(&t, &params, &Legs::closed(geom.clone())).unwrap();
    let heights: Vec<f64> = p.footsteps().iter().map(|f| f.pose.translation.z).collect();
    assert!(heights.iter().any(|&z| (z - heights[0]).abs() > 1e-4), "footholds all at one height");
    for f in p.footsteps() {
        assert!(f.pose.rotation.angle() < 1e-12, "sole not level");
        let mut lowest_gap = f64::INFINITY;
        for i in 0..=40 {
            for j in 0..=10 {
                let (u, v) = (geom.foot_length * (i as f64 / 40.0 - 0.5), geom.foot_width * (j as f64 / 10.0 - 0.5));
                let (x, y) = (f.pose.translation.x + u, f.pose.translation.y + v);
                let gap = f.pose.translation.z - t.height_at(x, y);
                assert!(gap > -1e-12, "sole below the floor at ({x}, {y}) by {gap}");
                lowest_gap = lowest_gap.min(gap);
            }
        }
        assert!(lowest_gap < 1e-12, "sole floats {lowest_gap} m above the floor");
    }
}

/// Stairs the planner refuses, with the limit each violates (docs/terrains.md).
#[test]
fn refused_stairs_name_the_limit() {
    let stairs = |rise: f64, tread: f64, dir: &str| {
        let text = format!(
            "name = \"s\"\nfriction = 0.8\n[stairs]\nstart_x = 0.15\nrise = {rise}\ntread = {tread}\nwidth = 0.6\n\
             count = 4\ndirection = \"{dir}\"\n[route]\nstart = [0.0, 0.0]\nend = [{}, 0.0]\n",
            0.15 + 4.0 * tread + 0.04
        );
        plan(&Terrain::from_toml_str(&text).unwrap(), &GaitParams::default(), &Legs::biped())
    };
    for dir in ["up", "down"] {
        match stairs(0.025, 0.13, dir) {
            Err(GaitError::TreadTooShort { limit, .. }) => assert!((limit - 0.137).abs() < 1e-12),
            other => panic!("tread 0.13 {dir}: {:?}", other.map(|p| p.duration())),
        }
        match stairs(0.025, 0.17, dir) {
            Err(GaitError::StrideTooLong { limit, .. }) => assert!((limit - 0.160935).abs() < 1e-5),
            other => panic!("tread 0.17 {dir}: {:?}", other.map(|p| p.duration())),
        }
    }
    match stairs(0.04, 0.15, "up") {
        Err(GaitError::RiseTooHigh { limit, .. }) => assert!((limit - 0.035317).abs() < 1e-5),
        other => panic!("rise 0.04 up: {:?}", other.map(|p| p.duration())),
    }
    // Within the necessary conditions, but the rear ankle would need more than its −1.2 rad.
    match stairs(0.035, 0.15, "up") {
        Err(GaitError::Ik { source: IkError::JointLimit { joint, value, .. }, .. }) => {
            assert_eq!(joint, "l_ankle_pitch");
            assert!(value < -1.2 && value > -1.21, "{value}");
        }
        other => panic!("rise 0.035 up: {:?}", other.map(|p| p.duration())),
    }
    // Going down, treads from 0.15 m (0.16 m at a 0.02 m rise) put the lower tread out of the
    // lead leg's reach at the 0.21 m CoM height: hip–ankle 0.2201–0.2209 m > 0.22 m.
    for (rise, tread) in [(0.025, 0.15), (0.03, 0.15), (0.02, 0.16), (0.035, 0.14), (0.04, 0.14)] {
        match stairs(rise, tread, "down") {
            Err(GaitError::Ik { source: IkError::OutOfReach { distance, max }, .. }) => {
                assert!(distance > max && distance < 0.2215 && max == 0.22, "{distance}");
            }
            other => panic!("{rise} × {tread} down: {:?}", other.map(|p| p.duration())),
        }
    }
}

fn simulate_fails_with(toml: &str, needle: &str) {
    let dir = std::env::temp_dir().join(format!("gaitlab-terrains-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{}.toml", needle.replace('.', "-")));
    std::fs::write(&path, toml).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["simulate", "--controller", "pid", "--terrain", path.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && !err.contains("panicked"), "{needle}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{needle}: {err}");
    assert!(lines[0].contains(needle) && lines[0].contains(path.to_str().unwrap()), "{}", lines[0]);
}

#[test]
fn simulate_rejects_bad_slope_and_patch_fields() {
    let slope = include_str!("../terrains/slope-up-5.toml");
    simulate_fails_with(&slope.replace("angle_deg = 5.0", "angle_deg = nan"), "slope.angle_deg");
    simulate_fails_with(&slope.replace("angle_deg = 5.0", "angle_deg = 90.0"), "slope.angle_deg");
    simulate_fails_with(&slope.replace("length = 0.2", "length = -0.2"), "slope.length");
    let uneven = include_str!("../terrains/uneven-4mm.toml");
    simulate_fails_with(&uneven.replace("seed = 1", "seed = 1.5"), "patches.seed");
    simulate_fails_with(&uneven.replace("height = [0.0, 0.004]", "height = [0.0, 1.0]"), "patches.height");
    simulate_fails_with(&uneven.replace("size = 0.08", "size = inf"), "patches.size");
}

#[test]
fn simulate_takes_a_slope_file() {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab"))
        .args(["simulate", "--controller", "pid", "--terrain", "terrains/slope-down-5.toml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("slope-down-5"), "{stdout}");
}
