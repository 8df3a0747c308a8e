//! The balance stabiliser shared by every joint controller: it corrects the gait plan's joint
//! references from the sensed foot forces, joint angles and torso attitude, upstream of the
//! joint controllers, which still only track references.
//!
//! It is the CoM–ZMP controller of the LIPM-tracking stabiliser of Kajita et al., "Biped
//! walking stabilization based on linear inverted pendulum tracking" (IROS 2010, §III; the law
//! is Choi et al.'s, IEEE T-RO 23(6), 2007): the torso's horizontal reference moves by Δ with
//!
//! `Δ̇ = k_zmp·(p − p_ref) − k_com·(c − c_ref)`,
//!
//! where p is the ZMP measured by the foot force sensors and c − c_ref the CoM error relative
//! to the planned stance feet, estimated from the encoders (leg kinematics) and the IMU
//! (attitude): `c − sole = R_imu·(c_torso − sole_torso(q))`, with c_torso the plan's CoM in the
//! torso frame. Each planned stance foot's centre of pressure is placed on its planned sole
//! (the robot knows its feet only relative to itself); a foot that lands early is still on its
//! swing path in the plan, so it counts for p where it is and not for the CoM error. On the LIPM
//! `p = c − c̈/ω²` the error e = c − c_ref obeys `(k_zmp/ω²)·ë + ė + (k_com − k_zmp)·e = 0`,
//! stable for `k_com > k_zmp > 0`.
//!
//! The corrected torso pose and the planned soles go through the plan's leg IK
//! ([`crate::gait::Legs`]: the closed form on the shipped biped, the model's chains elsewhere,
//! warm-started from the planned solution); the stabiliser adds the difference to the planned references, and
//! leaves the planned rates and the arms alone.
//!
//! Kajita's foot force difference control is part of it: the soles' planned height
//! difference (left minus right) moves by `Δż = k_f·(f_L/(f_L + f_R) − s) − Δz/T_f`, with s the
//! share of the load the plan's ZMP asks of the left foot (its place between the soles in double
//! support, 1 or 0 in single support), half of it raising the left sole and half lowering the
//! right. Position-controlled legs in double support otherwise hold the load where it was:
//! on the G1 the trailing foot still carried 30 % of the weight when its lift-off came, and
//! the body rolled over the stance foot's edge in the first single support.
//!
//! Kajita's other two parts were tried and left out: foot damping control (ankle roll/pitch
//! references from each foot's CoP error, D = 1.5 N·m·s/rad, T = 0.2 s) made all three
//! controllers fall going down the stairs (30 of 30 episodes, seeds 0–9), and IMU torso-posture
//! feedback (k = 2 and 5 /s) left the PID preset's falls going down the stairs as they were
//! (2 of 10 either way, in an earlier version of this controller).

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, Vector2};

use crate::gait::{GaitSample, Legs, Side, Support};
use crate::sensing::Readings;

/// Gains and limits of the stabiliser (one set for every controller).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilizerGains {
    /// k_zmp (1/s): torso reference velocity per metre of ZMP error.
    pub k_zmp: f64,
    /// k_com (1/s): torso reference velocity per metre of CoM error.
    pub k_com: f64,
    /// Largest horizontal torso correction (m).
    pub torso_max: f64,
    /// A foot with less normal force (N) counts neither for the ZMP nor for the CoM estimate.
    pub min_load: f64,
    /// k_f (m/s): rate of the soles' height difference per unit error of the left foot's
    /// share of the load (foot force difference control).
    pub k_force: f64,
    /// T_f (s): the height difference's decay time.
    pub force_decay: f64,
}

impl Default for StabilizerGains {
    /// k_com = 12 /s is above ω = √(g/0.21 m) ≈ 6.8 /s and k_zmp = 4 /s below it, as Choi et
    /// al. ask; chosen among (k_zmp, k_com) ∈ {2…6} × {8…16} on seeds 1–3 of the PID preset
    /// (the weakest tracker). Δ is capped at 3 cm, a quarter of the foot's length. k_f = 0.4 m/s
    /// and T_f = 0.2 s: chosen among k_f ∈ {0.02…0.8}, T_f ∈ {0.1, 0.2, 0.5} on the G1's flat
    /// walk (ideal plant), where the weight transfer is what fails (1 → 3 of 13 footsteps); on
    /// the biped the 90 walks of seeds 0–9 stay without a fall.
    fn default() -> Self {
        Self { k_zmp: 4.0, k_com: 12.0, torso_max: 0.03, min_load: 5.0, k_force: 0.4, force_decay: 0.2 }
    }
}

