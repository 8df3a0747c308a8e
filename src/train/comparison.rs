//! The paper's optimiser comparison (section 6, Figs. 7–8): every optimiser trains the same
//! controller on the same cost with the same budget and the same seeds, `runs` times.

use serde::{Deserialize, Serialize};

use super::cost::TrainingCost;
use crate::optim::stats::{mean, median, rank_sum_test, std_dev};
use crate::optim::{run_until, Bounds, Budget, OptimError, OptimizerKind, Stop};

/// One optimiser's results over all runs.
#[derive(Clone, Debug, Serialize)]
pub struct OptimizerSummary {
    /// Optimiser name.
    pub optimizer: String,
    /// Best cost of each run.
    pub best_costs: Vec<f64>,
    /// Mean over runs of the best-so-far cost per iteration (Fig. 7).
    pub mean_curve: Vec<f64>,
    /// Median over runs of the best-so-far cost per iteration.
    pub median_curve: Vec<f64>,
    /// Mean of the runs' best costs.
    pub mean: f64,
    /// Median of the runs' best costs.
    pub median: f64,
    /// Sample standard deviation of the runs' best costs.
    pub std: f64,
    /// Lowest best cost.
    pub best: f64,
    /// Highest best cost.
    pub worst: f64,
    /// Mean |τ| of the leg joints (N·m) of each run's best controller over its episodes
    /// (Fig. 8's "required torque").
    pub torque_per_run: Vec<f64>,
    /// Falls of each run's best controller, summed over its episodes.
    pub falls_per_run: Vec<usize>,
    /// Each run's best parameter vector.
    #[serde(skip)]
    pub best_x: Vec<Vec<f64>>,
}

impl OptimizerSummary {
    /// Whether the paper compares this optimiser ([`OptimizerKind::PAPER`]): its claims are
    /// decided among those only.
    pub fn in_paper(&self) -> bool {
        self.optimizer.parse::<OptimizerKind>().is_ok_and(OptimizerKind::in_paper)
    }
}

/// A two-sided Wilcoxon rank-sum test between two optimisers' best costs.
#[derive(Clone, Debug, Serialize)]
pub struct PairTest {
    /// First optimiser.
    pub a: String,
    /// Second optimiser.
    pub b: String,
    /// Median best cost of `a`.
    pub median_a: f64,
    /// Median best cost of `b`.
    pub median_b: f64,
    /// Two-sided p-value.
    pub p_value: f64,
}

/// The whole comparison.
#[derive(Clone, Debug, Serialize)]
pub struct ComparisonReport {
    /// Controller trained.
    pub controller: String,
    /// Budget of every run.
    pub population: usize,
    /// Iterations of every run.
    pub iterations: usize,
    /// Runs per optimiser (run r uses seed `seed + r` for every optimiser).
    pub runs: usize,
    /// First seed.
    pub seed: u64,
    /// Per optimiser.
    pub summaries: Vec<OptimizerSummary>,
    /// Every pair.
    pub rank_sum: Vec<PairTest>,
    /// The optimiser with the lowest median best cost among the paper's five (the one the
    /// verdict names; CMA-ES's standing is in `versus_cmaes`).
    pub best_by_median: String,
    /// Plain-language verdict on the paper's claim that ISMA beats the other four of the paper's
    /// optimisers, decided among those five only.
    pub verdict: String,
    /// Where ISMA stands against CMA-ES in best cost and in its controllers' torque: a
    /// reviewer's check beside the paper's claim, never folded into `verdict`; `None` when ISMA
    /// or CMA-ES has no finished run.
    pub versus_cmaes: Option<String>,
    /// Whether the comparison was stopped early: then the summaries hold the runs completed
    /// before (the run in flight is left out), and later optimisers are missing.
    pub interrupted: bool,
}

/// Per-iteration statistic across runs.
fn across(curves: &[Vec<f64>], stat: fn(&[f64]) -> f64) -> Vec<f64> {
    let n = curves.iter().map(Vec::len).min().unwrap_or(0);
    (0..n).map(|i| stat(&curves.iter().map(|c| c[i]).collect::<Vec<_>>())).collect()
}

