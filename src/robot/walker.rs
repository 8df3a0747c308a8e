//! A robot made ready to walk: its joint layout, its legs, and the gait, contact, stabiliser
//! and controller numbers sized for it from the shipped biped's by one rule, dynamic
//! similarity.
//!
//! With `s` the robot's leg length (thigh + shank) over the biped's and `m` its mass over the
//! biped's (both measured on the biped by this same code, so on the biped they are exactly 1):
//! - lengths × s: step length and heights, nose clearance, heel gap, the crouch (hip height
//!   above the ankle), the torso correction's cap, the built-in terrains (stair rise and tread,
//!   routes); the feet stand under the hip joints (the stance width is the hips' distance, the
//!   biped's 0.10 m: the G1's soles hang 0.24 m apart at its zero pose, and that stance asked
//!   more ankle roll than its ±0.26 rad on the stairs);
//! - times × √s (the pendulum's time √(l/g)): step, stair-step and standing durations, the
//!   stabiliser's response and rate-filter times (its k_dcm is a ratio of lengths);
//! - forces × m: contact stiffnesses (so the static sinkage is the biped's ≈ 1 mm, × s would
//!   keep it similar but a 2.5 mm sink on the G1 gains nothing), the stabiliser's minimum foot
//!   load; contact dampings × √m (see [`crate::sim::stand::contact_for_mass`] for why not × m);
//! - torques × each joint's torque limit over the biped joint's: the controllers work in the
//!   biped's torque units (their gains, presets, search boxes and trained weights), and the
//!   command to joint k is `effort_k / effort_biped_k` times theirs; on the legs, times one more
//!   factor `g ≥ 1` where that leaves the ankles softer than similarity has them (see
//!   [`leg_gain_factor`]).
//!
//! A robot whose legs the closed form describes (the biped, renamed, reordered or with axes
//! flipped) walks exactly as the biped does: its scales are 1 and its plan is the biped's.

use std::sync::{Arc, LazyLock};

use nalgebra::{Isometry3, Vector3};

use super::{JointLayout, LegRole, RobotError, RobotMap};
use crate::balance::StabilizerGains;
use crate::contact::ContactParams;
use crate::control::{NUM_JOINTS, NUM_LEG_JOINTS};
use crate::gait::{GaitError, GaitParams, GaitPlan, Legs, Side, CROUCH, DESCENT_DIP};
use crate::model::{Model, ModelOptions};
use crate::terrain::{Terrain, TerrainError};

/// The robot's size relative to the shipped biped's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyScale {
    /// Leg length (thigh + shank) over the biped's.
    pub length: f64,
    /// Mass over the biped's.
    pub mass: f64,
}

impl BodyScale {
    /// The shipped biped's size.
    pub const UNIT: BodyScale = BodyScale { length: 1.0, mass: 1.0 };

    /// The time scale √s of dynamic similarity.
    pub fn time(&self) -> f64 {
        self.length.sqrt()
    }

    /// Whether this is the biped's size (both scales exactly 1).
    pub fn is_unit(&self) -> bool {
        self.length == 1.0 && self.mass == 1.0
    }

    /// `base` (sized for the biped) sized for this robot: stiffnesses × m, dampings × √m.
    pub fn contact(&self, base: &ContactParams) -> ContactParams {
        let m = self.mass;
        ContactParams {
            stiffness: base.stiffness * m,
            damping: base.damping * m.sqrt(),
            tangential_stiffness: base.tangential_stiffness * m,
            tangential_damping: base.tangential_damping * m.sqrt(),
            prediction: base.prediction,
        }
    }

    /// `base` (tuned on the biped) for this robot: times × √s, the correction's cap × s, the
    /// minimum load × m (k_dcm is a ratio of lengths).
    pub fn stabilizer(&self, base: &StabilizerGains) -> StabilizerGains {
        let t = self.time();
        StabilizerGains {
            k_dcm: base.k_dcm,
            response: base.response * t,
            rate_filter: base.rate_filter * t,
            torso_max: base.torso_max * self.length,
            min_load: base.min_load * self.mass,
            k_force: base.k_force * self.length / t,
            force_decay: base.force_decay * t,
        }
    }
}

/// What the biped measures, the reference of every scale.
struct Reference {
    leg: f64,
    mass: f64,
    efforts: [Option<f64>; NUM_JOINTS],
    inertias: [f64; NUM_JOINTS],
    gait: GaitParams,
}

