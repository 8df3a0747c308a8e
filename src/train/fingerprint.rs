//! The fingerprint of a training setting: one SHA-256 per thing a training run depended on,
//! recorded in the weights file it writes, so that weights trained on another plan, plant,
//! robot, cost or controller than the current code's are told apart from matching ones.
//!
//! Components (each a SHA-256 hex of bit patterns, not of printed numbers):
//! - `robot`: the robot's source digest (URDF text, every file it refers to, the joint map; given
//!   by the caller), then the loaded model's numbers (links' placements and inertias, joints'
//!   axes, limits, damping and armature, gravity) and the robot as the walking code sees it
//!   (paper joint layout and signs, body scale, torque scale, the controllers' effort limits);
//! - `servos`: the servo of every joint as used (stall torque, no-load speed, encoder step);
//! - `plant`: the episode settings but the duration (time step, contact after the robot's scaling,
//!   fall criteria, perturbation, plant kind, control timing, sensing, stabiliser on/off, push),
//!   the stabiliser gains after scaling, the joint stops' stiffness and damping;
//! - `plans`: per training terrain in order, the terrain (name, friction, boxes, route) and its
//!   gait plan: duration, body scale, footholds, initial pose, and at every instant of the
//!   simulator's clock (t₀ = 0, tₖ₊₁ = tₖ + dt, summed as the episode does) over the whole planned
//!   walk the sampled reference: q_des, v_des, CoM, ZMP, torso and both sole poses, support phase;
//! - `cost`: the weights of J ([`super::COST_WEIGHTS`]), the training episodes' seed and the
//!   training duration (`None`: the whole walk);
//! - `controller`: kind, parameter count, parameter box, the search space's map, and the structural
//!   constants of its equations (joint groups, gain range, arm gains, the eq. 12 gain, fuzzy
//!   breakpoints and rules, fractional memory, network sizes);
//!
//! and `combined`, the SHA-256 of the six. Floats are hashed by their bits, so a change of
//! rounding in the planner is a change of plan: the weights were trained on the old bits.

use nalgebra::{Isometry3, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::balance::StabilizerGains;
use crate::control::params::ControllerKind;
use crate::gait::{GaitPlan, Side, Support};
use crate::model::Model;
use crate::robot::{RobotError, Walker};
use crate::servo::Servo;
use crate::sim::EpisodeConfig;
use crate::terrain::Terrain;

/// The names of the components, in the order they are hashed and reported.
pub const COMPONENTS: [&str; 6] = ["robot", "servos", "plant", "plans", "cost", "controller"];

/// One SHA-256 (lowercase hex) per component of a training setting, and their combination.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fingerprint {
    /// The robot model and how the walking code sees it.
    pub robot: String,
    /// The servos used.
    pub servos: String,
    /// Plant and stabiliser settings.
    pub plant: String,
    /// The training terrains and their planned references.
    pub plans: String,
    /// The cost definition and the training duration.
    pub cost: String,
    /// The controller's structure.
    pub controller: String,
    /// SHA-256 of the six above.
    pub combined: String,
}

/// Why a fingerprint could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum FingerprintError {
    /// The robot cannot be walked (no joint layout): it cannot have been trained.
    #[error("fingerprint: {0}")]
    Robot(#[from] RobotError),
    /// The episode settings do not serialise (cannot happen for finite settings).
    #[error("fingerprint: the episode settings do not serialise: {0}")]
    Config(#[from] serde_json::Error),
}

/// Everything a training run depends on, as the training loaded it.
pub struct TrainingSetting<'a> {
    /// The digest of the robot's files (URDF text, the files it refers to, its joint map).
    pub robot_digest: &'a str,
    /// The robot.
    pub model: &'a Model,
    /// Its servos, joint order.
    pub servos: &'a [Servo],
    /// The training terrains with their plans, in training order.
    pub walks: Vec<(&'a Terrain, &'a GaitPlan)>,
    /// The training episodes' settings (their `duration` is the training duration).
    pub config: &'a EpisodeConfig,
    /// The controller trained.
    pub kind: ControllerKind,
}

