//! Push-recovery curves: survival rate against impulse, per controller, terrain and direction.

use serde::{Deserialize, Serialize};

use super::summary::LEVEL;
use super::{EpisodeRow, EvalError};
use crate::scenario::{Direction, Variation};
use crate::stats::{wilson_interval, Interval};

/// Survival rate that counts as "survived" for the headline number (the 90 %).
pub const SURVIVAL: f64 = 0.9;

/// One point of a curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushPoint {
    /// Impulse (N·s).
    pub impulse_ns: f64,
    /// Episodes.
    pub episodes: u64,
    /// Episodes without a fall.
    pub survived: u64,
    /// Survival rate with its Wilson 95 % interval.
    pub rate: Interval,
}

/// A controller's push-recovery curve on a terrain in one direction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PushCurve {
    /// Controller.
    pub controller: String,
    /// Terrain.
    pub terrain: String,
    /// Direction.
    pub direction: Direction,
    /// Points by increasing impulse.
    pub points: Vec<PushPoint>,
    /// The largest impulse such that it and every smaller one were survived in ≥ 90 % of their
    /// episodes; `None` if even the smallest was not.
    pub largest_survived_ns: Option<f64>,
}

/// The curves of every (controller, terrain, direction) among `rows` of push variations, in
/// the rows' order of first appearance. Interrupted episodes are left out.
pub fn push_recovery(rows: &[EpisodeRow]) -> Result<Vec<PushCurve>, EvalError> {
    let pushes: Vec<(&EpisodeRow, Direction, f64)> = rows
        .iter()
        .filter(|r| !r.interrupted)
        .filter_map(|r| match r.variation {
            Variation::Push { direction, impulse_ns, .. } => Some((r, direction, impulse_ns)),
            _ => None,
        })
        .collect();
    let mut keys: Vec<(&str, &str, Direction)> = Vec::new();
    for (r, d, _) in &pushes {
        let key = (r.controller.as_str(), r.terrain.as_str(), *d);
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys.into_iter()
        .map(|(controller, terrain, direction)| {
            let mine: Vec<&(&EpisodeRow, Direction, f64)> = pushes
                .iter()
                .filter(|(r, d, _)| r.controller == controller && r.terrain == terrain && *d == direction)
                .collect();
            let mut impulses: Vec<f64> = mine.iter().map(|p| p.2).collect();
            impulses.sort_by(f64::total_cmp);
            impulses.dedup();
            let points = impulses
                .iter()
                .map(|&i| {
                    let at: Vec<_> = mine.iter().filter(|p| p.2 == i).collect();
                    let survived = at.iter().filter(|p| !p.0.metrics.fell).count() as u64;
                    let n = at.len() as u64;
                    Ok(PushPoint { impulse_ns: i, episodes: n, survived, rate: wilson_interval(survived, n, LEVEL)? })
                })
                .collect::<Result<Vec<_>, EvalError>>()?;
            let largest_survived_ns =
                points.iter().take_while(|p| p.rate.estimate >= SURVIVAL).last().map(|p| p.impulse_ns);
            Ok(PushCurve {
                controller: controller.into(),
                terrain: terrain.into(),
                direction,
                points,
                largest_survived_ns,
            })
        })
        .collect()
}
