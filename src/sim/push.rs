//! A push: an external force on the torso's centre of mass over a short interval.
//!
//! The push-recovery literature (e.g. Stephens & Atkeson; Pratt et al.'s capture point work)
//! specifies pushes by their impulse; a real push lasts 0.05–0.2 s. A push of impulse `ι` is
//! applied here as the constant force `ι/T` over `T` (0.1 s by default), not as a jump of the
//! velocity in one step: the contact springs and the joint servos see the load a hand would
//! apply, and the total momentum change is still exactly `ι` (plus what the ground returns).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A push on the torso.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Push {
    /// When it starts (s of simulated time).
    pub start_s: f64,
    /// How long it lasts (s, > 0).
    pub duration_s: f64,
    /// Its impulse (N·s, world frame).
    pub impulse_ns: [f64; 3],
}

impl Push {
    /// The force (N, world frame) the push applies during the step that starts at `t`.
    pub fn force_at(&self, t: f64) -> Vector3<f64> {
        if t >= self.start_s && t < self.start_s + self.duration_s {
            Vector3::from(self.impulse_ns) / self.duration_s
        } else {
            Vector3::zeros()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_integrates_to_the_impulse() {
        let p = Push { start_s: 0.5, duration_s: 0.1, impulse_ns: [0.9, -0.3, 0.0] };
        let dt = 1e-3;
        let total: Vector3<f64> = (0..2000).map(|k| p.force_at(k as f64 * dt) * dt).sum();
        assert!((total - Vector3::new(0.9, -0.3, 0.0)).norm() < 1e-9, "{total}");
        assert_eq!(p.force_at(0.49), Vector3::zeros());
        assert_eq!(p.force_at(0.6 + 1e-9), Vector3::zeros());
    }
}