impl Fingerprint {
    /// The fingerprint of `s`. Its cost is a pass over each plan at the simulator's clock (tens
    /// of milliseconds for the three shipped terrains), nothing simulated.
    pub fn of(s: &TrainingSetting<'_>) -> Result<Fingerprint, FingerprintError> {
        let walker = Walker::find(s.model)?;
        let components = [
            robot(s.robot_digest, s.model, &walker),
            servos(s.servos),
            plant(s.config, &s.walks)?,
            plans(&s.walks, s.config.dt),
            cost(s.config.duration),
            controller(s.kind),
        ];
        Ok(Fingerprint::from_components(components))
    }

    /// The same setting for another controller: only `controller` (and `combined`) change.
    pub fn for_controller(&self, kind: ControllerKind) -> Fingerprint {
        let [robot, servos, plant, plans, cost, _] = self.components().map(|(_, h)| h.to_owned());
        Fingerprint::from_components([robot, servos, plant, plans, cost, controller(kind)])
    }

    fn from_components(c: [String; 6]) -> Fingerprint {
        let [robot, servos, plant, plans, cost, controller] = c;
        let mut f = Fingerprint { robot, servos, plant, plans, cost, controller, combined: String::new() };
        f.combined = f.combination();
        f
    }

    /// The SHA-256 of the six components, named.
    fn combination(&self) -> String {
        let mut h = Hasher::default();
        for (name, hash) in self.components() {
            h.str(name);
            h.str(hash);
        }
        h.hex()
    }

    /// The components as (name, hash), in [`COMPONENTS`] order.
    pub fn components(&self) -> [(&'static str, &str); 6] {
        let c = [&self.robot, &self.servos, &self.plant, &self.plans, &self.cost, &self.controller];
        std::array::from_fn(|i| (COMPONENTS[i], c[i].as_str()))
    }

    /// The components in which `recorded` differs from `self`, in [`COMPONENTS`] order;
    /// `combined` when only the recorded combination is off (a hand-edited file).
    pub fn differences(&self, recorded: &Fingerprint) -> Vec<&'static str> {
        let mut out: Vec<&'static str> =
            self.components().iter().zip(recorded.components()).filter(|(a, b)| a.1 != b.1).map(|(a, _)| a.0).collect();
        if out.is_empty() && recorded.combined != self.combined {
            out.push("combined");
        }
        out
    }
}

/// A SHA-256 fed with typed values (each with a tag, strings and lists with their length, so
/// that no two sequences of values feed the same bytes).
#[derive(Default)]
struct Hasher(Sha256);

impl Hasher {
    fn f(&mut self, x: f64) {
        self.0.update([b'f']);
        self.0.update(x.to_bits().to_le_bytes());
    }

    fn fs(&mut self, xs: &[f64]) {
        self.len(xs.len());
        xs.iter().for_each(|&x| self.f(x));
    }

    fn u(&mut self, x: u64) {
        self.0.update([b'u']);
        self.0.update(x.to_le_bytes());
    }

    fn len(&mut self, n: usize) {
        self.0.update([b'n']);
        self.0.update((n as u64).to_le_bytes());
    }

    fn str(&mut self, s: &str) {
        self.0.update([b's']);
        self.0.update((s.len() as u64).to_le_bytes());
        self.0.update(s.as_bytes());
    }

    fn v3(&mut self, v: &Vector3<f64>) {
        self.fs(v.as_slice());
    }

    fn v2(&mut self, v: &Vector2<f64>) {
        self.fs(v.as_slice());
    }

    fn pose(&mut self, p: &Isometry3<f64>) {
        self.v3(&p.translation.vector);
        self.fs(p.rotation.coords.as_slice());
    }

