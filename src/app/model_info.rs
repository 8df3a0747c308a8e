//! `gaitlab model`: what the robot model is, as loaded: links, joints, mass, feet, files.

use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::Serialize;

use super::robot::RobotSource;
use crate::algorithm::{center_of_mass, forward_kinematics};
use crate::model::{Data, Model, Shape, VisualGeometry};
use crate::robot::{find_feet, ArmRole, JointMapFile, LegRole, RobotMap};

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
    /// The robot map, or why it could not be built.
    pub map: Result<MapSummary, String>,
    /// Whether the walking commands take the robot, with the gait sized for it, or why not
    /// ([`RobotSource::check_walks`], [`crate::robot::Walker`]).
    pub walking: Result<String, String>,
    /// The built-in stairs (`stairs-up`, `stairs-down`) as sized for the robot and whether its
    /// gait plans them; empty when the walking commands do not take it.
    pub stairs: Vec<StairsSummary>,
}

/// A built-in staircase as sized for the robot ([`crate::robot::Walker::terrain`]).
#[derive(Debug, Serialize)]
pub struct StairsSummary {
    /// The terrain's name.
    pub terrain: &'static str,
    /// Rise (m) of one step.
    pub rise_m: f64,
    /// Tread (m) of one step.
    pub tread_m: f64,
    /// The rise over the shipped file's × the robot's length scale: below 1 where the stairs
    /// shrank for the robot's reach.
    pub share_of_scaled_rise: f64,
    /// Why its gait does not plan them, when it does not.
    pub refused: Option<String>,
}

/// The robot map ([`RobotMap`]) by joint names.
#[derive(Debug, Serialize)]
pub struct MapSummary {
    /// Whether the robot faces +x of its base frame.
    pub faces_plus_x: bool,
    /// Distance between the hip-pitch joints (m).
    pub hip_width_m: f64,
    /// Left leg, right leg.
    pub legs: Vec<LegSummary>,
    /// Left arm, right arm (empty when none was found).
    pub arms: Vec<Vec<(ArmRole, String, f64)>>,
    /// Joints held at their posture.
    pub held: Vec<String>,
}

/// One leg of the map.
#[derive(Debug, Serialize)]
pub struct LegSummary {
    /// `left` or `right`.
    pub side: crate::gait::Side,
    /// (role, joint, sign) in the paper's order.
    pub joints: Vec<(LegRole, String, f64)>,
    /// Thigh, shank, ankle-to-sole and hip-to-sole lengths (m).
    pub thigh_m: f64,
    /// Knee to ankle (m).
    pub shank_m: f64,
    /// Ankle to sole (m).
    pub sole_depth_m: f64,
    /// Hip to sole at the zero pose (m).
    pub length_m: f64,
}

fn map_summary(model: &Model, map: &RobotMap) -> MapSummary {
    let name = |j: usize| model.joints[j].name.clone();
    MapSummary {
        faces_plus_x: map.faces_plus_x,
        hip_width_m: map.hip_width,
        legs: map
            .legs
            .iter()
            .map(|l| LegSummary {
                side: l.side,
                joints: LegRole::ALL.iter().zip(&l.joints).map(|(r, m)| (*r, name(m.joint), m.sign)).collect(),
                thigh_m: l.thigh,
                shank_m: l.shank,
                sole_depth_m: l.sole_depth,
                length_m: l.length,
            })
            .collect(),
        arms: map
            .arms
            .iter()
            .flatten()
            .map(|a| ArmRole::ALL.iter().zip(&a.joints).map(|(r, m)| (*r, name(m.joint), m.sign)).collect())
            .collect(),
        held: map.held.iter().map(|&j| name(j)).collect(),
    }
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
    /// The same axis in the base link's frame at the zero pose: what the robot map reads roles
    /// from (hip yaw about up, roll about forward, …) and a joint map's author compares.
    pub axis_in_base: [f64; 3],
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

/// Summarises `model` with `map` (found, or with a joint map's overrides) and whether it walks.
fn summary_with(
    model: &Model,
    map: Result<RobotMap, crate::robot::RobotError>,
    walking: Result<String, String>,
    stairs: Vec<StairsSummary>,
) -> ModelSummary {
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
                axis_in_base: (data.omi[0].rotation.inverse() * data.omi[index + 1].rotation * j.axis.into_inner())
                    .into(),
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
        map: map.map(|m| map_summary(model, &m)).map_err(|e| e.to_string()),
        walking,
        stairs,
    }
}

