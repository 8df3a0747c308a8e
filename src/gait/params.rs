//! Gait parameters (TOML-overridable, every field has a default).
use super::GaitError;
use serde::Deserialize;

/// Tunable numbers of the walking pattern. Any subset can be given in TOML; the rest keep the
/// defaults (`#[serde(default)]`), unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaitParams {
    /// Distance (m) between consecutive footprints along the route on flat ground (a foot
    /// advances twice this per swing). Default 0.05.
    pub step_length: f64,
    /// Lateral distance (m) between the foot centres; default 0.10 = the hip spacing.
    pub step_width: f64,
    /// Swing apex clearance (m) of the sole above the higher of lift-off and touchdown
    /// surfaces on level steps and steps down. Default 0.025.
    pub step_height: f64,
    /// Swing apex clearance (m) of the sole above the upper tread on steps up. Default 0.04.
    /// Larger than `step_height` because the trailing foot, lifted behind the crouched hip, is
    /// tilted toe-down by up to 0.5 rad (see `plan`'s swing-foot tilt), which drops its toe by
    /// up to 30 mm below the sole centre: with 0.025 the planned toe passed the first stair
    /// nose 2 mm above it, and the ≈ 20 mm lag of the joint PID's swing foot behind the plan
    /// drove the toe into the riser (32 N backwards, torso pitched back, fall). 0.04 leaves
    /// 12 mm at the nose; 0.045 needs more ankle pitch than the joint allows.
    pub ascent_step_height: f64,
    /// Duration (s) of one step = double support + single support on routes without stairs.
    /// Default 0.6.
    pub step_duration: f64,
    /// Duration (s) of one step on a route with stairs. Default 1.2: a stair swing travels a
    /// whole tread and the riser on top, and with the flat 0.6 s its joint rates reached
    /// 20 rad/s, four times the 4.8 rad/s actuator limit.
    pub stair_step_duration: f64,
    /// Fraction of `step_duration` spent in double support. Default 0.3.
    pub double_support_ratio: f64,
    /// CoM height (m) above the rear foot's surface (see `plan`). Default 0.21: knees bent,
    /// hip 0.15 m above the ankle. The window is narrow: lower, a flat stance foot behind the
    /// hip needs more ankle pitch than ±1.2 rad; higher, the rear leg cannot span a tread, and
    /// on the 0.14 m × 0.025 m stairs going down the lead leg cannot reach the lower tread
    /// (0.215 already breaks the 4.8 rad/s rate limit there, 0.205 the ankle limit).
    pub com_height: f64,
    /// Minimum horizontal gap (m) between a foot and a stair nose or riser, for planted feet
    /// and swinging ones below the nose: a tread must be at least foot length + 2 × this.
    /// Default 0.005, so the 0.127 m foot fits the 0.14 m treads.
    pub nose_clearance: f64,
    /// Smallest horizontal gap (m) between the heel and the riser behind it on a tread reached
    /// going down the stairs. Default 0.02. The foot sits in the middle of the tread unless that
    /// leaves a smaller gap; then it sits forward, its toe overhanging the lower nose (by
    /// 7 mm on the 0.127 m foot and 0.14 m treads). Why: a swinging foot trails its plan at
    /// touchdown (the PID preset's by ≈ 1 cm); centred, with 6.5 mm to spare, the trailing heel
    /// came down on the upper nose and rolled the robot over (PID preset from 3 of 10 perturbed
    /// starts, MCIWO-NN from 1). Going up, a trailing foot lands toward the nose behind it,
    /// where it overhangs harmlessly, so the ascent keeps the middle of the tread.
    pub descent_heel_gap: f64,
    /// Share of a stair's rise (in [0, 1)) by which the CoM dips while the lead leg steps down
    /// to the lower tread, back up over the double support after its touchdown. Default 0: the
    /// CoM keeps the upper tread's height until the rear foot follows (`Timeline::base_z`).
    /// A walker uses [`DESCENT_DIP`] for a robot whose descent cannot be planned without it.
    pub descent_dip: f64,
    /// Standing double support (s) before the first and after the last step. Default 1.0.
    pub stand_duration: f64,
    /// Shoulder pitch swing amplitude (rad), opposite to the same-side hip pitch. Default 0.2.
    pub arm_swing: f64,
    /// Constant elbow angle (rad, flexion negative). Default −0.3.
    pub elbow: f64,
    /// Outward shoulder roll (rad, applied +left / −right). Default 0.1.
    pub shoulder_roll: f64,
}

impl Default for GaitParams {
    fn default() -> Self {
        GaitParams {
            step_length: 0.05,
            step_width: 0.10,
            step_height: 0.025,
            ascent_step_height: 0.04,
            step_duration: 0.6,
            stair_step_duration: 1.2,
            double_support_ratio: 0.3,
            com_height: 0.21,
            nose_clearance: 0.005,
            descent_heel_gap: 0.02,
            descent_dip: 0.0,
            stand_duration: 1.0,
            arm_swing: 0.2,
            elbow: -0.3,
            shoulder_roll: 0.1,
        }
    }
}

