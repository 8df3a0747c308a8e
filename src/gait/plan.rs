//! The gait plan: footsteps + ZMP-preview CoM + swing feet + leg IK, tabulated at
//! [`PREVIEW_DT`] and linearly interpolated when sampled (every 1 ms by the simulator).
use super::footsteps::{plan_footsteps, Step};
use super::geometry::Side;
use super::legs::{Legs, CROUCH};
use super::planned_ik::PlannedIkCell;
use super::polygon::convex_hull;
use super::preview::{PreviewController, PREVIEW_DT, PREVIEW_HORIZON};
use super::timeline::{support_at, Support, Timeline};
use super::{GaitError, GaitParams};
use crate::terrain::Terrain;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};
use std::sync::Arc;

/// A planned touchdown: which foot, its sole pose (world) and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// The foot that lands.
    pub side: Side,
    /// Sole centre pose at touchdown.
    pub pose: Isometry3<f64>,
    /// Touchdown time (s).
    pub time: f64,
}

/// The planned state at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSample {
    /// Desired joint angles (rad), joint order.
    pub q_des: [f64; 18],
    /// Desired joint rates (rad/s), joint order.
    pub v_des: [f64; 18],
    /// Planned CoM (world).
    pub com: Vector3<f64>,
    /// Planned ZMP (world x, y) of the cart-table model.
    pub zmp: Vector2<f64>,
    /// Torso (base) pose used for the IK.
    pub torso: Isometry3<f64>,
    /// Left sole centre pose.
    pub left_foot: Isometry3<f64>,
    /// Right sole centre pose.
    pub right_foot: Isometry3<f64>,
    /// Planned support phase.
    pub support: Support,
    foot_size: Vector2<f64>,
}

/// One tabulated instant.
#[derive(Debug, Clone)]
struct Row {
    com: Vector3<f64>,
    zmp: Vector2<f64>,
    torso: Isometry3<f64>,
    feet: [Isometry3<f64>; 2],
    q: [f64; 18],
    v: [f64; 18],
}

/// A complete walking plan over a terrain's route.
#[derive(Debug, Clone)]
pub struct GaitPlan {
    rows: Vec<Row>,
    footsteps: Vec<Footstep>,
    swings: Vec<(f64, f64, Side)>,
    duration: f64,
    foot_size: Vector2<f64>,
    legs: Arc<Legs>,
    scale: crate::robot::BodyScale,
    /// Per paper joint, the robot's torque per unit of the controllers' and the factor on their
    /// derivative terms ([`crate::robot::Walker::torque_scale`], `damping_scale`).
    drive: ([f64; 18], [f64; 18]),
    /// The planned legs' IK at one episode clock's instants, built on first use.
    pub(super) planned_ik: PlannedIkCell,
}

