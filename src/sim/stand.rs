//! Standing: any robot on its feet, every joint held at its hold pose by a PD whose gains come
//! from the joint's limits and the model (the `hold` controller of `gaitlab simulate`).
//!
//! This is the first check of a robot that is new to gaitlab: does its description load,
//! collide and carry its weight on its feet? No gait plan, no controller search, nothing
//! specific to one robot: the feet are found from the model ([`crate::robot::find_feet`]).
//!
//! The hold pose is the zero pose with each joint clamped into its limits (iCub's elbows
//! start at 0.096 rad). Each joint `j` gets `K_p = τ_max / θ_full` (full torque at
//! [`FULL_TORQUE_ERROR_RAD`]), capped so that its natural frequency `√(K_p / M_jj)` stays at
//! most [`MAX_OMEGA_DT`]/dt with `M_jj` the mass-matrix diagonal at the hold pose (stable
//! with the 1 ms semi-implicit step), and `K_d = 2 ζ √(K_p M_jj)` with ζ = 1 (critical
//! damping of the joint alone). The PD reads the true state every step: standing tests the
//! plant (servo envelopes, stops, contact), not a sensor chain.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{DVector, Vector3};
use serde::{Deserialize, Serialize};

use super::episode::detect_fall;
use super::error::SimError;
use super::fall::{FallCriteria, FallReason};
use super::limits::JointStops;
use super::plant::{base_tilt, Plant};
use crate::algorithm::{crba, forward_kinematics};
use crate::balance::Balance;
use crate::contact::{ContactParams, ContactPoint};
use crate::model::{Data, Model};
use crate::robot::{find_feet, lowest_point};
use crate::servo::Servo;
use crate::terrain::Terrain;

/// Joint error (rad) at which the hold PD asks for the joint's whole effort limit.
pub const FULL_TORQUE_ERROR_RAD: f64 = 0.1;

/// Largest `ω·dt` of a held joint (see the module docs).
pub const MAX_OMEGA_DT: f64 = 0.2;

/// Mass (kg) the default [`ContactParams`] are sized for: the shipped biped's.
pub const CONTACT_REFERENCE_MASS_KG: f64 = 3.12;

/// The hold PD of every joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Hold {
    /// Target angle per joint (rad).
    pub target: Vec<f64>,
    /// Proportional gain per joint (N·m/rad).
    pub kp: Vec<f64>,
    /// Derivative gain per joint (N·m·s/rad).
    pub kd: Vec<f64>,
}

impl Hold {
    /// The hold PD of `model` for time step `dt` (see the module docs).
    pub fn new(model: &Model, dt: f64) -> Self {
        let target: Vec<f64> = model.joints.iter().map(|j| 0.0_f64.clamp(j.limits.lower, j.limits.upper)).collect();
        let q = hold_configuration(model, &target);
        let m = crba(model, &mut Data::new(model), &q).clone();
        let nb = model.base_nv();
        let (mut kp, mut kd) = (Vec::new(), Vec::new());
        for (j, joint) in model.joints.iter().enumerate() {
            let inertia = m[(nb + j, nb + j)];
            let cap = inertia * (MAX_OMEGA_DT / dt).powi(2);
            let p = (joint.limits.effort / FULL_TORQUE_ERROR_RAD).min(cap);
            kp.push(p);
            kd.push(2.0 * (p * inertia).sqrt());
        }
        Self { target, kp, kd }
    }

    /// The PD torques at joint angles `q` and rates `v` (joint parts only).
    pub fn torques(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        for (j, tau) in out.iter_mut().enumerate() {
            *tau = self.kp[j] * (self.target[j] - q[j]) - self.kd[j] * v[j];
        }
    }
}

/// The configuration of `model` with its joints at `joints` and the base at the origin.
fn hold_configuration(model: &Model, joints: &[f64]) -> DVector<f64> {
    let mut q = model.neutral_configuration();
    q.as_mut_slice()[model.base_nq()..].copy_from_slice(joints);
    q
}

