//! Footstep planning along the terrain's route.
//!
//! Flat ground: an alternating walk whose footprints are `step_length` apart along the route,
//! closed by a final step that brings the feet together. Stairs: a step-to gait (both feet on
//! every tread: the lead foot steps onto the next tread, the trailing foot joins, the lead
//! alternates) with the feet in the middle of each tread, or forward of it going down (see
//! [`GaitParams::descent_heel_gap`]). Slopes and uneven floors: the flat
//! walk with every sole resting on the terrain under it. All start and end in double support.
use super::geometry::{LegGeometry, Side};
use super::{GaitError, GaitParams};
use crate::terrain::{StairDirection, Stairs, Terrain};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};

/// One swing of one foot between two sole poses (world), with its timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The swinging foot.
    pub side: Side,
    /// Sole pose at lift-off.
    pub from: Isometry3<f64>,
    /// Sole pose at touchdown.
    pub to: Isometry3<f64>,
    /// Lift-off time (s): end of the double support that precedes the swing.
    pub lift_off: f64,
    /// Touchdown time (s).
    pub touchdown: f64,
    /// Highest terrain (m) under the sole swept from `from` to `to` (≥ both sole heights): the
    /// swing's apex clears it.
    pub clear_z: f64,
    /// Whether the swing goes from one stair tread to another (it then uses the stair profile
    /// that keeps the sole clear of the nose, see `SwingTrajectory`).
    pub riser: bool,
}

/// The footstep sequence: initial stance, the swings, total duration.
#[derive(Debug, Clone, PartialEq)]
pub struct FootstepPlan {
    /// Initial sole poses, `[left, right]`.
    pub start: [Isometry3<f64>; 2],
    /// The swings in time order.
    pub steps: Vec<Step>,
    /// Double support (s) before every swing.
    pub double_support: f64,
    /// Total duration (s) including the standing phases.
    pub duration: f64,
}

/// Walking frame of the route: where a foot of `side` stands at arc length `s`.
struct RouteFrame {
    start: Vector2<f64>,
    dir: Vector2<f64>,
    half_width: f64,
}

impl RouteFrame {
    fn foot_xy(&self, s: f64, side: Side) -> Vector2<f64> {
        let lateral = Vector2::new(-self.dir.y, self.dir.x);
        self.start + self.dir * s + lateral * (side.sign() * self.half_width)
    }

    fn yaw(&self) -> f64 {
        self.dir.y.atan2(self.dir.x)
    }
}

/// Largest gap (m) a resting sole may leave above the terrain under it off stairs: a foot on an
/// uneven floor rests on its highest patches and may bridge lower ones by this much (a larger
/// difference is a step, and steps are walked as stairs, foot fully on a tread).
pub const MAX_SOLE_GAP: f64 = 0.012;
/// Sample points of the sole footprint along its length and across it (edges included):
/// 8 mm × 20 mm apart on the 0.127 m × 0.08 m sole, finer than any generated patch.
const SOLE_SAMPLES: (usize, usize) = (17, 5);

/// Terrain samples under a horizontal footprint of the sole centred at `xy` with heading
/// `yaw`: (forward offset u, height, forward gradient of the face) per point.
fn footprint(
    terrain: &Terrain,
    geom: &LegGeometry,
    xy: Vector2<f64>,
    yaw: f64,
    index: usize,
) -> Result<Vec<(f64, f64, f64)>, GaitError> {
    let (fwd, lat) = (Vector2::new(yaw.cos(), yaw.sin()), Vector2::new(-yaw.sin(), yaw.cos()));
    let (nu, nv) = SOLE_SAMPLES;
    let mut out = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = geom.foot_length * (i as f64 / (nu - 1) as f64 - 0.5);
        for j in 0..nv {
            let p = xy + fwd * u + lat * (geom.foot_width * (j as f64 / (nv - 1) as f64 - 0.5));
            let surface = terrain.surface_at(p.x, p.y).ok_or(GaitError::Footstep {
                index,
                x: xy.x,
                reason: "no terrain under the foot",
            })?;
            let n = surface.normal;
            out.push((u, surface.z, -(n.x * fwd.x + n.y * fwd.y) / n.z));
        }
    }
    Ok(out)
}