/// Each paper joint's inertia: its diagonal entry of the joint-space mass matrix (CRBA, with
/// the armature) at the zero pose, the subtree it moves about its axis.
fn joint_inertias(model: &Model, layout: &JointLayout) -> [f64; NUM_JOINTS] {
    let mut data = crate::model::Data::new(model);
    let m = crate::algorithm::crba(model, &mut data, &model.neutral_configuration());
    let base = model.base_nv();
    std::array::from_fn(|k| layout.paper[k].map_or(f64::NAN, |p| m[(base + p.joint, base + p.joint)]))
}

static REFERENCE: LazyLock<Reference> = LazyLock::new(|| {
    let model = Model::from_urdf_str(crate::app::inputs::BIPED_URDF, &ModelOptions::default())
        .expect("the shipped biped loads");
    let map = RobotMap::find(&model).expect("the shipped biped has a map");
    let layout = JointLayout::of(&model, &map);
    Reference {
        leg: leg_length(&map),
        mass: model.total_mass(),
        efforts: layout.efforts(&model),
        inertias: joint_inertias(&model, &layout),
        gait: GaitParams::default(),
    }
});

/// `gait` with no arm motion when the robot has no mapped arms: their references stay at zero.
fn arms_for(gait: GaitParams, layout: &JointLayout) -> GaitParams {
    if layout.has_arms() {
        gait
    } else {
        GaitParams { arm_swing: 0.0, shoulder_roll: 0.0, elbow: 0.0, ..gait }
    }
}

fn leg_length(map: &RobotMap) -> f64 {
    map.legs[0].thigh + map.legs[0].shank
}

/// A robot ready to walk (immutable; build once per model).
#[derive(Clone, Debug)]
pub struct Walker {
    /// The paper's 18 joints on the robot.
    pub layout: JointLayout,
    /// Its legs.
    pub legs: Arc<Legs>,
    /// Its size relative to the biped.
    pub scale: BodyScale,
    /// Per paper joint, the robot's torque per unit of the controllers' (biped) torque.
    pub torque_scale: [f64; NUM_JOINTS],
    /// Per paper joint, the factor on the controllers' derivative terms on top of
    /// `torque_scale`, so that the damping gains scale as dynamic similarity has them (the
    /// joint's inertia over the biped's, ÷ √s for the time scale) rather than with the torque
    /// limit: a joint whose limit grew more than its inertia (the G1's ankles: 8.5 × the limit
    /// on 1.0–1.2 × the inertia) otherwise gets a derivative loop that the servo bus's 1 ms
    /// latency makes unstable; the leg joints × √g besides, g the [`leg_gain_factor`], which
    /// keeps their damping ratio on the stiffened legs. Exactly 1 on the biped.
    pub damping_scale: [f64; NUM_JOINTS],
    /// Its gait parameters.
    pub gait: GaitParams,
}

impl Walker {
    /// The walker of `model` with its found map.
    pub fn find(model: &Model) -> Result<Walker, RobotError> {
        Ok(Walker::of(model, &RobotMap::find(model)?))
    }