fn sole_corners(pose: &Isometry3<f64>, size: Vector2<f64>) -> [Vector2<f64>; 4] {
    [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
        .map(|(sx, sy)| (pose * nalgebra::Point3::new(0.5 * sx * size.x, 0.5 * sy * size.y, 0.0)).coords.xy())
}

impl GaitSample {
    /// Planned support polygon (convex, counter-clockwise, world x-y): the stance sole in single
    /// support, the convex hull of both soles (projected on the ground) in double support.
    pub fn support_polygon(&self) -> Vec<Vector2<f64>> {
        let l = sole_corners(&self.left_foot, self.foot_size);
        let r = sole_corners(&self.right_foot, self.foot_size);
        match self.support {
            Support::Left => l.to_vec(),
            Support::Right => r.to_vec(),
            Support::Double => convex_hull(&[l, r].concat()),
        }
    }
}

/// Arm pattern: each shoulder pitch swings opposite to its own leg's hip pitch (as in human
/// walking, counteracting the legs' yaw moment), scaled so the largest swing is
/// `params.arm_swing`; elbows at `params.elbow`; shoulders rolled outwards by
/// `params.shoulder_roll`. Writes joints 12..18.
fn set_arms(rows: &mut [Row], params: &GaitParams) {
    let spread = |q: &[f64; 18]| 0.5 * (q[2] - q[8]);
    let max_spread = rows.iter().map(|r| spread(&r.q).abs()).fold(0.0, f64::max);
    let gain = if max_spread > 1e-9 { params.arm_swing / max_spread } else { 0.0 };
    for row in rows {
        let s = gain * spread(&row.q);
        row.q[12..18].copy_from_slice(&[
            -s,
            params.shoulder_roll,
            params.elbow,
            s,
            -params.shoulder_roll,
            params.elbow,
        ]);
    }
}

/// Plans a walk over `terrain`'s route.
///
/// The CoM follows ZMP preview control in x and y with a constant height `com_height` above
/// the rear foot's surface (`Timeline::base_z`); the LIPM ignores the vertical acceleration
/// of the CoM climbing a riser (a 0.025 m min-jerk rise over one swing and double support,
/// 1.2 s, peaks at ≈ 0.1 m/s², 1 % of g; the tests bound its effect). The torso is
/// upright with the route's yaw, at CoM − R·`com_offset`. The legs' IK is `legs`' (the
/// numeric one warm-started from the previous row, every 5 ms).
///
/// # Errors
/// Footstep errors (stairs too high or too short, bad route) and [`GaitError::Ik`] if a planned
/// pose is out of the legs' reach or joint limits.
pub fn plan(terrain: &Terrain, params: &GaitParams, legs: &Legs) -> Result<GaitPlan, GaitError> {
    plan_with_body(terrain, params, legs, None)
}

/// Rounds of the whole-body CoM correction of [`plan_with_body`]: the correction moves the legs,
/// which moves the CoM again by a fraction; three rounds leave under 0.1 mm on the G1.
const BODY_ROUNDS: usize = 3;

/// Passes of the multibody ZMP correction of [`plan_with_body`].
const ZMP_PASSES: usize = 2;

/// A function giving the bodies' masses (kg) and centres of mass (world) for a torso pose and
/// the paper's 18 joint angles, into the vector it is given (cleared first).
pub type BodyMasses<'a> = &'a mut dyn FnMut(&Isometry3<f64>, &[f64; 18], &mut Vec<(f64, Vector3<f64>)>);

/// [`plan`], and with `body` two corrections for a robot whose limbs are heavy (the G1's legs are
/// 40 % of its mass), both after Kajita et al.'s two-stage preview control (IROS 2003): the
/// torso moves at every instant so that the whole body's CoM, swinging legs and arms included,
/// is the preview's CoM (not the torso plus a fixed offset); then the ZMP of the planned motion
/// of all the bodies (point masses: `Σ mᵢ((z̈ᵢ + g)xᵢ − zᵢẍᵢ) / Σ mᵢ(z̈ᵢ + g)`, the lift of a
/// swing leg included) is compared with the plan's, and the preview controller run on the
/// difference moves the CoM so as to cancel it. The planned ZMP stays the cart-table's.
pub fn plan_with_body(
    terrain: &Terrain,
    params: &GaitParams,
    legs: &Legs,
    body: Option<BodyMasses<'_>>,
) -> Result<GaitPlan, GaitError> {
    let robot = legs.geometry();
    let steps = plan_footsteps(terrain, params, robot)?;
    let timeline = Timeline::new(&steps, params);
    let swings: Vec<(f64, f64, Side)> = steps.steps.iter().map(|s| (s.lift_off, s.touchdown, s.side)).collect();
    let n = (steps.duration / PREVIEW_DT).ceil() as usize + 1;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * PREVIEW_DT).collect();
    let zmp_ref: Vec<Vector2<f64>> = times.iter().map(|&t| timeline.zmp_ref(t)).collect();
    let preview = PreviewController::new(params.com_height, PREVIEW_DT, PREVIEW_HORIZON);
    let axis = |i: usize| {
        let r: Vec<f64> = zmp_ref.iter().map(|p| p[i]).collect();
        preview.track(&r, Vector3::new(r[0], 0.0, 0.0))
    };
    let (cx, cy) = (axis(0), axis(1));
    let yaw = UnitQuaternion::from_axis_angle(
        &Vector3::z_axis(),
        terrain.route.direction().y.atan2(terrain.route.direction().x),
    );
    let mut rows = Vec::with_capacity(n);
    let mut warm = [CROUCH; 2];
    for (i, &t) in times.iter().enumerate() {
        let com = Vector3::new(cx[i].x, cy[i].x, timeline.base_z(t) + params.com_height);
        let torso = Isometry3::from_parts(Translation3::from(com - yaw * robot.com_offset), yaw);
        let mut feet = timeline.feet(t);
        match support_at(&swings, t) {
            Support::Left => feet[1] = tilt_swing_foot(legs, Side::Right, &torso, &feet[1], &warm[1]),
            Support::Right => feet[0] = tilt_swing_foot(legs, Side::Left, &torso, &feet[0], &warm[0]),
            Support::Double => {}
        }
        let mut q = [0.0; 18];
        for side in [Side::Left, Side::Right] {
            let k = usize::from(side == Side::Right);
            // With a body, these rows are only the first guess that `follow_body_com` moves:
            // the limits hold on what it returns.
            let leg = if body.is_some() {
                legs.ik_unlimited(side, &torso, &feet[k], &warm[k])
            } else {
                legs.ik(side, &torso, &feet[k], &warm[k])
            };
            let leg = leg.map_err(|source| GaitError::Ik { t, side, source })?;
            q[side.leg_offset()..side.leg_offset() + 6].copy_from_slice(&leg);
            warm[k] = leg;
        }
        let zmp = Vector2::new(preview.zmp(&cx[i]), preview.zmp(&cy[i]));
        rows.push(Row { com, zmp, torso, feet, q, v: [0.0; 18] });
    }
    set_arms(&mut rows, params);
    if let Some(masses) = body {
        let mut points = Vec::new();
        for pass in 0..ZMP_PASSES {
            follow_body_com(&mut rows, &times, &swings, legs, masses, &mut points, pass + 1 == ZMP_PASSES)?;
            if pass + 1 == ZMP_PASSES {
                break;
            }
            let error = zmp_error(&rows, &times, &timeline, masses, &mut points);
            for (k, axis) in [0, 1].into_iter().enumerate() {
                let reference: Vec<f64> = error.iter().map(|e| -e[axis]).collect();
                let shift = preview.track(&reference, Vector3::zeros());
                for (row, s) in rows.iter_mut().zip(&shift) {
                    row.com[k] += s.x;
                }
            }
        }
    }
    for i in 0..n {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let span = (b - a).max(1) as f64 * PREVIEW_DT;
        rows[i].v = std::array::from_fn(|j| (rows[b].q[j] - rows[a].q[j]) / span);
    }
    let footsteps =
        steps.steps.iter().map(|s: &Step| Footstep { side: s.side, pose: s.to, time: s.touchdown }).collect();
    let foot_size = Vector2::new(robot.foot_length, robot.foot_width);
    Ok(GaitPlan {
        rows,
        footsteps,
        swings,
        duration: steps.duration,
        foot_size,
        legs: Arc::new(legs.clone()),
        scale: crate::robot::BodyScale::UNIT,
        drive: ([1.0; 18], [1.0; 18]),
        planned_ik: PlannedIkCell::new(),
    })
}