/// Sole pose at (x, y) with the route's yaw, resting on the terrain under it.
///
/// The sole is pitched (about its lateral axis) by the gradient t and raised to the height z
/// that minimise z subject to z + u·t ≥ h(u) at every sample: the pose a rigid sole settles in.
/// t is searched between the gradients of the faces under the sole, so on one face the sole
/// lies on it (flat on level ground, pitched on an incline); across the concave edge at the
/// foot of an incline it rests on heel and toe, across the convex edge at its top on the face
/// under its centre (where every pitch between the faces' rests on the edge alone, the
/// centre's face is taken); on an uneven floor (level patches) it stays level on the highest
/// patch.
/// The sole must be fully on one surface on stairs, and bridge no gap over [`MAX_SOLE_GAP`]
/// elsewhere.
fn sole_on_terrain(
    terrain: &Terrain,
    geom: &LegGeometry,
    xy: Vector2<f64>,
    yaw: f64,
    index: usize,
) -> Result<Isometry3<f64>, GaitError> {
    let samples = footprint(terrain, geom, xy, yaw, index)?;
    let rest_z = |t: f64| samples.iter().map(|&(u, h, _)| h - u * t).fold(f64::NEG_INFINITY, f64::max);
    let (mut lo, mut hi) =
        samples.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| (lo.min(s.2), hi.max(s.2)));
    // rest_z is convex (a maximum of lines): ternary search down to 1e-12 in the gradient.
    while hi - lo > 1e-12 {
        let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if rest_z(a) <= rest_z(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let mut t = 0.5 * (lo + hi);
    // A sole centred near a convex edge rests on the edge alone at any pitch between the two
    // faces' (a plateau of rest_z): take the plane of the face under its centre.
    let centre_gradient = samples[samples.len() / 2].2;
    if rest_z(centre_gradient) <= rest_z(t) + 1e-12 {
        t = centre_gradient;
    }
    let z = rest_z(t);
    let gap = samples.iter().map(|&(u, h, _)| z + u * t - h).fold(0.0, f64::max);
    let max_gap = if terrain.stairs.is_some() { 1e-9 } else { MAX_SOLE_GAP };
    if gap > max_gap {
        let reason = if terrain.stairs.is_some() {
            "sole not fully on one surface"
        } else {
            "sole would bridge a step higher than MAX_SOLE_GAP"
        };
        return Err(GaitError::Footstep { index, x: xy.x, reason });
    }
    let rot = UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&nalgebra::Vector3::y_axis(), -t.atan());
    Ok(Isometry3::from_parts(Translation3::new(xy.x, xy.y, z), rot))
}

/// Highest terrain (m) under the sole's footprint swept from `from` to `to`: what a swing
/// between them must clear (a patch or the incline between the two footholds).
fn swept_height(terrain: &Terrain, geom: &LegGeometry, from: &Isometry3<f64>, to: &Isometry3<f64>, yaw: f64) -> f64 {
    let (a, b) = (from.translation.vector.xy(), to.translation.vector.xy());
    let n = ((b - a).norm() / 0.005).ceil().max(1.0) as usize;
    (0..=n)
        .filter_map(|k| footprint(terrain, geom, a.lerp(&b, k as f64 / n as f64), yaw, 0).ok())
        .flatten()
        .map(|s| s.1)
        .fold(from.translation.z.max(to.translation.z), f64::max)
}

