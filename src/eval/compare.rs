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
    /// Its training run ([`super::Contestant::run`]).
    pub a_run: usize,
    /// Second controller.
    pub b: String,
    /// Its training run.
    pub b_run: usize,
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

/// A controller's name and training run.
type Entrant<'a> = (&'a str, usize);

/// The pairs of (controller, training run) compared, in `names`' order: two different
/// controllers, of the same training run, or any run of one against a controller with a single
/// run (the untrained PID against each training run of a trained controller).
fn matchups<'a>(names: &[Entrant<'a>]) -> Vec<(Entrant<'a>, Entrant<'a>)> {
    let runs = |c: &str| names.iter().filter(|(n, _)| *n == c).count();
    let mut out = Vec::new();
    for (i, a) in names.iter().enumerate() {
        for b in &names[i + 1..] {
            if a.0 != b.0 && (a.1 == b.1 || runs(a.0) == 1 || runs(b.0) == 1) {
                out.push((*a, *b));
            }
        }
    }
    out
}

/// Every pairwise claim between the controllers (in `rows`' order; training runs paired as
/// [`matchups`] says) per terrain and scenario, with Holm's correction across all of them.
/// Interrupted episodes are left out, and a pair counts only when both controllers ran that
/// seed.
pub fn compare(rows: &[EpisodeRow]) -> Result<Vec<Claim>, EvalError> {
    let mut names: Vec<Entrant> = Vec::new();
    let mut cells: Vec<(&str, &str)> = Vec::new();
    for r in rows {
        if !names.contains(&(r.controller.as_str(), r.run)) {
            names.push((&r.controller, r.run));
        }
        if !cells.contains(&(r.terrain.as_str(), r.scenario.as_str())) {
            cells.push((&r.terrain, &r.scenario));
        }
    }
    let mut claims = Vec::new();
    for &(terrain, scenario) in &cells {
        for ((a, a_run), (b, b_run)) in matchups(&names) {
            let in_cell = |r: &EpisodeRow, c: &str, run: usize| {
                !r.interrupted && r.controller == c && r.run == run && r.terrain == terrain && r.scenario == scenario
            };
            let pairs: Vec<(&EpisodeRow, &EpisodeRow)> = rows
                .iter()
                .filter(|r| in_cell(r, a, a_run))
                .filter_map(|ra| rows.iter().find(|rb| in_cell(rb, b, b_run) && rb.seed == ra.seed).map(|rb| (ra, rb)))
                .collect();
            if pairs.is_empty() {
                continue;
            }
            let base = |metric: &str, test| Claim {
                a: a.to_string(),
                a_run,
                b: b.to_string(),
                b_run,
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
    let adjusted = holm_adjust(&claims.iter().map(|c| c.p_value).collect::<Vec<_>>())?;
    for (c, p) in claims.iter_mut().zip(adjusted) {
        c.p_holm = p;
        c.better = (p <= ALPHA && c.effect != 0.0).then(|| if c.effect > 0.0 { c.a.clone() } else { c.b.clone() });
    }
    Ok(claims)
}

/// One claim of `a` against `b` followed across their training runs: how the per-run claims
/// (each decided across paired episodes and Holm-corrected with every other claim) came out.
/// Five training runs cannot carry a test of their own after Holm's correction (the smallest
/// exact two-sided p of five runs against five is 2/252 ≈ 0.008), so this is a count: a claim
/// "holds across training runs" when it holds in every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AcrossRuns {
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
    /// Training runs compared.
    pub runs: usize,
    /// Runs in which `a` was better.
    pub a_better: usize,
    /// Runs in which `b` was better.
    pub b_better: usize,
    /// Median over the runs of the effect size (positive favours `a`).
    pub median_effect: f64,
}

/// The claims of [`compare`] grouped over training runs, in order of first appearance.
pub fn across_runs(claims: &[Claim]) -> Vec<AcrossRuns> {
    let key = |c: &Claim| (c.a.clone(), c.b.clone(), c.terrain.clone(), c.scenario.clone(), c.metric.clone());
    let mut keys = Vec::new();
    for c in claims {
        if !keys.contains(&key(c)) {
            keys.push(key(c));
        }
    }
    keys.into_iter()
        .map(|k| {
            let mine: Vec<&Claim> = claims.iter().filter(|c| key(c) == k).collect();
            let better = |who: &str| mine.iter().filter(|c| c.better.as_deref() == Some(who)).count();
            let effects: Vec<f64> = mine.iter().map(|c| c.effect).collect();
            let (a_better, b_better) = (better(&k.0), better(&k.1));
            let (a, b, terrain, scenario, metric) = k;
            AcrossRuns {
                a,
                b,
                terrain,
                scenario,
                metric,
                runs: mine.len(),
                a_better,
                b_better,
                median_effect: crate::optim::stats::median(&effects),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_pair_with_their_own_run_and_a_single_run_with_every_run() {
        let names = [("pid", 0), ("anffopid", 0), ("anffopid", 1), ("mciwo-nn", 0), ("mciwo-nn", 1)];
        let pairs = matchups(&names);
        assert_eq!(
            pairs,
            [
                (("pid", 0), ("anffopid", 0)),
                (("pid", 0), ("anffopid", 1)),
                (("pid", 0), ("mciwo-nn", 0)),
                (("pid", 0), ("mciwo-nn", 1)),
                (("anffopid", 0), ("mciwo-nn", 0)),
                (("anffopid", 1), ("mciwo-nn", 1)),
            ]
        );
    }

    #[test]
    fn pooled_falls_pair_episodes_over_terrains_and_runs() {
        use crate::scenario::Variation;
        use crate::sim::metrics::{MetricsAccumulator, MetricsHeader};
        let header = MetricsHeader {
            controller: String::new(),
            terrain: String::new(),
            stairs: None,
            seed: None,
            interrupted: false,
            dt: 1e-3,
            fall_reason: None,
            diverged: false,
            footsteps_planned: 0,
            route_completed: true,
            plant: Default::default(),
            balance: true,
        };
        let base = MetricsAccumulator::new(18).finish(header);
        let row = |controller: &str, run, terrain: &str, seed, fell| EpisodeRow {
            controller: controller.into(),
            run,
            terrain: terrain.into(),
            scenario: "sensing".into(),
            episode: seed,
            seed,
            variation: Variation::Nominal,
            interrupted: false,
            metrics: crate::sim::EpisodeMetrics { fell, ..base.clone() },
        };
        // Two runs × two terrains × 5 seeds: `b` falls in 9 pairs where `a` stands, `a` in 1.
        let mut rows = Vec::new();
        for run in 0..2 {
            for terrain in ["flat", "stairs-up"] {
                for seed in 0..5u64 {
                    let k = 10 * run as u64 + if terrain == "flat" { 0 } else { 5 } + seed;
                    rows.push(row("anffopid", run, terrain, seed, k == 0));
                    rows.push(row("mciwo-nn", run, terrain, seed, (1..10).contains(&k)));
                }
            }
        }
        let p = pooled_falls(&rows).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!((p[0].pairs, p[0].a_only, p[0].b_only), (20, 1, 9));
        // Exact McNemar: 2·P(X ≤ 1), X ~ Bin(10, ½) = 2·11/1024.
        assert!((p[0].p_value - 22.0 / 1024.0).abs() < 1e-12);
        assert_eq!(p[0].better.as_deref(), Some("anffopid"));
    }

    #[test]
    fn across_runs_counts_each_runs_verdict() {
        let claim = |run, better: Option<&str>, effect| Claim {
            a: "anffopid".into(),
            a_run: run,
            b: "mciwo-nn".into(),
            b_run: run,
            terrain: "flat".into(),
            scenario: "nominal".into(),
            metric: "rms_leg_error_rad".into(),
            test: ClaimTest::SignedRank,
            pairs: 30,
            median_difference: 0.0,
            effect,
            p_value: 0.01,
            p_holm: 0.02,
            better: better.map(String::from),
        };
        let claims = [
            claim(0, Some("anffopid"), 0.8),
            claim(1, Some("mciwo-nn"), -0.6),
            claim(2, None, 0.1),
            claim(3, Some("anffopid"), 0.5),
        ];
        let a = across_runs(&claims);
        assert_eq!(a.len(), 1);
        assert_eq!((a[0].runs, a[0].a_better, a[0].b_better), (4, 2, 1));
        // Median of (−0.6, 0.1, 0.5, 0.8) = (0.1 + 0.5)/2.
        assert!((a[0].median_effect - 0.3).abs() < 1e-15);
    }
}

/// Falls of `a` against `b` in one scenario, paired on the same episodes and pooled over the
/// scenario's terrains and the training runs [`matchups`] pairs: the scenario-level question
/// "who falls less under these conditions?", which a cell of ten episodes cannot answer after
/// Holm's correction over every cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PooledFalls {
    /// First controller.
    pub a: String,
    /// Second controller.
    pub b: String,
    /// Scenario.
    pub scenario: String,
    /// Paired episodes.
    pub pairs: usize,
    /// Pairs in which only `a` fell.
    pub a_only: u64,
    /// Pairs in which only `b` fell.
    pub b_only: u64,
    /// Exact McNemar two-sided p-value.
    pub p_value: f64,
    /// Holm-adjusted over every pooled comparison of the evaluation.
    pub p_holm: f64,
    /// The controller that falls less when `p_holm ≤ 0.05`.
    pub better: Option<String>,
}

/// [`PooledFalls`] of every pair of controllers and scenario, Holm-corrected together.
pub fn pooled_falls(rows: &[EpisodeRow]) -> Result<Vec<PooledFalls>, EvalError> {
    let mut names: Vec<Entrant> = Vec::new();
    let mut scenarios: Vec<&str> = Vec::new();
    for r in rows {
        if !names.contains(&(r.controller.as_str(), r.run)) {
            names.push((&r.controller, r.run));
        }
        if !scenarios.contains(&r.scenario.as_str()) {
            scenarios.push(&r.scenario);
        }
    }
    let mut out: Vec<PooledFalls> = Vec::new();
    for &scenario in &scenarios {
        for ((a, a_run), (b, b_run)) in matchups(&names) {
            fn of<'r>(
                rows: &'r [EpisodeRow],
                c: &'r str,
                run: usize,
                scenario: &'r str,
            ) -> impl Iterator<Item = &'r EpisodeRow> + 'r {
                rows.iter()
                    .filter(move |r| !r.interrupted && r.controller == c && r.run == run && r.scenario == scenario)
            }
            let pairs: Vec<(bool, bool)> = of(rows, a, a_run, scenario)
                .filter_map(|ra| {
                    of(rows, b, b_run, scenario)
                        .find(|rb| rb.terrain == ra.terrain && rb.seed == ra.seed)
                        .map(|rb| (ra.metrics.fell, rb.metrics.fell))
                })
                .collect();
            if pairs.is_empty() {
                continue;
            }
            let i = match out.iter().position(|p| p.a == a && p.b == b && p.scenario == scenario) {
                Some(i) => i,
                None => {
                    out.push(PooledFalls {
                        a: a.into(),
                        b: b.into(),
                        scenario: scenario.into(),
                        pairs: 0,
                        a_only: 0,
                        b_only: 0,
                        p_value: 1.0,
                        p_holm: 1.0,
                        better: None,
                    });
                    out.len() - 1
                }
            };
            let p = &mut out[i];
            p.pairs += pairs.len();
            p.a_only += pairs.iter().filter(|(x, y)| *x && !*y).count() as u64;
            p.b_only += pairs.iter().filter(|(x, y)| !*x && *y).count() as u64;
        }
    }
    for p in &mut out {
        p.p_value = mcnemar_exact(p.a_only, p.b_only);
    }
    let adjusted = holm_adjust(&out.iter().map(|p| p.p_value).collect::<Vec<_>>())?;
    for (p, h) in out.iter_mut().zip(adjusted) {
        p.p_holm = h;
        p.better =
            (h <= ALPHA && p.a_only != p.b_only).then(|| if p.a_only < p.b_only { p.a.clone() } else { p.b.clone() });
    }
    Ok(out)
}
