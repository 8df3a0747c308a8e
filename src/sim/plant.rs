//! The plant: one simulation step of the floating-base robot in contact with the terrain.

use nalgebra::{DVector, Isometry3, Vector3};
use parry3d_f64::shape::SharedShape;

use super::error::SimError;
use super::limits::JointStops;
use crate::algorithm::{
    aba_after_kinematics, forward_kinematics, forward_kinematics_velocity, integrate_in_place, point_velocity,
    update_velocities,
};
use crate::contact::{ContactBody, ContactGeometry, ContactParams, ContactPoint, ContactState};
use crate::model::{Data, Model, Shape};
use crate::servo::Servo;
use crate::spatial::Force;
use crate::terrain::Terrain;

/// Distance (m) from the terrain within which [`Plant::non_foot_touch`] looks at the current
/// link placements rather than ruling a touch out from the step's start.
pub const NEAR_TERRAIN_M: f64 = 0.005;

/// Names of the links whose (box) soles carry contact forces.
pub const FEET: [&str; 2] = ["l_foot", "r_foot"];

/// The explicit, resettable simulation state (MuJoCo style): everything that evolves.
#[derive(Clone)]
pub struct SimState {
    /// Generalised coordinates (nq).
    pub q: DVector<f64>,
    /// Generalised velocities (nv).
    pub v: DVector<f64>,
    /// Simulated time (s).
    pub t: f64,
    /// Steps taken.
    pub step: u64,
    /// Contact manifolds with their friction anchors.
    pub contact: ContactState,
}

/// Advances a [`SimState`] by semi-implicit (symplectic) Euler steps of `dt`.
///
/// The idealised plant (the paper's) applies the commanded torques as they are. The servo-real
/// plant ([`Plant::with_servos`], [`Plant::with_stops`]) clamps each into its servo's
/// torque–speed envelope at the true joint speed and adds the joints' mechanical stops.
///
/// Semi-implicit Euler (`v ← v + v̇ dt`, then `q ← q ⊕ v dt`) is the integrator of MuJoCo's
/// default and of most penalty-contact simulators: first order, but it keeps energy bounded for
/// the stiff contact springs where explicit Euler gains energy, at one ABA per step.
pub struct Plant<'m> {
    model: &'m Model,
    data: Data,
    /// Link placements of the state after the last step, for the fall check (kept apart from
    /// `data`, whose placements are the step's start, as [`Plant::link_poses`] promises).
    after: Data,
    /// The configuration `after` holds the placements of, when `after_valid`: the next step
    /// starts there and takes them over instead of computing them again.
    after_q: DVector<f64>,
    after_valid: bool,
    geometry: ContactGeometry,
    params: ContactParams,
    friction: f64,
    dt: f64,
    contacts: Vec<ContactPoint>,
    f_ext: Vec<Force>,
    tau: DVector<f64>,
    servos: Option<Vec<Servo>>,
    stops: Option<JointStops>,
    applied: Vec<f64>,
    push: Option<Vector3<f64>>,
}

impl<'m> Plant<'m> {
    /// A plant for `model` on `terrain` with time step `dt` (s); the links named in `feet`
    /// (left, right) carry contact forces through their collision shapes.
    pub fn new(
        model: &'m Model,
        terrain: &Terrain,
        params: ContactParams,
        dt: f64,
        feet: &[&str],
    ) -> Result<Self, SimError> {
        let mut links = Vec::new();
        for &foot in feet {
            let link = model.link_index(foot).ok_or_else(|| SimError::MissingFoot { foot: foot.to_string() })?;
            if model.links[link].shapes.is_empty() {
                return Err(SimError::FootShape { foot: foot.to_string() });
            }
            links.push((link, None));
        }
        Self::with_feet(model, terrain, params, dt, &links)
    }

    /// [`Plant::new`] for the robot's found `feet` (left, right): each meets the terrain
    /// through its sole plate ([`crate::robot::Sole::plate`]), or its box when it is one.
    pub fn on_feet(
        model: &'m Model,
        terrain: &Terrain,
        params: ContactParams,
        dt: f64,
        feet: &[crate::robot::Foot],
    ) -> Result<Self, SimError> {
        let links: Vec<_> = feet.iter().map(|f| (f.link, f.sole.plate())).collect();
        Self::with_feet(model, terrain, params, dt, &links)
    }

