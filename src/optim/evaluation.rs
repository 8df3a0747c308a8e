//! Batch evaluation and bookkeeping shared by every optimiser.

use rayon::prelude::*;

use super::{Budget, Objective, Progress, RunResult, Stop};

/// Maps a non-finite cost (NaN, ±inf) to `+inf` so that it never wins a comparison.
pub(crate) fn sanitize(cost: f64) -> f64 {
    if cost.is_finite() {
        cost
    } else {
        f64::INFINITY
    }
}

/// Evaluates an optimiser's batches and records the best point, the best-so-far cost per
/// iteration and every cost, so that no algorithm can get this bookkeeping wrong on its own.
pub(crate) struct Tracker<'a> {
    objective: &'a Objective<'a>,
    progress: Option<&'a Progress<'a>>,
    stop: &'a Stop<'a>,
    stopped: bool,
    best_x: Vec<f64>,
    best_cost: f64,
    best_per_iteration: Vec<f64>,
    evaluations: Vec<f64>,
}

/// Most entries [`Tracker::new`] reserves up front in a record: a run stopped early (Ctrl-C,
/// a failing objective) never fills a large budget's record, and growing by doubling past this
/// costs nothing next to the evaluations that fill it.
const RESERVE: usize = 1 << 16;

impl<'a> Tracker<'a> {
    /// An empty record for `budget`, reserving at most [`RESERVE`] entries of each list (the
    /// budget need not have been validated: the product cannot overflow here).
    pub(crate) fn new(
        objective: &'a Objective<'a>,
        progress: Option<&'a Progress<'a>>,
        budget: Budget,
        stop: &'a Stop<'a>,
    ) -> Self {
        Tracker {
            objective,
            progress,
            stop,
            stopped: false,
            best_x: Vec::new(),
            best_cost: f64::INFINITY,
            best_per_iteration: Vec::with_capacity(budget.iterations.min(RESERVE)),
            evaluations: Vec::with_capacity(budget.population.saturating_mul(budget.iterations).min(RESERVE)),
        }
    }

    /// Evaluates one iteration's points in parallel (order preserved) and returns their
    /// sanitised costs. The first strictly better point in batch order becomes the best, which
    /// keeps the choice among equal costs independent of the thread count.
    pub(crate) fn evaluate(&mut self, points: &[Vec<f64>]) -> Vec<f64> {
        let objective = self.objective;
        let costs: Vec<f64> = points.par_iter().map(|x| sanitize(objective(x))).collect();
        for (x, &cost) in points.iter().zip(&costs) {
            // An empty best_x means nothing was evaluated yet: even an infinite cost is a best.
            if cost < self.best_cost || self.best_x.is_empty() {
                self.best_cost = cost;
                self.best_x.clone_from(x);
            }
        }
        self.evaluations.extend_from_slice(&costs);
        let iteration = self.best_per_iteration.len();
        self.best_per_iteration.push(self.best_cost);
        if let Some(progress) = self.progress {
            progress(iteration, self.best_cost);
        }
        costs
    }

    /// Whether the run must end before its next batch: asks the stop predicate (never before
    /// the first batch, so a stopped run still has a best point); once true, stays true.
    pub(crate) fn stopped(&mut self) -> bool {
        self.stopped = self.stopped || (!self.best_x.is_empty() && (self.stop)());
        self.stopped
    }

    /// The best point evaluated so far (empty before the first batch).
    pub(crate) fn best_x(&self) -> &[f64] {
        &self.best_x
    }

    /// The best cost evaluated so far (`+inf` before the first batch).
    pub(crate) fn best_cost(&self) -> f64 {
        self.best_cost
    }

    /// The finished record.
    pub(crate) fn finish(self) -> RunResult {
        RunResult {
            best_x: self.best_x,
            best_cost: self.best_cost,
            best_per_iteration: self.best_per_iteration,
            evaluations: self.evaluations,
            stopped: self.stopped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_costs_become_infinite_and_never_win() {
        let objective = |x: &[f64]| if x[0] < 0.0 { f64::NAN } else { x[0] };
        let mut tracker = Tracker::new(&objective, None, Budget { population: 3, iterations: 1 }, &|| false);
        let costs = tracker.evaluate(&[vec![-1.0], vec![2.0], vec![1.0]]);
        assert_eq!(costs, vec![f64::INFINITY, 2.0, 1.0]);
        assert_eq!(tracker.best_cost(), 1.0);
        assert_eq!(tracker.best_x(), &[1.0]);
    }

    #[test]
    fn a_huge_budget_reserves_a_bounded_record() {
        // 3037000500² overflows usize; 99999999999 × 1 would be 800 GB reserved up front.
        let objective = |x: &[f64]| x[0];
        for (population, iterations) in [(3_037_000_500, 3_037_000_500), (99_999_999_999, 1), (1, 99_999_999_999)] {
            let mut tracker = Tracker::new(&objective, None, Budget { population, iterations }, &|| false);
            assert!(tracker.evaluations.capacity() <= RESERVE && tracker.best_per_iteration.capacity() <= RESERVE);
            tracker.evaluate(&[vec![1.0]]);
            assert_eq!(tracker.finish().evaluations, vec![1.0]);
        }
    }

    #[test]
    fn all_infinite_batch_still_has_a_best_point() {
        let objective = |_: &[f64]| f64::INFINITY;
        let mut tracker = Tracker::new(&objective, None, Budget { population: 2, iterations: 1 }, &|| false);
        tracker.evaluate(&[vec![5.0], vec![6.0]]);
        assert_eq!(tracker.best_x(), &[5.0]);
    }
}
