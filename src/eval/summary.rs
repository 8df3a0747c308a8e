//! Per-cell summaries: fall and completion rates with Wilson intervals, medians with seeded
//! bootstrap intervals.

use serde::{Deserialize, Serialize};

use super::{EpisodeRow, EvalError};
use crate::sim::EpisodeMetrics;
use crate::stats::{bootstrap_median_ci, wilson_interval, Interval};

/// Confidence level of every interval in an evaluation.
pub const LEVEL: f64 = 0.95;
/// Bootstrap resamples per interval.
pub const RESAMPLES: usize = 2000;

/// A per-episode metric the evaluation summarises and compares.
#[derive(Debug, Clone, Copy)]
pub struct Metric {
    /// Key (the metrics JSON's).
    pub key: &'static str,
    /// Whether a lower value is better.
    pub lower_is_better: bool,
    /// Reads it from an episode's metrics.
    pub get: fn(&EpisodeMetrics) -> f64,
}

/// The metrics of the paper's controller claims (Figs. 9–16): tracking, torque, balance, and
/// the walk's straightness.
pub const METRICS: [Metric; 4] = [
    Metric { key: "rms_leg_error_rad", lower_is_better: true, get: |m| m.rms_leg_error_rad },
    Metric { key: "mean_abs_leg_torque_nm", lower_is_better: true, get: |m| m.mean_abs_leg_torque_nm },
    Metric { key: "zmp_inside_fraction", lower_is_better: false, get: |m| m.zmp_inside_fraction },
    Metric { key: "mean_lateral_deviation_m", lower_is_better: true, get: |m| m.mean_lateral_deviation_m },
];

/// The summary of one (controller, terrain, scenario) cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellSummary {
    /// Controller.
    pub controller: String,
    /// Terrain.
    pub terrain: String,
    /// Scenario.
    pub scenario: String,
    /// Episodes run to their end (or their fall).
    pub episodes: u64,
    /// Episodes interrupted or never started (0 for a complete cell).
    pub missing: u64,
    /// Falls.
    pub falls: u64,
    /// Fall rate, Wilson 95 % interval.
    pub fall_rate: Interval,
    /// Route completion rate, Wilson 95 % interval.
    pub completion_rate: Interval,
    /// Median of each of [`METRICS`] (same order) with its bootstrap 95 % interval, over all
    /// episodes of the cell (a fallen episode's metrics cover the time until the fall).
    pub medians: Vec<(String, Interval)>,
}

/// Summaries of every (controller, terrain, scenario) cell — a controller's training runs
/// pooled — in the rows' order of first appearance; `expected(controller, scenario)` is the
/// number of episodes a complete cell has. Intervals are bootstrapped with seeds derived from `seed` and
/// the cell's index, so a summary is reproducible.
pub fn summarise(
    rows: &[EpisodeRow],
    expected: impl Fn(&str, &str) -> u64,
    seed: u64,
) -> Result<Vec<CellSummary>, EvalError> {
    let mut cells: Vec<(&str, &str, &str)> = Vec::new();
    for r in rows {
        let key = (r.controller.as_str(), r.terrain.as_str(), r.scenario.as_str());
        if !cells.contains(&key) {
            cells.push(key);
        }
    }
    cells
        .iter()
        .enumerate()
        .filter_map(|(i, &(c, t, s))| {
            let eps: Vec<&EpisodeMetrics> = rows
                .iter()
                .filter(|r| !r.interrupted && r.controller == c && r.terrain == t && r.scenario == s)
                .map(|r| &r.metrics)
                .collect();
            (!eps.is_empty()).then(|| summarise_cell(c, t, s, &eps, expected(c, s), seed.wrapping_add(i as u64)))
        })
        .collect()
}

fn summarise_cell(
    controller: &str,
    terrain: &str,
    scenario: &str,
    eps: &[&EpisodeMetrics],
    expected: u64,
    seed: u64,
) -> Result<CellSummary, EvalError> {
    let n = eps.len() as u64;
    let falls = eps.iter().filter(|m| m.fell).count() as u64;
    let completed = eps.iter().filter(|m| m.route_completed).count() as u64;
    let medians = METRICS
        .iter()
        .enumerate()
        .map(|(k, metric)| {
            let values: Vec<f64> = eps.iter().map(|m| (metric.get)(m)).collect();
            let ci = bootstrap_median_ci(&values, LEVEL, RESAMPLES, seed.wrapping_mul(31).wrapping_add(k as u64))?;
            Ok((metric.key.to_string(), ci))
        })
        .collect::<Result<_, EvalError>>()?;
    Ok(CellSummary {
        controller: controller.into(),
        terrain: terrain.into(),
        scenario: scenario.into(),
        episodes: n,
        missing: expected.saturating_sub(n),
        falls,
        fall_rate: wilson_interval(falls, n, LEVEL)?,
        completion_rate: wilson_interval(completed, n, LEVEL)?,
        medians,
    })
}