/// The whole body's CoM of `points` (mass, position).
fn com_of(points: &[(f64, Vector3<f64>)]) -> Vector3<f64> {
    let mass: f64 = points.iter().map(|p| p.0).sum();
    points.iter().map(|(m, p)| p * *m).sum::<Vector3<f64>>() / mass
}

/// Moves each row's torso horizontally until the whole body's CoM is the row's CoM
/// ([`BODY_ROUNDS`] rounds), the legs re-solved on the planned soles (a swinging one tilted
/// again for the moved torso, [`tilt_swing_foot`]). Joint limits are checked in the `last`
/// pass's last round only: the rounds before are iterates, and the point-mass torso of the
/// first guess can ask an ankle past a limit that the body's own CoM does not (the iCub's
/// stairs: −0.773 rad in the guess, −0.715 in the plan, for its −0.733 rad limit).
fn follow_body_com(
    rows: &mut [Row],
    times: &[f64],
    swings: &[(f64, f64, Side)],
    legs: &Legs,
    masses: BodyMasses<'_>,
    points: &mut Vec<(f64, Vector3<f64>)>,
    last: bool,
) -> Result<(), GaitError> {
    for round in 0..BODY_ROUNDS {
        let limited = last && round + 1 == BODY_ROUNDS;
        for (row, &t) in rows.iter_mut().zip(times) {
            masses(&row.torso, &row.q, points);
            let d = com_of(points) - row.com;
            row.torso.translation.vector -= Vector3::new(d.x, d.y, 0.0);
            let swinging = match support_at(swings, t) {
                Support::Left => Some(Side::Right),
                Support::Right => Some(Side::Left),
                Support::Double => None,
            };
            for side in [Side::Left, Side::Right] {
                let (k, o) = (usize::from(side == Side::Right), side.leg_offset());
                let warm: [f64; 6] = row.q[o..o + 6].try_into().expect("6 leg joints");
                if swinging == Some(side) {
                    row.feet[k] = tilt_swing_foot(legs, side, &row.torso, &row.feet[k], &warm);
                }
                let leg = if limited {
                    legs.ik(side, &row.torso, &row.feet[k], &warm)
                } else {
                    legs.ik_unlimited(side, &row.torso, &row.feet[k], &warm)
                };
                let leg = leg.map_err(|source| GaitError::Ik { t, side, source })?;
                row.q[o..o + 6].copy_from_slice(&leg);
            }
        }
    }
    Ok(())
}

