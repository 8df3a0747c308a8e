//! The compliant contact force law, one contact point at a time.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of the compliant contact model, per contact point.
///
/// Sized for the 3.1 kg biped: a box–box manifold between a flat sole and a tread has four
/// points, so in single support the total normal stiffness is `4 · stiffness` = 32 kN/m and the
/// static sink under the robot's 30.6 N weight is ≈ 1 mm; `damping` makes that mode (3 kg on
/// 32 kN/m, ω ≈ 100 rad/s) about critically damped (ζ ≈ 0.65) without making the explicit
/// damping term stiff for a 0.15 kg foot at the 1 ms step (c·dt/m ≈ 2.7 per foot is avoided by
/// the joints' reflected inertia, which makes the foot's effective mass > 0.5 kg).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Normal stiffness, N/m per contact point.
    pub stiffness: f64,
    /// Normal damping, N·s/m per contact point (acts only while it pushes: no pull).
    pub damping: f64,
    /// Tangential anchor-spring stiffness, N/m per contact point.
    pub tangential_stiffness: f64,
    /// Tangential anchor-spring damping, N·s/m per contact point.
    pub tangential_damping: f64,
    /// Distance (m) at which parry starts reporting a pair, so manifolds exist before touching.
    pub prediction: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            stiffness: 8000.0,
            damping: 100.0,
            tangential_stiffness: 8000.0,
            tangential_damping: 60.0,
            prediction: 0.002,
        }
    }
}

/// Normal force magnitude for penetration `depth` (m, > 0 inside) growing at `depth_rate` (m/s).
///
/// `f_n = max(0, k·δ + c·δ̇)` for δ > 0, else 0: a Kelvin–Voigt contact clamped so that the
/// damper cannot pull the foot onto the ground as it lifts off.
pub fn normal_force(p: &ContactParams, depth: f64, depth_rate: f64) -> f64 {
    if depth <= 0.0 {
        return 0.0;
    }
    (p.stiffness * depth + p.damping * depth_rate).max(0.0)
}

/// Spring-anchored Coulomb friction at one contact point.
///
/// `point` is the contact point on the foot, `anchor` its tie point on the terrain, `v_t` the
/// point's tangential velocity, `n` the unit contact normal (pointing into the foot), `mu` the
/// friction coefficient and `f_n` the normal force. Returns the tangential force on the foot;
/// when the spring force exceeds the cone `μ·f_n` the force is scaled onto the cone and `anchor`
/// is moved so that the spring alone carries `μ·f_n` (the point slips).
pub fn friction_force(
    p: &ContactParams,
    point: &Vector3<f64>,
    anchor: &mut Vector3<f64>,
    v_t: &Vector3<f64>,
    n: &Vector3<f64>,
    mu: f64,
    f_n: f64,
) -> Vector3<f64> {
    let mut d = point - *anchor;
    d -= n * n.dot(&d);
    let f = -p.tangential_stiffness * d - p.tangential_damping * v_t;
    let cap = mu * f_n;
    let norm = f.norm();
    if norm <= cap {
        return f;
    }
    // Slip: the force lies on the cone and the anchor moves so that the spring alone carries
    // it (stretch −f_slip/k_t), whatever part the damper had in exceeding the cone.
    let f_slip = f * (cap / norm);
    *anchor = point - n * n.dot(&(point - *anchor)) + f_slip / p.tangential_stiffness;
    f_slip
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_force_never_pulls() {
        let p = ContactParams::default();
        assert_eq!(normal_force(&p, -1e-3, 0.0), 0.0);
        assert_eq!(normal_force(&p, 1e-3, -10.0), 0.0);
        assert!((normal_force(&p, 1e-3, 0.0) - 8.0).abs() < 1e-12);
        assert!((normal_force(&p, 1e-3, 0.01) - 9.0).abs() < 1e-12);
    }

    #[test]
    fn friction_sticks_inside_the_cone() {
        let p = ContactParams::default();
        let n = Vector3::z();
        let point = Vector3::new(1e-4, 0.0, 0.0);
        let mut anchor = Vector3::zeros();
        let f = friction_force(&p, &point, &mut anchor, &Vector3::zeros(), &n, 0.8, 10.0);
        assert!((f - Vector3::new(-0.8, 0.0, 0.0)).norm() < 1e-12);
        assert_eq!(anchor, Vector3::zeros());
    }

    #[test]
    fn friction_slips_on_the_cone_and_moves_the_anchor() {
        let p = ContactParams::default();
        let n = Vector3::z();
        let point = Vector3::new(0.01, 0.0, 0.0);
        let mut anchor = Vector3::zeros();
        let f = friction_force(&p, &point, &mut anchor, &Vector3::zeros(), &n, 0.5, 10.0);
        assert!((f.norm() - 5.0).abs() < 1e-12, "force on the cone: {f}");
        assert!(f.x < 0.0);
        // The anchor now sits μ f_n / k_t behind the point.
        assert!((anchor.x - (0.01 - 5.0 / 8000.0)).abs() < 1e-12);
        // Next step, same point: the spring alone is exactly on the cone.
        let f2 = friction_force(&p, &point, &mut anchor, &Vector3::zeros(), &n, 0.5, 10.0);
        assert!((f2.norm() - 5.0).abs() < 1e-9);
    }
}