    /// The walker of `model` with `map`.
    ///
    /// A robot without mapped arms walks with the arms' references at zero (nothing to swing).
    pub fn of(model: &Model, map: &RobotMap) -> Walker {
        let layout = JointLayout::of(model, map);
        let chains = Legs::of(model, map);
        let legs = if closed_form_fits(&chains) { Legs::biped() } else { chains };
        let r = &*REFERENCE;
        let scale = BodyScale { length: leg_length(map) / r.leg, mass: model.total_mass() / r.mass };
        let efforts = layout.efforts(model);
        // A joint the robot does not have keeps the biped's units (its torque goes nowhere).
        let torque_scale: [f64; NUM_JOINTS] = std::array::from_fn(|k| match (efforts[k], r.efforts[k]) {
            (Some(e), Some(b)) => e / b,
            _ => 1.0,
        });
        // The biped's legs (renamed, reordered, with extra joints or mass): the biped's plan; the
        // mass still sizes the contact and the stabiliser.
        if scale.length == 1.0 && legs.is_closed_form() {
            let damping_scale = [1.0; NUM_JOINTS];
            let gait = arms_for(r.gait.clone(), &layout);
            return Walker { layout, legs: Arc::new(legs), scale, torque_scale, damping_scale, gait };
        }
        // The CoM's place in the torso frame at the standing posture, which the crouch moves:
        // found by fixed-point iteration from the zero pose's (three rounds settle it to 0.1 mm).
        let (mut legs, biped) = (legs, Legs::biped());
        let mut gait = sized_from(&r.gait, &biped, &legs, scale.length);
        for _ in 0..3 {
            let Some(com) = standing_com(model, &layout, &legs, &gait) else { break };
            legs = legs.with_com_offset(com);
            gait = sized_from(&r.gait, &biped, &legs, scale.length);
        }
        let g = leg_gain_factor(&torque_scale, scale);
        let mut torque_scale = torque_scale;
        torque_scale[..NUM_LEG_JOINTS].iter_mut().for_each(|t| *t *= g);
        let inertia = joint_inertias(model, &layout);
        let damping_scale = std::array::from_fn(|k| {
            // The leg gain factor's √g: the damping ratio the similarity damping has (see
            // `leg_gain_factor`).
            let stiffened = if k < NUM_LEG_JOINTS { g.sqrt() } else { 1.0 };
            let d = inertia[k] / r.inertias[k] / scale.time() / torque_scale[k] * stiffened;
            if d.is_nan() {
                1.0
            } else {
                d
            }
        });
        let gait = arms_for(gait, &layout);
        Walker { layout, legs: Arc::new(legs), scale, torque_scale, damping_scale, gait }
    }

    /// The whole body's CoM (world) of `model` (this walker's) at torso pose `torso` and the
    /// paper's joints `paper`, held joints at their posture.
    pub fn body_com(&self, model: &Model, torso: &Isometry3<f64>, paper: &[f64; NUM_JOINTS]) -> Vector3<f64> {
        BodyPose::new(model, &self.layout, &self.legs).com(torso, paper)
    }

    /// The effort limits the controllers saturate at, in their (the biped's) torque units.
    pub fn controller_efforts(&self, model: &Model) -> Vec<f64> {
        self.controller_efforts_for(model, &self.torque_scale)
    }

    /// [`Self::controller_efforts`] for the joints of `model` (this walker's robot, or a
    /// perturbed copy of it) driven by `torque_scale` (a plan's, [`GaitPlan::drive`]).
    pub fn controller_efforts_for(&self, model: &Model, torque_scale: &[f64; NUM_JOINTS]) -> Vec<f64> {
        let r = &*REFERENCE;
        let efforts = self.layout.efforts(model);
        (0..NUM_JOINTS).map(|k| efforts[k].or(r.efforts[k]).unwrap_or(0.0) / torque_scale[k]).collect()
    }

    /// Whether the controllers' torques reach the joints unscaled.
    pub fn unit_torques(&self) -> bool {
        self.torque_scale.iter().all(|&s| s == 1.0)
    }

    /// The walk of `model` (this walker's) over `terrain` with this robot's gait and legs; on a
    /// robot other than the biped the torso follows the whole body's CoM
    /// ([`crate::gait::plan_with_body`]). Where that plan runs out of the legs' reach and the
    /// gait has no [`GaitParams::descent_dip`] of its own, it is planned again with
    /// [`DESCENT_DIP`] (only stairs down change: the dip lowers the CoM while a lead foot steps
    /// down), so a robot whose descent plans without it keeps that plan.
    pub fn plan(&self, model: &Model, terrain: &Terrain) -> Result<GaitPlan, GaitError> {
        if self.legs.is_closed_form() && self.scale.length == 1.0 {
            return Ok(crate::gait::plan(terrain, &self.gait, &self.legs)?
                .with_scale(self.scale)
                .with_drive(self.torque_scale, self.damping_scale));
        }
        let mut body = BodyPose::new(model, &self.layout, &self.legs);
        let mut masses = |torso: &Isometry3<f64>, paper: &[f64; NUM_JOINTS], out: &mut Vec<(f64, Vector3<f64>)>| {
            body.masses(torso, paper, out)
        };
        let plan = match crate::gait::plan_with_body(terrain, &self.gait, &self.legs, Some(&mut masses)) {
            Err(GaitError::Ik { .. }) if self.gait.descent_dip == 0.0 => {
                let dipped = GaitParams { descent_dip: DESCENT_DIP, ..self.gait.clone() };
                crate::gait::plan_with_body(terrain, &dipped, &self.legs, Some(&mut masses))
            }
            planned => planned,
        }?;
        Ok(plan.with_scale(self.scale).with_drive(self.torque_scale, self.damping_scale))
    }

