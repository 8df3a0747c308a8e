//! The leg IK of the plan's own torso and soles at an episode's control instants, tabulated once
//! per plan.
//!
//! The balance stabiliser solves each leg's IK twice a control period: on the plan's torso pose
//! and on the corrected one, and adds the difference to the references. The first solve is a
//! function of the plan and the instant only, and every episode on a plan (thousands in a
//! training run: 1 501 evaluations a paper unit, each walking the same three plans) asks for the
//! same instants, so [`GaitPlan::planned_ik`] solves it once for all of them. The table holds
//! exactly what [`leg_ik`] returns on [`GaitPlan::sample`]'s poses at those instants, so a
//! stabiliser that reads it computes the same bits as one that solves itself: each leg solved
//! with the plan's legs ([`GaitPlan::legs`]), warm-started from the sample's own references.

use std::sync::OnceLock;

use super::geometry::Side;
use super::plan::GaitPlan;

/// Most control instants tabulated (at 1 ms, 200 s of walking; 23 MB): a finer step or a
/// longer plan gets no table and the stabiliser solves itself.
const MAX_INSTANTS: usize = 200_000;

/// The planned legs' joint angles at the instants `t_0 = 0`, `t_{k+1} = t_k + dt` (the
/// simulator's clock, summed the same way), `None` where the IK has no solution within the
/// joint limits.
#[derive(Debug, Clone)]
pub struct PlannedIk {
    dt: f64,
    /// The bits of each instant t_k, to check that a caller's clock is this one.
    t: Vec<u64>,
    /// Left and right leg angles (joint order) at each instant.
    legs: Vec<[Option<[f64; 6]>; 2]>,
}

/// The lazily built table of a plan ([`GaitPlan::planned_ik`]): the first dt asked for; `None` inside when that needs more than [`MAX_INSTANTS`] instants.
pub(super) type PlannedIkCell = OnceLock<Option<PlannedIk>>;

impl PlannedIk {
    fn new(plan: &GaitPlan, dt: f64) -> Option<Self> {
        // Past the plan's end the samples stop changing; episodes that stand on solve
        // themselves there.
        let instants = (plan.duration() / dt).ceil();
        if !(instants.is_finite() && instants >= 0.0 && (instants as usize) < MAX_INSTANTS) {
            return None;
        }
        let n = instants as usize + 2;
        let (mut t, mut times, mut legs) = (0.0, Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            let sample = plan.sample(t);
            let solve = |side: Side, sole| planned_leg(plan, &sample, side, sole);
            times.push(f64::to_bits(t));
            legs.push([solve(Side::Left, &sample.left_foot), solve(Side::Right, &sample.right_foot)]);
            t += dt;
        }
        Some(Self { dt, t: times, legs })
    }

    /// The left and right planned leg angles at simulation step `step` and time `t`, if this
    /// table holds that instant (same step count, same clock bits).
    pub fn at(&self, step: u64, t: f64) -> Option<&[Option<[f64; 6]>; 2]> {
        let k = usize::try_from(step).ok()?;
        (self.t.get(k) == Some(&t.to_bits())).then(|| &self.legs[k])
    }
}

impl GaitPlan {
    /// The [`PlannedIk`] of this plan for control instants `dt` apart, built on the first call
    /// (one leg IK pair per instant) and shared by every later one, from any thread. `None` for
    /// another `dt` than the first call's, or a table too long: the caller then solves the IK
    /// itself ([`planned_leg`]).
    pub fn planned_ik(&self, dt: f64) -> Option<&PlannedIk> {
        let table = self.planned_ik.get_or_init(|| PlannedIk::new(self, dt)).as_ref()?;
        (table.dt.to_bits() == dt.to_bits()).then_some(table)
    }
}

/// The IK of `side` on `sample`'s own torso and `sole`, warm-started from the sample's
/// references: what [`PlannedIk`] tabulates.
pub fn planned_leg(
    plan: &GaitPlan,
    sample: &crate::gait::GaitSample,
    side: Side,
    sole: &nalgebra::Isometry3<f64>,
) -> Option<[f64; 6]> {
    let o = side.leg_offset();
    let warm: [f64; 6] = sample.q_des[o..o + 6].try_into().expect("6 leg joints");
    plan.legs().ik(side, &sample.torso, sole, &warm).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::{plan, GaitParams};

    #[test]
    fn the_table_is_the_ik_of_the_samples_bit_for_bit() {
        let terrain = crate::app::inputs::load_terrain(std::path::Path::new("flat")).unwrap();
        let gait = plan(&terrain, &GaitParams::default(), &crate::gait::Legs::biped()).unwrap();
        let dt = 1e-3;
        let table = gait.planned_ik(dt).expect("a table for the first dt");
        let mut t = 0.0;
        for step in 0..(gait.duration() / dt) as u64 {
            let sample = gait.sample(t);
            let legs = table.at(step, t).expect("every instant of the plan");
            for (side, sole, leg) in
                [(Side::Left, &sample.left_foot, legs[0]), (Side::Right, &sample.right_foot, legs[1])]
            {
                let direct = planned_leg(&gait, &sample, side, sole);
                assert_eq!(leg.map(|q| q.map(f64::to_bits)), direct.map(|q| q.map(f64::to_bits)), "step {step}");
            }
            t += dt;
        }
        // Another clock is not this table's.
        assert!(table.at(1, 1e-3 * 1.0000001).is_none());
        assert!(gait.planned_ik(5e-4).is_none());
    }
}
