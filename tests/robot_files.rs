//! A real robot's description as a user brings it: meshes found through `package://`,
//! `--package-dir` and relative paths, and every kind of bad file refused in one line naming
//! it, with a non-zero exit and no panic.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn gaitlab(args: &[&str], env: &[(&str, &str)]) -> (bool, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gaitlab"));
    cmd.args(args).current_dir(env!("CARGO_MANIFEST_DIR")).env_remove("ROS_PACKAGE_PATH");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn fails_with(args: &[&str], env: &[(&str, &str)], needles: &[&str]) {
    let (ok, _, err) = gaitlab(args, env);
    assert!(!ok, "{args:?} succeeded");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: `{}` lacks `{n}`", lines[0]);
    }
}

/// A package folder `DIR/pkg` with `meshes/` and `urdf/`, fresh for each test.
fn package(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-robot-files-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
    std::fs::create_dir_all(dir.join("pkg/urdf")).unwrap();
    std::fs::write(dir.join("pkg/meshes/box.STL"), BOX_STL).unwrap();
    dir
}

/// A 4 × 2 × 1 cm box as ASCII STL (12 triangles).
const BOX_STL: &str = {
    "solid b
facet normal 0 0 -1
outer loop
vertex -0.02 -0.01 -0.005
vertex -0.02 0.01 -0.005
vertex 0.02 0.01 -0.005
endloop
endfacet
facet normal 0 0 -1
outer loop
vertex -0.02 -0.01 -0.005
vertex 0.02 0.01 -0.005
vertex 0.02 -0.01 -0.005
endloop
endfacet
facet normal 0 0 1
outer loop
vertex -0.02 -0.01 0.005
vertex 0.02 0.01 0.005
vertex -0.02 0.01 0.005
endloop
endfacet
facet normal 0 0 1
outer loop
vertex -0.02 -0.01 0.005
vertex 0.02 -0.01 0.005
vertex 0.02 0.01 0.005
endloop
endfacet
endsolid b
"
};

/// Two legs of two links each, the feet drawn by `mesh` (a `<mesh>` element) and the rest by
/// `joint_extra` inserted into the left knee's `<joint>` (type and so on).
fn robot(mesh: &str, knee_type: &str, extra: &str) -> String {
    let inertial = r#"<inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial>"#;
    let leg = |side: &str, y: f64, kind: &str| {
        format!(
            r#"<link name="{side}_shin">{inertial}<collision><geometry><cylinder radius="0.01" length="0.1"/></geometry></collision></link>
            <link name="{side}_foot">{inertial}<visual><geometry>{mesh}</geometry></visual><collision><geometry>{mesh}</geometry></collision></link>
            <joint name="{side}_hip" type="revolute"><parent link="base"/><child link="{side}_shin"/><origin xyz="0 {y} -0.05"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="5"/></joint>
            <joint name="{side}_knee" type="{kind}"><parent link="{side}_shin"/><child link="{side}_foot"/><origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="5"/>{extra}</joint>"#
        )
    };
    format!(
        r#"<robot name="r"><link name="base">{inertial}<collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision></link>{}{}</robot>"#,
        leg("l", 0.05, knee_type),
        leg("r", -0.05, "revolute").replace(extra, "")
    )
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_owned()
}

