//! Logistic map in its fully chaotic regime, the random-number substitute of MCIWO.

/// Added (mod 1) to a collapsed state to leave it: the golden-ratio fraction, which maps each of
/// the collapsing points 0, 1/4, 1/2, 3/4, 1 to a point that is not one of them.
const ESCAPE: f64 = 0.618_033_988_749_894_8;

/// The logistic map `x ← 4x(1 − x)` on (0, 1).
///
/// Its orbits are chaotic with the arcsine invariant density `1/(π√(x(1−x)))`, except those that
/// hit 1/2 (→ 1 → 0, fixed) or 1/4 (→ 3/4, fixed). In floating point such a hit is possible, so a
/// state on one of these points is moved off it by adding the golden-ratio fraction modulo 1.
#[derive(Debug, Clone, PartialEq)]
pub struct LogisticMap {
    x: f64,
}

impl LogisticMap {
    /// A map started at `x0` (reduced into (0, 1) and moved off the collapsing points).
    pub fn new(x0: f64) -> Self {
        LogisticMap { x: escape(x0.rem_euclid(1.0)) }
    }

    /// One step of the map, `4x(1 − x)`.
    pub fn step(x: f64) -> f64 {
        4.0 * x * (1.0 - x)
    }

    /// Advances the map and returns the new state, in (0, 1).
    pub fn next_value(&mut self) -> f64 {
        self.x = escape(Self::step(self.x));
        self.x
    }
}

/// `x` itself if its orbit stays chaotic, else `x + ESCAPE` modulo 1.
fn escape(x: f64) -> f64 {
    let collapsing = !(x > 0.0 && x < 1.0) || x == 0.25 || x == 0.5 || x == 0.75;
    if collapsing {
        (x + ESCAPE).rem_euclid(1.0)
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_matches_the_closed_form() {
        assert!((LogisticMap::step(0.2) - 0.64).abs() < 1e-15);
        assert_eq!(LogisticMap::step(0.5), 1.0);
        let mut map = LogisticMap::new(0.2);
        assert!((map.next_value() - 0.64).abs() < 1e-15);
        assert!((map.next_value() - 4.0 * 0.64 * 0.36).abs() < 1e-15);
    }

    #[test]
    fn collapsing_points_are_left() {
        for x0 in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let mut map = LogisticMap::new(x0);
            for _ in 0..100 {
                let x = map.next_value();
                assert!(x > 0.0 && x < 1.0 && x != 0.75, "start {x0} reached {x}");
            }
        }
        // 0.5 → 1 would collapse to 0: the state is moved instead.
        assert_eq!(LogisticMap::new(0.5), LogisticMap::new(0.5 + ESCAPE));
    }

    #[test]
    fn orbit_follows_the_arcsine_density() {
        let mut map = LogisticMap::new(0.123);
        let n = 200_000;
        let values: Vec<f64> = (0..n).map(|_| map.next_value()).collect();
        let mean = values.iter().sum::<f64>() / n as f64;
        // P(x < 0.1) = (2/π)·asin(√0.1) ≈ 0.2048 under the arcsine law (uniform would give 0.1).
        let below = values.iter().filter(|&&x| x < 0.1).count() as f64 / n as f64;
        let expected = 2.0 / std::f64::consts::PI * 0.1_f64.sqrt().asin();
        assert!((mean - 0.5).abs() < 0.01, "mean {mean}");
        assert!((below - expected).abs() < 0.01, "P(x<0.1) = {below}, expected {expected}");
    }
}
