//! Joint position limits: a stiff one-sided spring–damper (the joint's mechanical stop) at each
//! URDF limit.
//!
//! Why a penalty stop and not a limit constraint: gaitlab's dynamics are one ABA per step with
//! penalty contacts, and no constraint solver. An exact limit constraint would need one (an
//! LCP or impulse step coupled with the foot contacts). A spring–damper at the limit is one
//! torque per joint, resolved at the 1 ms step because the armature (0.011 kg·m²) bounds every
//! joint's effective inertia from below: ω = √(k/I) ≤ √(2000/0.011) ≈ 430 rad/s, ω·dt ≈ 0.43,
//! well inside semi-implicit Euler's stability (ω·dt < 2). The stop never pulls (like the
//! contact's normal force), so a joint leaves its limit freely. Static overshoot is τ/k: the
//! 4.1 N·m stall torque plus gravity (≲ 4 N·m) sink it ≈ 4 mm, far inside the 0.02 rad the
//! issue allows; [`crate::sim::EpisodeMetrics::joint_limit_overshoot_max_rad`] reports it.

use crate::model::Model;

/// A one-sided spring–damper at each joint's position limits.
#[derive(Clone, Debug, PartialEq)]
pub struct JointStops {
    /// (lower, upper) limit of each actuated joint (rad).
    limits: Vec<(f64, f64)>,
    /// Stiffness (N·m/rad).
    pub stiffness: f64,
    /// Damping (N·m·s/rad).
    pub damping: f64,
}

/// Stop stiffness (N·m/rad): see the module docs.
pub const STOP_STIFFNESS: f64 = 2000.0;
/// Stop damping (N·m·s/rad): about critical (2√(k·I) ≈ 9.4) for the armature alone, and
/// d·dt/I ≈ 0.8 keeps the damper explicit-stable.
pub const STOP_DAMPING: f64 = 8.0;

impl JointStops {
    /// Stops at `model`'s URDF position limits.
    pub fn new(model: &Model) -> Self {
        Self {
            limits: model.joints.iter().map(|j| (j.limits.lower, j.limits.upper)).collect(),
            stiffness: STOP_STIFFNESS,
            damping: STOP_DAMPING,
        }
    }

    /// The stop torque of joint `j` at angle `q` and rate `v` (0 inside the limits).
    pub fn torque(&self, j: usize, q: f64, v: f64) -> f64 {
        let (lo, hi) = self.limits[j];
        if q > hi {
            (-self.stiffness * (q - hi) - self.damping * v).min(0.0)
        } else if q < lo {
            (self.stiffness * (lo - q) - self.damping * v).max(0.0)
        } else {
            0.0
        }
    }

    /// How far joint `j` at `q` is past its limit (rad, 0 inside).
    pub fn overshoot(&self, j: usize, q: f64) -> f64 {
        let (lo, hi) = self.limits[j];
        (q - hi).max(lo - q).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::aba;
    use crate::model::{Data, ModelOptions};

    #[test]
    fn the_stop_never_pulls_and_is_zero_inside() {
        let model = Model::from_urdf_str(crate::app::inputs::BIPED_URDF, &ModelOptions::default()).unwrap();
        let stops = JointStops::new(&model);
        let knee = model.joint_index("l_knee").unwrap(); // limits [0, 2.3]
        assert_eq!(stops.torque(knee, 1.0, 5.0), 0.0);
        assert!((stops.torque(knee, -0.01, 0.0) - 20.0).abs() < 1e-12);
        assert!((stops.torque(knee, -0.01, -1.0) - 28.0).abs() < 1e-12);
        assert_eq!(stops.torque(knee, -0.001, 10.0), 0.0, "leaving fast: no pull");
        assert!((stops.torque(knee, 2.31, 0.0) + 20.0).abs() < 1e-9);
        assert!((stops.overshoot(knee, -0.015) - 0.015).abs() < 1e-15);
    }

    /// A knee driven at full stall torque into its limit (hyperextension), on a welded robot
    /// under gravity, stops within the 0.02 rad tolerance and settles at ≈ τ/k.
    #[test]
    fn a_joint_driven_into_its_limit_stops_within_tolerance() {
        let opts = ModelOptions { floating_base: false, ..Default::default() };
        let model = Model::from_urdf_str(crate::app::inputs::BIPED_URDF, &opts).unwrap();
        let stops = JointStops::new(&model);
        let knee = model.joint_index("l_knee").unwrap();
        let mut data = Data::new(&model);
        let (dt, n) = (1e-3, model.nv());
        let mut q = nalgebra::DVector::zeros(n);
        q[knee] = 0.5;
        let mut v = nalgebra::DVector::zeros(n);
        let mut tau = nalgebra::DVector::zeros(n);
        let f_ext = vec![crate::spatial::Force::zero(); model.nlinks()];
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            for j in 0..n {
                tau[j] = stops.torque(j, q[j], v[j]);
            }
            tau[knee] -= 4.1;
            let ddq = aba(&model, &mut data, &q, &v, &tau, &f_ext);
            v.axpy(dt, ddq, 1.0);
            q.axpy(dt, &v, 1.0);
            worst = worst.max(stops.overshoot(knee, q[knee]));
        }
        assert!(worst < 0.02, "overshoot {worst}");
        assert!(worst > 1e-3, "the joint did reach the stop ({worst})");
        assert!((q[knee] + 4.1 / STOP_STIFFNESS).abs() < 2e-3, "settles near −τ/k: {}", q[knee]);
    }
}
