//! One episode: a controller tracks a gait plan on a terrain until the plan ends or it falls.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{DVector, Isometry3, Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use super::error::SimError;
use super::fall::{FallCriteria, FallReason};
use super::metrics::{EpisodeMetrics, MetricsAccumulator, MetricsHeader};
use super::plant::{base_tilt, Plant, SimState, FEET};
use super::push::Push;
use crate::balance::Balance;
use crate::contact::{ContactParams, ContactPoint};
use crate::control::{ControlInput, Controller, Schedule};
use crate::gait::{GaitPlan, GaitSample, Side};
use crate::model::Model;
use crate::terrain::Terrain;

/// Settings of an episode that are not the robot, the terrain or the controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeConfig {
    /// Simulation and control time step (s). 1 ms: the contact springs (ω ≈ 100 rad/s) and the
    /// joint servos (ω ≈ 40 rad/s with the reflected rotor inertia) are resolved ≥ 60 steps a
    /// period.
    pub dt: f64,
    /// Simulated time (s); `None` runs the whole plan.
    pub duration: Option<f64>,
    /// Contact model parameters.
    pub contact: ContactParams,
    /// Fall thresholds.
    pub fall: FallCriteria,
    /// Half-width (rad) of the uniform noise added to every joint of the initial pose when a
    /// seed is given (see [`run_episode`]).
    pub perturbation: f64,
    /// A push on the torso during the episode, if any.
    pub push: Option<Push>,
}

impl EpisodeConfig {
    /// Checks the settings' domains: a finite positive `dt`, a finite non-negative duration
    /// and perturbation.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |what: &str, x: f64| SimError::Config(format!("{what} = {x}"));
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(bad("dt", self.dt));
        }
        if let Some(d) = self.duration.filter(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(bad("duration", d));
        }
        if !(self.perturbation.is_finite() && self.perturbation >= 0.0) {
            return Err(bad("perturbation", self.perturbation));
        }
        Ok(())
    }
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            duration: None,
            contact: ContactParams::default(),
            fall: FallCriteria::default(),
            perturbation: 0.02,
            push: None,
        }
    }
}

/// Everything an observer (the recorder) may look at after a step.
pub struct Frame<'a> {
    /// Simulated time at the start of the step (s).
    pub t: f64,
    /// Step index.
    pub step: u64,
    /// Configuration at the start of the step.
    pub q: &'a DVector<f64>,
    /// Joint torques applied during the step (N·m).
    pub tau: &'a [f64],
    /// The plan at `t`.
    pub sample: &'a GaitSample,
    /// Link world placements at `t`.
    pub link_poses: &'a [Isometry3<f64>],
    /// Contact points and forces during the step.
    pub contacts: &'a [ContactPoint],
    /// Measured balance at `t`.
    pub balance: &'a Balance,
    /// Measured centre of mass at `t` (only computed when an observer asks, see
    /// [`Observer::wants_frame`]).
    pub com: Vector3<f64>,
    /// The controller's gain schedule at this step, if it has one.
    pub schedule: Option<Schedule>,
}

/// Receives the episode as it runs (the recorder implements it).
pub trait Observer {
    /// Whether the observer wants a full [`Frame`] at this step (it may subsample).
    fn wants_frame(&self, step: u64) -> bool;
    /// A full frame.
    fn frame(&mut self, frame: &Frame);
    /// A foot touched down at `position` (sole centre, world) at time `t`.
    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>);
}

/// Load (N) above which a foot counts as landed; below [`LIFT_N`] it counts as in the air.
const LAND_N: f64 = 8.0;
const LIFT_N: f64 = 1.0;
/// A touchdown needs this much time in the air first (s), so that the settling of the initial
/// pose and brief unloadings while standing are not counted as steps.
const MIN_SWING_S: f64 = 0.1;

/// A touchdown is the planned footstep of its foot whose planned time is nearest, if that is
/// within this many seconds (a quarter of the 2.4 s between one foot's stair touchdowns and
/// below half the 1.2 s on flat ground) and not matched yet. Matching by time, not by order,
/// keeps one extra touch (a heel that bounces, a re-landing) from shifting every later match by
/// a stride.
const MATCH_WINDOW_S: f64 = 0.5;

/// Per-foot touchdown detection with hysteresis.
#[derive(Clone, Copy, Default)]
struct FootPhase {
    airborne_since: Option<f64>,
}