    /// The values of a JSON tree, without its keys (objects in key order): the numbers a
    /// struct serialises to, so that renaming a field is no change of setting.
    fn json(&mut self, v: &serde_json::Value) {
        use serde_json::Value;
        match v {
            Value::Null => self.0.update([b'0']),
            Value::Bool(b) => self.0.update([b'b', u8::from(*b)]),
            Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
                (Some(u), _, _) => self.u(u),
                (None, Some(i), _) => {
                    self.0.update([b'i']);
                    self.0.update(i.to_le_bytes());
                }
                (None, None, x) => self.f(x.unwrap_or(f64::NAN)),
            },
            Value::String(s) => self.str(s),
            Value::Array(a) => {
                self.len(a.len());
                a.iter().for_each(|x| self.json(x));
            }
            Value::Object(o) => {
                self.0.update([b'o']);
                self.len(o.len());
                o.values().for_each(|x| self.json(x));
            }
        }
    }

    fn hex(self) -> String {
        self.0.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }
}

fn robot(digest: &str, model: &Model, walker: &Walker) -> String {
    let mut h = Hasher::default();
    h.str(digest);
    h.str(&model.name);
    h.v3(&model.gravity);
    h.len(model.links.len());
    for l in &model.links {
        h.str(&l.name);
        h.u(l.parent.map_or(u64::MAX, |p| p as u64));
        h.fs(l.placement.rotation.as_slice());
        h.v3(&l.placement.translation);
        h.f(l.inertia.mass);
        h.v3(&l.inertia.com);
        h.fs(l.inertia.rotational.as_slice());
    }
    h.len(model.joints.len());
    for j in &model.joints {
        h.str(&j.name);
        h.v3(&j.axis);
        h.fs(&[j.limits.lower, j.limits.upper, j.limits.effort, j.limits.velocity, j.damping, j.armature]);
    }
    for m in &walker.layout.paper {
        // A mapped joint as before; one the robot does not have as a marker no joint index takes.
        match m {
            Some(m) => {
                h.u(m.joint as u64);
                h.f(m.sign);
            }
            None => h.u(u64::MAX),
        }
    }
    h.len(walker.layout.held.len());
    walker.layout.held.iter().for_each(|&j| h.u(j as u64));
    h.fs(&[walker.scale.length, walker.scale.mass]);
    h.fs(&walker.torque_scale);
    h.fs(&walker.controller_efforts(model));
    h.hex()
}

fn servos(servos: &[Servo]) -> String {
    let mut h = Hasher::default();
    h.len(servos.len());
    for s in servos {
        h.fs(&[s.stall_torque, s.no_load_speed, s.encoder_resolution]);
    }
    h.hex()
}

fn plant(config: &EpisodeConfig, walks: &[(&Terrain, &GaitPlan)]) -> Result<String, FingerprintError> {
    let mut h = Hasher::default();
    // The duration is the cost's (how much of each walk J sees), not the plant's.
    let mut c = serde_json::to_value(EpisodeConfig { duration: None, ..*config })?;
    if let Some(o) = c.as_object_mut() {
        o.remove("duration");
    }
    h.json(&c);
    // What the episode derives from the settings and the planned robot's size.
    for (_, plan) in walks {
        let scale = plan.scale();
        h.json(&serde_json::to_value(scale.contact(&config.contact))?);
        // Destructured, so that a new gain cannot be left out of the hash.
        let StabilizerGains { k_dcm, response, rate_filter, torso_max, min_load, k_force, force_decay } =
            scale.stabilizer(&StabilizerGains::default());
        h.fs(&[k_dcm, response, rate_filter, torso_max, min_load, k_force, force_decay]);
    }
    h.fs(&[crate::sim::limits::STOP_STIFFNESS, crate::sim::limits::STOP_DAMPING]);
    Ok(h.hex())
}

fn side(s: Side) -> u64 {
    match s {
        Side::Left => 0,
        Side::Right => 1,
    }
}

