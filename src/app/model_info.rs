//! `gaitlab model`: what the robot model is, as loaded: links, joints, mass, feet, files.

use std::path::PathBuf;

use anyhow::Result;
use serde::Serialize;

use super::robot::RobotSource;
use crate::algorithm::{center_of_mass, forward_kinematics};
use crate::model::{Data, Model, Shape, VisualGeometry};
use crate::robot::find_feet;

/// A summary of a model, as printed by `gaitlab model`.
#[derive(Debug, Serialize)]
pub struct ModelSummary {
    /// URDF robot name.
    pub name: String,
    /// Base degrees of freedom (6 for a floating base).
    pub base_dof: usize,
    /// Actuated joints.
    pub actuated_dof: usize,
    /// Configuration size nq.
    pub nq: usize,
    /// Velocity size nv.
    pub nv: usize,
    /// Total mass (kg).
    pub total_mass_kg: f64,
    /// Centre of mass at the zero pose, base frame at the origin (m).
    pub com_at_zero_pose_m: [f64; 3],
    /// Joints in coordinate order, with limits.
    pub joints: Vec<JointSummary>,
    /// Links (after fixed joints are merged), depth-first.
    pub links: Vec<LinkSummary>,
    /// URDF links merged into others or dropped, with why.
    pub merged_links: Vec<[String; 2]>,
    /// The feet found, or why none were.
    pub feet: Result<Vec<FootSummary>, String>,
    /// Every file the URDF refers to: as written, and where it was found.
    pub files: Vec<(String, PathBuf)>,
}

/// One actuated joint.
#[derive(Debug, Serialize)]
pub struct JointSummary {
    /// Index in the joint part of q.
    pub index: usize,
    /// URDF name.
    pub name: String,
    /// `revolute` or `continuous`.
    pub kind: &'static str,
    /// Axis in the child link's frame (unit).
    pub axis: [f64; 3],
    /// Lower, upper position limit (rad).
    pub limits_rad: [f64; 2],
    /// Effort limit (N·m).
    pub effort_nm: f64,
    /// Velocity limit (rad/s).
    pub velocity_rad_s: f64,
}

/// One link.
#[derive(Debug, Serialize)]
pub struct LinkSummary {
    /// Name.
    pub name: String,
    /// Parent link, none for the root.
    pub parent: Option<String>,
    /// Mass (kg), fixed children included.
    pub mass_kg: f64,
    /// World position at the zero pose (m).
    pub position_at_zero_pose_m: [f64; 3],
    /// Collision shapes, e.g. `box 0.127×0.080×0.006`, `hull 64 of 312 vertices`.
    pub collision: Vec<String>,
    /// Visual geometry, e.g. `mesh 4210 triangles`, `sphere r 0.05`.
    pub visual: Vec<String>,
}

/// A foot found by [`find_feet`].
#[derive(Debug, Serialize)]
pub struct FootSummary {
    /// `left` or `right`.
    pub side: crate::gait::Side,
    /// Its link.
    pub link: String,
    /// Sole centre in the link frame (m).
    pub sole_center_m: [f64; 3],
    /// Sole length and width (m).
    pub sole_size_m: [f64; 2],
}

fn shape_text(shape: &Shape) -> String {
    match shape {
        Shape::Cuboid { half_extents: h } => format!("box {:.3}×{:.3}×{:.3}", 2.0 * h.x, 2.0 * h.y, 2.0 * h.z),
        Shape::Cylinder { half_height, radius } => format!("cylinder r {radius:.3} l {:.3}", 2.0 * half_height),
        Shape::Sphere { radius } => format!("sphere r {radius:.3}"),
        Shape::ConvexHull { hull } => {
            format!("hull {} vertices (of {} on the full hull)", hull.vertices.len(), hull.full_vertices)
        }
    }
}

