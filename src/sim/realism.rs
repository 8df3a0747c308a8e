//! Which plant an episode simulates: the servo-real robot (default) or the paper's idealised
//! one, so that a user can see what each element of realism changes.

use serde::{Deserialize, Serialize};

use super::latency::ControlTiming;
use crate::sensing::SensingParams;

/// The plant's kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PlantKind {
    /// Servo envelopes, joint stops, encoders, IMU, foot force sensing, control period and
    /// latency.
    #[default]
    Real,
    /// The paper's plant: controllers read the true state every step and their torques, clamped
    /// only at the URDF effort limit, act at once; joints have no stops.
    Ideal,
}

impl PlantKind {
    /// Its name on the command line and in metrics (`real`, `ideal`).
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Real => "real",
            PlantKind::Ideal => "ideal",
        }
    }
}

impl std::str::FromStr for PlantKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "real" => Ok(PlantKind::Real),
            "ideal" => Ok(PlantKind::Ideal),
            _ => Err(format!("unknown plant `{s}` (expected real or ideal)")),
        }
    }
}

/// The plant and what the controllers see of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct PlantConfig {
    /// Real or ideal.
    pub kind: PlantKind,
    /// Control period and latency (the real plant's; the ideal plant controls every step at
    /// once).
    pub timing: ControlTiming,
    /// Sensor noise and rate estimation (the real plant's).
    pub sensing: SensingParams,
}
