//! 2D convex polygons: hull, containment and signed distance (the ZMP balance margin).
use nalgebra::Vector2;

fn cross(o: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Convex hull by Andrew's monotone chain: counter-clockwise, no repeated or collinear
/// vertices. Fewer than three distinct points give the distinct points (a point or segment).
pub fn convex_hull(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    convex_hull_of(points.to_vec())
}

/// [`convex_hull`] of points the caller gives away (sorted in place, both chains built in the
/// returned vector rather than in two of their own).
pub fn convex_hull_of(mut p: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    let mut hull = Vec::with_capacity(2 * p.len());
    convex_hull_into(&mut p, &mut hull);
    hull
}

/// [`convex_hull`] of `points` (sorted and deduplicated in place) written into `hull`, whose
/// previous content is dropped and whose storage is reused: the ZMP margin takes a hull every
/// simulation step, and two allocations a step were 1 % of it.
pub fn convex_hull_into(points: &mut Vec<Vector2<f64>>, hull: &mut Vec<Vector2<f64>>) {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    hull.clear();
    if points.len() < 3 {
        hull.extend_from_slice(points);
        return;
    }
    monotone_chain(hull, points.iter());
    monotone_chain(hull, points.iter().rev());
}

/// One half of Andrew's hull over sorted points, appended to `hull` without its last point (the
/// other half's first); the points already in `hull` (the other half) are left alone.
fn monotone_chain<'a>(hull: &mut Vec<Vector2<f64>>, sorted: impl Iterator<Item = &'a Vector2<f64>>) {
    let start = hull.len();
    for &q in sorted {
        while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
            hull.pop();
        }
        hull.push(q);
    }
    hull.pop();
}

/// Distance from `p` to the segment [a, b].
fn segment_distance(p: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let ab = b - a;
    let t = if ab.norm_squared() > 0.0 { ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * t)).norm()
}

/// Whether `p` is inside or on the counter-clockwise convex polygon `poly`.
pub fn contains(poly: &[Vector2<f64>], p: Vector2<f64>) -> bool {
    poly.len() >= 3 && (0..poly.len()).all(|i| cross(poly[i], poly[(i + 1) % poly.len()], p) >= 0.0)
}

/// Signed distance from `p` to the boundary of the counter-clockwise convex polygon `poly`:
/// positive inside, negative outside (the ZMP stability margin). −∞ for an empty polygon.
pub fn signed_distance(poly: &[Vector2<f64>], p: Vector2<f64>) -> f64 {
    let n = poly.len();
    let d = (0..n).map(|i| segment_distance(p, poly[i], poly[(i + 1) % n])).fold(f64::INFINITY, f64::min);
    match (n, contains(poly, p)) {
        (0, _) => f64::NEG_INFINITY,
        (_, true) => d,
        _ => -d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn hull_of_square_with_inner_and_collinear_points() {
        let pts = [v(1.0, 1.0), v(0.0, 0.0), v(0.5, 0.5), v(1.0, 0.0), v(0.0, 1.0), v(0.5, 0.0), v(0.0, 0.0)];
        assert_eq!(convex_hull(&pts), vec![v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)]);
        assert_eq!(convex_hull(&[v(1.0, 2.0), v(1.0, 2.0)]), vec![v(1.0, 2.0)]);
    }

    #[test]
    fn signed_distance_hand_values() {
        let sq = convex_hull(&[v(0.0, 0.0), v(2.0, 0.0), v(2.0, 1.0), v(0.0, 1.0)]);
        assert!((signed_distance(&sq, v(1.0, 0.5)) - 0.5).abs() < 1e-15);
        assert!((signed_distance(&sq, v(1.8, 0.5)) - 0.2).abs() < 1e-15);
        assert!((signed_distance(&sq, v(3.0, 0.5)) + 1.0).abs() < 1e-15);
        assert!((signed_distance(&sq, v(3.0, 2.0)) + 2f64.sqrt()).abs() < 1e-15);
        assert!(contains(&sq, v(2.0, 1.0)) && !contains(&sq, v(2.0, 1.0 + 1e-12)));
        assert_eq!(signed_distance(&[], v(0.0, 0.0)), f64::NEG_INFINITY);
    }
}