impl GaitParams {
    /// Parses a TOML table of overrides.
    pub fn from_toml_str(s: &str) -> Result<GaitParams, GaitError> {
        let p: GaitParams = toml::from_str(s).map_err(|e| GaitError::ParamToml(e.message().to_owned()))?;
        p.validate()?;
        Ok(p)
    }

    /// Step duration and double-support duration (s) on a route with or without stairs.
    pub fn step_timing(&self, stairs: bool) -> (f64, f64) {
        let step = if stairs { self.stair_step_duration } else { self.step_duration };
        (step, step * self.double_support_ratio)
    }

    /// Swing apex clearance (m) of a swing that climbs `rise` (m): `ascent_step_height` when
    /// it goes up, `step_height` otherwise.
    pub fn apex_clearance(&self, rise: f64) -> f64 {
        if rise > 1e-9 {
            self.ascent_step_height
        } else {
            self.step_height
        }
    }

    /// Double-support duration (s) without stairs.
    pub fn double_support(&self) -> f64 {
        self.step_duration * self.double_support_ratio
    }

    /// Single-support (swing) duration (s) without stairs.
    pub fn single_support(&self) -> f64 {
        self.step_duration - self.double_support()
    }

    /// Rejects non-finite or out-of-range values, naming the parameter.
    pub fn validate(&self) -> Result<(), GaitError> {
        let positive = [
            ("step_length", self.step_length),
            ("step_width", self.step_width),
            ("step_height", self.step_height),
            ("ascent_step_height", self.ascent_step_height),
            ("step_duration", self.step_duration),
            ("stair_step_duration", self.stair_step_duration),
            ("com_height", self.com_height),
            ("stand_duration", self.stand_duration),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(GaitError::Param { name, value, reason: "must be finite and > 0" });
            }
        }
        let r = self.double_support_ratio;
        if !(r > 0.0 && r < 1.0) {
            return Err(GaitError::Param { name: "double_support_ratio", value: r, reason: "must be in (0, 1)" });
        }
        let others = [
            ("nose_clearance", self.nose_clearance),
            ("arm_swing", self.arm_swing),
            ("elbow", self.elbow),
            ("shoulder_roll", self.shoulder_roll),
        ];
        for (name, value) in others {
            if !value.is_finite() {
                return Err(GaitError::Param { name, value, reason: "must be finite" });
            }
        }
        let gap = self.descent_heel_gap;
        if !(gap.is_finite() && gap >= 0.0) {
            return Err(GaitError::Param { name: "descent_heel_gap", value: gap, reason: "must be finite and ≥ 0" });
        }
        let dip = self.descent_dip;
        if !(0.0..1.0).contains(&dip) {
            return Err(GaitError::Param { name: "descent_dip", value: dip, reason: "must be in [0, 1)" });
        }
        Ok(())
    }
}

/// The [`GaitParams::descent_dip`] a walker plans a robot's descent with when the lead leg
/// cannot reach the lower tread at the upper tread's height (see `Walker::plan`).
///
/// 0.3, measured on the iCub (scratch builds, PID preset, real plant, seeds 0–4): the dip lets
/// its descent plan at a larger share of its scaled rise the deeper it is (0.54 at 0.3, 0.63 at
/// 0.4, 0.815 at 0.6 with the rise back over half the double support), but only 0.3 walked
/// every seed (0.4: 1 fall of 5; 0.6: 3). Deeper, the stance knee folds further while the lead
/// swings and the CoM comes back up fast in the double support.
pub const DESCENT_DIP: f64 = 0.3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_overrides_a_subset_and_rejects_unknown_keys() {
        let p = GaitParams::from_toml_str("step_length = 0.04\n").unwrap();
        assert_eq!(p.step_length, 0.04);
        assert_eq!(p.step_width, GaitParams::default().step_width);
        assert!(GaitParams::from_toml_str("step_lenght = 0.04\n").unwrap_err().to_string().contains("step_lenght"));
        let e = GaitParams::from_toml_str("double_support_ratio = 1.5\n").unwrap_err();
        assert!(e.to_string().contains("double_support_ratio"));
        let e = GaitParams::from_toml_str("descent_heel_gap = -0.01\n").unwrap_err();
        assert!(e.to_string().contains("descent_heel_gap"));
        for bad in ["1.0", "-0.1", "nan"] {
            let e = GaitParams::from_toml_str(&format!("descent_dip = {bad}\n")).unwrap_err();
            assert!(e.to_string().contains("descent_dip"), "{bad}: {e}");
        }
    }
}