/// One run of one optimiser: a unit of the comparison, computed on its own (by any shard) and
/// stored exactly (`crate::batch::exact`: a best cost can be +∞, a torque NaN).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunOutcome {
    /// The optimiser.
    pub optimizer: OptimizerKind,
    /// Run index r (its seed is the comparison's seed + r).
    pub run: usize,
    /// Best cost reached.
    #[serde(with = "crate::batch::exact")]
    pub best_cost: f64,
    /// Best-so-far cost after each iteration.
    #[serde(with = "crate::batch::exact::vec")]
    pub best_per_iteration: Vec<f64>,
    /// The best parameter vector.
    #[serde(with = "crate::batch::exact::vec")]
    pub best_x: Vec<f64>,
    /// Mean |τ| of the leg joints (N·m) of the best controller over its episodes.
    #[serde(with = "crate::batch::exact")]
    pub torque: f64,
    /// Falls of the best controller, summed over its episodes.
    pub falls: usize,
    /// Simulation steps of the run, its evaluations and its best point's episodes
    /// ([`TrainingCost::simulated_steps`]): its work, whatever the machine (0 in unit files
    /// written before it was recorded).
    #[serde(default)]
    pub simulated_steps: u64,
}

/// Run `r` of optimiser `kind` on `cost` with the comparison's `budget` and first `seed`;
/// `None` if `stop` (Ctrl-C) or a systemic error of the cost ([`TrainingCost::failed`]) ended
/// it early: a cut run is no result.
pub fn optimizer_run(
    cost: &TrainingCost,
    kind: OptimizerKind,
    budget: Budget,
    seed: u64,
    r: usize,
    stop: &Stop,
) -> Result<Option<RunOutcome>, OptimError> {
    let space = cost.kind.search_space();
    let b = space.search_box();
    let bounds = Bounds::new(b.lower, b.upper)?;
    let before = cost.simulated_steps();
    let objective = |z: &[f64]| cost.cost(&space.params(z));
    let stop = || stop() || cost.failed();
    let res = run_until(kind, &objective, &bounds, budget, seed.wrapping_add(r as u64), None, &stop)?;
    if res.stopped {
        return Ok(None);
    }
    // A best point that cannot be simulated (never seen: it was evaluated) shows as NaN.
    let best_x = space.params(&res.best_x);
    let episodes = cost.episodes(&best_x).unwrap_or_default();
    let n = episodes.len() as f64;
    Ok(Some(RunOutcome {
        optimizer: kind,
        run: r,
        best_cost: res.best_cost,
        best_per_iteration: res.best_per_iteration,
        best_x,
        torque: episodes.iter().map(|m| m.mean_abs_leg_torque_nm).sum::<f64>() / n,
        falls: episodes.iter().filter(|m| m.fell).count(),
        simulated_steps: cost.simulated_steps() - before,
    }))
}

/// Runs the comparison in this process. `progress(optimizer, run)` is called as each run
/// starts. Once `stop` (Ctrl-C) or a systemic error of the cost says stop, the run in flight
/// ends after its iteration and nothing more runs: the report is `interrupted`.
pub fn compare_optimizers(
    cost: &TrainingCost,
    optimizers: &[OptimizerKind],
    budget: Budget,
    runs: usize,
    seed: u64,
    progress: &(dyn Fn(OptimizerKind, usize) + Sync),
    stop: &Stop,
) -> Result<ComparisonReport, OptimError> {
    let mut outcomes = Vec::new();
    'all: for &kind in optimizers {
        for r in 0..runs {
            // Ctrl-C between runs starts no new one.
            if stop() {
                break 'all;
            }
            progress(kind, r);
            match optimizer_run(cost, kind, budget, seed, r, stop)? {
                Some(o) => outcomes.push(o),
                None => break 'all,
            }
        }
    }
    summarise(cost.kind.name(), optimizers, budget, runs, seed, &outcomes)
}