/// The built-in stairs sized for `model` by `walker`, each planned once.
fn stairs_summary(model: &Model, walker: &crate::robot::Walker) -> Vec<StairsSummary> {
    let named = super::inputs::TERRAINS.iter().filter(|(name, _)| name.starts_with("stairs"));
    named
        .filter_map(|&(name, text)| {
            let shipped = crate::terrain::Terrain::from_toml_str(text).ok()?.stairs?;
            let terrain = walker.terrain(model, text).ok()?;
            let sized = terrain.stairs.as_ref()?;
            Some(StairsSummary {
                terrain: name,
                rise_m: sized.rise,
                tread_m: sized.tread,
                share_of_scaled_rise: sized.rise / (shipped.rise * walker.scale.length),
                refused: walker.plan(model, &terrain).err().map(|e| e.to_string()),
            })
        })
        .collect()
}

/// A joint map file (`--joint-map`), one-line errors naming it.
pub fn load_joint_map(path: &std::path::Path) -> Result<JointMapFile> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read joint map `{}`", path.display()))?;
    toml::from_str(&text)
        .map_err(|e| anyhow::anyhow!("joint map `{}`: {}", path.display(), crate::toml_error::one_line(&text, &e)))
}

/// `gaitlab model [--urdf PATH | --robot NAME] [--joint-map FILE] [--write-joint-map FILE] [--json]`.
pub fn model(robot: &RobotSource, json: bool, write: Option<&std::path::Path>) -> Result<()> {
    if let Some(w) = write {
        super::output::check_writable(w)?;
    }
    let model = robot.load()?;
    let map = RobotMap::find(&model);
    if let Some(w) = write {
        let map = map.as_ref().map_err(|e| anyhow::anyhow!("no joint map to write: {e}"))?;
        let text = toml::to_string(&map.to_file(&model))?;
        let head =
            format!("# Joint map of `{}` as gaitlab found it: edit, then pass it with --joint-map.\n", model.name);
        std::fs::write(w, head + &text).with_context(|| format!("cannot write `{}`", w.display()))?;
    }
    // A `--servos` table is checked against the joints (and summed up in the text).
    let servos = robot.servos.as_ref().map(|_| robot.servos(&model)).transpose()?;
    let mut stairs = Vec::new();
    let walking = robot.check_walks(&model).map_err(|e| e.to_string()).and_then(|()| {
        let w = crate::robot::Walker::find(&model).map_err(|e| e.to_string())?;
        stairs = stairs_summary(&model, &w);
        let g = &w.gait;
        Ok(format!(
            "leg {:.2} × the biped's, mass {:.2} ×: steps {:.3} m in {:.2} s (stairs {:.2} s), stance {:.3} m, \
             CoM {:.3} m above the sole, swing apex {:.3} m ({:.3} m up stairs)",
            w.scale.length,
            w.scale.mass,
            g.step_length,
            g.step_duration,
            g.stair_step_duration,
            g.step_width,
            g.com_height,
            g.step_height,
            g.ascent_step_height
        ))
    });
    let s = summary_with(&model, map, walking, stairs);
    if json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    print!("{}", text(&s));
    if let (Some(table), Some(servos)) = (&robot.servos, servos) {
        let weakest = servos.iter().map(|s| s.stall_torque).fold(f64::INFINITY, f64::min);
        println!(
            "servos: {} joints from `{}` (stall torque {weakest:.3}–{:.3} N·m)",
            servos.len(),
            table.display(),
            servos.iter().map(|s| s.stall_torque).fold(0.0, f64::max)
        );
    }
    if let Some(w) = write {
        println!("joint map written to {}", w.display());
    }
    Ok(())
}

