//! The balance stabiliser shared by every joint controller: it corrects the gait plan's joint
//! references from the sensed foot forces, joint angles and torso attitude, upstream of the
//! joint controllers, which still only track references.
//!
//! **Divergent-component (capture point) feedback on the torso.** With e = c − c_ref the CoM
//! error relative to the planned stance feet and ω = √(g/z) the pendulum's rate at the plan's
//! CoM height z over the stance soles, the divergent component of motion of the linear inverted
//! pendulum is ξ = c + ċ/ω (Takenaka et al. 2009; Englsberger et al., IEEE T-RO 31(2), 2015),
//! and its error ξ − ξ_ref = e + ė/ω is what the ZMP has to act on: the stable part of the
//! pendulum's motion decays by itself, the divergent part only through the ZMP. The torso's
//! horizontal reference moves by Δ, which follows
//!
//! `Δ_target = −k_dcm·(e + ė/ω)`, `Δ̇ = (Δ_target − Δ)/T_r`,
//!
//! with ė the error's rate, low-pass filtered with time constant T_f. The CoM error is estimated
//! from the encoders (leg kinematics) and the IMU (attitude): `c − sole = R_imu·(c_torso −
//! sole_torso(q))`, with c_torso the plan's CoM in the torso frame; each loaded planned stance
//! foot counts by its share of the load (the robot knows its feet only relative to itself; a
//! foot that lands early is still on its swing path in the plan, so it does not count).
//!
//! Why not the integrating law this module had before (Kajita et al., IROS 2010, §III, after
//! Choi et al., IEEE T-RO 23(6), 2007: `Δ̇ = k_zmp·(p − p_ref) − k_com·(c − c_ref)`): an
//! integrator keeps the correction it built in one single support into the next, where the
//! lateral error has the other sign. On the G1, Talos and iCub the torso entered each single
//! support still shifted a few centimetres outward over the new stance foot, whose ZMP then sat
//! on the sole's outer edge until the robot rolled over it (flat floor, PID preset, real plant,
//! seeds 0–4: 15 falls in 15 walks, 1–4 of 13 footsteps each). The proportional law has no
//! memory: the correction is gone when the error is. With it the G1 and the iCub walk their
//! whole flat route on every seed (0 falls in 10). An integral term on top (0.5–4 /s) and the
//! measured-ZMP term of the old law (2–4 /s) each made those walks fall again, so neither is
//! here; the measured ZMP is still logged with the correction.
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
//! feedback (k = 2 and 5 /s on the biped; 2–20 /s on the G1, Talos and iCub) did not help
//! either: the biped's falls going down the stairs stayed as they were, the zoo robots fell
//! sooner.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, Vector2};

use crate::gait::{GaitSample, Legs, Side, Support};
use crate::sensing::Readings;

/// Gains and limits of the stabiliser (one set for every controller).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilizerGains {
    /// k_dcm: torso correction per metre of divergent-component error (dimensionless).
    pub k_dcm: f64,
    /// T_r (s): the time constant with which the correction follows its target.
    pub response: f64,
    /// T_f (s): the time constant of the low-pass filter on the CoM error's rate.
    pub rate_filter: f64,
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
    /// k_dcm = 0.4, T_r = 20 ms and T_f = 50 ms on the biped (times × √s on another robot):
    /// chosen among k_dcm ∈ {0.2…3}, T_r ∈ {5…100 ms}, T_f ∈ {5…50 ms} on the flat walks of
    /// the G1, Talos and iCub (PID preset, real plant, seeds 0–4), where every k_dcm from 0.2
    /// to 0.6 walks the G1 and the iCub without a fall and above 1 none does; on the biped the
    /// 90 walks of seeds 0–9 (three controllers, three terrains) stay without a fall. Δ is
    /// capped at 3 cm, a quarter of the foot's length. k_f = 0.4 m/s and T_f = 0.2 s: chosen
    /// among k_f ∈ {0.02…0.8}, T_f ∈ {0.1, 0.2, 0.5} on the G1's flat walk (ideal plant),
    /// where the weight transfer is what failed (1 → 3 of 13 footsteps).
    fn default() -> Self {
        Self {
            k_dcm: 0.4,
            response: 0.02,
            rate_filter: 0.05,
            torso_max: 0.03,
            min_load: 5.0,
            k_force: 0.4,
            force_decay: 0.2,
        }
    }
}

/// What the stabiliser did at its last period (logged to the recordings).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Correction {
    /// Horizontal torso correction Δ (world x, y, m).
    pub torso: Vector2<f64>,
    /// The measured ZMP (world x, y; a planned stance foot's centre of pressure on its planned
    /// sole), if a foot was loaded: logged with the correction, which does not use it.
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
    /// The CoM error at the last period it was estimated and the time since (s), and the
    /// error's filtered rate.
    com_err: Option<(Vector2<f64>, f64)>,
    com_rate: Vector2<f64>,
}

impl Stabilizer {
    /// A stabiliser with `gains` for `legs` (the plan's, [`crate::gait::GaitPlan::legs`]).
    pub fn new(gains: StabilizerGains, legs: Arc<Legs>) -> Self {
        Self { gains, legs, last: Correction::default(), warm: [None; 2], com_err: None, com_rate: Vector2::zeros() }
    }