/// The comparison from its runs, in any order: statistics per optimiser, in the order of
/// `optimizers`, and the rank-sum test of every pair. With fewer than `runs` runs of every
/// optimiser (a stopped comparison) the report is `interrupted`: it counts the runs it has, and
/// an optimiser without runs is left out.
pub fn summarise(
    controller: &str,
    optimizers: &[OptimizerKind],
    budget: Budget,
    runs: usize,
    seed: u64,
    outcomes: &[RunOutcome],
) -> Result<ComparisonReport, OptimError> {
    let mut summaries = Vec::new();
    for &kind in optimizers {
        let mut mine: Vec<&RunOutcome> = outcomes.iter().filter(|o| o.optimizer == kind).collect();
        if mine.is_empty() {
            continue;
        }
        mine.sort_by_key(|o| o.run);
        let best_costs: Vec<f64> = mine.iter().map(|o| o.best_cost).collect();
        let curves: Vec<Vec<f64>> = mine.iter().map(|o| o.best_per_iteration.clone()).collect();
        summaries.push(OptimizerSummary {
            optimizer: kind.name().to_string(),
            mean: mean(&best_costs),
            median: median(&best_costs),
            std: if best_costs.len() > 1 { std_dev(&best_costs) } else { 0.0 },
            best: best_costs.iter().copied().fold(f64::INFINITY, f64::min),
            worst: best_costs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean_curve: across(&curves, mean),
            median_curve: across(&curves, median),
            best_costs,
            torque_per_run: mine.iter().map(|o| o.torque).collect(),
            falls_per_run: mine.iter().map(|o| o.falls).collect(),
            best_x: mine.iter().map(|o| o.best_x.clone()).collect(),
        });
    }
    let interrupted = outcomes.len() < optimizers.len() * runs;
    let mut rank_sum = Vec::new();
    for (i, a) in summaries.iter().enumerate() {
        for b in &summaries[i + 1..] {
            let t = rank_sum_test(&a.best_costs, &b.best_costs)?;
            rank_sum.push(PairTest {
                a: a.optimizer.clone(),
                b: b.optimizer.clone(),
                median_a: a.median,
                median_b: b.median,
                p_value: t.p_value,
            });
        }
    }
    let best_by_median = paper_best(&summaries).map(|s| s.optimizer.clone()).unwrap_or_default();
    let mut verdict = verdict(&summaries, &rank_sum);
    let versus_cmaes = versus(&summaries, OptimizerKind::Cmaes);
    if interrupted {
        verdict = format!("INTERRUPTED: only the runs completed before the stop are counted. {verdict}");
    }
    Ok(ComparisonReport {
        controller: controller.to_string(),
        population: budget.population,
        iterations: budget.iterations,
        runs,
        seed,
        summaries,
        rank_sum,
        best_by_median,
        verdict,
        versus_cmaes,
        interrupted,
    })
}

/// Runs per optimiser below which no two-sided rank-sum difference reaches p < 0.05 (with 3
/// runs each the smallest p is 0.1; with 4 it is 0.029).
const MIN_RUNS_FOR_SIGNIFICANCE: usize = 4;

/// The paper's optimiser with the lowest median best cost.
fn paper_best(summaries: &[OptimizerSummary]) -> Option<&OptimizerSummary> {
    summaries.iter().filter(|s| s.in_paper()).min_by(|a, b| a.median.total_cmp(&b.median))
}

/// Whether ISMA's is the lower median in `t` (a test with ISMA as `a` or `b`).
fn isma_lower(t: &PairTest) -> bool {
    if t.a == "isma" {
        t.median_a < t.median_b
    } else {
        t.median_b < t.median_a
    }
}

/// " With k run(s) …" when the fewest runs of `summaries` cannot reach p < 0.05, else "".
fn too_few_runs<'a>(summaries: impl IntoIterator<Item = &'a OptimizerSummary>) -> String {
    let fewest = summaries.into_iter().map(|s| s.best_costs.len()).min().unwrap_or(0);
    if fewest < MIN_RUNS_FOR_SIGNIFICANCE {
        format!(" With {fewest} run(s) of an optimiser no difference can reach p < 0.05: run more to decide.")
    } else {
        String::new()
    }
}

