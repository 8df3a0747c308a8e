//! The joints' servos as data: a TOML servo table (`assets/servos.toml`) maps every actuated
//! joint to a servo model, whose torque–speed envelope ([`envelope`]) and encoder the real plant
//! simulates.

pub mod envelope;
mod table;

pub use envelope::Servo;
pub use table::{ServoSpec, ServoTable};

use std::path::PathBuf;

use crate::shown::shown;

/// The shipped servo table, `assets/servos.toml` (XM430-W350 on every joint).
pub const SERVOS_TOML: &str = include_str!("../../assets/servos.toml");

/// Why a servo table was rejected: one line naming the file, the servo or joint, and the field.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum ServoError {
    /// The file could not be read.
    #[error("cannot read servo table {path}: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error's text.
        reason: String,
    },
    /// Malformed TOML, or unknown or missing keys.
    #[error("servo table TOML: {0}")]
    Parse(String),
    /// A servo's field is not a positive finite number.
    #[error("servo table: `servos.{servo}.{field}` must be a positive finite number, got {}", shown(.value))]
    Field {
        /// The servo model.
        servo: String,
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A `[joints]` entry names a joint the robot does not have.
    #[error("servo table: `joints.{0}` is not a joint of the robot")]
    UnknownJoint(String),
    /// An actuated joint has no `[joints]` entry.
    #[error("servo table: joint `{0}` has no entry in `[joints]`")]
    MissingJoint(String),
    /// A `[joints]` entry names a servo model that `[servos]` does not define.
    #[error("servo table: `joints.{joint}` names servo `{servo}`, which `[servos]` does not define")]
    UnknownServo {
        /// The joint.
        joint: String,
        /// The servo model it names.
        servo: String,
    },
}
