//! One episode: a controller tracks a gait plan on a terrain until the plan ends or it falls.
//!
//! An [`Episode`] is built once from the model, terrain, plan and settings, and run with a
//! controller, a seed and an observer. Each step: the [`ControlLoop`] (sensors, stabiliser,
//! joint controller, bus latency) gives the commanded torques, the [`Plant`] (servo envelopes,
//! joint stops, contacts, dynamics) advances the state, and the metrics, touchdowns and fall
//! check look at the result.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{DVector, Isometry3, Vector2};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use super::control_loop::ControlLoop;
use super::error::SimError;
use super::fall::{FallCriteria, FallReason};
use super::limits::JointStops;
use super::metrics::{EpisodeMetrics, MetricsAccumulator, MetricsHeader, StairsWalked};
use super::observer::{Frame, Observer};
use super::paper_view::PaperView;
use super::plant::{base_tilt, Plant, SimState};
use super::realism::{PlantConfig, PlantKind};
use super::touchdown::Touchdowns;
use crate::balance::{Balance, Stabilizer, StabilizerGains};
use crate::contact::ContactParams;
use crate::control::{Controller, NUM_JOINTS, NUM_LEG_JOINTS};
use crate::gait::GaitPlan;
use crate::model::Model;
use crate::robot::Walker;
use crate::sensing::Sensors;
use crate::servo::{Servo, ServoTable};
use crate::shown::Shown;
use crate::terrain::Terrain;

/// How near the plan's end (horizontally) the torso must end for the route to count as
/// completed, on the biped (m); a robot of another size has it × its leg-length scale s, like
/// every other length of its walk ([`crate::robot::Walker`]): the G1's 1.75 m route ends
/// 8 cm short of the plan on a walk whose every footstep lands, 2.7 cm in the biped's units.
pub const ROUTE_END_TOLERANCE_M: f64 = 0.05;

/// Settings of an episode that are not the robot, the terrain or the controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeConfig {
    /// Simulation time step (s). 1 ms: the contact springs (ω ≈ 100 rad/s), the joint servos
    /// (ω ≈ 40 rad/s with the reflected rotor inertia) and the joint stops (ω ≤ 430 rad/s) are
    /// resolved.
    pub dt: f64,
    /// Simulated time (s); `None` runs the whole plan.
    pub duration: Option<f64>,
    /// Contact model parameters.
    pub contact: ContactParams,
    /// Fall thresholds.
    pub fall: FallCriteria,
    /// Half-width (rad) of the uniform noise added to every joint of the initial pose when a
    /// seed is given (see [`Episode::run`]).
    pub perturbation: f64,
    /// The plant: real (default) or ideal, with its timing and sensing.
    pub plant: PlantConfig,
    /// Whether the balance stabiliser corrects the references (default on).
    pub balance: bool,
    /// A push on the torso during the episode (none by default).
    pub push: Option<Push>,
}

/// A constant force on the torso origin for a while: a disturbance to recover from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Push {
    /// Start (s).
    pub start_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// World force (N).
    pub force: [f64; 3],
}

impl EpisodeConfig {
    /// Checks the settings' domains: a finite positive `dt`, a finite duration of at least one
    /// step, a finite non-negative perturbation, the control timing and the sensing parameters.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |what: &str, x: f64| SimError::Config(format!("{what} = {}", Shown(x)));
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(bad("dt", self.dt));
        }
        // Under one step an episode would run no step and report a walk all the same.
        if let Some(d) = self.duration.filter(|d| !(d.is_finite() && *d >= self.dt)) {
            return Err(SimError::Config(format!(
                "duration = {} (at least one step, dt = {})",
                Shown(d),
                Shown(self.dt)
            )));
        }
        if !(self.perturbation.is_finite() && self.perturbation >= 0.0) {
            return Err(bad("perturbation", self.perturbation));
        }
        self.plant.timing.in_steps(self.dt)?;
        self.plant.sensing.validate()?;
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
            plant: PlantConfig::default(),
            balance: true,
            push: None,
        }
    }
}

