//! The space the optimisers search: a symmetric box z ∈ [−1, 1]ᵈ mapped onto a controller's
//! parameter box by one logistic map per coordinate, the same map for every controller and every
//! optimiser.
//!
//! Why not search the parameter box itself: SMA's and ISMA's `X = vc·X` branch (eq. 25) shrinks
//! every coordinate toward 0, and the box clamps what falls outside it. With ANFFOPID's gain
//! columns in [0, K_max/G] a negative vc lands exactly on the lower bound, so about half of
//! those agents' gains were exactly zero: the box, not the controller, favoured one update rule
//! (and a gain of exactly zero was over-represented in every population). In z-space the same
//! branch shrinks toward z = 0, the middle of every parameter's range, and |vc·z| ≤ |z| never
//! leaves the box. The logistic keeps the map smooth and invertible, and its ends
//! (z = ±1 ↦ 0.25 % and 99.75 % of the range, σ(±6)) keep any clamp that does happen — PSO's
//! velocity, GA's mutation, SMA's other branch — off the exact bound: no agent sits on a gain of
//! exactly 0 or exactly K_max. A log map was the other candidate; it needs a positive lower
//! bound (a gain floor chosen by hand) and puts the box centre at a geometric mean far below the
//! preset gains, where the logistic centre is the middle of the range (for the leg gains,
//! K_max/2 ≈ the preset).

use super::bounds::ParamBounds;

/// Slope of the logistic at the box edge: z = ±1 maps to σ(±6) = 0.25 % / 99.75 % of the range.
pub const STEEPNESS: f64 = 6.0;

/// The optimisers' search space of one controller: z ∈ [−1, 1]ᵈ ↦ θ in the controller's box.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSpace {
    range: ParamBounds,
}

impl SearchSpace {
    /// The logistic map onto `range` (each coordinate θ = lo + (hi − lo)·σ(6·z)).
    pub fn logistic(range: ParamBounds) -> Self {
        SearchSpace { range }
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.range.len()
    }

    /// True when there are no coordinates.
    pub fn is_empty(&self) -> bool {
        self.range.is_empty()
    }

    /// The box the optimisers search: [−1, 1] in every coordinate.
    pub fn search_box(&self) -> ParamBounds {
        ParamBounds::repeat(&[(-1.0, 1.0)], self.len())
    }

    /// The controller's parameters θ of a point z of the search box.
    ///
    /// # Panics
    /// If `z` has another length than the space (a caller bug: optimisers keep the dimension).
    pub fn params(&self, z: &[f64]) -> Vec<f64> {
        assert_eq!(z.len(), self.len(), "search point of the wrong dimension");
        z.iter()
            .zip(self.range.lower.iter().zip(&self.range.upper))
            .map(|(z, (lo, hi))| lo + (hi - lo) * sigmoid(STEEPNESS * z))
            .collect()
    }
}

fn sigmoid(s: f64) -> f64 {
    1.0 / (1.0 + (-s).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_centre_is_the_range_middle_and_its_edges_stay_off_the_bounds() {
        let s = SearchSpace::logistic(ParamBounds::repeat(&[(0.0, 80.0), (-5.0, 5.0)], 1));
        assert_eq!(s.search_box(), ParamBounds::repeat(&[(-1.0, 1.0)], 2));
        assert_eq!(s.params(&[0.0, 0.0]), vec![40.0, 0.0]);
        // σ(6) = 1/(1 + e⁻⁶) = 0.997527376843365 by hand.
        let edge = s.params(&[1.0, -1.0]);
        assert!((edge[0] - 80.0 * 0.997_527_376_843_365).abs() < 1e-12, "{edge:?}");
        assert!((edge[1] - (-5.0 + 10.0 * (1.0 - 0.997_527_376_843_365))).abs() < 1e-12, "{edge:?}");
        assert!(edge[0] < 80.0 && edge[1] > -5.0);
    }

    #[test]
    fn the_map_is_increasing_in_every_coordinate() {
        let s = SearchSpace::logistic(ParamBounds::repeat(&[(0.5, 1.5)], 1));
        let p: Vec<f64> = (-10..=10).map(|i| s.params(&[i as f64 / 10.0])[0]).collect();
        assert!(p.windows(2).all(|w| w[0] < w[1]), "{p:?}");
    }
}