/// Runs one episode and returns its metrics.
///
/// `seed`, when given, perturbs the initial pose (uniform noise of `config.perturbation` on
/// every joint; every seed, 0 included, perturbs); `None` starts from the plan's exact pose.
/// `stop`, when set by another thread (Ctrl-C), ends the episode early: the metrics cover the
/// steps taken and say `interrupted`. The controller is reset first.
#[allow(clippy::too_many_arguments)]
pub fn run_episode(
    model: &Model,
    terrain: &Terrain,
    plan: &GaitPlan,
    controller: &mut dyn Controller,
    config: &EpisodeConfig,
    seed: Option<u64>,
    mut observer: Option<&mut dyn Observer>,
    stop: Option<&AtomicBool>,
) -> Result<EpisodeMetrics, SimError> {
    config.validate()?;
    let mut plant = Plant::new(model, terrain, config.contact, config.dt, &FEET)?;
    let mut state = initial_state(&plant, plan, config, seed);
    let duration = config.duration.unwrap_or(plan.duration());
    let n_steps = (duration / config.dt).round() as u64;
    let nj = model.njoints();
    controller.reset();

    let foot_links: Vec<usize> = FEET.iter().filter_map(|f| model.link_index(f)).collect();
    let sole_offset = sole_offsets(model, &foot_links);
    let route_normal = route_normal(terrain);
    let planned: [Vec<(Vector3<f64>, f64)>; 2] = [Side::Left, Side::Right].map(|side| {
        plan.footsteps().iter().filter(|s| s.side == side).map(|s| (s.pose.translation.vector, s.time)).collect()
    });
    let mut phases = [FootPhase::default(); 2];
    let mut matched: [Vec<bool>; 2] = [vec![false; planned[0].len()], vec![false; planned[1].len()]];
    let mut acc = MetricsAccumulator::new(nj);
    let mut tau = vec![0.0; nj];
    let mut err = vec![0.0; nj];
    let mut fall = None;
    let mut interrupted = false;
    let mut data = crate::model::Data::new(model);

    for _ in 0..n_steps {
        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            interrupted = true;
            break;
        }
        let t = state.t;
        let sample = plan.sample(t);
        let input = ControlInput {
            t,
            dt: config.dt,
            q: &state.q.as_slice()[model.base_nq()..],
            v: &state.v.as_slice()[model.base_nv()..],
            q_des: &sample.q_des,
            v_des: &sample.v_des,
        };
        controller.torques(&input, &mut tau);
        for ((e, qd), q) in err.iter_mut().zip(&sample.q_des).zip(input.q) {
            *e = qd - q;
        }
        // The pre-step configuration is kept only for a step the observer will look at: a
        // clone of q every step would be an allocation on the hot path for nothing.
        if let Some(push) = &config.push {
            plant.set_push(push.force_at(t));
        }
        let wants_frame = observer.as_deref().is_some_and(|o| o.wants_frame(state.step));
        let q_start = wants_frame.then(|| state.q.clone());
        plant.step(&mut state, &tau);
        acc.step(&tau, &err);

        let contacts = plant.contacts();
        let balance = Balance::from_contacts(contacts);
        if balance.zmp.is_some() {
            acc.balance(balance.margin);
        }
        acc.sink(contacts.iter().map(|c| c.depth).fold(0.0, f64::max));
        for (side_idx, phase) in phases.iter_mut().enumerate() {
            let load: f64 = contacts.iter().filter(|c| c.foot == side_idx).map(|c| c.force.z).sum();
            if load < LIFT_N {
                phase.airborne_since.get_or_insert(t);
            } else if load > LAND_N && phase.airborne_since.take().is_some_and(|t0| t - t0 >= MIN_SWING_S) {
                let link = foot_links[side_idx];
                let pos = (plant.link_poses()[link] * sole_offset[side_idx]).coords;
                let side = if side_idx == 0 { Side::Left } else { Side::Right };
                let nearest = planned[side_idx]
                    .iter()
                    .enumerate()
                    .filter(|(k, (_, tp))| !matched[side_idx][*k] && (tp - t).abs() < MATCH_WINDOW_S)
                    .min_by(|a, b| (a.1 .1 - t).abs().total_cmp(&(b.1 .1 - t).abs()));
                if let Some((k, &(target, _))) = nearest {
                    matched[side_idx][k] = true;
                    let lateral = (pos - target).xy().dot(&route_normal).abs();
                    acc.touchdown(lateral, (pos - target).xy().norm());
                }
                if let Some(o) = observer.as_deref_mut() {
                    o.touchdown(t, side, pos);
                }
            }
        }
        if let (Some(o), Some(q_start)) = (observer.as_deref_mut(), &q_start) {
            let com = crate::algorithm::center_of_mass(model, &mut data, q_start);
            o.frame(&Frame {
                t,
                step: state.step - 1,
                q: q_start,
                tau: &tau,
                sample: &sample,
                link_poses: plant.link_poses(),
                contacts,
                balance: &balance,
                com,
                schedule: controller.schedule(),
            });
        }
        fall = detect_fall(&mut plant, &state, terrain, &config.fall);
        if fall.is_some() {
            break;
        }
    }

    let end = plan.sample(duration);
    let torso_end = state.q.fixed_rows::<2>(0).into_owned();
    let completed = fall.is_none()
        && state.step >= n_steps
        && duration >= plan.duration()
        && (torso_end - end.torso.translation.vector.xy()).norm() < 0.05;
    Ok(acc.finish(MetricsHeader {
        controller: controller.name().to_string(),
        terrain: terrain.name.clone(),
        seed,
        interrupted,
        dt: config.dt,
        diverged: matches!(fall, Some(FallReason::Diverged { .. })),
        fall_reason: fall,
        footsteps_planned: plan.footsteps().len(),
        route_completed: completed,
    }))
}