/// What the stabiliser did at its last period (logged to the recordings).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Correction {
    /// Horizontal torso correction Δ (world x, y, m).
    pub torso: Vector2<f64>,
    /// The measured ZMP it used (world x, y), if a foot was loaded.
    pub zmp: Option<Vector2<f64>>,
    /// Added to the 12 leg joints' references (rad).
    pub dq: [f64; 12],
    /// Left sole height minus right sole height added to the plan (m).
    pub dz: f64,
}

/// The stabiliser's state.
#[derive(Clone, Debug)]
pub struct Stabilizer {
    gains: StabilizerGains,
    legs: Arc<Legs>,
    last: Correction,
    /// Each leg's last corrected angles: the numeric IK's warm start (the closed form ignores
    /// it). The correction moves little in a control period, so this start is a step or two
    /// from the answer where the planned angles, up to the correction's cap away, are more.
    warm: [Option<[f64; 6]>; 2],
}

impl Stabilizer {
    /// A stabiliser with `gains` for `legs` (the plan's, [`crate::gait::GaitPlan::legs`]).
    pub fn new(gains: StabilizerGains, legs: Arc<Legs>) -> Self {
        Self { gains, legs, last: Correction::default(), warm: [None; 2] }
    }

    /// Back to no correction.
    pub fn reset(&mut self) {
        self.last = Correction::default();
        self.warm = [None; 2];
    }

    /// The last correction.
    pub fn correction(&self) -> &Correction {
        &self.last
    }

    /// The legs its IK solves with.
    pub fn legs(&self) -> &Legs {
        &self.legs
    }