fn plans(walks: &[(&Terrain, &GaitPlan)], dt: f64) -> String {
    let mut h = Hasher::default();
    h.len(walks.len());
    for (terrain, plan) in walks {
        h.str(&terrain.name);
        h.f(terrain.friction);
        h.len(terrain.boxes.len());
        for b in &terrain.boxes {
            h.v3(&b.center);
            h.v3(&b.half_extents);
            h.fs(b.rotation.coords.as_slice());
        }
        h.v2(&terrain.route.start);
        h.v2(&terrain.route.end);
        h.f(plan.duration());
        h.fs(&[plan.scale().length, plan.scale().mass]);
        h.len(plan.footsteps().len());
        for s in plan.footsteps() {
            h.u(side(s.side));
            h.pose(&s.pose);
            h.f(s.time);
        }
        h.fs(&plan.initial_q());
        // The instants an episode samples the plan at, its clock summed the same way.
        let steps = (plan.duration() / dt).round() as u64;
        let mut t = 0.0;
        for _ in 0..=steps {
            let s = plan.sample(t);
            h.fs(&s.q_des);
            h.fs(&s.v_des);
            h.v3(&s.com);
            h.v2(&s.zmp);
            h.pose(&s.torso);
            h.pose(&s.left_foot);
            h.pose(&s.right_foot);
            h.u(match s.support {
                Support::Left => 0,
                Support::Right => 1,
                Support::Double => 2,
            });
            t += dt;
        }
    }
    h.hex()
}

fn cost(duration: Option<f64>) -> String {
    let mut h = Hasher::default();
    let (we, wt, cf, wf) = super::COST_WEIGHTS;
    h.fs(&[we, wt, cf, wf]);
    h.u(super::cost::TRAINING_SEED.unwrap_or(u64::MAX));
    match duration {
        Some(d) => h.f(d),
        None => h.str("whole walk"),
    }
    h.hex()
}