/// The plan's initial pose, perturbed by `seed` if given, at rest.
fn initial_state(plant: &Plant, plan: &GaitPlan, config: &EpisodeConfig, seed: Option<u64>) -> SimState {
    let mut q = DVector::from_row_slice(&plan.initial_q());
    if let Some(seed) = seed {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
        let nb = plant.model().base_nq();
        for qi in q.as_mut_slice()[nb..].iter_mut() {
            *qi += rng.random_range(-config.perturbation..=config.perturbation);
        }
    }
    plant.state_at(q)
}

/// Sole centre of each foot in its link frame (the centre of its collision box's bottom face).
fn sole_offsets(model: &Model, feet: &[usize]) -> Vec<nalgebra::Point3<f64>> {
    feet.iter()
        .map(|&l| {
            let s = &model.links[l].shapes[0];
            let h = match s.shape {
                crate::model::Shape::Cuboid { half_extents } => half_extents.z,
                _ => 0.0,
            };
            s.placement * nalgebra::Point3::new(0.0, 0.0, -h)
        })
        .collect()
}

/// Unit normal of the terrain's reference line in the ground plane (pointing left).
fn route_normal(terrain: &Terrain) -> Vector2<f64> {
    let d = terrain.route.direction();
    Vector2::new(-d.y, d.x)
}

/// A fall or divergence of the state after the step (its configuration, not the step's
/// start), if any.
fn detect_fall(plant: &mut Plant, state: &SimState, terrain: &Terrain, c: &FallCriteria) -> Option<FallReason> {
    if !state.q.iter().chain(state.v.iter()).all(|x| x.is_finite()) {
        return Some(FallReason::Diverged { step: state.step });
    }
    let height = state.q[2] - terrain.ground_below(state.q[0], state.q[1]);
    if height < c.min_base_height {
        return Some(FallReason::BaseTooLow { height_m: height });
    }
    let tilt = base_tilt(&state.q);
    if tilt > c.max_tilt {
        return Some(FallReason::Tilt { angle_rad: tilt });
    }
    let link = plant.non_foot_touch(&state.q)?;
    Some(FallReason::LinkContact { link: plant.model().links[link].name.clone() })
}

/// Two observers fed from one episode (e.g. a recorder and a progress bar).
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn wants_frame(&self, step: u64) -> bool {
        self.0.wants_frame(step) || self.1.wants_frame(step)
    }

    fn frame(&mut self, frame: &Frame) {
        if self.0.wants_frame(frame.step) {
            self.0.frame(frame);
        }
        if self.1.wants_frame(frame.step) {
            self.1.frame(frame);
        }
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        self.0.touchdown(t, side, position);
        self.1.touchdown(t, side, position);
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn wants_frame(&self, step: u64) -> bool {
        (**self).wants_frame(step)
    }

    fn frame(&mut self, frame: &Frame) {
        (**self).frame(frame);
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        (**self).touchdown(t, side, position);
    }
}

impl<O: Observer> Observer for Option<O> {
    fn wants_frame(&self, step: u64) -> bool {
        self.as_ref().is_some_and(|o| o.wants_frame(step))
    }

    fn frame(&mut self, frame: &Frame) {
        if let Some(o) = self {
            o.frame(frame);
        }
    }

