//! Fall detection: an event that ends the episode and is reported, never hidden.

use serde::{Deserialize, Serialize};

/// Why an episode ended early.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FallReason {
    /// The torso origin came closer to the terrain below it than the limit.
    BaseTooLow {
        /// Height above the terrain (m).
        height_m: f64,
    },
    /// The torso's up axis tilted beyond the limit.
    Tilt {
        /// Angle between the torso's z axis and the vertical (rad).
        angle_rad: f64,
    },
    /// A link other than a foot touched the terrain.
    LinkContact {
        /// The link's name.
        link: String,
    },
    /// The state became non-finite (NaN or ∞) at this step.
    Diverged {
        /// The step index.
        step: u64,
    },
}

impl std::fmt::Display for FallReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BaseTooLow { height_m } => write!(f, "torso {height_m:.3} m above the terrain"),
            Self::Tilt { angle_rad } => write!(f, "torso tilted {:.0}°", angle_rad.to_degrees()),
            Self::LinkContact { link } => write!(f, "{link} touched the terrain"),
            Self::Diverged { step } => write!(f, "state became non-finite at step {step}"),
        }
    }
}

/// Thresholds of fall detection.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallCriteria {
    /// Minimum torso-origin height above the terrain below it (m). The hip sits ≈ 0.21 m above
    /// the sole when walking; 0.12 m means the legs have folded.
    pub min_base_height: f64,
    /// Maximum torso tilt from vertical (rad). 45° by default: the plan keeps the torso
    /// upright, and at 45° the torso's own centre of mass (0.1 m above the hips) lies 7 cm
    /// off the hips' vertical, more than the sole's 6.4 cm half-length, which ankle torque
    /// cannot bring back: the robot is falling. A tighter limit would call recoverable wobbles
    /// falls; a looser one only simulates the fall for longer before ending the episode.
    pub max_tilt: f64,
}

impl Default for FallCriteria {
    fn default() -> Self {
        Self { min_base_height: 0.12, max_tilt: 45f64.to_radians() }
    }
}