    /// A built-in terrain's TOML `text` sized for `model` (this walker's): lengths × s, then
    /// each tread kept longer than the foot (the biped's 0.14 m treads for its 0.127 m foot,
    /// the planner's nose clearances and heel gap) and within the rear leg's reach across a
    /// tread at the crouch in the biped's proportion (√(l² − h²), 0.161 m on the biped: a robot
    /// standing taller reaches less far). When the gait cannot be planned on those stairs (the
    /// lead leg stepping down cannot reach its tread with the torso still at the upper tread's
    /// height, even with the descent dip of [`Walker::plan`]: the G1's and the iCub's descents),
    /// rise and longest tread shrink together by 5 % steps until it can, down to a third of the
    /// rise ([`MIN_SHRINK`]). The text as is on the biped.
    pub fn terrain(&self, model: &Model, text: &str) -> Result<Terrain, TerrainError> {
        if self.scale.length == 1.0 && self.legs.is_closed_form() {
            return Terrain::from_toml_str(text);
        }
        let biped = Legs::biped();
        let (b, g, p) = (biped.geometry(), self.legs.geometry(), &self.gait);
        let reach = |p: &GaitParams, g: &crate::gait::LegGeometry| {
            let h = p.com_height - g.com_offset.z + g.hip_height - g.sole_depth;
            ((g.thigh + g.shank).powi(2) - h * h).max(0.0).sqrt()
        };
        let shortest = (BIPED_TREAD_M / b.foot_length * g.foot_length)
            .max(g.foot_length + 2.0 * p.nose_clearance)
            .max(p.descent_heel_gap + 0.75 * g.foot_length)
            * (1.0 + 1e-9);
        let longest = (BIPED_TREAD_M / reach(&GaitParams::default(), b) * reach(p, g)).max(shortest);
        let s = self.scale.length;
        let mut shrink = 1.0;
        loop {
            let treads = (shortest, (longest * shrink).max(shortest));
            let terrain = Terrain::sized_from_toml_str(text, s, s * shrink, treads)?;
            let limited = terrain.stairs.is_some()
                && shrink * 0.95 >= MIN_SHRINK
                && matches!(self.plan(model, &terrain), Err(GaitError::Ik { .. }));
            if !limited {
                return Ok(terrain);
            }
            shrink *= 0.95;
        }
    }
}

/// The factor on every leg joint's torque scale: the one that brings the weaker ankle pitch's
/// (its effort limit over the biped's) up to dynamic similarity's torque scale m·s, or 1 where
/// it is there already; exactly 1 on the biped.
///
/// A stance ankle holds the body's weight over the sole: the stiffness it needs against
/// toppling is m·g·h, × m·s from the biped's. Effort limits do not grow that way: the G1's
/// ankles have 8.5 × the biped's limit for 31 × its m·s, Talos's 39 × for 93 ×, the iCub's
/// 5.9 × for 18 ×, so their PID presets held the body at a third to a half of the biped's
/// stiffness, and the stance ankle let the CoM run out over the toe in the long single supports
/// of the stairs (every zoo robot fell on them). Every leg joint gets the factor, not only the
/// ankles, so that the leg keeps the balance of stiffness between its joints that the limits
/// give. Torques still saturate at each joint's limit. The factor is 3.65 on the G1, 2.38 on
/// Talos, 3.08 on the iCub; 0.8 × it left Talos's flat walks with the ZMP inside the support
/// only 84 % of the time.
///
/// The derivative terms get √g on top of their similarity damping ([`Walker::damping_scale`]):
/// a joint's damping ratio is ζ = D/(2√(K·I)), so stiffness × g with the damping unchanged
/// lowers it by √g, and × √g keeps the one the similarity damping gives on the joint's own
/// inertia. Without it the swing ankle, the foot's small inertia on 3.65 × the stiffness, rang
/// at ≈ 10 Hz (±0.08 rad of roll and pitch on the G1): the foot landed on one corner of its
/// sole and bounced for half a second (airborne half of that time), and between the bounces the
/// body carried it 2–3 cm forward: each foot landed on the last one's error, so the footholds
/// drifted 5 cm forward and 8 cm sideways going down the stairs, until a toe landed past a
/// nose (the G1's fall on seed 1). With √g the G1 walks the flat floor and both stairs on
/// seeds 0–4 with the ZMP inside on ≥ 99 % of loaded steps (before: one fall down, 89.5 % up
/// on seed 1), and Romeo completes its flat route on every seed; ^0.25 still left the fall,
/// × g (D with the stiffness: √g × the damping ratio, 3.65 × the similarity damping behind the
/// bus's 1 ms latency) made the G1 fall on every stair walk.
pub fn leg_gain_factor(torque_scale: &[f64; NUM_JOINTS], scale: BodyScale) -> f64 {
    let ankles = LegRole::AnklePitch as usize;
    let weaker = torque_scale[ankles].min(torque_scale[NUM_LEG_JOINTS / 2 + ankles]);
    (scale.mass * scale.length / weaker).max(1.0)
}

