//! A robot whose joints are the paper's under other names, in another order, with other axis
//! signs and with extra joints walks: the robot map puts its joints in the paper's order
//! (`gaitlab::robot::JointLayout`). Renamed with a knee axis flipped, the shipped biped walks
//! bit for bit as itself; reordered and with a held head joint it walks all three terrains;
//! without its arms it walks them too, and Talos (no shoulder pitch) walks with no mapped arms.

mod common;

use std::path::{Path, PathBuf};

use common::{gaitlab, scratch_dir};

const BIPED: &str = include_str!("../assets/biped.urdf");

/// Every joint renamed `j_NAME`, and the left knee's axis (and so its limits) flipped.
fn renamed_and_flipped() -> String {
    let mut s = BIPED.to_owned();
    let names: Vec<String> = BIPED
        .match_indices(r#"<joint name=""#)
        .map(|(i, m)| BIPED[i + m.len()..].split('"').next().unwrap().to_owned())
        .collect();
    for n in &names {
        s = s.replace(&format!(r#"<joint name="{n}""#), &format!(r#"<joint name="j_{n}""#));
    }
    let start = s.find(r#"<joint name="j_l_knee""#).unwrap();
    let end = start + s[start..].find("</joint>").unwrap();
    let knee = s[start..end]
        .replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 -1 0"/>"#)
        .replace(r#"lower="0" upper="2.3""#, r#"lower="-2.3" upper="0""#);
    assert_ne!(knee, s[start..end], "the knee block changed");
    format!("{}{knee}{}", &s[..start], &s[end..])
}

/// [`renamed_and_flipped`] with the right leg's joints and links first (so the model's joint
/// order starts with the right leg) and a 50 g head on a yaw joint, which the map holds.
fn reordered_with_a_head() -> String {
    let s = renamed_and_flipped();
    let first = s.find("<link ").unwrap().min(s.find("<joint ").unwrap());
    let last = s.rfind("</robot>").unwrap();
    let mut blocks: Vec<&str> = Vec::new();
    let mut rest = &s[first..last];
    // The top-level blocks, in order (comments between them are dropped).
    while let Some(i) = [rest.find("<link "), rest.find("<joint ")].into_iter().flatten().min() {
        let tag = if rest[i..].starts_with("<link") { "link" } else { "joint" };
        let close = format!("</{tag}>");
        // A link without a body closes itself.
        let end = match (rest[i..].find(&close), rest[i..].find("/>")) {
            (Some(c), _) => i + c + close.len(),
            (None, Some(e)) => i + e + 2,
            _ => break,
        };
        blocks.push(&rest[i..end]);
        rest = &rest[end..];
    }
    let right_leg = |b: &&str| {
        let name = b.split('"').nth(1).unwrap_or("");
        ["r_hip", "r_knee", "r_ankle", "r_thigh", "r_shank", "r_foot", "r_pelvis"].iter().any(|p| name.contains(p))
    };
    let (right, others): (Vec<&str>, Vec<&str>) = blocks.into_iter().partition(right_leg);
    assert!(right.len() >= 12, "{} right-leg blocks", right.len());
    let head = r#"<joint name="head_pan" type="revolute"><parent link="torso"/><child link="head"/>
        <origin xyz="0 0 0.24" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="4.1" velocity="4.8"/></joint>
        <link name="head"><inertial><origin xyz="0 0 0.02"/><mass value="0.05"/>
        <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>"#;
    format!("{}{}\n{}\n{head}\n</robot>\n", &s[..first], right.join("\n"), others.join("\n"))
}

/// The shipped servo table with one servo for every joint (`"*"`), whatever its name.
fn star_servos(dir: &Path) -> PathBuf {
    let shipped = include_str!("../assets/servos.toml");
    let table = format!("{}[joints]\n\"*\" = \"xm430-w350\"\n", &shipped[..shipped.find("[joints]").unwrap()]);
    let p = dir.join("star.toml");
    std::fs::write(&p, table).unwrap();
    p
}

fn metrics(dir: &Path, tag: &str, terrain: &str, robot: &[&str]) -> serde_json::Value {
    let m = dir.join(format!("{tag}-{terrain}.json"));
    let mut args: Vec<String> =
        ["simulate", "--controller", "pid", "--terrain", terrain, "--metrics"].map(String::from).to_vec();
    args.push(m.display().to_string());
    args.extend(robot.iter().map(|s| s.to_string()));
    gaitlab(&args, &[]);
    serde_json::from_str(&std::fs::read_to_string(m).unwrap()).unwrap()
}

#[test]
fn renamed_with_a_flipped_knee_the_biped_walks_bit_for_bit_as_itself() {
    let dir = scratch_dir("layout-renamed");
    let urdf = dir.join("renamed.urdf");
    std::fs::write(&urdf, renamed_and_flipped()).unwrap();
    let servos = star_servos(&dir);
    let robot = ["--urdf", urdf.to_str().unwrap(), "--servos", servos.to_str().unwrap()];
    for terrain in ["flat", "stairs-up"] {
        assert_eq!(metrics(&dir, "renamed", terrain, &robot), metrics(&dir, "biped", terrain, &[]), "{terrain}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn reordered_with_a_held_head_the_biped_walks_every_terrain() {
    let dir = scratch_dir("layout-reordered");
    let urdf = dir.join("reordered.urdf");
    std::fs::write(&urdf, reordered_with_a_head()).unwrap();
    let servos = star_servos(&dir);
    let u = urdf.to_str().unwrap();
    // The model's order starts with the right leg and the head is held.
    let model = gaitlab(&["model".into(), "--urdf".into(), u.into()], &[]);
    assert!(model.contains("  0  j_r_hip_yaw") && model.contains("held at their posture (1): head_pan"), "{model}");
    assert!(model.contains("\nwalking: the walking commands take it"), "{model}");
    let robot = ["--urdf", u, "--servos", servos.to_str().unwrap()];
    for terrain in ["flat", "stairs-up", "stairs-down"] {
        let (m, biped) = (metrics(&dir, "reordered", terrain, &robot), metrics(&dir, "biped", terrain, &[]));
        assert_eq!(m["fell"], false, "{terrain}: {m}");
        assert_eq!(m["route_completed"], true, "{terrain}: {m}");
        let (e, b) = (m["rms_leg_error_rad"].as_f64().unwrap(), biped["rms_leg_error_rad"].as_f64().unwrap());
        assert!((e / b - 1.0).abs() < 0.05, "{terrain}: RMS leg error {e} vs the biped's {b}");
        assert!(m["zmp_inside_fraction"].as_f64().unwrap() >= 0.95, "{terrain}: {m}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The shipped biped with both arms (shoulder pitch, shoulder roll, elbow and their links) cut
/// off: a robot without arms.
fn armless() -> String {
    let start = BIPED.find(r#"  <joint name="l_shoulder_pitch""#).unwrap();
    format!("{}{}", &BIPED[..start], &BIPED[BIPED.rfind("</robot>").unwrap()..])
}

#[test]
fn a_robot_without_arms_walks_with_none() {
    let dir = scratch_dir("layout-armless");
    let urdf = dir.join("armless.urdf");
    std::fs::write(&urdf, armless()).unwrap();
    let servos = star_servos(&dir);
    let u = urdf.to_str().unwrap();
    let model = gaitlab(&["model".into(), "--urdf".into(), u.into()], &[]);
    assert!(model.contains("no arms mapped") && model.contains("\nwalking: the walking commands take it"), "{model}");
    let robot = ["--urdf", u, "--servos", servos.to_str().unwrap()];
    for terrain in ["flat", "stairs-up", "stairs-down"] {
        let m = metrics(&dir, "armless", terrain, &robot);
        assert_eq!(m["fell"], false, "{terrain}: {m}");
        assert_eq!(m["route_completed"], true, "{terrain}: {m}");
        assert!(m["zmp_inside_fraction"].as_f64().unwrap() >= 0.95, "{terrain}: {m}");
        // Scored on the 12 joints it has: "all" is the legs.
        assert_eq!(m["rms_joint_error_overall_rad"], m["rms_leg_error_rad"], "{terrain}: {m}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn without_mapped_arms_the_arm_entries_are_empty_their_references_zero_and_the_arms_held() {
    use gaitlab::model::{Model, ModelOptions};
    use gaitlab::robot::Walker;
    let check = |model: &Model, held: usize| {
        let walker = Walker::find(model).unwrap();
        assert!(!walker.layout.has_arms() && walker.layout.paper[12..].iter().all(Option::is_none));
        assert!(walker.layout.paper[..12].iter().all(Option::is_some));
        assert_eq!(walker.layout.held.len(), held);
        assert_eq!(walker.torque_scale[12..], [1.0; 6]);
        let terrain = gaitlab::app::inputs::load_terrain_for(Path::new("flat"), model).unwrap();
        let plan = walker.plan(model, &terrain).unwrap();
        let end = plan.duration();
        for k in 0..=100 {
            let s = plan.sample(end * k as f64 / 100.0);
            assert_eq!(s.q_des[12..], [0.0; 6], "at {k} %");
            assert!(s.q_des[..12].iter().any(|&q| q != 0.0));
        }
        // The paper's state reads zero for the joints the robot does not have.
        let mut paper = [1.0; 18];
        walker.layout.to_paper(&vec![0.5; model.njoints()], &mut paper);
        assert_eq!((&paper[..12], &paper[12..]), (&[0.5; 12][..], &[0.0; 6][..]));
    };
    check(&Model::from_urdf_str(&armless(), &ModelOptions::default()).unwrap(), 0);
    common::zoo_fetched();
    let talos = gaitlab::app::RobotSource { robot: Some("talos".into()), ..Default::default() }.load().unwrap();
    // Talos: head, waist, both seven-joint arms and grippers held.
    check(&talos, 20);
}