/// The servos of a robot that has no servo table: stall torque = the URDF effort limit,
/// no-load speed = its velocity limit (none when 0), encoders of [`DEFAULT_ENCODER_COUNTS`].
pub fn servos_from_limits(model: &Model) -> Vec<Servo> {
    model
        .joints
        .iter()
        .map(|j| Servo {
            stall_torque: j.limits.effort,
            no_load_speed: if j.limits.velocity > 0.0 { j.limits.velocity } else { f64::INFINITY },
            encoder_resolution: std::f64::consts::TAU / f64::from(DEFAULT_ENCODER_COUNTS),
        })
        .collect()
}

/// Encoder counts per revolution of a joint whose servo is not in a table: 16 bits. A URDF
/// without a servo table is most likely a research robot's, whose joint encoders are finer than
/// the XM430's 12 bits (absolute encoders of 14–19 bits, or motor encoders behind the gear);
/// a servo table states a robot's own (`encoder_counts_per_rev`). With 12 bits the 8-period
/// rate window a finer encoder shortens ([`crate::sensing::encoder::window_for`]) stays, and
/// the G1 falls on its flat walks at the leg gains its stairs need.
pub const DEFAULT_ENCODER_COUNTS: u32 = 65536;

/// Settings of a standing run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandConfig {
    /// Time step (s).
    pub dt: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Contact parameters; [`StandConfig::for_model`] scales the default ones by weight.
    pub contact: ContactParams,
    /// Whether the servos' envelopes and the joint stops act (the real plant).
    pub real: bool,
}

impl StandConfig {
    /// 1 ms steps for `duration`, on the real plant, with contact sized for `model`'s weight
    /// ([`contact_for_mass`]).
    pub fn for_model(model: &Model, duration: f64) -> Self {
        Self { dt: 1e-3, duration, contact: contact_for_mass(model.total_mass()), real: true }
    }
}

/// The default contact parameters scaled to a robot of `mass` kg: stiffnesses ∝ mass, so the
/// static sinkage is the shipped biped's (about 1 mm on its box soles); dampings ∝ √mass.
///
/// Why not dampings ∝ mass too (which would keep the whole robot's contact damping ratio):
/// the damper acts first on the foot, and feet grow slower than robots (Talos's is 2 % of its
/// mass, the biped's 7 %), so `c·dt / m_foot` passed the explicit step's limit and the Talos
/// bounced off the floor on its first contact. With √mass it stands, and so do the G1 and
/// iCub (tests/zoo.rs).
pub fn contact_for_mass(mass: f64) -> ContactParams {
    crate::robot::BodyScale { length: 1.0, mass: mass / CONTACT_REFERENCE_MASS_KG }.contact(&ContactParams::default())
}

/// What a standing run found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StandMetrics {
    /// The robot's name.
    pub robot: String,
    /// The foot links, left then right.
    pub feet: [String; 2],
    /// Steps simulated.
    pub steps: u64,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Why it fell, if it did.
    pub fall: Option<FallReason>,
    /// Whether Ctrl-C cut the run short.
    pub interrupted: bool,
    /// Largest torso tilt from the vertical (rad).
    pub max_tilt_rad: f64,
    /// Torso height above the ground at the start and at the end (m).
    pub base_height_m: [f64; 2],
    /// Mean vertical contact force on each foot over the last tenth of the run (N).
    pub foot_force_n: [f64; 2],
    /// The robot's weight (N).
    pub weight_n: f64,
    /// Whether it stood: no fall, and each foot carries at least a fifth of the weight with
    /// both together within 10 % of it.
    pub stood: bool,
}

/// What a standing run shows an observer (the recorder) after a step.
pub struct StandFrame<'a> {
    /// Time at the start of the step (s).
    pub t: f64,
    /// Configuration at the end of the step.
    pub q: &'a DVector<f64>,
    /// Link world placements at the start of the step.
    pub link_poses: &'a [nalgebra::Isometry3<f64>],
    /// Contacts during the step.
    pub contacts: &'a [ContactPoint],
    /// Measured balance.
    pub balance: &'a Balance,
    /// Joint errors (target − q) and applied torques.
    pub error: &'a [f64],
    /// Applied joint torques (N·m).
    pub tau: &'a [f64],
}