/// The multibody ZMP of the rows' motion (point masses, accelerations by central differences at
/// [`PREVIEW_DT`], heights above the rear foot's surface) minus the rows' planned ZMP.
fn zmp_error(
    rows: &[Row],
    times: &[f64],
    timeline: &Timeline,
    masses: BodyMasses<'_>,
    points: &mut Vec<(f64, Vector3<f64>)>,
) -> Vec<Vector2<f64>> {
    let bodies: Vec<Vec<(f64, Vector3<f64>)>> = rows
        .iter()
        .map(|row| {
            masses(&row.torso, &row.q, points);
            points.clone()
        })
        .collect();
    let n = rows.len();
    let h2 = PREVIEW_DT * PREVIEW_DT;
    let mut error: Vec<Vector2<f64>> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if a == i || b == i {
                return Vector2::zeros();
            }
            let ground = timeline.base_z(times[i]);
            let (mut num, mut den) = (Vector2::zeros(), 0.0);
            for ((&(m, p), before), after) in bodies[i].iter().zip(&bodies[a]).zip(&bodies[b]) {
                let acc = (after.1 - 2.0 * p + before.1) / h2;
                let lift = m * (acc.z + super::preview::GRAVITY);
                num += lift * p.xy() - m * (p.z - ground) * acc.xy();
                den += lift;
            }
            num / den - rows[i].zmp
        })
        .collect();
    if n >= 3 {
        (error[0], error[n - 1]) = (error[1], error[n - 2]);
    }
    error
}

/// Ankle-pitch margin (rad) inside which a swinging foot is tilted instead of held flat.
const ANKLE_MARGIN: f64 = 0.05;

/// A swinging foot far behind (or ahead of) a crouched hip would need more ankle pitch than the
/// joint allows if kept flat; tilt it about the ankle's pitch axis (toe down behind, toe up
/// ahead) just enough to stay `ANKLE_MARGIN` inside the limit. Continuous in time (the tilt
/// grows from zero); the ankle position, hence the knee, is unchanged.
///
/// Kept although the paper holds the feet flat (Ω6 = Ω12 = 0): the stance feet are still flat
/// and the swing foot is flat at lift-off and touchdown, but without the tilt the rear foot of
/// a 0.08–0.14 m step, lifted while the hip is ahead of it at the 0.15 m hip-to-ankle height,
/// needs −1.202 rad of ankle pitch (stairs, both directions) beyond the ±1.2 rad limit.
fn tilt_swing_foot(
    legs: &Legs,
    side: Side,
    torso: &Isometry3<f64>,
    sole: &Isometry3<f64>,
    warm: &[f64; 6],
) -> Isometry3<f64> {
    let robot = legs.geometry();
    let Ok(q) = legs.ik_unlimited(side, torso, sole, warm) else { return *sole };
    let (lo, hi) = robot.leg_limits[4];
    let tilt = (lo + ANKLE_MARGIN - q[4]).max(0.0) + (hi - ANKLE_MARGIN - q[4]).min(0.0);
    let ankle = Isometry3::translation(0.0, 0.0, robot.sole_depth);
    sole * ankle * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt) * ankle.inverse()
}

