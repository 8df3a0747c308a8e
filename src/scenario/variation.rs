//! One episode's concrete conditions, drawn from a scenario, and what they change.

use nalgebra::{Matrix3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use super::{Direction, Family, Range, Scenario};
use crate::model::Model;
use crate::sim::{EpisodeConfig, Push};
use crate::spatial::Inertia;
use crate::terrain::Terrain;

/// Mixed into the episode seed so that the scenario's draws are a stream of their own, not the
/// initial-pose perturbation's numbers again.
const STREAM: u64 = 0x5CE7_A210_0000_0001;

/// The conditions of one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "family")]
pub enum Variation {
    /// Training conditions.
    Nominal,
    /// A push of `impulse_ns` towards `direction` for `duration_s`, starting at `phase` of the
    /// walk.
    Push {
        /// Direction relative to the walk.
        direction: Direction,
        /// Impulse magnitude (N·s).
        impulse_ns: f64,
        /// Duration (s).
        duration_s: f64,
        /// Start, as a fraction of the walk's planned duration.
        phase: f64,
    },
    /// A point mass `mass_kg` at `offset` (torso frame) from the torso's CoM.
    Payload {
        /// kg.
        mass_kg: f64,
        /// m, torso frame.
        offset: [f64; 3],
    },
    /// Scale factors per link (mass, inertia; the base first) and per joint (damping, armature).
    ModelError {
        /// Per link.
        mass: Vec<f64>,
        /// Per link.
        inertia: Vec<f64>,
        /// Per joint.
        damping: Vec<f64>,
        /// Per joint.
        armature: Vec<f64>,
    },
    /// The terrain's friction coefficient.
    Friction {
        /// μ.
        mu: f64,
    },
    /// Sensor noise (standard deviations) and latency of the real plant.
    Sensing {
        /// rad.
        encoder_noise_rad: f64,
        /// rad.
        attitude_noise_rad: f64,
        /// rad/s.
        gyro_noise_rad_s: f64,
        /// N.
        force_noise_n: f64,
        /// Whole control periods.
        latency_periods: u64,
        /// The IMU's attitude bias (rad, scaled axis).
        attitude_bias_rad: [f64; 3],
        /// The IMU's gyro bias (rad/s).
        gyro_bias_rad_s: [f64; 3],
    },
}

fn draw(rng: &mut Xoshiro256PlusPlus, r: Range) -> f64 {
    if r.lo == r.hi {
        r.lo
    } else {
        rng.random_range(r.lo..=r.hi)
    }
}

impl Variation {
    /// The variation of episode `episode` (seeded by `seed`) of `scenario` for `model` (which
    /// sets how many links and joints are scaled). The same arguments give the same variation.
    pub fn draw(scenario: &Scenario, model: &Model, episode: u64, seed: u64) -> Variation {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ STREAM);
        match &scenario.family {
            Family::Nominal | Family::Terrain { .. } => Variation::Nominal,
            Family::Push { directions, impulse_ns, duration_s, phase } => {
                let d = directions.len() as u64;
                Variation::Push {
                    direction: directions[(episode % d) as usize],
                    impulse_ns: impulse_ns[((episode / d) % impulse_ns.len() as u64) as usize],
                    duration_s: *duration_s,
                    phase: draw(&mut rng, *phase),
                }
            }
            Family::Payload { mass_fraction, com_offset_m } => {
                let mass_kg = draw(&mut rng, *mass_fraction) * model.total_mass();
                let r = draw(&mut rng, *com_offset_m);
                let angle = rng.random_range(0.0..std::f64::consts::TAU);
                Variation::Payload { mass_kg, offset: [r * angle.cos(), r * angle.sin(), 0.0] }
            }
            Family::ModelError { mass_scale, inertia_scale, damping_scale, armature_scale } => {
                let mut many = |n: usize, r: Range| (0..n).map(|_| draw(&mut rng, r)).collect::<Vec<_>>();
                let (nl, nj) = (model.links.len(), model.joints.len());
                Variation::ModelError {
                    mass: many(nl, *mass_scale),
                    inertia: many(nl, *inertia_scale),
                    damping: many(nj, *damping_scale),
                    armature: many(nj, *armature_scale),
                }
            }
            Family::Friction { mu } => Variation::Friction { mu: draw(&mut rng, *mu) },
            Family::Sensing {
                encoder_noise_rad,
                attitude_noise_rad,
                gyro_noise_rad_s,
                attitude_bias_rad,
                gyro_bias_rad_s,
                force_noise_n,
                latency_periods,
            } => {
                let (encoder_noise_rad, attitude_noise_rad, gyro_noise_rad_s, force_noise_n) = (
                    draw(&mut rng, *encoder_noise_rad),
                    draw(&mut rng, *attitude_noise_rad),
                    draw(&mut rng, *gyro_noise_rad_s),
                    draw(&mut rng, *force_noise_n),
                );
                let latency_periods = rng.random_range(latency_periods.0..=latency_periods.1);
                // Drawn after the rest, so adding biases left every other draw as it was.
                let mut bias = |r: Range| {
                    std::array::from_fn(|_| {
                        let m = draw(&mut rng, r);
                        if rng.random::<bool>() {
                            m
                        } else {
                            -m
                        }
                    })
                };
                let (attitude_bias_rad, gyro_bias_rad_s) = (bias(*attitude_bias_rad), bias(*gyro_bias_rad_s));
                Variation::Sensing {
                    encoder_noise_rad,
                    attitude_noise_rad,
                    gyro_noise_rad_s,
                    force_noise_n,
                    latency_periods,
                    attitude_bias_rad,
                    gyro_bias_rad_s,
                }
            }
        }
    }

    /// The plant's robot under this variation (the planner keeps the nominal one).
    pub fn plant_model(&self, model: &Model) -> Model {
        let mut m = model.clone();
        match self {
            Variation::Payload { mass_kg, offset } if *mass_kg > 0.0 => {
                let torso = &mut m.links[0].inertia;
                let at = torso.com + Vector3::from(*offset);
                *torso = *torso + Inertia::new(*mass_kg, at, Matrix3::zeros());
            }
            Variation::ModelError { mass, inertia, damping, armature } => {
                for ((link, sm), si) in m.links.iter_mut().zip(mass).zip(inertia) {
                    link.inertia =
                        Inertia::new(link.inertia.mass * sm, link.inertia.com, link.inertia.rotational * *si);
                }
                for ((joint, sd), sa) in m.joints.iter_mut().zip(damping).zip(armature) {
                    joint.damping *= sd;
                    joint.armature *= sa;
                }
            }
            _ => {}
        }
        m
    }

    /// The plant's terrain under this variation.
    pub fn plant_terrain(&self, terrain: &Terrain) -> Terrain {
        let mut t = terrain.clone();
        if let Variation::Friction { mu } = self {
            t.friction = *mu;
        }
        t
    }

    /// The episode settings under this variation, for a walk of `planned_s` seconds along
    /// `terrain`'s reference line.
    pub fn plant_config(&self, config: &EpisodeConfig, terrain: &Terrain, planned_s: f64) -> EpisodeConfig {
        let mut c = *config;
        if let Variation::Sensing {
            encoder_noise_rad,
            attitude_noise_rad,
            gyro_noise_rad_s,
            force_noise_n,
            latency_periods,
            attitude_bias_rad,
            gyro_bias_rad_s,
        } = *self
        {
            let s = &mut c.plant.sensing;
            (s.encoder_noise_rad, s.attitude_noise_rad, s.gyro_noise_rad_s, s.force_noise_n) =
                (encoder_noise_rad, attitude_noise_rad, gyro_noise_rad_s, force_noise_n);
            (s.attitude_bias_rad, s.gyro_bias_rad_s) = (attitude_bias_rad, gyro_bias_rad_s);
            c.plant.timing.latency_s = latency_periods as f64 * c.plant.timing.period_s;
        }
        if let Variation::Push { direction, impulse_ns, duration_s, phase } = self {
            let forward = terrain.route.direction();
            let left = nalgebra::Vector2::new(-forward.y, forward.x);
            let d = match direction {
                Direction::Forward => forward,
                Direction::Backward => -forward,
                Direction::Left => left,
                Direction::Right => -left,
            } * *impulse_ns;
            let force = d / *duration_s;
            c.push = Some(Push { start_s: phase * planned_s, duration_s: *duration_s, force: [force.x, force.y, 0.0] });
        }
        c
    }

    /// A short description for tables ("μ = 0.41", "+0.62 kg at 1.2 cm", …).
    pub fn describe(&self) -> String {
        match self {
            Variation::Nominal => "nominal".into(),
            Variation::Push { direction, impulse_ns, phase, .. } => {
                format!("{impulse_ns} N·s {} at {:.0} % of the walk", direction.name(), 100.0 * phase)
            }
            Variation::Payload { mass_kg, offset } => {
                format!("+{mass_kg:.3} kg at {:.1} cm", 100.0 * Vector3::from(*offset).norm())
            }
            Variation::ModelError { mass, damping, armature, .. } => {
                let spread = |v: &[f64]| {
                    let (lo, hi) =
                        v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)));
                    format!("{lo:.2}–{hi:.2}")
                };
                format!("mass ×{}, damping ×{}, armature ×{}", spread(mass), spread(damping), spread(armature))
            }
            Variation::Friction { mu } => format!("μ = {mu:.3}"),
            Variation::Sensing {
                encoder_noise_rad, attitude_noise_rad, latency_periods, attitude_bias_rad, ..
            } => format!(
                "encoder σ {:.2} mrad, IMU σ {:.2} mrad, IMU tilt bias {:.1} mrad, latency {latency_periods} periods",
                1000.0 * encoder_noise_rad,
                1000.0 * attitude_noise_rad,
                1000.0 * Vector3::from(*attitude_bias_rad).norm()
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelOptions;

    fn biped() -> Model {
        Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/biped.urdf"), &ModelOptions::default())
            .unwrap()
    }

    #[test]
    fn payload_adds_its_mass_and_moves_the_com() {
        let model = biped();
        let s = Scenario::load("payload").unwrap();
        let v = Variation::draw(&s, &model, 0, 3);
        let Variation::Payload { mass_kg, offset } = v.clone() else { panic!("{v:?}") };
        assert!(mass_kg > 0.0 && mass_kg <= 0.3 * model.total_mass() + 1e-12);
        let plant = v.plant_model(&model);
        assert!((plant.total_mass() - model.total_mass() - mass_kg).abs() < 1e-12);
        // The torso's CoM moves towards the payload by m_p/(m + m_p) of its offset.
        let (before, after) = (model.links[0].inertia, plant.links[0].inertia);
        let expected = before.com + Vector3::from(offset) * mass_kg / (before.mass + mass_kg);
        assert!((after.com - expected).norm() < 1e-12);
        assert!(after.is_physical());
        assert_eq!(Variation::draw(&s, &model, 0, 3), v);
        assert_ne!(Variation::draw(&s, &model, 0, 4), v);
    }

    #[test]
    fn model_error_scales_within_its_ranges() {
        let model = biped();
        let s = Scenario::load("model-error").unwrap();
        let v = Variation::draw(&s, &model, 0, 9);
        let plant = v.plant_model(&model);
        for (a, b) in model.links.iter().zip(&plant.links) {
            let r = b.inertia.mass / a.inertia.mass;
            assert!((0.9..=1.1).contains(&r), "{r}");
            assert!(b.inertia.is_physical());
        }
        for (a, b) in model.joints.iter().zip(&plant.joints) {
            assert!((0.5..=2.0).contains(&(b.damping / a.damping)));
            assert!((0.7..=1.3).contains(&(b.armature / a.armature)));
        }
        assert_ne!(plant.total_mass(), model.total_mass());
    }

    #[test]
    fn pushes_sweep_directions_and_magnitudes_and_point_along_the_route() {
        let model = biped();
        let terrain = Terrain::from_toml_str(include_str!("../../terrains/flat.toml")).unwrap();
        let s = Scenario::load("push").unwrap();
        let config = EpisodeConfig::default();
        let pushes: Vec<Push> = (0..20)
            .map(|k| Variation::draw(&s, &model, k, 100 + k).plant_config(&config, &terrain, 10.0).push.unwrap())
            .collect();
        // Episode 0: forward (+x on this route) 0.3 N·s; 1: backward; 2: left (+y); 3: right;
        // episode 4 starts the next magnitude. Impulse = force × duration.
        let impulse = |p: &Push| Vector3::from(p.force) * p.duration_s;
        let close = |p: &Push, x: f64, y: f64| (impulse(p) - Vector3::new(x, y, 0.0)).norm() < 1e-12;
        assert!(close(&pushes[0], 0.3, 0.0) && close(&pushes[1], -0.3, 0.0));
        assert!(close(&pushes[2], 0.0, 0.3) && close(&pushes[3], 0.0, -0.3));
        assert!(close(&pushes[4], 0.6, 0.0) && close(&pushes[19], 0.0, -1.5));
        assert!(pushes.iter().all(|p| (2.0..=8.0).contains(&p.start_s) && p.duration_s == 0.1));
        assert_eq!(
            Variation::draw(&Scenario::load("nominal").unwrap(), &model, 0, 1).plant_config(&config, &terrain, 10.0),
            config
        );
    }

    #[test]
    fn sensing_sets_the_real_plants_noise_and_latency() {
        let model = biped();
        let terrain = Terrain::from_toml_str(include_str!("../../terrains/flat.toml")).unwrap();
        let s = Scenario::load("sensing").unwrap();
        let config = EpisodeConfig::default();
        let latencies: Vec<f64> = (0..40)
            .map(|k| {
                let c = Variation::draw(&s, &model, k, 300 + k).plant_config(&config, &terrain, 10.0);
                let n = &c.plant.sensing;
                assert!((0.0..=0.005).contains(&n.encoder_noise_rad) && n.encoder_noise_rad > 0.0);
                assert!((0.0..=0.01).contains(&n.attitude_noise_rad) && (0.0..=0.05).contains(&n.gyro_noise_rad_s));
                assert!((0.0..=1.0).contains(&n.force_noise_n));
                assert!(n.attitude_bias_rad.iter().chain(&n.gyro_bias_rad_s).all(|b| b.abs() <= 0.02));
                assert!(n.attitude_bias_rad.iter().any(|b| b.abs() > 0.0));
                assert_eq!(c.plant.timing.period_s, config.plant.timing.period_s);
                c.plant.timing.latency_s
            })
            .collect();
        // Whole periods from 0 to 5 ms, each drawn at least once in 40 episodes.
        for periods in 0..=5 {
            assert!(
                latencies.iter().any(|l| (l - periods as f64 * 1e-3).abs() < 1e-12),
                "{periods} periods never drawn"
            );
        }
        assert!(latencies.iter().all(|l| *l <= 5e-3 + 1e-12));
    }

    #[test]
    fn friction_replaces_the_terrains_and_nominal_changes_nothing() {
        let model = biped();
        let terrain = Terrain::from_toml_str(include_str!("../../terrains/flat.toml")).unwrap();
        let v = Variation::draw(&Scenario::load("friction").unwrap(), &model, 0, 1);
        let Variation::Friction { mu } = v else { panic!() };
        assert!((0.3..=1.2).contains(&mu));
        assert_eq!(v.plant_terrain(&terrain).friction, mu);
        assert_eq!(v.plant_model(&model), model);
        let n = Variation::draw(&Scenario::load("nominal").unwrap(), &model, 0, 1);
        assert_eq!(n.plant_model(&model), model);
        assert_eq!(n.plant_terrain(&terrain), terrain);
    }
}
