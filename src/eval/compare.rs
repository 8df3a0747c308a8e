//! Paired comparisons between controllers on the same episodes, Holm-corrected.

use serde::{Deserialize, Serialize};

use super::{EpisodeRow, EvalError, METRICS};
use crate::stats::{holm_adjust, mcnemar_exact, rank_biserial, signed_rank_test};

/// Family-wise significance level of the claims.
pub const ALPHA: f64 = 0.05;

/// Which test decided a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClaimTest {
    /// Wilcoxon signed-rank on the paired metric (pairs where neither controller fell).
    SignedRank,
    /// Exact McNemar on the paired falls.
    McNemar,
}

/// "`a` is better than `b` in `metric` on `terrain` under `scenario`", tested.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// First controller.
    pub a: String,
    /// Second controller.
    pub b: String,
    /// Terrain.
    pub terrain: String,
    /// Scenario.
    pub scenario: String,
    /// Metric key, or `falls`.
    pub metric: String,
    /// The test.
    pub test: ClaimTest,
    /// Pairs the test used.
    pub pairs: usize,
    /// Median of `a − b` over the pairs (for falls: falls of `a` minus falls of `b`).
    pub median_difference: f64,
    /// Rank-biserial correlation of `a − b` (signed-rank); for falls, `(b_only − a_only)/(discordant)`,
    /// positive when `a` falls less. Positive always means `a` is better.
    pub effect: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Holm-adjusted over every claim of the evaluation.
    pub p_holm: f64,
    /// The better controller when `p_holm ≤ 0.05`, else `None` (no difference shown).
    pub better: Option<String>,
}

/// Every pairwise claim between the controllers (in `rows`' order) per terrain and scenario,
/// with Holm's correction across all of them. Interrupted episodes are left out, and a pair
/// counts only when both controllers ran that seed.
pub fn compare(rows: &[EpisodeRow]) -> Result<Vec<Claim>, EvalError> {
    let mut names: Vec<&str> = Vec::new();
    let mut cells: Vec<(&str, &str)> = Vec::new();
    for r in rows {
        if !names.contains(&r.controller.as_str()) {
            names.push(&r.controller);
        }
        if !cells.contains(&(r.terrain.as_str(), r.scenario.as_str())) {
            cells.push((&r.terrain, &r.scenario));
        }
    }
    let mut claims = Vec::new();
    for &(terrain, scenario) in &cells {
        for (i, a) in names.iter().enumerate() {
            for b in &names[i + 1..] {
                let pairs: Vec<(&EpisodeRow, &EpisodeRow)> = rows
                    .iter()
                    .filter(|r| !r.interrupted && r.controller == *a && r.terrain == terrain && r.scenario == scenario)
                    .filter_map(|ra| {
                        rows.iter()
                            .find(|rb| {
                                !rb.interrupted
                                    && rb.controller == *b
                                    && rb.terrain == terrain
                                    && rb.scenario == scenario
                                    && rb.seed == ra.seed
                            })
                            .map(|rb| (ra, rb))
                    })
                    .collect();
                if pairs.is_empty() {
                    continue;
                }
                let base = |metric: &str, test| Claim {
                    a: a.to_string(),
                    b: b.to_string(),
                    terrain: terrain.into(),
                    scenario: scenario.into(),
                    metric: metric.into(),
                    test,
                    pairs: 0,
                    median_difference: 0.0,
                    effect: 0.0,
                    p_value: 1.0,
                    p_holm: 1.0,
                    better: None,
                };
                let a_only = pairs.iter().filter(|(x, y)| x.metrics.fell && !y.metrics.fell).count() as u64;
                let b_only = pairs.iter().filter(|(x, y)| !x.metrics.fell && y.metrics.fell).count() as u64;
                let discordant = (a_only + b_only) as f64;
                claims.push(Claim {
                    pairs: pairs.len(),
                    median_difference: a_only as f64 - b_only as f64,
                    effect: if discordant > 0.0 { (b_only as f64 - a_only as f64) / discordant } else { 0.0 },
                    p_value: mcnemar_exact(a_only, b_only),
                    ..base("falls", ClaimTest::McNemar)
                });
                let standing: Vec<_> = pairs.iter().filter(|(x, y)| !x.metrics.fell && !y.metrics.fell).collect();
                if standing.is_empty() {
                    continue;
                }
                for metric in &METRICS {
                    let xa: Vec<f64> = standing.iter().map(|(x, _)| (metric.get)(&x.metrics)).collect();
                    let xb: Vec<f64> = standing.iter().map(|(_, y)| (metric.get)(&y.metrics)).collect();
                    let t = signed_rank_test(&xa, &xb)?;
                    let diffs: Vec<f64> = xa.iter().zip(&xb).map(|(p, q)| p - q).collect();
                    let sign = if metric.lower_is_better { -1.0 } else { 1.0 };
                    claims.push(Claim {
                        pairs: standing.len(),
                        median_difference: crate::optim::stats::median(&diffs),
                        effect: sign * rank_biserial(&t),
                        p_value: t.p_value,
                        ..base(metric.key, ClaimTest::SignedRank)
                    });
                }
            }
        }
    }
    let adjusted = holm_adjust(&claims.iter().map(|c| c.p_value).collect::<Vec<_>>())?;
    for (c, p) in claims.iter_mut().zip(adjusted) {
        c.p_holm = p;
        c.better = (p <= ALPHA && c.effect != 0.0).then(|| if c.effect > 0.0 { c.a.clone() } else { c.b.clone() });
    }
    Ok(claims)
}