/// The smallest share of its scaled rise a robot's stairs shrink to (see [`Walker::terrain`]).
///
/// A third. Without the descent dip ([`DESCENT_DIP`]) the iCub's descent planned at 0.377
/// (0.95¹⁹; 1.87 cm where it climbs 4.96 cm), the G1's at 0.74, Talos's at 0.95: the step-to
/// gait keeps the torso at the upper tread's height until the lead foot is down, and the
/// iCub, standing tall on its −0.733 rad ankles, ran out of reach late in the lead's swing at
/// every rise from the full one down to 0.40 (the first sample out of reach is 0.1–0.8 mm short
/// whatever the rise: the lead leg is straight already as its foot comes down). With the dip
/// they plan at 0.54, 0.86 and 1. Below a third a stair is no longer a stair for the robot (the
/// biped's rise is 11 % of its thigh and shank, a third of it 3.8 %).
pub const MIN_SHRINK: f64 = 1.0 / 3.0;

/// The tread (m) of the shipped stairs, `terrains/stairs-up.toml` and `stairs-down.toml`.
const BIPED_TREAD_M: f64 = 0.14;

/// The shipped biped's gait parameters sized by `s` for `legs` (see the module docs): what
/// [`Walker::gait`] is on a robot other than the biped.
pub fn sized_gait(legs: &Legs, s: f64) -> GaitParams {
    sized_from(&GaitParams::default(), &Legs::biped(), legs, s)
}

/// `base` (the biped's gait on `biped`) sized by `s` for `legs`.
///
/// The crouch (hip height above the ankle) is the biped's relative to the leg, unless that
/// bends the ankle further toward its limit than the biped's does: the shank's lean from the
/// vertical with the foot flat under the hip, φ, is at most the biped's share of its ankle's
/// range (φ_biped / |ankle limit|, 0.82 / 1.2 rad), so the G1 (ankle to −0.87 rad) and the iCub
/// (−0.73 rad) stand taller than the biped, which bends its knees to 68 % of the leg.
fn sized_from(base: &GaitParams, biped: &Legs, legs: &Legs, s: f64) -> GaitParams {
    let (g, b) = (legs.geometry(), biped.geometry());
    let hip_above_ankle =
        |p: &GaitParams, g: &crate::gait::LegGeometry| p.com_height - g.com_offset.z + g.hip_height - g.sole_depth;
    let h_biped = hip_above_ankle(base, b);
    let lean = |h: f64, g: &crate::gait::LegGeometry| {
        ((h * h + g.shank * g.shank - g.thigh * g.thigh) / (2.0 * h * g.shank)).clamp(-1.0, 1.0).acos()
    };
    let share = lean(h_biped, b) / b.leg_limits[4].0.abs();
    let phi = share * g.leg_limits[4].0.abs();
    let h_ankle = g.shank * phi.cos() + (g.thigh.powi(2) - (g.shank * phi.sin()).powi(2)).max(0.0).sqrt();
    let h = (h_biped * s).max(h_ankle).min(0.95 * (g.thigh + g.shank));
    let t = s.sqrt();
    GaitParams {
        step_length: base.step_length * s,
        step_width: 2.0 * g.hip_offset_y,
        step_height: base.step_height * s,
        ascent_step_height: base.ascent_step_height * s,
        step_duration: base.step_duration * t,
        stair_step_duration: base.stair_step_duration * t,
        com_height: h + g.com_offset.z - g.hip_height + g.sole_depth,
        nose_clearance: base.nose_clearance * s,
        descent_heel_gap: base.descent_heel_gap * s,
        stand_duration: base.stand_duration * t,
        ..base.clone()
    }
}