fn controller(kind: ControllerKind) -> String {
    use crate::control::{anffopid, fractional, fuzzy, gain, group, mciwo_nn, pid, search};
    let mut h = Hasher::default();
    h.str(kind.name());
    h.u(kind.param_count() as u64);
    let b = kind.bounds();
    h.fs(&b.lower);
    h.fs(&b.upper);
    // The search space's map, at its centre and edges.
    let space = kind.search_space();
    h.f(search::STEEPNESS);
    for z in [-1.0, 0.0, 1.0] {
        h.fs(&space.params(&vec![z; space.len()]));
    }
    h.u(crate::control::NUM_JOINTS as u64);
    h.u(crate::control::NUM_LEG_JOINTS as u64);
    group::LEG_GROUPS.iter().for_each(|g| h.u(g.index() as u64));
    let (gmax, arm) = (group::GAIN_MAX, pid::ARM_GAINS);
    h.fs(&[gmax.kp, gmax.kd, gmax.ki, arm.kp, arm.kd, arm.ki]);
    match kind {
        ControllerKind::Anffopid => {
            let g = gain::NonlinearGain::default();
            h.fs(&[g.k0, g.k1, g.k2]);
            h.str(&format!("{:?}", g.shape));
            h.f(anffopid::G);
            h.u(fuzzy::NUM_TERMS as u64);
            h.u(fuzzy::NUM_RULES as u64);
            h.fs(&fuzzy::BREAKS);
            let m = fractional::GlMemory::default();
            h.u(m.samples as u64);
            h.str(&format!("{:?}", m.method));
            h.u(fractional::DIRECT_WEIGHTS as u64);
        }
        ControllerKind::MciwoNn => {
            let g = gain::NonlinearGain::default();
            h.fs(&[g.k0, g.k1, g.k2]);
            h.str(&format!("{:?}", g.shape));
            h.u(mciwo_nn::NUM_HIDDEN as u64);
            h.u(mciwo_nn::NUM_OUTPUTS as u64);
            h.f(mciwo_nn::INPUT_SCALE);
        }
        ControllerKind::Pid => {}
    }
    h.hex()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::inputs::{load_model, load_terrain};
    use crate::app::simulate::plan_for;

    struct Setup {
        model: Model,
        servos: Vec<Servo>,
        terrain: Terrain,
        plan: GaitPlan,
    }

    fn setup() -> Setup {
        let model = load_model(None).unwrap();
        let servos = crate::servo::ServoTable::shipped().servos_for(&model).unwrap();
        let terrain = load_terrain(std::path::Path::new("flat")).unwrap();
        let plan = plan_for(&terrain, &model).unwrap();
        Setup { model, servos, terrain, plan }
    }

    fn of(s: &Setup, plan: &GaitPlan, servos: &[Servo], config: &EpisodeConfig, kind: ControllerKind) -> Fingerprint {
        let setting = TrainingSetting {
            robot_digest: "biped",
            model: &s.model,
            servos,
            walks: vec![(&s.terrain, plan)],
            config,
            kind,
        };
        Fingerprint::of(&setting).unwrap()
    }

    #[test]
    fn each_change_shows_in_its_own_component_only() {
        let s = setup();
        let config = EpisodeConfig::default();
        let base = of(&s, &s.plan, &s.servos, &config, ControllerKind::Anffopid);
        assert_eq!(base, of(&s, &s.plan, &s.servos, &config, ControllerKind::Anffopid), "deterministic");
        assert_eq!(base.combined.len(), 64);

        // A plan parameter: shorter steps (the planner spreads whole steps evenly over the
        // route, so it takes more of them), and a higher swing.
        let replanned = |change: fn(&mut crate::gait::GaitParams)| {
            let mut walker = Walker::find(&s.model).unwrap();
            change(&mut walker.gait);
            walker.plan(&s.model, &s.terrain).unwrap()
        };
        for plan in [replanned(|g| g.step_length -= 0.005), replanned(|g| g.step_height += 0.002)] {
            assert_eq!(base.differences(&of(&s, &plan, &s.servos, &config, ControllerKind::Anffopid)), ["plans"]);
        }

        // A plant setting: the contact stiffness, and the latency.
        let mut stiffer = config;
        stiffer.contact.stiffness *= 1.01;
        assert_eq!(base.differences(&of(&s, &s.plan, &s.servos, &stiffer, ControllerKind::Anffopid)), ["plant"]);
        let mut late = config;
        late.plant.timing.latency_s = 2e-3;
        assert_eq!(base.differences(&of(&s, &s.plan, &s.servos, &late, ControllerKind::Anffopid)), ["plant"]);
        let off = EpisodeConfig { balance: false, ..config };
        assert_eq!(base.differences(&of(&s, &s.plan, &s.servos, &off, ControllerKind::Anffopid)), ["plant"]);

        // A servo, the training duration, the controller.
        let mut weaker = s.servos.clone();
        weaker[3].stall_torque *= 0.99;
        assert_eq!(base.differences(&of(&s, &s.plan, &weaker, &config, ControllerKind::Anffopid)), ["servos"]);
        let short = EpisodeConfig { duration: Some(0.5), ..config };
        assert_eq!(base.differences(&of(&s, &s.plan, &s.servos, &short, ControllerKind::Anffopid)), ["cost"]);
        let mciwo = of(&s, &s.plan, &s.servos, &config, ControllerKind::MciwoNn);
        assert_eq!(base.differences(&mciwo), ["controller"]);
        assert_eq!(base.for_controller(ControllerKind::MciwoNn), mciwo);

        // A hand-edited combination alone.
        let edited = Fingerprint { combined: "0".repeat(64), ..base.clone() };
        assert_eq!(base.differences(&edited), ["combined"]);
    }

    #[test]
    fn a_fingerprint_reads_back_from_its_json() {
        let s = setup();
        let f = of(&s, &s.plan, &s.servos, &EpisodeConfig::default(), ControllerKind::Pid);
        let json = serde_json::to_value(&f).unwrap();
        assert_eq!(json.as_object().unwrap().len(), 7);
        assert_eq!(serde_json::from_value::<Fingerprint>(json).unwrap(), f);
    }
}