#[test]
fn a_robot_with_package_meshes_loads_and_prints_its_files_and_feet() {
    let dir = package("good");
    let urdf = write(
        &dir.join("pkg/urdf"),
        "r.urdf",
        &robot(r#"<mesh filename="package://pkg/meshes/box.stl"/>"#, "revolute", ""),
    );
    // Found from the folders above the URDF (the extension's case forgiven)...
    let (ok, out, err) = gaitlab(&["model", "--urdf", &urdf], &[]);
    assert!(ok, "{err}");
    assert!(out.contains("package://pkg/meshes/box.stl ->") && out.contains("box.STL"), "{out}");
    assert!(out.contains("Left: l_foot") && out.contains("Right: r_foot"), "{out}");
    assert!(out.contains("hull 8 vertices"), "{out}");
    // ...and a copy elsewhere through --package-dir, or ROS_PACKAGE_PATH.
    let other = std::env::temp_dir().join(format!("gaitlab-robot-files-{}-alone.urdf", std::process::id()));
    std::fs::copy(&urdf, &other).unwrap();
    let other = other.to_str().unwrap();
    let root = dir.to_str().unwrap();
    assert!(gaitlab(&["model", "--urdf", other, "--package-dir", root], &[]).0);
    assert!(gaitlab(&["model", "--urdf", other], &[("ROS_PACKAGE_PATH", root)]).0);
    fails_with(&["model", "--urdf", other], &[], &["unknown package `pkg`", "l_foot"]);
    // JSON carries the same.
    let (ok, out, _) = gaitlab(&["model", "--urdf", &urdf, "--json"], &[]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["feet"]["Ok"][0]["link"], "l_foot");
    assert_eq!(v["files"][0][0], "package://pkg/meshes/box.stl");
}

#[test]
fn bad_robot_files_are_one_line_each() {
    let dir = package("bad");
    let urdf_dir = dir.join("pkg/urdf");
    let mesh = |f: &str| format!(r#"<mesh filename="{f}"/>"#);
    write(&dir.join("pkg/meshes"), "empty.stl", "solid e\nendsolid e\n");
    write(&dir.join("pkg/meshes"), "nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write(
        &dir.join("pkg/meshes"),
        "garbage.stl",
        "\u{1}\u{2} this is not an STL file at all, nor is it binary STL-sized",
    );
    write(&dir.join("pkg/meshes"), "garbage.obj", "v 0 0\nf 1 2 9\n");
    write(&dir.join("pkg/meshes"), "garbage.dae", "<COLLADA><library_geometries><geometry><mesh><source>");
    let cases: Vec<(String, Vec<&str>)> = vec![
        (robot(&mesh("../meshes/missing.stl"), "revolute", ""), vec!["missing.stl", "not found", "tried"]),
        (robot(&mesh("package://nopkg/box.stl"), "revolute", ""), vec!["unknown package `nopkg`"]),
        (robot(&mesh("../meshes/empty.stl"), "revolute", ""), vec!["empty.stl", "no triangles"]),
        (robot(&mesh("../meshes/nan.obj"), "revolute", ""), vec!["nan.obj"]),
        (robot(&mesh("../meshes/garbage.stl"), "revolute", ""), vec!["garbage.stl"]),
        (robot(&mesh("../meshes/garbage.obj"), "revolute", ""), vec!["garbage.obj"]),
        (robot(&mesh("../meshes/garbage.dae"), "revolute", ""), vec!["garbage.dae"]),
        (robot(r#"<mesh filename="../meshes/box.STL" scale="0 1 1"/>"#, "revolute", ""), vec!["box.STL", "scale"]),
        (robot(r#"<mesh filename="../meshes/box.STL" scale="nan 1 1"/>"#, "revolute", ""), vec!["scale"]),
        (robot(&mesh("../meshes/box.STL"), "prismatic", ""), vec!["l_knee", "prismatic"]),
        (robot(&mesh("../meshes/box.STL"), "floating", ""), vec!["l_knee", "floating"]),
        (
            robot(&mesh("../meshes/box.STL"), "revolute", r#"<mimic joint="nobody"/>"#),
            vec!["l_knee", "unknown joint `nobody`"],
        ),
        (robot(&mesh("../meshes/box.STL"), "revolute", r#"<mimic joint="l_hip"/>"#), vec!["l_knee", "mimics `l_hip`"]),
    ];
    for (i, (text, needles)) in cases.iter().enumerate() {
        let urdf = write(&urdf_dir, &format!("case{i}.urdf"), text);
        fails_with(&["model", "--urdf", &urdf], &[], needles);
        // The same refusal from a command that builds a plant.
        fails_with(&["simulate", "--controller", "hold", "--urdf", &urdf], &[], needles);
    }
    let xacro = write(&urdf_dir, "r.urdf.xacro", "<robot/>");
    fails_with(&["model", "--urdf", &xacro], &[], &["xacro", "r.urdf.xacro"]);
    let sdf = write(&urdf_dir, "r.sdf", "<?xml version='1.0'?><sdf version='1.7'><model name='m'/></sdf>");
    fails_with(&["model", "--urdf", &sdf], &[], &["SDF"]);
    fails_with(&["model", "--robot", "op3"], &[], &["unknown robot `op3`", "g1"]);
    // A zoo robot the walking commands cannot walk (Bolt: three-joint legs): said in one line.
    common::zoo_fetched();
    fails_with(&["simulate", "--robot", "bolt"], &[], &["robot `bolt", "Left leg", "--controller hold"]);
    // A cache that cannot be made: the fetch says where and why, in one line.
    fails_with(
        &["model", "--robot", "g1"],
        &[("GAITLAB_CACHE", "/proc/gaitlab-cache")],
        &["fetching the robot zoo", "/proc/gaitlab-cache"],
    );
    fails_with(&["model", "--urdf", &xacro, "--package-dir", "/no/such/dir"], &[], &["--package-dir", "/no/such/dir"]);
}

#[test]
fn a_mimic_on_a_fixed_joint_is_ignored_and_a_world_link_is_dropped() {
    let dir = package("habits");
    let text = robot(r#"<mesh filename="package://pkg/meshes/box.stl"/>"#, "revolute", "");
    let with_world = text.replace(
        r#"<robot name="r">"#,
        r#"<robot name="r"><link name="world"/><joint name="w" type="fixed"><parent link="world"/><child link="base"/></joint>
           <link name="sensor"/><joint name="s" type="fixed"><parent link="base"/><child link="sensor"/><mimic joint="l_hip"/></joint>"#,
    );
    let urdf = write(&dir.join("pkg/urdf"), "w.urdf", &with_world);
    let (ok, out, err) = gaitlab(&["model", "--urdf", &urdf], &[]);
    assert!(ok, "{err}");
    assert!(out.starts_with("r: 4 actuated joints + 6 base DOF"), "{out}");
    assert!(out.contains("world: massless link above the floating base, dropped"), "{out}");
    assert!(out.contains("sensor: fixed to `base`, merged into it"), "{out}");
}