/// Whether the paper's claim (ISMA has the lowest cost of its five optimisers) holds here, and
/// how firmly: it "does not hold" only where another of the paper's optimisers is significantly
/// cheaper than ISMA; a lower median alone leaves it "not supported". Optimisers the paper does
/// not compare (CMA-ES) are left out, whatever they reach: the claim is about the paper's rivals.
fn verdict(summaries: &[OptimizerSummary], tests: &[PairTest]) -> String {
    if summaries.is_empty() {
        return "No optimiser run finished: nothing to compare.".into();
    }
    let paper: Vec<&OptimizerSummary> = summaries.iter().filter(|s| s.in_paper()).collect();
    let Some(best) = paper_best(summaries) else {
        return "No run of the paper's five optimisers finished: nothing to decide its claim on.".into();
    };
    let (best, best_name) = (best.optimizer.as_str(), best.optimizer.to_uppercase());
    if !paper.iter().any(|s| s.optimizer == "isma") {
        return format!("ISMA was not run; lowest median best cost of the paper's optimisers: {best_name}.");
    }
    let in_paper = |name: &str| paper.iter().any(|s| s.optimizer == name);
    let vs_isma: Vec<&PairTest> =
        tests.iter().filter(|t| (t.a == "isma" || t.b == "isma") && in_paper(&t.a) && in_paper(&t.b)).collect();
    let significant_wins = vs_isma.iter().filter(|t| isma_lower(t) && t.p_value < 0.05).count();
    let few = too_few_runs(paper.iter().copied());
    let wins = format!("ISMA is significantly lower than {significant_wins} of {} other optimisers", vs_isma.len());
    if best == "isma" {
        return format!("ISMA has the lowest median best cost, as the paper claims; {wins} (rank-sum p < 0.05).{few}");
    }
    let against_best = vs_isma.iter().find(|t| t.a == best || t.b == best).map_or(1.0, |t| t.p_value);
    if against_best < 0.05 {
        format!(
            "The paper's claim does not hold here: {best_name} has a significantly lower median best cost than \
             ISMA (rank-sum p = {against_best:.3}); {wins} at p < 0.05."
        )
    } else {
        format!(
            "The paper's claim is not supported here: {best_name} has the lowest median best cost, ISMA's is not \
             significantly higher (rank-sum p = {against_best:.3}); {wins} at p < 0.05.{few}"
        )
    }
}

