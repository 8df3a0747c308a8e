//! Parsing and checking the servo table.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use super::{Servo, ServoError};
use crate::model::Model;

/// One servo model's datasheet numbers (at the stated supply voltage).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// Supply voltage the numbers hold at (V); documentation only.
    pub voltage_v: f64,
    /// Stall torque (N·m).
    pub stall_torque_nm: f64,
    /// No-load output speed (rev/min).
    pub no_load_speed_rpm: f64,
    /// Encoder counts per output revolution.
    pub encoder_counts_per_rev: u32,
    /// Gear ratio (motor turns per output turn); documentation only, the armature is a model
    /// option ([`crate::model::ModelOptions::armature`]).
    pub gear_ratio: f64,
}

/// The `[joints]` key that names the servo of every joint not listed.
pub const ANY_JOINT: &str = "*";

/// The whole table: servo models, and the model driving each joint.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoTable {
    /// Servo models by name.
    pub servos: BTreeMap<String, ServoSpec>,
    /// Servo model name by joint name.
    pub joints: BTreeMap<String, String>,
}

impl ServoTable {
    /// Parses and checks a table (every servo field positive and finite).
    pub fn from_toml_str(text: &str) -> Result<Self, ServoError> {
        let table: ServoTable =
            toml::from_str(text).map_err(|e| ServoError::Parse(crate::toml_error::one_line(text, &e)))?;
        for (name, s) in &table.servos {
            let fields = [
                ("voltage_v", s.voltage_v),
                ("stall_torque_nm", s.stall_torque_nm),
                ("no_load_speed_rpm", s.no_load_speed_rpm),
                ("encoder_counts_per_rev", f64::from(s.encoder_counts_per_rev)),
                ("gear_ratio", s.gear_ratio),
            ];
            if let Some((field, value)) = fields.into_iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
                return Err(ServoError::Field { servo: name.clone(), field, value });
            }
        }
        Ok(table)
    }

    /// Reads a table from a file.
    pub fn from_toml_file(path: &Path) -> Result<Self, ServoError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ServoError::Read { path: path.to_path_buf(), reason: e.to_string() })?;
        Self::from_toml_str(&text)
    }

    /// The shipped table ([`super::SERVOS_TOML`]).
    pub fn shipped() -> Self {
        Self::from_toml_str(super::SERVOS_TOML).expect("the shipped servo table is valid (tested)")
    }

    /// The servo of each of `model`'s actuated joints, in joint order. The key `"*"` in
    /// `[joints]` names the servo of every joint not listed (a real robot's 29 joints need not
    /// be listed one by one).
    ///
    /// # Errors
    /// An entry for a joint the model does not have, a joint without an entry (and no `"*"`),
    /// or an entry naming an undefined servo.
    pub fn servos_for(&self, model: &Model) -> Result<Vec<Servo>, ServoError> {
        if let Some(j) = self.joints.keys().find(|j| *j != ANY_JOINT && model.joint_index(j).is_none()) {
            return Err(ServoError::UnknownJoint(j.clone()));
        }
        model
            .joints
            .iter()
            .map(|joint| {
                let name = self
                    .joints
                    .get(&joint.name)
                    .or_else(|| self.joints.get(ANY_JOINT))
                    .ok_or_else(|| ServoError::MissingJoint(joint.name.clone()))?;
                let spec = self
                    .servos
                    .get(name)
                    .ok_or_else(|| ServoError::UnknownServo { joint: joint.name.clone(), servo: name.clone() })?;
                Ok(Servo::from_spec(spec))
            })
            .collect()
    }
}

/// The first line of a (multi-line) TOML error, so every error stays one line.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::inputs::BIPED_URDF;
    use crate::model::ModelOptions;

    fn biped() -> Model {
        Model::from_urdf_str(BIPED_URDF, &ModelOptions::default()).unwrap()
    }

    #[test]
    fn shipped_table_covers_the_biped_with_the_xm430_numbers() {
        let servos = ServoTable::shipped().servos_for(&biped()).unwrap();
        assert_eq!(servos.len(), 18);
        let s = servos[3];
        assert_eq!(s.stall_torque, 4.1);
        assert!((s.no_load_speed - 46.0 * std::f64::consts::TAU / 60.0).abs() < 1e-12);
        assert_eq!(s.encoder_resolution, std::f64::consts::TAU / 4096.0);
    }

    #[test]
    fn bad_tables_name_the_field_or_joint() {
        let bad_torque = SERVOS.replace("stall_torque_nm = 4.1", "stall_torque_nm = -1.0");
        assert_eq!(
            ServoTable::from_toml_str(&bad_torque).unwrap_err().to_string(),
            "servo table: `servos.xm430-w350.stall_torque_nm` must be a positive finite number, got -1"
        );
        let nan_speed = SERVOS.replace("no_load_speed_rpm = 46.0", "no_load_speed_rpm = nan");
        assert!(matches!(
            ServoTable::from_toml_str(&nan_speed),
            Err(ServoError::Field { field: "no_load_speed_rpm", .. })
        ));
        let unknown = format!("{SERVOS}\nl_tail = \"xm430-w350\"\n");
        assert_eq!(
            ServoTable::from_toml_str(&unknown).unwrap().servos_for(&biped()),
            Err(ServoError::UnknownJoint("l_tail".into()))
        );
        let missing = SERVOS.replace("r_elbow = \"xm430-w350\"\n", "");
        assert_eq!(
            ServoTable::from_toml_str(&missing).unwrap().servos_for(&biped()),
            Err(ServoError::MissingJoint("r_elbow".into()))
        );
        let undefined = SERVOS.replace("l_knee = \"xm430-w350\"", "l_knee = \"mx-28\"");
        assert!(matches!(
            ServoTable::from_toml_str(&undefined).unwrap().servos_for(&biped()),
            Err(ServoError::UnknownServo { .. })
        ));
        // "*" covers every joint not listed.
        let star = SERVOS.replace("r_elbow = \"xm430-w350\"\n", "\"*\" = \"xm430-w350\"\n");
        assert_eq!(ServoTable::from_toml_str(&star).unwrap().servos_for(&biped()).unwrap().len(), 18);
        let typo = SERVOS.replace("gear_ratio", "gear_ration");
        let e = ServoTable::from_toml_str(&typo).unwrap_err().to_string();
        assert!(e.starts_with("servo table TOML:") && !e.contains('\n'), "{e}");
    }

    const SERVOS: &str = super::super::SERVOS_TOML;
}