    /// Back to no correction.
    pub fn reset(&mut self) {
        self.last = Correction::default();
        self.warm = [None; 2];
        self.com_err = None;
        self.com_rate = Vector2::zeros();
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
        if stance_load > 0.0 {
            let com_in_torso = sample.torso.inverse_transform_point(&Point3::from(sample.com)).coords;
            let mut com_err = Vector2::zeros();
            let mut sole_z = 0.0;
            for side in (0..2).filter(|&s| stance[s] && loads[s] > 0.0) {
                let leg = side_of(side);
                let o = leg.leg_offset();
                let q_leg: [f64; 6] = sensed.q[o..o + 6].try_into().expect("6 leg joints");
                let sole_in_torso = self.legs.fk(leg, &Isometry3::identity(), &q_leg);
                let sensed_rel = sensed.imu.orientation * (com_in_torso - sole_in_torso.translation.vector);
                let planned_rel = sample.com - soles[side].translation.vector;
                let w = loads[side] / stance_load;
                com_err += w * (sensed_rel - planned_rel).xy();
                sole_z += w * soles[side].translation.z;
            }
            if let Some((before, since)) = self.com_err {
                let a = period / (period + g.rate_filter);
                self.com_rate += a * ((com_err - before) / (since + period) - self.com_rate);
            }
            self.com_err = Some((com_err, 0.0));
            let omega = (crate::gait::preview::GRAVITY / (sample.com.z - sole_z)).sqrt();
            let target = -g.k_dcm * (com_err + self.com_rate / omega);
            let next = c.torso + (target - c.torso) * (period / (period + g.response));
            c.torso = if next.norm() > g.torso_max { next * (g.torso_max / next.norm()) } else { next };
        } else if let Some((_, since)) = &mut self.com_err {
            // No loaded stance foot (a bounce, a foot landing early): the last estimate and its
            // rate hold, and the next rate is taken over the whole gap. Restarting the rate from
            // zero instead took the derivative term away for the filter's rise time after every
            // bounce (Talos, flat, seeds 0–4: 5 falls against 3).
            *since += period;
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

    /// A single-support instant of the flat walk, sensed as planned except for the CoM: the
    /// stance (left) leg's angles are those of the torso moved by `com_offset`, so the CoM the
    /// stabiliser estimates is `com_offset` from the planned one relative to the sole.
    fn single_support(com_offset: Vector2<f64>) -> (GaitSample, Readings) {
        let terrain = crate::app::inputs::load_terrain(std::path::Path::new("flat")).unwrap();
        let gait = plan(&terrain, &GaitParams::default(), &Legs::biped()).unwrap();
        let t = (0..2000).map(|k| k as f64 * 5e-3).find(|&t| gait.support(t) == Support::Left).unwrap() + 0.1;
        let sample = gait.sample(t);
        let mut sensed = Readings::new(18);
        let o = Side::Left.leg_offset();
        let torso = Translation3::new(com_offset.x, com_offset.y, 0.0) * sample.torso;
        let left = Legs::biped().ik(Side::Left, &torso, &sample.left_foot, &[0.0; 6]).unwrap();
        sensed.q[o..o + 6].copy_from_slice(&left);
        sensed.imu.orientation = sample.torso.rotation;
        let p = sample.zmp;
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

    /// Two periods of `Δ̇ = (−k_dcm·(e + ė/ω) − Δ)/T_r` (implicit Euler) with the CoM error e
    /// going from e₁ to e₂, hand-computed: the first period has no rate yet, so
    /// Δ₁ = −k_dcm·e₁·a with a = T/(T + T_r); the second's rate is the filtered difference
    /// ė = b·(e₂ − e₁)/T with b = T/(T + T_f), ω = √(g/z) at the plan's CoM height over the
    /// sole. The corrected leg references move the torso by Δ relative to the stance sole (leg
    /// forward kinematics).
    #[test]
    fn a_dcm_error_moves_the_torso_reference_by_the_law() {
        let (e1, e2) = (Vector2::new(0.01, -0.005), Vector2::new(0.012, -0.004));
        let g = StabilizerGains::default();
        let legs = Legs::biped();
        let mut s = Stabilizer::new(g, Arc::new(legs.clone()));
        let dt = 1e-3;
        let (a, b) = (dt / (dt + g.response), dt / (dt + g.rate_filter));
        let (sample, sensed) = single_support(e1);
        let mut q = sample.q_des;
        s.correct(&sample, &sensed, dt, None, &mut q);
        let d1 = s.correction().torso;
        let expect = -g.k_dcm * e1 * a;
        assert!((d1 - expect).norm() < 1e-9 * expect.norm().max(1e-3), "{d1} vs {expect}");
        let o = Side::Left.leg_offset();
        let planned = legs.ik(Side::Left, &sample.torso, &sample.left_foot, &[0.0; 6]).unwrap();
        let after: [f64; 6] = std::array::from_fn(|k| planned[k] + s.correction().dq[k]);
        let fk = |q: &[f64; 6]| legs.fk(Side::Left, &sample.torso, q).translation.vector;
        // The sole stays where it is when the torso moves by Δ: in the old torso frame it moves
        // by −Δ.
        let moved = fk(&after) - fk(&planned);
        assert!((moved.xy() + d1).norm() < 1e-9, "{moved} vs {d1}");
        assert!((q[o] - after[0]).abs() < 1e-12);

        let (_, sensed) = single_support(e2);
        let mut q = sample.q_des;
        s.correct(&sample, &sensed, dt, None, &mut q);
        let omega = (crate::gait::preview::GRAVITY / (sample.com.z - sample.left_foot.translation.z)).sqrt();
        let rate = b * (e2 - e1) / dt;
        let expect = d1 + (-g.k_dcm * (e2 + rate / omega) - d1) * a;
        let d2 = s.correction().torso;
        assert!((d2 - expect).norm() < 1e-9, "{d2} vs {expect}");
    }
}