    fn with_feet(
        model: &'m Model,
        terrain: &Terrain,
        params: ContactParams,
        dt: f64,
        feet: &[(usize, Option<Plate>)],
    ) -> Result<Self, SimError> {
        let bodies = contact_bodies(model, feet);
        Ok(Self {
            model,
            data: Data::new(model),
            after: Data::new(model),
            after_q: DVector::zeros(model.nq()),
            after_valid: false,
            geometry: ContactGeometry::new(terrain, bodies)?,
            params,
            friction: terrain.friction,
            dt,
            contacts: Vec::new(),
            f_ext: vec![Force::zero(); model.nlinks()],
            tau: DVector::zeros(model.nv()),
            servos: None,
            stops: None,
            applied: vec![0.0; model.njoints()],
            push: None,
        })
    }

    /// The plant with a servo per joint (joint order): torques are clamped into their
    /// torque–speed envelopes. `servos` must have one entry per joint.
    pub fn with_servos(mut self, servos: Vec<Servo>) -> Self {
        assert_eq!(servos.len(), self.model.njoints(), "one servo per joint");
        self.servos = Some(servos);
        self
    }

    /// The plant with mechanical stops at the joints' position limits.
    pub fn with_stops(mut self, stops: JointStops) -> Self {
        self.stops = Some(stops);
        self
    }

    /// Sets a horizontal push (world force, N) on the root link's origin for the next steps;
    /// `None` ends it.
    pub fn set_push(&mut self, force: Option<Vector3<f64>>) {
        self.push = force;
    }

    /// The joint torques the servos applied in the last step (N·m), after the envelope; the
    /// stops' torques are not included.
    pub fn applied(&self) -> &[f64] {
        &self.applied
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The contact geometry (terrain boxes and collision bodies).
    pub fn geometry(&self) -> &ContactGeometry {
        &self.geometry
    }

    /// A state at configuration `q`, at rest, with no contacts yet.
    pub fn state_at(&self, q: DVector<f64>) -> SimState {
        SimState { q, v: DVector::zeros(self.model.nv()), t: 0.0, step: 0, contact: self.geometry.new_state() }
    }

    /// World placements of the links at the last step's start.
    pub fn link_poses(&self) -> &[Isometry3<f64>] {
        &self.data.omi
    }

    /// Contact points and forces of the last step.
    pub fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }

    /// The first non-foot link touching the terrain at configuration `q` (the state after the
    /// last step, when checking for a fall), if any.
    ///
    /// The placements at `q` cost a kinematics pass (a tenth of a step), so they are computed
    /// only when, at the step's start, some non-foot body was within [`NEAR_TERRAIN_M`] of the
    /// terrain; a link farther away than that cannot touch it one step later unless it moves
    /// faster than `NEAR_TERRAIN_M / dt` (5 m/s at 1 ms), and even then it is caught a step later.
    /// The next [`Plant::step`] from `q` takes those placements over rather than computing them
    /// again (on the stairs a shank is that near the steps in much of the walk).
    pub fn non_foot_touch(&mut self, q: &DVector<f64>) -> Option<usize> {
        if !self.geometry.non_foot_near(&self.data.omi, NEAR_TERRAIN_M) {
            return None;
        }
        if !(self.after_valid && same_bits(&self.after_q, q)) {
            forward_kinematics(self.model, &mut self.after, q);
            self.after_q.copy_from(q);
            self.after_valid = true;
        }
        self.geometry.non_foot_touch(&self.after.omi)
    }