/// Splits [a, b] into the fewest equal parts no longer than `max_gap`; returns the interior
/// points and b (not a).
fn split(a: f64, b: f64, max_gap: f64) -> Vec<f64> {
    let n = ((b - a) / max_gap - 1e-9).ceil().max(1.0) as usize;
    (1..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect()
}

/// Necessary kinematic conditions for a step-to gait on `stairs` (see [`GaitError`] variants):
/// the tread fits the foot with `nose_clearance` on both sides; a swing foot lifted by
/// rise + its apex clearance ([`GaitParams::apex_clearance`]) right under its hip stays beyond the knee-limited shortest leg (best
/// case: torso over the stance foot, so the swing foot is `step_width − hip_offset_y` aside);
/// the rear leg spans one tread at the standing hip height with a straight knee at most (the
/// CoM height follows the rear foot, see `Timeline::base_z`, so this holds in both directions).
fn check_stairs(stairs: &Stairs, params: &GaitParams, geom: &LegGeometry) -> Result<(), GaitError> {
    let min_tread = geom.foot_length + 2.0 * params.nose_clearance;
    if stairs.tread < min_tread {
        return Err(GaitError::TreadTooShort { tread: stairs.tread, limit: min_tread });
    }
    let min_descent = params.descent_heel_gap + 0.75 * geom.foot_length;
    if stairs.direction == StairDirection::Down && stairs.tread < min_descent {
        return Err(GaitError::DescentTreadTooShort { tread: stairs.tread, limit: min_descent });
    }
    let hip_height = params.com_height - geom.com_offset.z + geom.hip_height - geom.sole_depth;
    let aside = params.step_width - geom.hip_offset_y;
    let shortest_vertical = (geom.min_leg_length().powi(2) - aside * aside).max(0.0).sqrt();
    let climb = if stairs.direction == StairDirection::Up { stairs.rise } else { 0.0 };
    let rise_limit = hip_height - params.apex_clearance(climb) - shortest_vertical;
    if stairs.rise > rise_limit {
        let reason =
            "h − apex clearance (ascent_step_height up, step_height down) − √(l_min² − (step_width − hip_offset_y)²), \
            h = com_height − com_offset.z + hip_height − sole_depth, \
            l_min = √(thigh² + shank² + 2·thigh·shank·cos(knee_max)) (swing foot lifted under the hip)";
        return Err(GaitError::RiseTooHigh { rise: stairs.rise, limit: rise_limit, reason });
    }
    let stride_limit = (geom.max_leg_length().powi(2) - hip_height * hip_height).max(0.0).sqrt();
    if stairs.tread > stride_limit {
        return Err(GaitError::StrideTooLong { stride: stairs.tread, limit: stride_limit });
    }
    Ok(())
}

/// How far (m) forward of a tread's middle the feet stand going down `stairs`: enough to keep
/// the heel [`GaitParams::descent_heel_gap`] from the riser behind it; 0 going up.
fn descent_offset(stairs: &Stairs, params: &GaitParams, geom: &LegGeometry) -> f64 {
    match stairs.direction {
        StairDirection::Up => 0.0,
        StairDirection::Down => (params.descent_heel_gap - 0.5 * (stairs.tread - geom.foot_length)).max(0.0),
    }
}

/// The step-to stations (both feet together) after the start, for stairs along +x: the landing
/// before the first riser, every tread, the platform, the end. Each is (arc length of the
/// middle of its surface, forward offset of the feet from it): `offset` on the landing, the
/// treads and the platform, so that every stair stride is one tread long (going down, the step
/// off the landing with centred feet there was beyond the lead leg's reach); 0 on the way to
/// the landing and from the platform to the end.
fn stair_stations(stairs: &Stairs, start_x: f64, end_x: f64, offset: f64) -> Result<Vec<(f64, f64)>, GaitError> {
    let tread_mid = |j: usize| stairs.start_x + (j as f64 - 0.5) * stairs.tread;
    let (first, last) = (tread_mid(0), tread_mid(stairs.count));
    if start_x > first + 1e-9 {
        return Err(GaitError::Route(format!("starts at x = {start_x} after the approach position {first:.4}")));
    }
    if end_x < last - 1e-9 {
        return Err(GaitError::Route(format!("ends at x = {end_x} before the last stair position {last:.4}")));
    }
    let mut xs = Vec::new();
    if first - start_x > 1e-9 {
        let approach = split(start_x, first, stairs.tread);
        xs.extend(approach[..approach.len() - 1].iter().map(|&x| (x, 0.0)));
    }
    xs.extend((0..=stairs.count).map(|j| (tread_mid(j), offset)));
    if end_x - last > 1e-9 {
        xs.extend(split(last, end_x, stairs.tread).into_iter().map(|x| (x, 0.0)));
    }
    Ok(xs.into_iter().map(|(x, offset)| (x - start_x, offset)).collect())
}

/// Plans the footsteps of `terrain`'s route.
///
/// Stairs get the step-to gait; every other terrain (flat, slopes, uneven floors) the
/// alternating walk, each sole resting on the terrain under it (see `sole_on_terrain`: pitched
/// on an incline, on the highest patch of an uneven floor).
///
/// # Errors
/// Stairs that are too high or too short ([`GaitError::RiseTooHigh`],
/// [`GaitError::TreadTooShort`], [`GaitError::StrideTooLong`]), a route not along +x over
/// stairs or a slope, or a footprint off the terrain, not on one tread, or bridging more than
/// [`MAX_SOLE_GAP`].
pub fn plan_footsteps(terrain: &Terrain, params: &GaitParams, geom: &LegGeometry) -> Result<FootstepPlan, GaitError> {
    params.validate()?;
    let route = &terrain.route;
    let frame = RouteFrame { start: route.start, dir: route.direction(), half_width: 0.5 * params.step_width };
    // Each entry: (swinging side, arc length of its touchdown, forward offset of the sole from
    // its resting place there, see `stair_stations`).
    if (terrain.slope.is_some() || terrain.stairs.is_some()) && (frame.dir.y.abs() > 1e-9 || frame.dir.x <= 0.0) {
        return Err(GaitError::Route("must run along +x over stairs and slopes".into()));
    }
    let swings: Vec<(Side, f64, f64)> = match &terrain.stairs {
        None => {
            let n = (route.length() / params.step_length - 1e-9).ceil().max(1.0) as usize;
            let footprint = |k: usize| route.length() * k as f64 / n as f64;
            let side = |k: usize| if k % 2 == 1 { Side::Left } else { Side::Right };
            let mut w: Vec<(Side, f64, f64)> = (1..=n).map(|k| (side(k), footprint(k), 0.0)).collect();
            w.push((side(n).other(), footprint(n), 0.0));
            w
        }
        Some(stairs) => {
            check_stairs(stairs, params, geom)?;
            let offset = descent_offset(stairs, params, geom);
            let stations = stair_stations(stairs, route.start.x, route.end.x, offset)?;
            let lead = |i: usize| if i.is_multiple_of(2) { Side::Left } else { Side::Right };
            stations.iter().enumerate().flat_map(|(i, &(s, d))| [(lead(i), s, d), (lead(i).other(), s, d)]).collect()
        }
    };
    let yaw = frame.yaw();
    let start_of = |side| sole_on_terrain(terrain, geom, frame.foot_xy(0.0, side), yaw, 0);
    let start = [start_of(Side::Left)?, start_of(Side::Right)?];
    let mut feet = start;
    let (t_step, t_ds) = params.step_timing(terrain.stairs.is_some());
    let mut steps = Vec::with_capacity(swings.len());
    for (k, &(side, s, offset)) in swings.iter().enumerate() {
        // Rested on the tread's middle, then moved forward level (its toe past the nose).
        let rest = sole_on_terrain(terrain, geom, frame.foot_xy(s, side), yaw, k + 1)?;
        let to = Translation3::new(frame.dir.x * offset, frame.dir.y * offset, 0.0) * rest;
        let slot = (side == Side::Right) as usize;
        let ds_start = params.stand_duration + k as f64 * t_step;
        let from = feet[slot];
        steps.push(Step {
            side,
            from,
            to,
            lift_off: ds_start + t_ds,
            touchdown: ds_start + t_step,
            clear_z: swept_height(terrain, geom, &from, &to, yaw),
            riser: terrain.stairs.is_some() && (to.translation.z - from.translation.z).abs() > 1e-9,
        });
        feet[slot] = to;
    }
    let duration = 2.0 * params.stand_duration + steps.len() as f64 * t_step;
    Ok(FootstepPlan { start, steps, double_support: t_ds, duration })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terrain(toml: &str) -> Terrain {
        Terrain::from_toml_str(&format!(
            "name = \"t\"\nfriction = 0.8\n{toml}\n[route]\nstart = [0.0, 0.0]\nend = [0.5, 0.0]\n"
        ))
        .unwrap()
    }

    /// Resting poses at the edges of a 5° incline without transitions (from x = 0.2, so its
    /// foot is a concave edge at 0.2 and its top a convex one at 0.5), hand values.
    #[test]
    fn soles_rest_on_heel_and_toe_or_on_the_face_under_their_centre() {
        let t = terrain("[slope]\nstart_x = 0.2\nlength = 0.3\nangle_deg = 5.0\nwidth = 0.6\ndirection = \"up\"");
        let (g, geom) = (5f64.to_radians().tan(), LegGeometry::default());
        let half = 0.5 * geom.foot_length;
        let pitch_of = |p: &Isometry3<f64>| {
            let x = p.rotation * nalgebra::Vector3::x();
            x.z / x.xy().norm()
        };
        // Centred on the concave edge: heel on the landing, toe on the incline (0.0635·tan 5°
        // up): gradient tan 5° / 2, centre 0.0635·tan 5° / 2 high.
        let p = sole_on_terrain(&t, &geom, Vector2::new(0.2, 0.05), 0.0, 1).unwrap();
        assert!((pitch_of(&p) - 0.5 * g).abs() < 1e-9 && (p.translation.z - 0.5 * half * g).abs() < 1e-9, "{p}");
        // Fully on the incline: its gradient, on its surface.
        let p = sole_on_terrain(&t, &geom, Vector2::new(0.35, 0.05), 0.0, 1).unwrap();
        assert!((pitch_of(&p) - g).abs() < 1e-12 && (p.translation.z - 0.15 * g).abs() < 1e-12);
        // 25 mm after the convex edge, on the platform: level, its heel overhanging the incline.
        let p = sole_on_terrain(&t, &geom, Vector2::new(0.525, 0.05), 0.0, 1).unwrap();
        assert!(pitch_of(&p).abs() < 1e-12 && (p.translation.z - 0.3 * g).abs() < 1e-12);
        // 25 mm before it, on the incline: the incline's pitch.
        let p = sole_on_terrain(&t, &geom, Vector2::new(0.475, 0.05), 0.0, 1).unwrap();
        assert!((pitch_of(&p) - g).abs() < 1e-12 && (p.translation.z - 0.275 * g).abs() < 1e-12);
    }

    /// Off stairs a sole may bridge up to `MAX_SOLE_GAP` below it; a 20 mm block under its toe
    /// is a step, refused.
    #[test]
    fn a_sole_bridges_small_gaps_only() {
        let geom = LegGeometry::default();
        let floor =
            "[[boxes]]\ncenter = [0.0, 0.0, -0.05]\nsize = [2.0, 1.0, 0.1]\n[[boxes]]\ncenter = [0.1, 0.0, 0.0]";
        let low = terrain(&format!("{floor}\nsize = [0.1, 0.2, 0.01]"));
        let p = sole_on_terrain(&low, &geom, Vector2::new(0.0, 0.0), 0.0, 1).unwrap();
        assert!((p.translation.z - 0.005).abs() < 1e-12 && p.rotation.angle() < 1e-12);
        let high = terrain(&format!("{floor}\nsize = [0.1, 0.2, 0.04]"));
        match sole_on_terrain(&high, &geom, Vector2::new(0.0, 0.0), 0.0, 1) {
            Err(GaitError::Footstep { reason, .. }) => assert!(reason.contains("MAX_SOLE_GAP")),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn split_is_even_and_bounded() {
        let p = split(0.0, 0.2, 0.16);
        assert_eq!(p.len(), 2);
        assert!((p[0] - 0.1).abs() < 1e-15 && (p[1] - 0.2).abs() < 1e-15);
        assert_eq!(split(0.0, 0.16, 0.16).len(), 1);
    }

    #[test]
    fn rise_limit_follows_the_leg_lengths() {
        let stairs =
            Stairs { start_x: 0.15, rise: 0.03, tread: 0.16, width: 0.6, count: 4, direction: StairDirection::Up };
        let (p, g) = (GaitParams::default(), LegGeometry::default());
        assert!(check_stairs(&stairs, &p, &g).is_ok());
        // Hand value: hip height 0.21 − 0.03 − 0.03 = 0.15; shortest leg at knee 2.3:
        // 0.22·cos(1.15) = 0.089873; aside 0.05 → vertical 0.074683; limit 0.15 − 0.04 − 0.074683
        // going up (ascent_step_height), 0.15 − 0.025 − 0.074683 going down (step_height).
        match check_stairs(&Stairs { rise: 0.2, ..stairs.clone() }, &p, &g) {
            Err(GaitError::RiseTooHigh { limit, .. }) => assert!((limit - 0.035317).abs() < 1e-5, "{limit}"),
            other => panic!("{other:?}"),
        }
        let down = Stairs { rise: 0.2, direction: StairDirection::Down, ..stairs.clone() };
        match check_stairs(&down, &p, &g) {
            Err(GaitError::RiseTooHigh { limit, .. }) => assert!((limit - 0.050317).abs() < 1e-5, "{limit}"),
            other => panic!("{other:?}"),
        }
        // √(0.22² − 0.15²) = 0.160935.
        match check_stairs(&Stairs { tread: 0.17, ..stairs.clone() }, &p, &g) {
            Err(GaitError::StrideTooLong { limit, .. }) => assert!((limit - 0.160935).abs() < 1e-5, "{limit}"),
            other => panic!("{other:?}"),
        }
        match check_stairs(&Stairs { tread: 0.10, ..stairs.clone() }, &p, &g) {
            Err(GaitError::TreadTooShort { limit, .. }) => assert!((limit - 0.137).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        // Going down with a 7 cm heel gap: 0.07 + ¾·0.127 = 0.16525 > 0.16.
        let far = GaitParams { descent_heel_gap: 0.07, ..p.clone() };
        match check_stairs(&Stairs { direction: StairDirection::Down, ..stairs.clone() }, &far, &g) {
            Err(GaitError::DescentTreadTooShort { limit, .. }) => assert!((limit - 0.16525).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        assert!(check_stairs(&Stairs { direction: StairDirection::Up, ..stairs }, &far, &g).is_ok());
    }

    /// Going down the 0.14 m treads the feet stand 0.02 − (0.14 − 0.127)/2 = 13.5 mm forward of
    /// each tread's middle (heel 20 mm from the riser behind); going up, in the middle.
    #[test]
    fn descent_feet_stand_forward_of_the_tread_middle() {
        let (p, g) = (GaitParams::default(), LegGeometry::default());
        let load = |n: &str| {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("terrains/{n}.toml"));
            Terrain::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
        };
        for (name, offset) in [("stairs-down", 0.0135), ("stairs-up", 0.0)] {
            let t = load(name);
            let st = t.stairs.as_ref().unwrap();
            assert!((descent_offset(st, &p, &g) - offset).abs() < 1e-12);
            let plan = plan_footsteps(&t, &p, &g).unwrap();
            // The lead foot's touchdown on the first tread.
            let first = plan.steps.iter().find(|s| s.to.translation.x > st.start_x).unwrap();
            let middle = st.start_x + 0.5 * st.tread;
            assert!((first.to.translation.x - (middle + offset)).abs() < 1e-12, "{name}: {}", first.to.translation.x);
        }
    }
}