fn lerp_pose(a: &Isometry3<f64>, b: &Isometry3<f64>, alpha: f64) -> Isometry3<f64> {
    let p = a.translation.vector.lerp(&b.translation.vector, alpha);
    Isometry3::from_parts(Translation3::from(p), a.rotation.slerp(&b.rotation, alpha))
}

impl GaitPlan {
    /// Total duration (s), standing phases included.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The same plan for a robot of size `scale` (what [`crate::robot::Walker::plan`] stamps).
    pub fn with_scale(mut self, scale: crate::robot::BodyScale) -> Self {
        self.scale = scale;
        self
    }

    /// The same plan for a robot whose controllers' torques reach its joints × `torque_scale`,
    /// their derivative terms × `damping_scale` on top (the walker's, see [`Self::drive`]).
    pub fn with_drive(mut self, torque_scale: [f64; 18], damping_scale: [f64; 18]) -> Self {
        self.drive = (torque_scale, damping_scale);
        self
    }

    /// The torque and damping scales of the robot it was planned for (ones on the biped): an
    /// episode drives its joints by them, and its controllers saturate at the joints' limits in
    /// these units, so that a scenario perturbing the plant's masses and inertias leaves the
    /// controllers' gains as the nominal robot has them.
    pub fn drive(&self) -> &([f64; 18], [f64; 18]) {
        &self.drive
    }

    /// The size of the robot it was planned for: an episode sizes its contact and stabiliser
    /// by it, so a scenario that perturbs the plant's masses keeps the nominal robot's.
    pub fn scale(&self) -> crate::robot::BodyScale {
        self.scale
    }

    /// The legs it was planned for (the stabiliser solves with them).
    pub fn legs(&self) -> &Arc<Legs> {
        &self.legs
    }

    /// The planned touchdowns in time order.
    pub fn footsteps(&self) -> &[Footstep] {
        &self.footsteps
    }

    /// Planned support phase at `t`.
    pub fn support(&self, t: f64) -> Support {
        support_at(&self.swings, t)
    }

    /// The plan at `t` (clamped to [0, duration]): linear interpolation of the 5 ms table.
    pub fn sample(&self, t: f64) -> GaitSample {
        let x = (t / PREVIEW_DT).clamp(0.0, (self.rows.len() - 1) as f64);
        let i = (x.floor() as usize).min(self.rows.len().saturating_sub(2));
        let alpha = x - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[(i + 1).min(self.rows.len() - 1)]);
        let mix = |p: &[f64; 18], q: &[f64; 18]| std::array::from_fn(|j| p[j] + (q[j] - p[j]) * alpha);
        GaitSample {
            q_des: mix(&a.q, &b.q),
            v_des: mix(&a.v, &b.v),
            com: a.com.lerp(&b.com, alpha),
            zmp: a.zmp.lerp(&b.zmp, alpha),
            torso: lerp_pose(&a.torso, &b.torso, alpha),
            left_foot: lerp_pose(&a.feet[0], &b.feet[0], alpha),
            right_foot: lerp_pose(&a.feet[1], &b.feet[1], alpha),
            support: self.support(t),
            foot_size: self.foot_size,
        }
    }

    /// Floating-base configuration at t = 0 (nq = 25: base position, base quaternion stored
    /// x, y, z, w, then the 18 joints in the paper's order): standing with both soles on the
    /// start surface. The base is where [`Legs::base_pose`] puts it.
    pub fn initial_q(&self) -> [f64; 25] {
        let row = &self.rows[0];
        let base = self.legs.base_pose(&row.torso);
        let (p, r) = (base.translation.vector, base.rotation.coords);
        let mut q = [0.0; 25];
        q[..3].copy_from_slice(p.as_slice());
        q[3..7].copy_from_slice(r.as_slice());
        q[7..].copy_from_slice(&row.q);
        q
    }
}