    /// One step with commanded joint torques `tau_joints` (length `njoints`).
    pub fn step(&mut self, state: &mut SimState, tau_joints: &[f64]) {
        let model = self.model;
        // A fall check that looked closely at this configuration computed its placements (the
        // same function of q); only the twists are new.
        if self.after_valid && same_bits(&self.after_q, &state.q) {
            // `after` now holds the last step's start, which no one asks for.
            std::mem::swap(&mut self.data, &mut self.after);
            self.after_valid = false;
            update_velocities(model, &mut self.data, Some(&state.v));
        } else {
            forward_kinematics_velocity(model, &mut self.data, &state.q, &state.v);
        }
        let data = &self.data;
        self.geometry.contact_forces(
            &self.params,
            self.friction,
            &mut state.contact,
            &data.omi,
            |link, p| point_velocity(data, link, p),
            &mut self.contacts,
        );
        self.f_ext.fill(Force::zero());
        for c in &self.contacts {
            self.f_ext[c.link] += Force::at_point(&c.position, &c.force);
        }
        if let Some(f) = &self.push {
            self.f_ext[0] += Force::at_point(&self.data.omi[0].translation.vector, f);
        }
        let nb = model.base_nv();
        let (nq0, v_joints) = (model.base_nq(), &state.v.as_slice()[nb..]);
        match &self.servos {
            Some(servos) => {
                for ((a, s), (&t, &w)) in self.applied.iter_mut().zip(servos).zip(tau_joints.iter().zip(v_joints)) {
                    *a = s.apply(t, w);
                }
            }
            None => self.applied.copy_from_slice(tau_joints),
        }
        self.tau.as_mut_slice()[nb..].copy_from_slice(&self.applied);
        if let Some(stops) = &self.stops {
            for (j, t) in self.tau.as_mut_slice()[nb..].iter_mut().enumerate() {
                *t += stops.torque(j, state.q[nq0 + j], v_joints[j]);
            }
        }
        let ddq = aba_after_kinematics(model, &mut self.data, &state.v, &self.tau, &self.f_ext);
        state.v.axpy(self.dt, ddq, 1.0);
        integrate_in_place(model, &mut state.q, &state.v, self.dt);
        state.t += self.dt;
        state.step += 1;
    }
}

/// A foot's sole plate: its placement in the foot link frame and half extents.
type Plate = (Isometry3<f64>, Vector3<f64>);

/// The robot's collision bodies for contact: first the feet (link, plate) in `feet` order (so
/// that a [`ContactPoint::foot`] index is an index into `feet`), each its plate or, without
/// one, its link's shapes; then every other link's shapes.
fn contact_bodies(model: &Model, feet: &[(usize, Option<Plate>)]) -> Vec<ContactBody> {
    let mut bodies = Vec::new();
    // Feet first, in the order named (their contact manifolds are kept in this order).
    for (n, &(link, plate)) in feet.iter().enumerate() {
        match plate {
            Some((local, h)) => {
                bodies.push(ContactBody { link, local, shape: SharedShape::cuboid(h.x, h.y, h.z), foot: Some(n) })
            }
            None => bodies.extend(model.links[link].shapes.iter().map(|s| ContactBody {
                link,
                local: s.placement,
                shape: parry_shape(&s.shape),
                foot: Some(n),
            })),
        }
    }
    for (link, l) in model.links.iter().enumerate().filter(|(i, _)| !feet.iter().any(|f| f.0 == *i)) {
        for s in &l.shapes {
            bodies.push(ContactBody { link, local: s.placement, shape: parry_shape(&s.shape), foot: None });
        }
    }
    bodies
}

/// A model shape as parry's.
pub fn parry_shape(s: &Shape) -> SharedShape {
    match s {
        Shape::Cuboid { half_extents: h } => SharedShape::cuboid(h.x, h.y, h.z),
        Shape::Cylinder { half_height, radius } => SharedShape::cylinder(*half_height, *radius),
        Shape::Sphere { radius } => SharedShape::ball(*radius),
        Shape::ConvexHull { hull } => {
            let points: Vec<_> = hull.vertices.iter().map(|p| parry3d_f64::math::Vector::new(p.x, p.y, p.z)).collect();
            // The loader checked that the hull has a volume, so parry builds it; a ball of its
            // extent is the stand-in were it ever to refuse.
            SharedShape::convex_hull(&points)
                .unwrap_or_else(|| SharedShape::ball(hull.vertices.iter().map(|p| p.coords.norm()).fold(0.0, f64::max)))
        }
    }
}

/// Whether two vectors are equal bit for bit (`==` takes −0 for 0, which a sine does not).
fn same_bits(a: &DVector<f64>, b: &DVector<f64>) -> bool {
    a.len() == b.len() && a.iter().zip(b.iter()).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// Torso tilt: the angle between the base's z axis and the world vertical (rad).
pub fn base_tilt(q: &DVector<f64>) -> f64 {
    let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
    libm::acos((quat * Vector3::z()).z.clamp(-1.0, 1.0))
}
