//! Solid terrain boxes, axis-aligned or tilted, and the surface a vertical line meets on them.
use nalgebra::{UnitQuaternion, Vector3};

/// A solid box of the terrain; its upward faces are walkable. Tilted boxes make slopes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerrainBox {
    /// Centre (m, world).
    pub center: Vector3<f64>,
    /// Half sizes (m) along the box's own axes.
    pub half_extents: Vector3<f64>,
    /// Orientation of the box's axes in the world (identity for an axis-aligned box).
    pub rotation: UnitQuaternion<f64>,
}

/// The terrain surface met by a vertical line from above: height and outward unit normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Height (m).
    pub z: f64,
    /// Outward unit normal of the face (world); +z on a level face.
    pub normal: Vector3<f64>,
}

impl TerrainBox {
    /// An axis-aligned box.
    pub fn axis_aligned(center: Vector3<f64>, half_extents: Vector3<f64>) -> Self {
        TerrainBox { center, half_extents, rotation: UnitQuaternion::identity() }
    }

    /// Where the vertical line through (x, y) enters the box from above (boundary included),
    /// by the slab test in the box frame; `None` if the line misses it.
    pub fn surface_at(&self, x: f64, y: f64) -> Option<Surface> {
        let inv = self.rotation.inverse();
        // The line (x, y, −s) for s ∈ ℝ, in the box frame: o + s·d.
        let o = inv * (Vector3::new(x, y, 0.0) - self.center);
        let d = inv * Vector3::new(0.0, 0.0, -1.0);
        let h = self.half_extents;
        let (mut enter, mut leave, mut axis) = (f64::NEG_INFINITY, f64::INFINITY, 2);
        for i in 0..3 {
            if d[i].abs() < 1e-15 {
                if o[i].abs() > h[i] {
                    return None;
                }
                continue;
            }
            let (a, b) = ((-h[i] - o[i]) / d[i], (h[i] - o[i]) / d[i]);
            if a.min(b) > enter {
                enter = a.min(b);
                axis = i;
            }
            leave = leave.min(a.max(b));
        }
        if enter > leave {
            return None;
        }
        let mut n = Vector3::zeros();
        n[axis] = -d[axis].signum();
        Some(Surface { z: -enter, normal: self.rotation * n })
    }

    /// Lowest point (m) of the box's top face: its height on an axis-aligned box.
    pub fn top_z(&self) -> f64 {
        self.top_corners().iter().map(|c| c.z).fold(f64::INFINITY, f64::min)
    }

    /// Corners of the box's top face (its local +z face), world frame, counter-clockwise seen
    /// from above: what the recorder's and the figures' top views outline.
    pub fn top_corners(&self) -> [Vector3<f64>; 4] {
        let h = self.half_extents;
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(sx, sy)| self.center + self.rotation * Vector3::new(sx * h.x, sy * h.y, h.z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_aligned_box_top_and_edges() {
        let b = TerrainBox::axis_aligned(Vector3::new(0.3, 0.0, -0.05), Vector3::new(1.0, 0.5, 0.05));
        let s = b.surface_at(0.2, 0.1).unwrap();
        assert_eq!((s.z, s.normal), (0.0, Vector3::z()));
        assert!(b.surface_at(1.3, 0.5).is_some(), "the boundary is included");
        assert!(b.surface_at(1.3 + 1e-9, 0.0).is_none());
    }

    /// A slab pitched by 10° (rising along +x): height = tan(10°)·(x − x_c) + the top's offset
    /// h_z / cos(10°) above the centre; the normal is (−sin, 0, cos).
    #[test]
    fn tilted_box_surface_is_its_inclined_top() {
        let a = 10f64.to_radians();
        let b = TerrainBox {
            center: Vector3::new(1.0, 0.0, 0.0),
            half_extents: Vector3::new(0.5, 0.3, 0.02),
            rotation: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -a),
        };
        for x in [0.8, 1.0, 1.3] {
            let s = b.surface_at(x, 0.0).unwrap();
            assert!((s.z - (a.tan() * (x - 1.0) + 0.02 / a.cos())).abs() < 1e-12, "{x}: {}", s.z);
            assert!((s.normal - Vector3::new(-a.sin(), 0.0, a.cos())).norm() < 1e-12);
        }
        assert!(b.surface_at(1.0, 0.31).is_none());
        // Past the top face's end the line enters through the end face (normal +x).
        let end = b.surface_at(1.0 + 0.5 * a.cos() + 0.001, 0.0).unwrap();
        assert!((end.normal - b.rotation * Vector3::x()).norm() < 1e-12);
        let c = b.top_corners();
        assert!((c[1].z - c[0].z - 1.0 * a.sin()).abs() < 1e-12);
    }
}