/// Summarises `model`.
pub fn summary(model: &Model) -> ModelSummary {
    let q0 = model.neutral_configuration();
    let mut data = Data::new(model);
    let com = center_of_mass(model, &mut data, &q0);
    forward_kinematics(model, &mut data, &q0);
    let feet = find_feet(model).map_err(|e| e.to_string()).map(|(feet, _)| {
        feet.iter()
            .map(|f| FootSummary {
                side: f.side,
                link: model.links[f.link].name.clone(),
                sole_center_m: f.sole.center.coords.into(),
                sole_size_m: [f.sole.length, f.sole.width],
            })
            .collect()
    });
    ModelSummary {
        name: model.name.clone(),
        base_dof: model.base_nv(),
        actuated_dof: model.njoints(),
        nq: model.nq(),
        nv: model.nv(),
        total_mass_kg: model.total_mass(),
        com_at_zero_pose_m: [com.x, com.y, com.z],
        joints: model
            .joints
            .iter()
            .enumerate()
            .map(|(index, j)| JointSummary {
                index,
                name: j.name.clone(),
                kind: if j.limits.lower.is_finite() { "revolute" } else { "continuous" },
                axis: j.axis.into_inner().into(),
                limits_rad: [j.limits.lower, j.limits.upper],
                effort_nm: j.limits.effort,
                velocity_rad_s: j.limits.velocity,
            })
            .collect(),
        links: model
            .links
            .iter()
            .zip(&data.omi)
            .map(|(l, pose)| LinkSummary {
                name: l.name.clone(),
                parent: l.parent.map(|p| model.links[p].name.clone()),
                mass_kg: l.inertia.mass,
                position_at_zero_pose_m: pose.translation.vector.into(),
                collision: l.shapes.iter().map(|s| shape_text(&s.shape)).collect(),
                visual: l
                    .visuals
                    .iter()
                    .map(|v| match &v.geometry {
                        VisualGeometry::Primitive(s) => shape_text(s),
                        VisualGeometry::Mesh(m) => format!("mesh {} triangles", m.triangles.len()),
                    })
                    .collect(),
            })
            .collect(),
        merged_links: model.merged.iter().map(|(a, b)| [a.clone(), b.clone()]).collect(),
        feet,
        files: model.files.clone(),
    }
}

/// `gaitlab model [--urdf PATH | --robot NAME] [--json]`.
pub fn model(robot: &RobotSource, json: bool) -> Result<()> {
    let s = summary(&robot.load()?);
    if json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    print!("{}", text(&s));
    Ok(())
}

/// The summary as the text `gaitlab model` prints.
pub fn text(s: &ModelSummary) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "{}: {} actuated joints + {} base DOF (nq = {}, nv = {})", s.name, s.actuated_dof, s.base_dof, s.nq, s.nv);
    let [x, y, z] = s.com_at_zero_pose_m;
    let _ = writeln!(o, "total mass {:.3} kg, centre of mass at the zero pose ({x:.4}, {y:.4}, {z:.4}) m", s.total_mass_kg);
    let _ = writeln!(o, "\njoints\n{:>3}  {:<24} {:<10} {:>20}  {:>17}  {:>7}  {:>9}", "q", "joint", "type", "axis", "limits (rad)", "effort", "velocity");
    for j in &s.joints {
        let [ax, ay, az] = j.axis;
        let _ = writeln!(
            o,
            "{:>3}  {:<24} {:<10} ({ax:>5.2}, {ay:>5.2}, {az:>5.2})  [{:>6.2}, {:>6.2}]  {:>5.1} N·m  {:>5.1} rad/s",
            j.index, j.name, j.kind, j.limits_rad[0], j.limits_rad[1], j.effort_nm, j.velocity_rad_s
        );
    }
    let _ = writeln!(o, "\nlinks (fixed children merged)\n{:<28} {:>8}  {:<28} geometry", "link", "mass", "at the zero pose (m)");
    for l in &s.links {
        let [px, py, pz] = l.position_at_zero_pose_m;
        let collision = if l.collision.is_empty() { "none".to_owned() } else { l.collision.join(", ") };
        let visual = if l.visual.is_empty() { String::new() } else { format!("; visual: {}", l.visual.join(", ")) };
        let _ = writeln!(o, "{:<28} {:>5.3} kg  ({px:>7.3}, {py:>7.3}, {pz:>7.3})  collision: {collision}{visual}", l.name, l.mass_kg);
    }
    if !s.merged_links.is_empty() {
        let _ = writeln!(o, "\nmerged or dropped URDF links");
        for [name, why] in &s.merged_links {
            let _ = writeln!(o, "  {name}: {why}");
        }
    }
    match &s.feet {
        Ok(feet) => {
            let _ = writeln!(o, "\nfeet");
            for f in feet {
                let [cx, cy, cz] = f.sole_center_m;
                let _ = writeln!(
                    o,
                    "  {:?}: {} (sole {:.3} × {:.3} m, centre ({cx:.3}, {cy:.3}, {cz:.3}) in the link frame)",
                    f.side, f.link, f.sole_size_m[0], f.sole_size_m[1]
                );
            }
        }
        Err(why) => {
            let _ = writeln!(o, "\nfeet: none found: {why}");
        }
    }
    if !s.files.is_empty() {
        let _ = writeln!(o, "\nfiles ({})", s.files.len());
        for (uri, path) in &s.files {
            let _ = writeln!(o, "  {uri} -> {}", path.display());
        }
    }
    o
}
