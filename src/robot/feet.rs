//! Finding a robot's two feet and the soles it stands on.
//!
//! At the zero pose (base at the origin, every joint at 0) the feet are the two links whose
//! collision geometry reaches lowest, in two separate branches of the tree (neither is the
//! other's ancestor), within [`FEET_HEIGHT_TOLERANCE_M`] of each other. Left is the one on the
//! robot's left: +y of the base frame for a robot that faces +x, −y for one that faces −x
//! (iCub's models do). A robot faces the way its soles reach past its ankles (toes are longer
//! than heels); a sole centred on its ankle is taken to face +x.
//!
//! A sole is what touches flat ground: the points of the foot's collision shapes within
//! [`SOLE_BAND_M`] of its lowest point (a box's bottom corners, a sphere's lowest point, a
//! hull's lowest vertices), their bounding rectangle in the foot frame.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use super::RobotError;
use crate::algorithm::forward_kinematics;
use crate::gait::Side;
use crate::model::{Data, Model, Shape};

/// How far apart in height the two feet may be at the zero pose (m).
pub const FEET_HEIGHT_TOLERANCE_M: f64 = 0.02;

/// How far above a foot's lowest point a point still belongs to its sole (m).
pub const SOLE_BAND_M: f64 = 0.003;

/// A foot: its link, side and sole.
#[derive(Clone, Debug, PartialEq)]
pub struct Foot {
    /// The foot link's index.
    pub link: usize,
    /// Which foot.
    pub side: Side,
    /// Its sole.
    pub sole: Sole,
}

/// A foot's sole, in the foot link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Sole {
    /// Centre of the sole, on its lowest plane.
    pub center: Point3<f64>,
    /// Extent along the robot's forward direction at the zero pose (m).
    pub length: f64,
    /// Extent across it (m).
    pub width: f64,
    /// The sole's axes in the foot link frame (x along `length`, y across, z out of the ground):
    /// a box foot's own axes, else the world's at the zero pose.
    pub axes: UnitQuaternion<f64>,
    /// Whether the foot's collision geometry is this sole's box alone (the shipped biped's sole
    /// plate); otherwise the foot meets the terrain through [`Sole::plate`].
    pub is_box: bool,
}

/// Thickness (m) of the plate a foot meets the terrain with ([`Sole::plate`]).
pub const SOLE_PLATE_M: f64 = 0.01;

impl Sole {
    /// The box a foot meets the terrain with when its collision geometry is not one box: the
    /// sole's rectangle, [`SOLE_PLATE_M`] thick, its bottom face on the sole's plane; its
    /// placement in the foot link frame and half extents. `None` for a box foot, whose box is
    /// already that (and is used as it is, so the biped's contacts keep their bits).
    ///
    /// Why not the URDF's own shapes: a real foot stands on a rigid sole, and the shapes that
    /// stand for it are approximations that differ from it where stairs are concerned. The G1's
    /// four 5 mm corner balls leave no support at all once the toe balls pass a stair nose (the
    /// sole's front half rests on that nose), and the mesh hulls of Talos's and the iCub's feet
    /// meet flat ground on one to three of their bottom vertices, rocking. With the plate,
    /// walking the PID preset on the real plant (seeds 0–4), Talos's flat walks go from 3 falls
    /// in 5 to none; the feet above the sole no longer touch the terrain (the swing keeps its
    /// clearance above the sole).
    pub fn plate(&self) -> Option<(Isometry3<f64>, Vector3<f64>)> {
        if self.is_box {
            return None;
        }
        let up = self.axes * Vector3::z();
        let placement = Isometry3::from_parts((self.center.coords + up * (0.5 * SOLE_PLATE_M)).into(), self.axes);
        Some((placement, Vector3::new(0.5 * self.length, 0.5 * self.width, 0.5 * SOLE_PLATE_M)))
    }
}