/// The whole body's CoM in the torso frame standing on flat ground with `gait`'s crouch and
/// stance and arm posture, the held joints at their posture; `None` if the legs cannot reach.
fn standing_com(model: &Model, layout: &JointLayout, legs: &Legs, gait: &GaitParams) -> Option<Vector3<f64>> {
    let paper = standing_posture(legs, gait)?;
    Some(BodyPose::new(model, layout, legs).com(&Isometry3::identity(), &paper))
}

/// The paper's joints standing on flat ground with `gait`'s crouch, stance and arm posture,
/// the torso at the origin.
fn standing_posture(legs: &Legs, gait: &GaitParams) -> Option<[f64; NUM_JOINTS]> {
    let off = legs.geometry().com_offset;
    let mut paper = [0.0; NUM_JOINTS];
    for (side, sign) in [(Side::Left, 1.0), (Side::Right, -1.0)] {
        let sole = Isometry3::translation(off.x, off.y + sign * 0.5 * gait.step_width, off.z - gait.com_height);
        let q = legs.ik(side, &Isometry3::identity(), &sole, &CROUCH).ok()?;
        paper[side.leg_offset()..side.leg_offset() + 6].copy_from_slice(&q);
    }
    paper[12..18].copy_from_slice(&[0.0, gait.shoulder_roll, gait.elbow, 0.0, -gait.shoulder_roll, gait.elbow]);
    Some(paper)
}

/// The model's configuration for a torso pose and the paper's joints (held joints at their
/// posture), and its CoM.
struct BodyPose<'a> {
    model: &'a Model,
    layout: &'a JointLayout,
    turn: nalgebra::UnitQuaternion<f64>,
    q: nalgebra::DVector<f64>,
    data: crate::model::Data,
}

impl<'a> BodyPose<'a> {
    fn new(model: &'a Model, layout: &'a JointLayout, legs: &Legs) -> Self {
        let mut q = model.neutral_configuration();
        let nq0 = model.base_nq();
        for &j in &layout.held {
            let limits = &model.joints[j].limits;
            q[nq0 + j] = 0.0_f64.clamp(limits.lower, limits.upper);
        }
        BodyPose { model, layout, turn: legs.turn(), q, data: crate::model::Data::new(model) }
    }

    fn com(&mut self, torso: &Isometry3<f64>, paper: &[f64; NUM_JOINTS]) -> Vector3<f64> {
        self.set(torso, paper);
        crate::algorithm::center_of_mass(self.model, &mut self.data, &self.q)
    }

    /// Each link's mass and CoM (world).
    fn masses(&mut self, torso: &Isometry3<f64>, paper: &[f64; NUM_JOINTS], out: &mut Vec<(f64, Vector3<f64>)>) {
        self.set(torso, paper);
        crate::algorithm::forward_kinematics(self.model, &mut self.data, &self.q);
        out.clear();
        out.extend(
            self.model
                .links
                .iter()
                .zip(&self.data.omi)
                .map(|(link, pose)| (link.inertia.mass, pose.transform_point(&link.inertia.com.into()).coords)),
        );
    }

    fn set(&mut self, torso: &Isometry3<f64>, paper: &[f64; NUM_JOINTS]) {
        let nq0 = self.model.base_nq();
        if nq0 == 7 {
            let base = torso * self.turn;
            let (p, r) = (base.translation.vector, base.rotation);
            self.q.as_mut_slice()[..7].copy_from_slice(&[p.x, p.y, p.z, r.i, r.j, r.k, r.w]);
        }
        self.layout.to_model(paper, &mut self.q.as_mut_slice()[nq0..]);
    }
}

/// Whether the closed form with the biped's geometry is these legs' kinematics: their forward
/// kinematics agree to 1e-9 at a few poses of each leg.
fn closed_form_fits(chains: &Legs) -> bool {
    let biped = Legs::biped();
    let poses = [CROUCH, [0.1, -0.05, -0.5, 0.9, -0.35, 0.04], [-0.2, 0.1, 0.3, 0.2, 0.5, -0.1]];
    [Side::Left, Side::Right].iter().all(|&side| {
        poses.iter().all(|q| {
            let (a, b) = (chains.fk(side, &Isometry3::identity(), q), biped.fk(side, &Isometry3::identity(), q));
            (a.translation.vector - b.translation.vector).norm() < 1e-9 && a.rotation.angle_to(&b.rotation) < 1e-9
        })
    })
}