/// Stands `model` on `terrain` at the start of its route for `config.duration`, the joints
/// held by [`Hold`]; `servos` (one per joint) act on the real plant. `observer` sees every
/// step; `stop`, once set (Ctrl-C), ends the run early with [`StandMetrics::interrupted`].
pub fn stand(
    model: &Model,
    terrain: &Terrain,
    servos: Vec<Servo>,
    config: &StandConfig,
    observer: &mut dyn FnMut(&StandFrame),
    stop: Option<&AtomicBool>,
) -> Result<StandMetrics, SimError> {
    if !(config.dt.is_finite() && config.dt > 0.0 && config.duration.is_finite() && config.duration >= config.dt) {
        let (dt, d) = (crate::shown::Shown(config.dt), crate::shown::Shown(config.duration));
        return Err(SimError::Config(format!("standing dt = {dt} s, duration = {d} s")));
    }
    if servos.len() != model.njoints() {
        return Err(SimError::Config(format!("{} servos for {} joints", servos.len(), model.njoints())));
    }
    let (feet, _) = find_feet(model)?;
    let names = feet.clone().map(|f| model.links[f.link].name.clone());
    let hold = Hold::new(model, config.dt);
    let mut q = hold_configuration(model, &hold.target);
    // Feet on the ground at the route's start: the lowest point of either foot at z = ground.
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q);
    let low = feet.iter().map(|f| lowest_point(model, f.link, &data.omi[f.link])).fold(f64::INFINITY, f64::min);
    let start = terrain.route.start;
    q[0] = start.x;
    q[1] = start.y;
    q[2] = terrain.ground_below(start.x, start.y) - low;
    let mut plant = Plant::on_feet(model, terrain, config.contact, config.dt, &feet)?;
    if config.real {
        plant = plant.with_servos(servos).with_stops(JointStops::new(model));
    }
    let mut state = plant.state_at(q);
    let height = |q: &DVector<f64>| q[2] - terrain.ground_below(q[0], q[1]);
    let h0 = height(&state.q);
    let criteria = FallCriteria { min_base_height: 0.5 * h0, ..FallCriteria::default() };
    let steps = (config.duration / config.dt).round() as u64;
    let tail = (steps / 10).max(1);
    let (nq0, nv0, nj) = (model.base_nq(), model.base_nv(), model.njoints());
    let (mut tau, mut error) = (vec![0.0; nj], vec![0.0; nj]);
    let (mut balance, mut scratch) = (Balance::default(), Vec::new());
    let (mut max_tilt, mut force, mut fall) = (0.0_f64, [0.0; 2], None);
    let mut interrupted = false;
    for _ in 0..steps {
        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            interrupted = true;
            break;
        }
        let t = state.t;
        hold.torques(&state.q.as_slice()[nq0..], &state.v.as_slice()[nv0..], &mut tau);
        for ((e, target), q) in error.iter_mut().zip(&hold.target).zip(&state.q.as_slice()[nq0..]) {
            *e = target - q;
        }
        plant.step(&mut state, &tau);
        balance.update(plant.contacts(), &mut scratch);
        if state.step + tail > steps {
            for c in plant.contacts() {
                force[c.foot] += c.force.dot(&Vector3::z()) / tail as f64;
            }
        }
        max_tilt = max_tilt.max(base_tilt(&state.q));
        observer(&StandFrame {
            t,
            q: &state.q,
            link_poses: plant.link_poses(),
            contacts: plant.contacts(),
            balance: &balance,
            error: &error,
            tau: plant.applied(),
        });
        fall = detect_fall(&mut plant, &state, terrain, &criteria);
        if fall.is_some() {
            break;
        }
    }
    let weight = model.total_mass() * model.gravity.norm();
    let carried = force[0] + force[1];
    let stood = fall.is_none()
        && state.step == steps
        && force.iter().all(|f| *f >= 0.2 * weight)
        && (carried - weight).abs() <= 0.1 * weight;
    Ok(StandMetrics {
        robot: model.name.clone(),
        feet: names,
        steps: state.step,
        duration_s: state.t,
        fall,
        interrupted,
        max_tilt_rad: max_tilt,
        base_height_m: [h0, height(&state.q)],
        foot_force_n: force,
        weight_n: weight,
        stood,
    })
}