/// The feet of `model`, left first, and whether it faces +x (`true`) or −x.
pub fn find_feet(model: &Model) -> Result<([Foot; 2], bool), RobotError> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &model.neutral_configuration());
    let poses = &data.omi;
    // Each link's lowest world point at the zero pose, for links with collision geometry.
    let lowest: Vec<Option<f64>> =
        (0..model.nlinks()).map(|l| link_points(model, l, &poses[l]).iter().map(|p| p.z).reduce(f64::min)).collect();
    let fail = |problem: String| RobotError::NoFeet { robot: model.name.clone(), problem };
    let mut order: Vec<usize> = (0..model.nlinks()).filter(|&i| lowest[i].is_some()).collect();
    order.sort_by(|&a, &b| lowest[a].unwrap_or(0.0).total_cmp(&lowest[b].unwrap_or(0.0)));
    let Some(&first) = order.first() else {
        let hint = match model.links.iter().any(|l| !l.visuals.is_empty()) {
            true => " (--visual-collision makes links without it collide with their visuals)",
            false => "",
        };
        return Err(fail(format!("no link has collision geometry, so no foot can stand on the ground{hint}")));
    };
    let related = |a: usize, b: usize| ancestor(model, a, b) || ancestor(model, b, a);
    let below = || {
        let mut joints = Vec::new();
        let mut l = first;
        while let Some(p) = model.links[l].parent {
            joints.push(model.joints[l - 1].name.as_str());
            l = p;
        }
        joints.reverse();
        match joints.is_empty() {
            true => format!("`{}` (the root link)", model.links[first].name),
            false => format!("`{}` (below joints {})", model.links[first].name, joints.join(", ")),
        }
    };
    let Some(&second) = order.iter().find(|&&l| !related(l, first)) else {
        return Err(fail(format!("only one branch of the tree reaches the ground, {}: two feet are needed", below())));
    };
    let (z1, z2) = (lowest[first].unwrap_or(0.0), lowest[second].unwrap_or(0.0));
    if z2 - z1 > FEET_HEIGHT_TOLERANCE_M {
        return Err(fail(format!(
            "one foot on the ground at the zero pose, {}; the next branch's lowest link `{}` is {:.3} m higher \
             (two feet are needed, within {FEET_HEIGHT_TOLERANCE_M} m of each other)",
            below(),
            model.links[second].name,
            z2 - z1
        )));
    }
    let soles = [first, second].map(|l| sole(model, l, &poses[l]));
    let lateral = (poses[first].translation.vector - poses[second].translation.vector).normalize();
    let faces_plus_x =
        match [first, second].map(|l| knee_swing(model, poses, l, &lateral)).iter().flatten().sum::<f64>() {
            // Knees bend so that the feet swing back.
            swing if swing.abs() > 1e-6 => swing < 0.0,
            // No knee found: the soles' reach past the ankles.
            _ => {
                let reach = |(l, s): (&usize, &Sole)| (poses[*l] * s.center).x - poses[*l].translation.vector.x;
                [first, second].iter().zip(&soles).map(reach).sum::<f64>() >= -1e-3
            }
        };
    let y = |l: usize| poses[l].translation.vector.y;
    let first_is_left = (y(first) > y(second)) == faces_plus_x;
    let [s1, s2] = soles;
    let (left, right) = if first_is_left {
        (Foot { link: first, side: Side::Left, sole: s1 }, Foot { link: second, side: Side::Right, sole: s2 })
    } else {
        (Foot { link: second, side: Side::Left, sole: s2 }, Foot { link: first, side: Side::Right, sole: s1 })
    };
    Ok(([left, right], faces_plus_x))
}

/// How a leg's knee moves its foot along x when it flexes: the knee is the joint of the chain
/// from the base to `foot` whose axis (at the zero pose) lies along `lateral` (a pitch joint)
/// and whose height is nearest the middle of the leg; it flexes toward its larger limit. The
/// x component of the foot's velocity for a unit flexion rate; `None` without such a joint.
fn knee_swing(model: &Model, poses: &[Isometry3<f64>], foot: usize, lateral: &Vector3<f64>) -> Option<f64> {
    let mut chain = Vec::new();
    let mut link = foot;
    while let Some(parent) = model.links[link].parent {
        chain.push(link);
        link = parent;
    }
    let top = chain.last().map(|&l| poses[l].translation.vector.z)?;
    let middle = (top + poses[foot].translation.vector.z) / 2.0;
    let knee = chain
        .iter()
        .filter(|&&l| (poses[l].rotation * model.joints[l - 1].axis.into_inner()).dot(lateral).abs() > 0.9)
        .min_by(|&&a, &&b| {
            let d = |l: usize| (poses[l].translation.vector.z - middle).abs();
            d(a).total_cmp(&d(b))
        })?;
    let joint = &model.joints[knee - 1];
    let flex = if joint.limits.upper.abs() >= joint.limits.lower.abs() { 1.0 } else { -1.0 };
    let axis = poses[*knee].rotation * joint.axis.into_inner();
    let arm = poses[foot].translation.vector - poses[*knee].translation.vector;
    Some(flex * axis.cross(&arm).x)
}