/// An episode ready to run: everything but the controller, the seed and the observer.
pub struct Episode<'a> {
    model: &'a Model,
    terrain: &'a Terrain,
    plan: &'a GaitPlan,
    config: EpisodeConfig,
    servos: Vec<Servo>,
    stops: JointStops,
    /// (simulation steps per control period, latency in periods) of the real plant.
    timing: (u64, usize),
    feet: [crate::robot::Foot; 2],
    walker: Walker,
}

impl<'a> Episode<'a> {
    /// An episode of `model` walking `plan` on `terrain`, with the shipped servo table.
    pub fn new(
        model: &'a Model,
        terrain: &'a Terrain,
        plan: &'a GaitPlan,
        config: &EpisodeConfig,
    ) -> Result<Self, SimError> {
        config.validate()?;
        // The shipped table when it names the robot's joints, else the URDF's limits; the
        // commands give the robot's own with `with_servos` (`RobotSource::servos`).
        let servos =
            ServoTable::shipped().servos_for(model).unwrap_or_else(|_| super::stand::servos_from_limits(model));
        let timing = config.plant.timing.in_steps(config.dt)?;
        let (found, _) = crate::robot::find_feet(model)?;
        let walker = Walker::find(model)?;
        Ok(Self {
            model,
            terrain,
            plan,
            config: *config,
            servos,
            stops: JointStops::new(model),
            timing,
            feet: found,
            walker,
        })
    }

    /// The effort limits its controller saturates at (in the controllers' units): the robot's
    /// limits over the plan's torque scale ([`GaitPlan::drive`]), the nominal robot's under a
    /// scenario that perturbs the plant's masses.
    pub fn controller_efforts(&self) -> Vec<f64> {
        self.walker.controller_efforts_for(self.model, &self.plan.drive().0)
    }

