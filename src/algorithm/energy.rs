use nalgebra::{DVector, Isometry3, Vector3};

use super::kinematics::{update_placements, update_velocities};
use crate::model::{Data, Model};
use crate::spatial::Force;

/// The whole-body centre of mass in the world frame (m).
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &DVector<f64>) -> Vector3<f64> {
    update_placements(model, data, q);
    weighted_com(model, data) / model.total_mass()
}

/// [`center_of_mass`] from world placements of the links already at hand (`poses[i]` of link
/// i, e.g. the plant's [`crate::sim::Plant::link_poses`]): no kinematics pass. Equal to it to
/// rounding (quaternion rather than matrix placements).
///
/// # Panics
/// If `poses.len() != model.nlinks()`.
pub fn center_of_mass_at(model: &Model, poses: &[Isometry3<f64>]) -> Vector3<f64> {
    assert_eq!(poses.len(), model.nlinks(), "{} poses for {} links", poses.len(), model.nlinks());
    let weighted: Vector3<f64> = model
        .links
        .iter()
        .zip(poses)
        .map(|(link, x)| x.transform_point(&link.inertia.com.into()).coords * link.inertia.mass)
        .sum();
    weighted / model.total_mass()
}

/// `Σ mᵢ cᵢ` in the world frame, from `data.oxi`.
fn weighted_com(model: &Model, data: &Data) -> Vector3<f64> {
    model.links.iter().zip(&data.oxi).map(|(link, x)| x.transform_point(&link.inertia.com) * link.inertia.mass).sum()
}

/// Kinetic energy `½ vᵀ M(q) v` (J): the links' `½ vᵢ · Iᵢ vᵢ` plus the rotors'
/// `½ armature q̇²`.
///
/// # Panics
/// If `q` or `v` have the wrong length.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> f64 {
    update_placements(model, data, q);
    update_velocities(model, data, Some(v));
    let links: f64 = model.links.iter().zip(&data.v).map(|(link, vi)| vi.dot(&link.inertia.mul_motion(vi))).sum();
    let rotors: f64 = model
        .joints
        .iter()
        .zip(&v.as_slice()[model.base_nv()..])
        .map(|(joint, rate)| joint.armature * rate * rate)
        .sum();
    0.5 * (links + rotors)
}

/// Gravitational potential energy `−Σ mᵢ g · cᵢ` (J), zero at the world origin's height.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn potential_energy(model: &Model, data: &mut Data, q: &DVector<f64>) -> f64 {
    update_placements(model, data, q);
    -model.gravity.dot(&weighted_com(model, data))
}

/// Total spatial momentum of the links in the world frame about the world origin:
/// `linear` = Σ mᵢ ċᵢ, `angular` = angular momentum about the origin. Rotor (armature)
/// momentum is not included: the armature is a reflected inertia on the joint axis only and
/// does not couple with the base, so this is the quantity conserved in free flight.
///
/// # Panics
/// If `q` or `v` have the wrong length.
pub fn momentum(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> Force {
    update_placements(model, data, q);
    update_velocities(model, data, Some(v));
    model
        .links
        .iter()
        .enumerate()
        .map(|(i, link)| data.oxi[i].act_force(&link.inertia.mul_motion(&data.v[i])))
        .fold(Force::zero(), |acc, h| acc + h)
}

/// Centroidal momentum: [`momentum`] with the angular part taken about the centre of mass
/// (world axes).
pub fn centroidal_momentum(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> Force {
    let h = momentum(model, data, q, v);
    let com = weighted_com(model, data) / model.total_mass();
    Force::new(h.linear, h.angular - com.cross(&h.linear))
}
