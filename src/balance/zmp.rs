//! The measured zero-moment point and the support polygon.
//!
//! Definition used everywhere in gaitlab (and logged as `zmp/measured`): the point `p` on the
//! horizontal plane `z = z0` about which the net contact wrench has no horizontal moment,
//!
//! `p_x = Σ (x_i f_zi − (z_i − z0) f_xi) / Σ f_zi`,  `p_y = Σ (y_i f_zi − (z_i − z0) f_yi) / Σ f_zi`,
//!
//! with `z0` the height of the lowest loaded contact point. On flat ground (all `z_i = z0`) it
//! is the centre of pressure; in double support on two treads it stays the exact ZMP of the
//! net contact wrench on the lower tread's plane (Sardain & Bessonnet 2004), which the plain
//! centre of pressure of vertical forces would not be.

use nalgebra::{Vector2, Vector3};

use crate::contact::ContactPoint;
use crate::gait::polygon;

/// Contacts carrying less than this normal force (N) do not count as loaded.
pub const LOADED_FORCE_N: f64 = 0.5;

/// The ZMP (see the module docs) of the contacts, or `None` when nothing is loaded.
pub fn measured_zmp(contacts: &[ContactPoint]) -> Option<Vector3<f64>> {
    let loaded = || loaded(contacts);
    let z0 = loaded().map(|c| c.position.z).fold(f64::INFINITY, f64::min);
    if !z0.is_finite() {
        return None;
    }
    let (mut sx, mut sy, mut fz) = (0.0, 0.0, 0.0);
    for c in loaded() {
        let dz = c.position.z - z0;
        sx += c.position.x * c.force.z - dz * c.force.x;
        sy += c.position.y * c.force.z - dz * c.force.y;
        fz += c.force.z;
    }
    Some(Vector3::new(sx / fz, sy / fz, z0))
}

/// Convex hull (counter-clockwise) of the loaded contact points projected on the ground plane.
pub fn support_polygon(contacts: &[ContactPoint]) -> Vec<Vector2<f64>> {
    polygon::convex_hull_of(loaded(contacts).map(|c| c.position.xy()).collect())
}

/// The contacts that count as loaded ([`LOADED_FORCE_N`]).
fn loaded(contacts: &[ContactPoint]) -> impl Iterator<Item = &ContactPoint> + Clone {
    contacts.iter().filter(|c| c.force.z > LOADED_FORCE_N)
}

/// The balance state of one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Balance {
    /// Measured ZMP, if any contact is loaded.
    pub zmp: Option<Vector3<f64>>,
    /// Support polygon (counter-clockwise), possibly degenerate.
    pub polygon: Vec<Vector2<f64>>,
    /// Signed distance (m) from the ZMP to the polygon's edge, positive inside.
    pub margin: Option<f64>,
}

impl Balance {
    /// Computes ZMP, support polygon and margin from the contact points.
    pub fn from_contacts(contacts: &[ContactPoint]) -> Self {
        let mut balance = Self::default();
        balance.update(contacts, &mut Vec::new());
        balance
    }

    /// [`Self::from_contacts`] in place, reusing the polygon's storage and `scratch` (the
    /// hull's input points): what the episode loop does every step, without allocating.
    pub fn update(&mut self, contacts: &[ContactPoint], scratch: &mut Vec<Vector2<f64>>) {
        self.zmp = measured_zmp(contacts);
        scratch.clear();
        scratch.extend(loaded(contacts).map(|c| c.position.xy()));
        polygon::convex_hull_into(scratch, &mut self.polygon);
        self.margin = match self.zmp {
            Some(p) if self.polygon.len() >= 3 => Some(polygon::signed_distance(&self.polygon, p.xy())),
            _ => None,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cp(x: f64, y: f64, z: f64, f: Vector3<f64>) -> ContactPoint {
        ContactPoint { link: 0, foot: 0, position: Vector3::new(x, y, z), normal: Vector3::z(), depth: 1e-3, force: f }
    }

    #[test]
    fn zmp_is_centre_of_pressure_on_flat_ground() {
        let c = [
            cp(0.0, 0.0, 0.0, Vector3::new(0.0, 0.0, 10.0)),
            cp(0.1, 0.0, 0.0, Vector3::new(0.0, 0.0, 30.0)),
            cp(0.1, 0.1, 0.0, Vector3::new(0.0, 0.0, 0.1)), // unloaded: ignored
        ];
        let p = measured_zmp(&c).unwrap();
        assert!((p - Vector3::new(0.075, 0.0, 0.0)).norm() < 1e-15);
        assert_eq!(support_polygon(&c).len(), 2);
    }

    #[test]
    fn zmp_on_two_treads_accounts_for_horizontal_forces() {
        // Upper contact 0.03 m higher pushing forward 2 N: its moment about the lower plane
        // shifts the ZMP back by 0.03·2/20 = 3 mm.
        let c = [cp(0.0, 0.0, 0.0, Vector3::new(0.0, 0.0, 10.0)), cp(0.2, 0.0, 0.03, Vector3::new(2.0, 0.0, 10.0))];
        let p = measured_zmp(&c).unwrap();
        assert!((p.x - (0.1 - 0.003)).abs() < 1e-15);
        assert_eq!(p.z, 0.0);
    }

    #[test]
    fn update_in_place_equals_a_fresh_balance() {
        let f = Vector3::new(0.0, 0.0, 10.0);
        let square = [cp(0.0, 0.0, 0.0, f), cp(0.1, 0.0, 0.0, f), cp(0.1, 0.1, 0.0, f), cp(0.0, 0.1, 0.0, f)];
        let (mut b, mut scratch) = (Balance::default(), Vec::new());
        for contacts in [&square[..], &square[..2], &[], &square[1..]] {
            b.update(contacts, &mut scratch);
            assert_eq!(b, Balance::from_contacts(contacts));
        }
        // The last set, three corners of the square: a triangle.
        assert_eq!(b.polygon.len(), 3);
    }

    #[test]
    fn nothing_loaded_means_no_zmp() {
        assert!(measured_zmp(&[]).is_none());
        let b = Balance::from_contacts(&[]);
        assert!(b.margin.is_none() && b.polygon.is_empty());
    }
}