    fn touchdown(&mut self, t: f64, side: Side, position: Vector3<f64>) {
        if let Some(o) = self {
            o.touchdown(t, side, position);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::inputs::{load_model, load_terrain};
    use crate::control::params::ControllerKind;
    use crate::gait::{plan, GaitParams, LegGeometry};
    use std::path::Path;

    fn setup(terrain: &str) -> (Model, Terrain, GaitPlan) {
        let model = load_model(None).unwrap();
        let terrain = load_terrain(Path::new(terrain)).unwrap();
        let gait = plan(&terrain, &GaitParams::default(), &LegGeometry::default()).unwrap();
        (model, terrain, gait)
    }

    #[test]
    fn the_fall_check_looks_at_the_state_after_the_step_not_its_start() {
        // A free 0.1 m cube, no feet: any touch of the floor is a link contact.
        let urdf = r#"<robot name="cube"><link name="cube"><inertial><mass value="1"/>
            <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
            <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>"#;
        let model = Model::from_urdf_str(urdf, &crate::model::ModelOptions::default()).unwrap();
        let terrain = load_terrain(Path::new("flat")).unwrap();
        let mut plant = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &[]).unwrap();
        let mut q = DVector::zeros(7);
        q[6] = 1.0;
        q[2] = 0.053; // 3 mm above the floor at the step's start
        let mut state = plant.state_at(q);
        plant.step(&mut state, &[]);
        state.q[2] = 0.049; // 1 mm into it after the step
        let only_links = FallCriteria { min_base_height: f64::NEG_INFINITY, max_tilt: f64::INFINITY };
        let fall = detect_fall(&mut plant, &state, &terrain, &only_links);
        assert_eq!(fall, Some(FallReason::LinkContact { link: "cube".into() }));
    }

    #[test]
    fn off_the_terrain_the_base_height_is_measured_from_its_floor_level_not_zero() {
        let (model, _, _) = setup("flat");
        // One raised platform with its top at 0.3 m.
        let terrain = Terrain::from_toml_str(
            "name = \"r\"\nfriction = 0.8\n[[boxes]]\ncenter = [0.0, 0.0, 0.2]\nsize = [1.0, 1.0, 0.2]\n\
             [route]\nstart = [0.0, 0.0]\nend = [0.3, 0.0]\n",
        )
        .unwrap();
        let mut plant = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &FEET).unwrap();
        let mut q = DVector::zeros(model.nq());
        q[6] = 1.0; // upright
        q[0] = 5.0; // far off the platform, 0.38 m up: 0.08 m below its top's 0.12 m limit
        q[2] = 0.38;
        let state = plant.state_at(q);
        let fall = detect_fall(&mut plant, &state, &terrain, &FallCriteria::default());
        assert!(
            matches!(fall, Some(FallReason::BaseTooLow { height_m }) if (height_m - 0.08).abs() < 1e-12),
            "{fall:?}"
        );
    }

    #[test]
    fn no_seed_is_the_exact_initial_pose_and_seed_zero_perturbs() {
        let (model, terrain, gait) = setup("flat");
        let plant = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &FEET).unwrap();
        let config = EpisodeConfig::default();
        let exact = DVector::from_row_slice(&gait.initial_q());
        assert_eq!(initial_state(&plant, &gait, &config, None).q, exact);
        let zero = initial_state(&plant, &gait, &config, Some(0)).q;
        let largest = (zero - &exact).amax();
        assert!(largest > 0.0 && largest <= config.perturbation, "{largest}");
    }

    #[test]
    fn impossible_settings_and_a_missing_foot_are_typed_errors() {
        let (model, terrain, gait) = setup("flat");
        let kind = ControllerKind::Pid;
        let effort: Vec<f64> = model.joints.iter().map(|j| j.limits.effort).collect();
        let mut c = kind.build(&kind.preset(), &effort).unwrap();
        let config = EpisodeConfig { dt: 0.0, ..Default::default() };
        let err = run_episode(&model, &terrain, &gait, c.as_mut(), &config, None, None, None).unwrap_err();
        assert_eq!(err, SimError::Config("dt = 0".into()));
        let config = EpisodeConfig { duration: Some(f64::NAN), ..Default::default() };
        assert!(matches!(
            run_episode(&model, &terrain, &gait, c.as_mut(), &config, None, None, None),
            Err(SimError::Config(_))
        ));
        let err = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &["l_heel"]).err().unwrap();
        assert_eq!(err, SimError::MissingFoot { foot: "l_heel".into() });
        let err = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &["l_thigh"]).err().unwrap();
        assert!(matches!(err, SimError::FootShape { .. }), "{err}");
    }

    #[test]
    fn an_interrupted_episode_says_so() {
        let (model, terrain, gait) = setup("flat");
        let kind = ControllerKind::Pid;
        let effort: Vec<f64> = model.joints.iter().map(|j| j.limits.effort).collect();
        let mut c = kind.build(&kind.preset(), &effort).unwrap();
        let stop = AtomicBool::new(true);
        let config = EpisodeConfig { duration: Some(0.1), ..Default::default() };
        let m = run_episode(&model, &terrain, &gait, c.as_mut(), &config, None, None, Some(&stop)).unwrap();
        assert!(m.interrupted && m.sim_steps == 0 && !m.route_completed);
        let m = run_episode(&model, &terrain, &gait, c.as_mut(), &config, None, None, None).unwrap();
        assert!(!m.interrupted && m.sim_steps == 100);
    }
}