/// The summary as the text `gaitlab model` prints.
pub fn text(s: &ModelSummary) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: {} actuated joints + {} base DOF (nq = {}, nv = {})",
        s.name, s.actuated_dof, s.base_dof, s.nq, s.nv
    );
    let [x, y, z] = s.com_at_zero_pose_m;
    let _ =
        writeln!(o, "total mass {:.3} kg, centre of mass at the zero pose ({x:.4}, {y:.4}, {z:.4}) m", s.total_mass_kg);
    let w = s.joints.iter().map(|j| j.name.len()).max().unwrap_or(5).max(5);
    let _ = writeln!(
        o,
        "\njoints\n{:>3}  {:<w$} {:<10} {:<20}  {:<20}  {:<16}  {:>10}  {:>11}",
        "q", "joint", "type", "axis (child frame)", "axis (base, zero q)", "limits (rad)", "effort", "velocity"
    );
    for j in &s.joints {
        // Shown to two decimals, without the "-0.00" of a rounding-level negative.
        let tidy = |a: [f64; 3]| a.map(|x| (x * 100.0).round() / 100.0 + 0.0);
        let [ax, ay, az] = tidy(j.axis);
        let [bx, by, bz] = tidy(j.axis_in_base);
        let _ = writeln!(
            o,
            "{:>3}  {:<w$} {:<10} ({ax:>5.2}, {ay:>5.2}, {az:>5.2})  ({bx:>5.2}, {by:>5.2}, {bz:>5.2})  [{:>6.2}, {:>6.2}]  {:>6.1} N·m  {:>5.1} rad/s",
            j.index, j.name, j.kind, j.limits_rad[0], j.limits_rad[1], j.effort_nm, j.velocity_rad_s
        );
    }
    let _ = writeln!(
        o,
        "\nlinks (fixed children merged)\n{:<28} {:>8}  {:<28} geometry",
        "link", "mass", "at the zero pose (m)"
    );
    for l in &s.links {
        let [px, py, pz] = l.position_at_zero_pose_m;
        let collision = if l.collision.is_empty() { "none".to_owned() } else { l.collision.join(", ") };
        let visual = if l.visual.is_empty() { String::new() } else { format!("; visual: {}", l.visual.join(", ")) };
        let _ = writeln!(
            o,
            "{:<28} {:>5.3} kg  ({px:>7.3}, {py:>7.3}, {pz:>7.3})  collision: {collision}{visual}",
            l.name, l.mass_kg
        );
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
    match &s.map {
        Ok(m) => {
            let facing = if m.faces_plus_x { "+x" } else { "-x" };
            let _ = writeln!(o, "\nrobot map (faces {facing} of its base frame, hips {:.3} m apart)", m.hip_width_m);
            for l in &m.legs {
                let roles: Vec<String> = l
                    .joints
                    .iter()
                    .map(|(r, j, s)| format!("{r:?} {j}{}", if *s < 0.0 { " (−)" } else { "" }))
                    .collect();
                let _ = writeln!(o, "  {:?} leg: {}", l.side, roles.join(", "));
                let _ = writeln!(
                    o,
                    "    thigh {:.3} m, shank {:.3} m, ankle to sole {:.3} m, hip to sole {:.3} m",
                    l.thigh_m, l.shank_m, l.sole_depth_m, l.length_m
                );
            }
            for (arm, side) in m.arms.iter().zip(["Left", "Right"]) {
                let roles: Vec<String> =
                    arm.iter().map(|(r, j, s)| format!("{r:?} {j}{}", if *s < 0.0 { " (−)" } else { "" })).collect();
                let _ = writeln!(o, "  {side} arm: {}", roles.join(", "));
            }
            if m.arms.is_empty() {
                let _ = writeln!(o, "  no arms mapped (no shoulder pitch, shoulder roll and elbow found by their axes): every arm joint is held");
            }
            let _ = writeln!(o, "  held at their posture ({}): {}", m.held.len(), m.held.join(", "));
        }
        Err(why) => {
            let _ = writeln!(o, "\nrobot map: none: {why}");
        }
    }
    match &s.walking {
        Ok(sizes) => {
            let _ = writeln!(o, "\nwalking: the walking commands take it (compare, train, evaluate, reproduce, …)");
            let _ = writeln!(o, "  gait: {sizes}");
            for st in &s.stairs {
                let share = match st.share_of_scaled_rise {
                    x if x > 1.0 - 1e-9 => "its scaled rise".to_owned(),
                    x => format!("{x:.2} × its scaled rise, shrunk to the legs' reach"),
                };
                let planned = st.refused.as_ref().map_or(String::new(), |why| format!("; not planned: {why}"));
                let (rise, tread) = (st.rise_m, st.tread_m);
                let _ = writeln!(o, "  {}: {rise:.4} × {tread:.3} m ({share}){planned}", st.terrain);
            }
        }
        Err(why) => {
            let _ = writeln!(o, "\nwalking: no: {why}");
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
