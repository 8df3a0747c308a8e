//! The TOML schema of a scenario file and its validation into a [`Scenario`].

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::ScenarioError;

/// The shipped scenarios, by name, compiled into the binary (like the terrains).
pub const SHIPPED: [(&str, &str); 7] = [
    ("nominal", include_str!("../../scenarios/nominal.toml")),
    ("push", include_str!("../../scenarios/push.toml")),
    ("payload", include_str!("../../scenarios/payload.toml")),
    ("model-error", include_str!("../../scenarios/model-error.toml")),
    ("friction", include_str!("../../scenarios/friction.toml")),
    ("sensing", include_str!("../../scenarios/sensing.toml")),
    ("terrain", include_str!("../../scenarios/terrain.toml")),
];

/// A closed interval `[lo, hi]` a parameter is drawn from uniformly (`lo = hi` fixes it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// Where a push points, relative to the walking direction (the terrain's reference line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Along the walk.
    Forward,
    /// Against the walk.
    Backward,
    /// To the walker's left.
    Left,
    /// To the walker's right.
    Right,
}

impl Direction {
    /// Name as in the files.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Backward => "backward",
            Direction::Left => "left",
            Direction::Right => "right",
        }
    }
}

/// A family of conditions with its parameter ranges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "family")]
pub enum Family {
    /// The training conditions (initial-pose perturbation only).
    Nominal,
    /// Pushes on the torso: episode `k` takes direction `k mod D` and magnitude
    /// `(k div D) mod M`, so every (direction, magnitude) gets the same number of episodes.
    Push {
        /// Directions, cycled.
        directions: Vec<Direction>,
        /// Impulse magnitudes (N·s), swept.
        impulse_ns: Vec<f64>,
        /// How long a push lasts (s).
        duration_s: f64,
        /// When it comes, as a fraction of the walk's planned duration (drawn uniformly).
        phase: Range,
    },
    /// A point mass on the torso.
    Payload {
        /// Its mass as a fraction of the robot's total mass.
        mass_fraction: Range,
        /// Its horizontal distance from the torso's CoM (m), in a uniformly random direction.
        com_offset_m: Range,
    },
    /// Per-link and per-joint scale factors of the plant's dynamics parameters.
    ModelError {
        /// Link mass scale.
        mass_scale: Range,
        /// Link rotational inertia scale (about its CoM).
        inertia_scale: Range,
        /// Joint viscous damping scale.
        damping_scale: Range,
        /// Joint armature (reflected rotor inertia) scale.
        armature_scale: Range,
    },
    /// The terrain's Coulomb friction coefficient.
    Friction {
        /// μ.
        mu: Range,
    },
    /// The real plant's sensor noise (standard deviations) and latency.
    Sensing {
        /// Encoder noise before quantisation (rad).
        encoder_noise_rad: Range,
        /// IMU attitude noise per axis (rad).
        attitude_noise_rad: Range,
        /// IMU rate noise per axis (rad/s).
        gyro_noise_rad_s: Range,
        /// Magnitude of the IMU's constant attitude bias per axis (rad; each axis's sign drawn
        /// at random).
        attitude_bias_rad: Range,
        /// Magnitude of the IMU's constant gyro bias per axis (rad/s; signs at random).
        gyro_bias_rad_s: Range,
        /// Foot force noise per axis (N).
        force_noise_n: Range,
        /// Sensing-to-actuation latency in whole control periods, drawn uniformly from
        /// `lo..=hi`.
        latency_periods: (u64, u64),
    },
    /// Nominal conditions on terrains of its own (instead of the evaluation's), by shipped name
    /// or file.
    Terrain {
        /// The terrains.
        terrains: Vec<String>,
    },
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Name (from the file).
    pub name: String,
    /// One line on what it does.
    pub description: String,
    /// The family and its ranges.
    pub family: Family,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioToml {
    name: String,
    description: String,
    nominal: Option<EmptyToml>,
    push: Option<PushToml>,
    payload: Option<PayloadToml>,
    model_error: Option<ModelErrorToml>,
    friction: Option<FrictionToml>,
    terrain: Option<TerrainToml>,
    sensing: Option<SensingToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SensingToml {
    encoder_noise_rad: [f64; 2],
    attitude_noise_rad: [f64; 2],
    gyro_noise_rad_s: [f64; 2],
    #[serde(default)]
    attitude_bias_rad: [f64; 2],
    #[serde(default)]
    gyro_bias_rad_s: [f64; 2],
    force_noise_n: [f64; 2],
    latency_periods: [u64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TerrainToml {
    terrains: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EmptyToml {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PushToml {
    directions: Vec<Direction>,
    impulse_ns: Vec<f64>,
    duration_s: f64,
    phase: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PayloadToml {
    mass_fraction: [f64; 2],
    com_offset_m: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelErrorToml {
    mass_scale: [f64; 2],
    inertia_scale: [f64; 2],
    damping_scale: [f64; 2],
    armature_scale: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionToml {
    mu: [f64; 2],
}

/// A range checked to be finite, ordered and within `[min, max]`.
fn range(field: &str, [lo, hi]: [f64; 2], min: f64, max: f64) -> Result<Range, ScenarioError> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(ScenarioError::invalid(field, "must be finite"));
    }
    if lo > hi {
        return Err(ScenarioError::invalid(field, format!("[{lo}, {hi}] is not ordered (low first)")));
    }
    if lo < min || hi > max {
        return Err(ScenarioError::invalid(field, format!("[{lo}, {hi}] must lie within [{min}, {max}]")));
    }
    Ok(Range { lo, hi })
}

impl Scenario {
    /// Parses and validates scenario TOML text (unknown keys are errors).
    ///
    /// Bounds keep every drawn plant physical and the family meaningful: scales in [0.1, 10]
    /// (a body of no mass cannot be simulated), a payload up to 2× the robot and 0.2 m off,
    /// friction in (0, 5].
    pub fn from_toml_str(text: &str) -> Result<Scenario, ScenarioError> {
        let t: ScenarioToml =
            toml::from_str(text).map_err(|e| ScenarioError::Parse(crate::toml_error::one_line(text, &e)))?;
        let count = [
            t.nominal.is_some(),
            t.push.is_some(),
            t.payload.is_some(),
            t.model_error.is_some(),
            t.friction.is_some(),
            t.terrain.is_some(),
            t.sensing.is_some(),
        ]
        .iter()
        .filter(|b| **b)
        .count();
        if count != 1 {
            return Err(ScenarioError::Families(count));
        }
        crate::writable::check_name(&t.name).map_err(|reason| ScenarioError::invalid("name", reason))?;
        let family = if let Some(p) = t.push {
            if p.directions.is_empty() {
                return Err(ScenarioError::invalid("push.directions", "must name at least one direction"));
            }
            if p.impulse_ns.is_empty() {
                return Err(ScenarioError::invalid("push.impulse_ns", "must list at least one impulse"));
            }
            for &i in &p.impulse_ns {
                range("push.impulse_ns", [i, i], 0.0, 100.0)?;
            }
            let duration = range("push.duration_s", [p.duration_s, p.duration_s], 0.0, 2.0)?.lo;
            if duration <= 0.0 {
                return Err(ScenarioError::invalid("push.duration_s", "must be positive"));
            }
            Family::Push {
                directions: p.directions,
                impulse_ns: p.impulse_ns,
                duration_s: duration,
                phase: range("push.phase", p.phase, 0.0, 1.0)?,
            }
        } else if let Some(p) = t.payload {
            Family::Payload {
                mass_fraction: range("payload.mass_fraction", p.mass_fraction, 0.0, 2.0)?,
                com_offset_m: range("payload.com_offset_m", p.com_offset_m, 0.0, 0.2)?,
            }
        } else if let Some(m) = t.model_error {
            let scale = |field, r| range(field, r, 0.1, 10.0);
            Family::ModelError {
                mass_scale: scale("model_error.mass_scale", m.mass_scale)?,
                inertia_scale: scale("model_error.inertia_scale", m.inertia_scale)?,
                damping_scale: scale("model_error.damping_scale", m.damping_scale)?,
                armature_scale: scale("model_error.armature_scale", m.armature_scale)?,
            }
        } else if let Some(n) = t.sensing {
            let [lo, hi] = n.latency_periods;
            if lo > hi || hi > 100 {
                return Err(ScenarioError::invalid(
                    "sensing.latency_periods",
                    format!("[{lo}, {hi}] must be ordered and within [0, 100]"),
                ));
            }
            Family::Sensing {
                encoder_noise_rad: range("sensing.encoder_noise_rad", n.encoder_noise_rad, 0.0, 0.1)?,
                attitude_noise_rad: range("sensing.attitude_noise_rad", n.attitude_noise_rad, 0.0, 0.5)?,
                gyro_noise_rad_s: range("sensing.gyro_noise_rad_s", n.gyro_noise_rad_s, 0.0, 5.0)?,
                attitude_bias_rad: range("sensing.attitude_bias_rad", n.attitude_bias_rad, 0.0, 0.2)?,
                gyro_bias_rad_s: range("sensing.gyro_bias_rad_s", n.gyro_bias_rad_s, 0.0, 1.0)?,
                force_noise_n: range("sensing.force_noise_n", n.force_noise_n, 0.0, 50.0)?,
                latency_periods: (lo, hi),
            }
        } else if let Some(t) = t.terrain {
            if t.terrains.is_empty() || t.terrains.iter().any(|n| n.trim().is_empty()) {
                return Err(ScenarioError::invalid("terrain.terrains", "must name at least one terrain, none empty"));
            }
            Family::Terrain { terrains: t.terrains }
        } else if let Some(f) = t.friction {
            let mu = range("friction.mu", f.mu, 0.0, 5.0)?;
            if mu.lo <= 0.0 {
                return Err(ScenarioError::invalid("friction.mu", "must be positive"));
            }
            Family::Friction { mu }
        } else {
            Family::Nominal
        };
        Ok(Scenario { name: t.name, description: t.description, family })
    }

    /// Loads and validates a scenario file; errors name the file.
    pub fn from_toml_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| ScenarioError::Io { path: path.to_path_buf(), source })?;
        Self::from_toml_str(&text)
            .map_err(|error| ScenarioError::InFile { path: path.to_path_buf(), error: Box::new(error) })
    }

    /// A shipped scenario by name, or a TOML file by path.
    pub fn load(name_or_path: &str) -> Result<Scenario, ScenarioError> {
        if let Some((_, text)) = SHIPPED.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_toml_str(text);
        }
        let path = Path::new(name_or_path);
        if path.extension().is_some_and(|e| e == "toml") || path.exists() {
            return Self::from_toml_file(path);
        }
        Err(ScenarioError::Unknown(name_or_path.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_scenarios_parse() {
        for (name, text) in SHIPPED {
            let s = Scenario::from_toml_str(text).unwrap();
            assert_eq!(s.name, name);
        }
        assert!(
            matches!(Scenario::load("friction").unwrap().family, Family::Friction { mu } if mu == Range { lo: 0.3, hi: 1.2 })
        );
    }

    #[test]
    fn bad_scenarios_name_the_field() {
        let head = "name = \"x\"\ndescription = \"d\"\n";
        let err = |body: &str| Scenario::from_toml_str(&format!("{head}{body}")).unwrap_err().to_string();
        assert!(err("[friction]\nmu = [0.0, 1.0]\n").contains("friction.mu"));
        assert!(err("[friction]\nmu = [1.0, 0.5]\n").contains("not ordered"));
        assert!(err("[friction]\nmu = [nan, 1.0]\n").contains("finite"));
        assert!(err("[model_error]\nmass_scale = [0.0, 1.1]\ninertia_scale = [1, 1]\ndamping_scale = [1, 1]\narmature_scale = [1, 1]\n")
            .contains("model_error.mass_scale"));
        assert!(err("[payload]\nmass_fraction = [0.0, 0.3]\n").contains("com_offset_m"));
        assert!(err("[nominal]\n[friction]\nmu = [1, 1]\n").contains("exactly one family"));
        assert!(err("").contains("exactly one family"));
        assert!(err("[terrain]\nterrains = []\n").contains("terrain.terrains"));
        let sensing = "[sensing]\nencoder_noise_rad = [0, 0.001]\nattitude_noise_rad = [0, 0]\ngyro_noise_rad_s = [0, 0]\nforce_noise_n = [0, 0]\n";
        assert!(err(&format!("{sensing}latency_periods = [3, 1]\n")).contains("sensing.latency_periods"));
        assert!(err(&format!("{sensing}latency_periods = [-1, 1]\n")).contains("-1"));
        assert!(err(&format!("{sensing}latency_periods = [0, 1]\nattitude_bias_rad = [0, 0.5]\n"))
            .contains("sensing.attitude_bias_rad"));
        assert!(err(&format!("{sensing}latency_periods = [0, 1]\ngyro_bias_rad_s = [0, nan]\n"))
            .contains("sensing.gyro_bias_rad_s"));
        assert!(err(&format!("{}latency_periods = [0, 1]\n", sensing.replace("[0, 0.001]", "[0, 1.0]")))
            .contains("sensing.encoder_noise_rad"));
        assert!(err("[nominal]\nspeed = 2\n").contains("speed"));
        let push = |body: &str| err(&format!("[push]\n{body}"));
        assert!(push("directions = []\nimpulse_ns = [1.0]\nduration_s = 0.1\nphase = [0.2, 0.8]\n")
            .contains("push.directions"));
        assert!(
            push("directions = [\"up\"]\nimpulse_ns = [1.0]\nduration_s = 0.1\nphase = [0.2, 0.8]\n").contains("up")
        );
        assert!(push("directions = [\"left\"]\nimpulse_ns = [-1.0]\nduration_s = 0.1\nphase = [0.2, 0.8]\n")
            .contains("push.impulse_ns"));
        assert!(push("directions = [\"left\"]\nimpulse_ns = [1.0]\nduration_s = 0.0\nphase = [0.2, 0.8]\n")
            .contains("push.duration_s"));
        assert!(push("directions = [\"left\"]\nimpulse_ns = [1.0]\nduration_s = 0.1\nphase = [0.2, 1.8]\n")
            .contains("push.phase"));
        assert!(matches!(Scenario::load("no-such-scenario"), Err(ScenarioError::Unknown(_))));
        assert!(Scenario::load("/no/such/file.toml").unwrap_err().to_string().contains("/no/such/file.toml"));
    }
}