/// Whether `a` is `b` or an ancestor of it.
fn ancestor(model: &Model, a: usize, mut b: usize) -> bool {
    loop {
        if a == b {
            return true;
        }
        match model.links[b].parent {
            Some(p) => b = p,
            None => return false,
        }
    }
}

/// The sole of foot link `link` (world placement `pose` at the zero pose) in its frame. A foot
/// of one box (the shipped biped's sole plate) has its bottom face's centre, computed as it
/// always was so the biped's numbers keep their bits.
///
/// A ball in the band counts with its rim (its lowest point ± its radius across the ground): a
/// sole whose corners are balls reaches as far as they do (the G1's 0.170 m between the centres
/// of its corner balls is a 0.180 m sole).
fn sole(model: &Model, link: usize, pose: &Isometry3<f64>) -> Sole {
    let shapes = &model.links[link].shapes;
    if let [s] = shapes.as_slice() {
        if let Shape::Cuboid { half_extents: h } = s.shape {
            return Sole {
                center: s.placement * Point3::new(0.0, 0.0, -h.z),
                length: 2.0 * h.x,
                width: 2.0 * h.y,
                axes: s.placement.rotation,
                is_box: true,
            };
        }
    }
    // The band and its rectangle in world axes at the zero pose, then into the foot frame.
    let points = link_points(model, link, pose);
    let low = points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let rims = shapes.iter().filter_map(|s| match s.shape {
        Shape::Sphere { radius } => Some((pose * s.placement * Point3::origin() - Vector3::z() * radius, radius)),
        _ => None,
    });
    let rims: Vec<Point3<f64>> = rims
        .filter(|(p, _)| p.z <= low + SOLE_BAND_M)
        .flat_map(|(p, r)| [p + Vector3::x() * r, p - Vector3::x() * r, p + Vector3::y() * r, p - Vector3::y() * r])
        .collect();
    let band = points.iter().filter(|p| p.z <= low + SOLE_BAND_M).chain(&rims);
    let (lo, hi) = band.fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
        (lo.inf(&p.coords), hi.sup(&p.coords))
    });
    let center = pose.inverse() * Point3::new((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0, low);
    Sole { center, length: hi.x - lo.x, width: hi.y - lo.y, axes: pose.rotation.inverse(), is_box: false }
}

/// The lowest world height (m) of link `link`'s collision shapes at world placement `pose`
/// (+∞ for a link without any).
pub fn lowest_point(model: &Model, link: usize, pose: &Isometry3<f64>) -> f64 {
    link_points(model, link, pose).iter().map(|p| p.z).fold(f64::INFINITY, f64::min)
}

/// World points of link `link`'s collision shapes at world placement `pose` that include each
/// shape's lowest point: a box's corners, a sphere's lowest point, a cylinder's rims (16 points
/// each), a hull's vertices.
fn link_points(model: &Model, link: usize, pose: &Isometry3<f64>) -> Vec<Point3<f64>> {
    let mut out = Vec::new();
    for s in &model.links[link].shapes {
        let at = pose * s.placement;
        match &s.shape {
            Shape::Sphere { radius } => out.push(at * Point3::origin() - Vector3::z() * *radius),
            shape => out.extend(shape_points(shape).into_iter().map(|p| at * p)),
        }
    }
    out
}

/// A box's corners, a cylinder's rims (16 points each), a hull's vertices, in the shape frame.
fn shape_points(shape: &Shape) -> Vec<Point3<f64>> {
    match shape {
        Shape::Cuboid { half_extents: h } => (0..8)
            .map(|i| {
                let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
            })
            .collect(),
        Shape::Sphere { .. } => vec![Point3::origin()],
        Shape::Cylinder { half_height, radius } => (0..32)
            .map(|i| {
                let a = (i % 16) as f64 * std::f64::consts::TAU / 16.0;
                let y = if i < 16 { -half_height } else { *half_height };
                Point3::new(radius * a.cos(), y, radius * a.sin())
            })
            .collect(),
        Shape::ConvexHull { hull } => hull.vertices.clone(),
    }
}