/// Where ISMA stands against `other`, an optimiser the paper does not compare: its median best
/// cost and its controllers' median torque against ISMA's, each with the two-sided rank-sum p
/// and which side is significantly lower, whichever it is. `None` without runs of both.
fn versus(summaries: &[OptimizerSummary], other: OptimizerKind) -> Option<String> {
    let isma = summaries.iter().find(|s| s.optimizer == OptimizerKind::Isma.name())?;
    let rival = summaries.iter().find(|s| s.optimizer == other.name())?;
    let name = other.label();
    let standing = |values: fn(&OptimizerSummary) -> &[f64], what: &str, unit: &str| {
        let (a, b) = (median(values(isma)), median(values(rival)));
        let side = match rank_sum_test(values(isma), values(rival)) {
            Ok(t) if t.p_value < 0.05 && a < b => {
                format!("ISMA's is significantly lower (rank-sum p = {:.3})", t.p_value)
            }
            Ok(t) if t.p_value < 0.05 && b < a => {
                format!("ISMA's is significantly higher (rank-sum p = {:.3})", t.p_value)
            }
            Ok(t) => format!("no significant difference (rank-sum p = {:.3})", t.p_value),
            // A NaN torque (a best point that could not be simulated) leaves nothing to test.
            Err(e) => format!("not tested: {e}"),
        };
        format!("median {what} ISMA {a:.4}{unit} against {name} {b:.4}{unit}, {side}")
    };
    Some(format!(
        "ISMA against {name} (not in the paper: a check beside its claim, not part of the verdict): {}; {}; {} and \
         {} runs.{}",
        standing(|s| &s.best_costs, "best cost", ""),
        standing(|s| &s.torque_per_run, "leg torque", " N·m"),
        isma.best_costs.len(),
        rival.best_costs.len(),
        too_few_runs([isma, rival]),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_comparison_with_no_finished_run_says_so() {
        let report =
            summarise("anffopid", &OptimizerKind::ALL, Budget { population: 2, iterations: 2 }, 3, 1, &[]).unwrap();
        assert!(report.interrupted && report.summaries.is_empty());
        assert!(report.verdict.ends_with("No optimiser run finished: nothing to compare."), "{}", report.verdict);
    }

    fn summary(name: &str, costs: &[f64]) -> OptimizerSummary {
        OptimizerSummary {
            optimizer: name.into(),
            mean: mean(costs),
            median: median(costs),
            std: 0.0,
            best: 0.0,
            worst: 0.0,
            mean_curve: Vec::new(),
            median_curve: Vec::new(),
            best_costs: costs.to_vec(),
            torque_per_run: Vec::new(),
            falls_per_run: Vec::new(),
            best_x: Vec::new(),
        }
    }

    fn test(a: &OptimizerSummary, b: &OptimizerSummary) -> PairTest {
        let p_value = rank_sum_test(&a.best_costs, &b.best_costs).unwrap().p_value;
        PairTest { a: a.optimizer.clone(), b: b.optimizer.clone(), median_a: a.median, median_b: b.median, p_value }
    }

    #[test]
    fn the_claim_fails_only_on_a_significant_difference() {
        let isma = summary("isma", &[5.0, 6.0, 7.0, 8.0, 9.0]);
        let clearly = summary("pso", &[1.0, 2.0, 3.0, 4.0, 4.5]);
        let v = verdict(&[isma.clone(), clearly.clone()], &[test(&isma, &clearly)]);
        assert!(v.starts_with("The paper's claim does not hold here: PSO has a significantly lower"), "{v}");
        let barely = summary("ga", &[4.9, 6.1, 6.9, 8.1, 9.1]);
        let v = verdict(&[isma.clone(), barely.clone()], &[test(&isma, &barely)]);
        assert!(v.starts_with("The paper's claim is not supported here: GA has the lowest"), "{v}");
        let (one_a, one_b) = (summary("isma", &[2.0]), summary("sma", &[1.0]));
        let v = verdict(&[one_a.clone(), one_b.clone()], &[test(&one_a, &one_b)]);
        assert!(v.contains("not supported") && v.contains("With 1 run(s)"), "{v}");
    }

    /// Builds the summaries and every pair's test as `summarise` does.
    fn with_tests(summaries: &[OptimizerSummary]) -> Vec<PairTest> {
        let mut tests = Vec::new();
        for (i, a) in summaries.iter().enumerate() {
            tests.extend(summaries[i + 1..].iter().map(|b| test(a, b)));
        }
        tests
    }

    #[test]
    fn cmaes_is_reported_beside_the_claim_and_never_decides_it() {
        let mut isma = summary("isma", &[1.0, 1.1, 1.2, 1.3, 1.4]);
        let sma = summary("sma", &[5.0, 6.0, 7.0, 8.0, 9.0]);
        let mut cmaes = summary("cmaes", &[0.1, 0.2, 0.3, 0.4, 0.5]);
        isma.torque_per_run = vec![0.4; 5];
        cmaes.torque_per_run = vec![0.5, 0.6, 0.7, 0.8, 0.9];
        let all = [isma.clone(), sma.clone(), cmaes.clone()];
        // CMA-ES is far cheaper, yet the paper's claim (among its five) holds.
        let v = verdict(&all, &with_tests(&all));
        assert!(v.starts_with("ISMA has the lowest median best cost, as the paper claims"), "{v}");
        assert!(v.contains("than 1 of 1 other optimisers"), "{v}");
        assert_eq!(paper_best(&all).map(|s| s.optimizer.as_str()), Some("isma"));
        let line = versus(&all, OptimizerKind::Cmaes).unwrap();
        assert!(line.starts_with("ISMA against CMA-ES (not in the paper"), "{line}");
        assert!(
            line.contains("median best cost ISMA 1.2000 against CMA-ES 0.3000, ISMA's is significantly higher"),
            "{line}"
        );
        assert!(
            line.contains("leg torque ISMA 0.4000 N·m against CMA-ES 0.7000 N·m, ISMA's is significantly lower"),
            "{line}"
        );
        assert!(line.contains("5 and 5 runs."), "{line}");
        // Either side, or neither: the line says so.
        let same = summary("cmaes", &[1.05, 1.15, 1.25, 1.35, 1.45]);
        let line = versus(&[isma.clone(), same], OptimizerKind::Cmaes).unwrap();
        assert!(line.contains("no significant difference"), "{line}");
        assert_eq!(versus(&[isma, sma.clone()], OptimizerKind::Cmaes), None);
        assert_eq!(versus(&[sma, cmaes.clone()], OptimizerKind::Cmaes), None);
        let v = verdict(&[cmaes], &[]);
        assert!(v.starts_with("No run of the paper's five optimisers finished"), "{v}");
    }
}