    /// The robot.
    pub fn model(&self) -> &'a Model {
        self.model
    }

    /// The terrain.
    pub fn terrain(&self) -> &'a Terrain {
        self.terrain
    }

    /// The settings.
    pub fn config(&self) -> &EpisodeConfig {
        &self.config
    }

    /// Simulation steps the whole episode takes (without a fall).
    pub fn steps(&self) -> u64 {
        (self.config.duration.unwrap_or(self.plan.duration()) / self.config.dt).round() as u64
    }

    /// The same episode with `servos` (joint order; the robot's, see
    /// [`crate::app::RobotSource::servos`]).
    pub fn with_servos(mut self, servos: Vec<Servo>) -> Self {
        self.servos = servos;
        self
    }

    /// Runs the episode and returns its metrics.
    ///
    /// `seed`, when given, perturbs the initial pose (uniform noise of `config.perturbation` on
    /// every joint; every seed, 0 included, perturbs) and seeds the sensor noise; `None` starts
    /// from the plan's exact pose (sensor noise seeded with 0). `stop`, when set by another
    /// thread (Ctrl-C), ends the episode early: the metrics cover the steps taken and say
    /// `interrupted`. The controller is reset first.
    pub fn run(
        &self,
        controller: &mut dyn Controller,
        seed: Option<u64>,
        observer: &mut dyn Observer,
        stop: Option<&AtomicBool>,
    ) -> Result<EpisodeMetrics, SimError> {
        let (model, config) = (self.model, &self.config);
        let real = config.plant.kind == PlantKind::Real;
        // The contact settings are the biped's; the planned robot's weight sizes them.
        let contact = self.plan.scale().contact(&config.contact);
        let mut plant = Plant::on_feet(model, self.terrain, contact, config.dt, &self.feet)?;
        let (sensors, (period_steps, latency)) = if real {
            plant = plant.with_servos(self.servos.clone()).with_stops(self.stops.clone());
            // The encoders of the paper's joints, in its order.
            // A joint the robot does not have reads zero, exactly at any resolution.
            let resolution: Vec<f64> = (self.walker.layout.paper.iter())
                .map(|m| m.map_or(1.0, |m| self.servos[m.joint].encoder_resolution))
                .collect();
            let coarsest = (self.walker.layout.paper.iter().flatten())
                .map(|m| self.servos[m.joint].encoder_resolution)
                .fold(0.0, f64::max);
            let mut sensing = config.plant.sensing;
            sensing.rate_window = crate::sensing::encoder::window_for(sensing.rate_window, coarsest);
            let period = self.timing.0 as f64 * config.dt;
            (Sensors::real(resolution, period, sensing, seed.unwrap_or(0)), self.timing)
        } else {
            (Sensors::exact(), (1, 0))
        };
        let gains = self.plan.scale().stabilizer(&StabilizerGains::default());
        let stabilizer = config.balance.then(|| Stabilizer::new(gains, self.plan.legs().clone()));
        let mut control =
            ControlLoop::new(controller, sensors, stabilizer, self.plan, period_steps, config.dt, latency);
        let (torque_scale, damping_scale) = *self.plan.drive();
        // The biped's (ones): its torques go on the bus as they are.
        if torque_scale.iter().any(|&t| t != 1.0) {
            control = control.with_torque_scale(torque_scale, damping_scale);
        }
        let mut state = self.initial_state(&plant, seed);
        let duration = config.duration.unwrap_or(self.plan.duration());
        let n_steps = self.steps();
        let (nq0, nv0, nj) = (model.base_nq(), model.base_nv(), model.njoints());
        // The paper's view of the state, unless the robot's joints are the paper's already.
        let layout = &self.walker.layout;
        let mut paper = (!layout.is_identity()).then(|| PaperView::new(model, config.dt, self.walker.legs.turn()));

        let mut touchdowns = Touchdowns::new(self.plan, route_normal(self.terrain));
        // A robot without arms is scored on the joints it has.
        let scored = if self.walker.layout.has_arms() { NUM_JOINTS } else { NUM_LEG_JOINTS };
        let mut acc = MetricsAccumulator::new(scored);
        let mut err = vec![0.0; NUM_JOINTS];
        let mut v_start = vec![0.0; nj];
        let mut fall = None;
        let mut interrupted = false;
        let (mut balance, mut hull_points) = (Balance::default(), Vec::new());

        for _ in 0..n_steps {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                interrupted = true;
                break;
            }
            let t = state.t;
            let push = config
                .push
                .filter(|p| (p.start_s..p.start_s + p.duration_s).contains(&t))
                .map(|p| nalgebra::Vector3::from(p.force));
            if config.push.is_some() {
                plant.set_push(push);
            }
            let sample = self.plan.sample(t);
            let soles =
                self.feet.each_ref().map(|f| plant.link_poses()[f.link] * Isometry3::from(f.sole.center.coords));
            if let Some(p) = &mut paper {
                p.read(layout, &state);
            }
            let (q, v) = paper.as_ref().map_or((&state.q, &state.v), |p| (&p.q, &p.v));
            control.update(&sample, &state, (q, v), plant.contacts(), &soles);
            for (e, (r, q)) in err.iter_mut().zip(control.reference().iter().zip(&q.as_slice()[nq0..])) {
                *e = r - q;
            }
            v_start.copy_from_slice(&state.v.as_slice()[nv0..]);
            // The pre-step configuration is kept only for a step the observer will look at: a
            // clone of q every step would be an allocation on the hot path for nothing.
            let q_start = observer.wants_frame(state.step).then(|| q.clone());
            match &mut paper {
                Some(p) => {
                    let command = p.command(layout, control.command(), &state);
                    plant.step(&mut state, command);
                }
                None => plant.step(&mut state, control.command()),
            }
            let applied = match &mut paper {
                Some(p) => &p.applied(layout, plant.applied())[..],
                None => plant.applied(),
            };
            acc.step(applied, &err);
            self.realism(&mut acc, &state, plant.applied(), &v_start, real);

            let contacts = plant.contacts();
            balance.update(contacts, &mut hull_points);
            if let Some(zmp) = balance.zmp {
                acc.balance(balance.margin);
                acc.zmp_gap((zmp.xy() - sample.zmp).norm());
            }
            acc.sink(contacts.iter().map(|c| c.depth).fold(0.0, f64::max));
            let centres = self.feet.each_ref().map(|f| plant.link_poses()[f.link] * f.sole.center);
            for td in touchdowns.update(t, contacts, &centres) {
                if let Some((lateral, distance)) = td.error {
                    acc.touchdown(lateral, distance);
                }
                observer.touchdown(t, td.side, td.position);
            }
            if let Some(q_start) = &q_start {
                // The plant's placements are those of `q_start` (the step's start).
                let com = crate::algorithm::center_of_mass_at(model, plant.link_poses());
                observer.frame(&Frame {
                    t,
                    step: state.step - 1,
                    q: q_start,
                    tau: applied,
                    sample: &sample,
                    q_ref: control.reference(),
                    correction: control.correction(),
                    link_poses: plant.link_poses(),
                    contacts,
                    balance: &balance,
                    com,
                    schedule: control.controller().schedule(),
                    push,
                });
            }
            fall = detect_fall(&mut plant, &state, self.terrain, &config.fall);
            if fall.is_some() {
                break;
            }
        }

        let end = self.plan.sample(duration);
        let torso_end = state.q.fixed_rows::<2>(0).into_owned();
        let completed = fall.is_none()
            && state.step >= n_steps
            && duration >= self.plan.duration()
            && (torso_end - end.torso.translation.vector.xy()).norm()
                < ROUTE_END_TOLERANCE_M * self.plan.scale().length;
        Ok(acc.finish(MetricsHeader {
            controller: control.controller().name().to_string(),
            terrain: self.terrain.name.clone(),
            stairs: self.terrain.stairs.as_ref().map(StairsWalked::from),
            seed,
            interrupted,
            dt: config.dt,
            diverged: matches!(fall, Some(FallReason::Diverged { .. })),
            fall_reason: fall,
            footsteps_planned: self.plan.footsteps().len(),
            route_completed: completed,
            plant: config.plant.kind,
            balance: config.balance,
        }))
    }

    /// The plan's initial pose, perturbed by `seed` if given, at rest: the paper's joints
    /// perturbed in the paper's order (the same draws on every robot), held joints at their
    /// posture.
    fn initial_state(&self, plant: &Plant, seed: Option<u64>) -> SimState {
        let mut q = DVector::from_row_slice(&self.plan.initial_q());
        let nq0 = self.model.base_nq();
        if let Some(seed) = seed {
            let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
            let p = self.config.perturbation;
            for qi in q.as_mut_slice()[nq0..].iter_mut() {
                *qi += rng.random_range(-p..=p);
            }
        }
        let layout = &self.walker.layout;
        if layout.is_identity() {
            return plant.state_at(q);
        }
        let mut model_q = self.model.neutral_configuration();
        model_q.as_mut_slice()[..nq0].copy_from_slice(&q.as_slice()[..nq0]);
        let joints = &mut model_q.as_mut_slice()[nq0..];
        for &j in &layout.held {
            let limits = &self.model.joints[j].limits;
            joints[j] = 0.0_f64.clamp(limits.lower, limits.upper);
        }
        layout.to_model(&q.as_slice()[nq0..], joints);
        plant.state_at(model_q)
    }

    /// The realism metrics of a step: joint-limit overshoot (on either plant), joint speed,
    /// and the independent check that the applied torques, at the speeds they were clamped at,
    /// lie in the servos' envelopes.
    fn realism(&self, acc: &mut MetricsAccumulator, state: &SimState, applied: &[f64], v_start: &[f64], real: bool) {
        let (nq0, nv0) = (self.model.base_nq(), self.model.base_nv());
        let q = &state.q.as_slice()[nq0..];
        let overshoot = q.iter().enumerate().map(|(j, &x)| self.stops.overshoot(j, x)).fold(0.0, f64::max);
        let speed = state.v.as_slice()[nv0..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let violated =
            real && self.servos.iter().zip(applied.iter().zip(v_start)).any(|(s, (&tau, &w))| s.exceeds(tau, w));
        acc.realism(overshoot, speed, violated);
    }
}