    /// One control period of `period` s: updates the correction from `sensed` against the plan
    /// `sample` and adds it to the leg references in `q_des`. `planned`, when given, is the
    /// [`crate::gait::PlannedIk`] entry of this instant: the IK of the sample's own torso and
    /// soles (left, right), which the stabiliser then does not solve again.
    pub fn correct(
        &mut self,
        sample: &GaitSample,
        sensed: &Readings,
        period: f64,
        planned: Option<&[Option<[f64; 6]>; 2]>,
        q_des: &mut [f64; 18],
    ) {
        let g = self.gains;
        let soles = [sample.left_foot, sample.right_foot];
        let stance = match sample.support {
            Support::Left => [true, false],
            Support::Right => [false, true],
            Support::Double => [true, true],
        };
        let loads = sensed.feet.map(|f| if f.cop.is_some() && f.force.z > g.min_load { f.force.z } else { 0.0 });
        let c = &mut self.last;
        c.zmp = measured_zmp(sensed, &soles, &stance, &loads);
        let stance_load: f64 = (0..2).filter(|&s| stance[s]).map(|s| loads[s]).sum();
        if let (Some(zmp), true) = (c.zmp, stance_load > 0.0) {
            let com_in_torso = sample.torso.inverse_transform_point(&Point3::from(sample.com)).coords;
            let mut com_err = Vector2::zeros();
            for side in (0..2).filter(|&s| stance[s] && loads[s] > 0.0) {
                let leg = side_of(side);
                let o = leg.leg_offset();
                let q_leg: [f64; 6] = sensed.q[o..o + 6].try_into().expect("6 leg joints");
                let sole_in_torso = self.legs.fk(leg, &Isometry3::identity(), &q_leg);
                let sensed_rel = sensed.imu.orientation * (com_in_torso - sole_in_torso.translation.vector);
                let planned_rel = sample.com - soles[side].translation.vector;
                com_err += loads[side] / stance_load * (sensed_rel - planned_rel).xy();
            }
            let next = c.torso + (g.k_zmp * (zmp - sample.zmp) - g.k_com * com_err) * period;
            c.torso = if next.norm() > g.torso_max { next * (g.torso_max / next.norm()) } else { next };
        }

        // Foot force difference control: the share of the load each foot carries follows the
        // planned ZMP's place between the soles.
        let total = loads[0] + loads[1];
        if total > 0.0 {
            let (pl, pr) = (soles[0].translation.vector.xy(), soles[1].translation.vector.xy());
            let share = match sample.support {
                Support::Left => 1.0,
                Support::Right => 0.0,
                Support::Double => {
                    let d = pl - pr;
                    ((sample.zmp - pr).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
                }
            };
            let err = loads[0] / total - share;
            c.dz += (g.k_force * err - c.dz / g.force_decay) * period;
        } else {
            c.dz -= c.dz / g.force_decay * period;
        }
        let planned_soles = soles;
        let mut soles = soles;
        soles[0].translation.vector.z += 0.5 * c.dz;
        soles[1].translation.vector.z -= 0.5 * c.dz;
        let shift = Translation3::new(c.torso.x, c.torso.y, 0.0);
        let torso = Isometry3::from_parts(shift * sample.torso.translation, sample.torso.rotation);
        for (side, sole) in soles.iter().enumerate() {
            let leg = side_of(side);
            let dq = &mut c.dq[6 * side..6 * side + 6];
            let base = match planned {
                Some(legs) => legs[side],
                None => {
                    let warm: [f64; 6] = sample.q_des[leg.leg_offset()..leg.leg_offset() + 6].try_into().expect("6");
                    self.legs.ik(leg, &sample.torso, &planned_soles[side], &warm).ok()
                }
            };
            let corrected = base.map(|base| self.legs.ik(leg, &torso, sole, &self.warm[side].unwrap_or(base)));
            match (base, corrected) {
                (Some(base), Some(Ok(corrected))) => {
                    for (k, d) in dq.iter_mut().enumerate() {
                        *d = corrected[k] - base[k];
                        q_des[leg.leg_offset() + k] += *d;
                    }
                    self.warm[side] = Some(corrected);
                }
                // Out of reach or past a limit: this leg keeps the plan's references.
                _ => {
                    dq.fill(0.0);
                    self.warm[side] = None;
                }
            }
        }
    }
}

/// The ZMP of the loaded feet's centres of pressure, weighted by their loads: a planned stance
/// foot's on its planned sole, any other foot's where it is.
fn measured_zmp(
    sensed: &Readings,
    soles: &[Isometry3<f64>; 2],
    stance: &[bool; 2],
    loads: &[f64; 2],
) -> Option<Vector2<f64>> {
    let total: f64 = loads.iter().sum();
    if total <= 0.0 {
        return None;
    }
    let mut zmp = Vector2::zeros();
    for side in (0..2).filter(|&s| loads[s] > 0.0) {
        let f = &sensed.feet[side];
        let p = match (stance[side], f.cop_sole, f.cop) {
            (true, Some(cop), _) => (soles[side] * Point3::new(cop.x, cop.y, 0.0)).coords.xy(),
            (_, _, Some(cop)) => cop.xy(),
            _ => continue,
        };
        zmp += loads[side] / total * p;
    }
    Some(zmp)
}

fn side_of(index: usize) -> Side {
    if index == 0 {
        Side::Left
    } else {
        Side::Right
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::{plan, GaitParams};
    use crate::sensing::FootReading;
    use nalgebra::Vector3;

    /// A single-support instant of the flat walk, sensed exactly as planned except for the ZMP,
    /// put `offset` away from the planned one on the stance (left) sole.
    fn single_support(offset: Vector2<f64>) -> (GaitSample, Readings) {
        let terrain = crate::app::inputs::load_terrain(std::path::Path::new("flat")).unwrap();
        let gait = plan(&terrain, &GaitParams::default(), &Legs::biped()).unwrap();
        let t = (0..2000).map(|k| k as f64 * 5e-3).find(|&t| gait.support(t) == Support::Left).unwrap() + 0.1;
        let sample = gait.sample(t);
        let mut sensed = Readings::new(18);
        let o = Side::Left.leg_offset();
        let left = Legs::biped().ik(Side::Left, &sample.torso, &sample.left_foot, &[0.0; 6]).unwrap();
        sensed.q[o..o + 6].copy_from_slice(&left);
        sensed.imu.orientation = sample.torso.rotation;
        let p = sample.zmp + offset;
        let cop = sample.left_foot.inverse_transform_point(&Point3::new(p.x, p.y, sample.left_foot.translation.z));
        sensed.feet[0] = FootReading {
            force: Vector3::new(0.0, 0.0, 30.0),
            cop: Some(Vector3::new(p.x, p.y, 0.0)),
            cop_sole: Some(cop.coords.xy()),
        };
        (sample, sensed)
    }

    /// Foot force difference control, one period: with the left foot carrying 80 % of the
    /// load where the planned ZMP asks for the share s of the plan, the soles' height difference
    /// grows by k_f·(0.8 − s)·T, and the corrected left leg lifts its sole by half of it (leg
    /// forward kinematics), the right leg lowers its own by the other half.
    #[test]
    fn an_unbalanced_double_support_moves_the_soles_apart_by_the_law() {
        let terrain = crate::app::inputs::load_terrain(std::path::Path::new("flat")).unwrap();
        let legs = Legs::biped();
        let gait = plan(&terrain, &GaitParams::default(), &legs).unwrap();
        let sample = gait.sample(0.5);
        assert_eq!(sample.support, Support::Double);
        let mut sensed = Readings::new(18);
        sensed.imu.orientation = sample.torso.rotation;
        let soles = [sample.left_foot, sample.right_foot];
        for (side, load) in [(0, 80.0), (1, 20.0)] {
            let leg = side_of(side);
            let q = legs.ik(leg, &sample.torso, &soles[side], &[0.0; 6]).unwrap();
            sensed.q[leg.leg_offset()..leg.leg_offset() + 6].copy_from_slice(&q);
            let c = soles[side].translation.vector;
            sensed.feet[side] = FootReading {
                force: Vector3::new(0.0, 0.0, load),
                cop: Some(Vector3::new(c.x, c.y, 0.0)),
                cop_sole: Some(Vector2::zeros()),
            };
        }
        let (pl, pr) = (soles[0].translation.vector.xy(), soles[1].translation.vector.xy());
        let share = (sample.zmp - pr).dot(&(pl - pr)) / (pl - pr).norm_squared();
        let g = StabilizerGains::default();
        let mut s = Stabilizer::new(g, Arc::new(legs.clone()));
        let mut q = sample.q_des;
        let dt = 1e-3;
        s.correct(&sample, &sensed, dt, None, &mut q);
        let expect = g.k_force * (0.8 - share) * dt;
        let dz = s.correction().dz;
        assert!((dz - expect).abs() < 1e-15, "{dz} vs {expect}");
        // Each sole relative to the torso it is solved from: the torso's horizontal shift does
        // not change the height.
        let c = s.correction();
        let torso = Isometry3::from_parts(
            Translation3::new(c.torso.x, c.torso.y, 0.0) * sample.torso.translation,
            sample.torso.rotation,
        );
        for (side, sign) in [(0, 0.5), (1, -0.5)] {
            let leg = side_of(side);
            let o = leg.leg_offset();
            let z = legs.fk(leg, &torso, &q[o..o + 6].try_into().unwrap()).translation.z;
            let dz_sole = z - soles[side].translation.z;
            assert!((dz_sole - sign * dz).abs() < 1e-9, "{side}: {dz_sole} vs {}", sign * dz);
        }
    }

    #[test]
    fn no_error_no_correction() {
        let (sample, sensed) = single_support(Vector2::zeros());
        let mut s = Stabilizer::new(StabilizerGains::default(), Arc::new(Legs::biped()));
        let mut q = sample.q_des;
        s.correct(&sample, &sensed, 1e-3, None, &mut q);
        assert!(s.correction().torso.norm() < 1e-9, "{}", s.correction().torso);
        assert!(q.iter().zip(&sample.q_des).all(|(a, b)| (a - b).abs() < 1e-9));
    }

    /// One period of Δ̇ = k_zmp·(p − p_ref) − k_com·(c − c_ref) with a 1 cm ZMP error and no CoM
    /// error: Δ = k_zmp · 0.01 m · T; the corrected leg references move the torso by Δ relative
    /// to the stance sole (leg forward kinematics).
    #[test]
    fn a_zmp_error_moves_the_torso_reference_by_the_law() {
        let offset = Vector2::new(0.01, -0.005);
        let (sample, sensed) = single_support(offset);
        let g = StabilizerGains::default();
        let legs = Legs::biped();
        let mut s = Stabilizer::new(g, Arc::new(legs.clone()));
        let mut q = sample.q_des;
        let dt = 1e-3;
        s.correct(&sample, &sensed, dt, None, &mut q);
        let d = s.correction().torso;
        let expect = g.k_zmp * offset * dt;
        assert!((d - expect).norm() < 1e-3 * expect.norm(), "{d} vs {expect}");
        let o = Side::Left.leg_offset();
        let before: [f64; 6] = sensed.q[o..o + 6].try_into().unwrap();
        let after: [f64; 6] = std::array::from_fn(|k| before[k] + s.correction().dq[k]);
        let fk = |q: &[f64; 6]| legs.fk(Side::Left, &sample.torso, q).translation.vector;
        // The sole stays where it is when the torso moves by Δ: in the old torso frame it moves
        // by −Δ.
        let moved = fk(&after) - fk(&before);
        assert!((moved.xy() + d).norm() < 1e-9, "{moved} vs {d}");
    }
}