/// Unit normal of the terrain's reference line in the ground plane (pointing left).
fn route_normal(terrain: &Terrain) -> Vector2<f64> {
    let d = terrain.route.direction();
    Vector2::new(-d.y, d.x)
}

/// A fall or divergence of the state after the step (its configuration, not the step's
/// start), if any.
pub(super) fn detect_fall(
    plant: &mut Plant,
    state: &SimState,
    terrain: &Terrain,
    c: &FallCriteria,
) -> Option<FallReason> {
    // On the slices: nalgebra's iterators cost 16 instructions an entry here, every step.
    if !state.q.as_slice().iter().chain(state.v.as_slice()).all(|x| x.is_finite()) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::inputs::{load_model, load_terrain};
    use crate::control::params::ControllerKind;
    use crate::gait::{plan, GaitParams};
    use crate::sim::plant::FEET;
    use std::path::Path;

    #[test]
    fn a_duration_under_one_step_or_not_finite_is_refused() {
        let with = |duration| EpisodeConfig { duration: Some(duration), ..Default::default() }.validate();
        assert!(with(1e-3).is_ok() && with(60.0).is_ok());
        for bad in [0.0, 5e-4, -1.0, f64::NAN, f64::INFINITY] {
            let err = with(bad).unwrap_err().to_string();
            assert!(err.contains("duration"), "{bad}: {err}");
        }
    }

    fn setup(terrain: &str) -> (Model, Terrain, GaitPlan) {
        let model = load_model(None).unwrap();
        let terrain = load_terrain(Path::new(terrain)).unwrap();
        let gait = plan(&terrain, &GaitParams::default(), &crate::gait::Legs::biped()).unwrap();
        (model, terrain, gait)
    }

    fn pid(model: &Model) -> Box<dyn Controller> {
        let kind = ControllerKind::Pid;
        kind.build(&kind.preset(), &crate::app::inputs::effort_limits(model)).unwrap()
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
        let episode = Episode::new(&model, &terrain, &gait, &config).unwrap();
        let exact = DVector::from_row_slice(&gait.initial_q());
        assert_eq!(episode.initial_state(&plant, None).q, exact);
        let zero = episode.initial_state(&plant, Some(0)).q;
        let largest = (zero - &exact).amax();
        assert!(largest > 0.0 && largest <= config.perturbation, "{largest}");
    }

    #[test]
    fn impossible_settings_and_a_missing_foot_are_typed_errors() {
        let (model, terrain, gait) = setup("flat");
        let config = EpisodeConfig { dt: 0.0, ..Default::default() };
        let err = Episode::new(&model, &terrain, &gait, &config).err().unwrap();
        assert_eq!(err, SimError::Config("dt = 0".into()));
        let config = EpisodeConfig { duration: Some(f64::NAN), ..Default::default() };
        assert!(matches!(Episode::new(&model, &terrain, &gait, &config), Err(SimError::Config(_))));
        let mut config = EpisodeConfig::default();
        config.plant.timing.latency_s = -1e-3;
        let err = Episode::new(&model, &terrain, &gait, &config).err().unwrap();
        assert!(err.to_string().contains("latency -0.001 s"), "{err}");
        let err = Plant::new(&model, &terrain, ContactParams::default(), 1e-3, &["l_heel"]).err().unwrap();
        assert_eq!(err, SimError::MissingFoot { foot: "l_heel".into() });
        let mut bare = model.clone();
        let thigh = bare.link_index("l_thigh").unwrap();
        bare.links[thigh].shapes.clear();
        let err = Plant::new(&bare, &terrain, ContactParams::default(), 1e-3, &["l_thigh"]).err().unwrap();
        assert!(matches!(err, SimError::FootShape { .. }), "{err}");
    }

    #[test]
    fn an_interrupted_episode_says_so() {
        let (model, terrain, gait) = setup("flat");
        let mut c = pid(&model);
        let stop = AtomicBool::new(true);
        let config = EpisodeConfig { duration: Some(0.1), ..Default::default() };
        let episode = Episode::new(&model, &terrain, &gait, &config).unwrap();
        let m = episode.run(c.as_mut(), None, &mut (), Some(&stop)).unwrap();
        assert!(m.interrupted && m.sim_steps == 0 && !m.route_completed);
        let m = episode.run(c.as_mut(), None, &mut (), None).unwrap();
        assert!(!m.interrupted && m.sim_steps == 100);
    }
}
