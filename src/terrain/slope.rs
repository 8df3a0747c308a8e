//! A straight incline along +x between two flat landings: a tilted slab on solid boxes.
use super::stairs::{StairDirection, BOX_BOTTOM_Z, LANDING_LENGTH};
use super::TerrainBox;
use nalgebra::{UnitQuaternion, Vector3};

/// Steepest slope accepted (degrees). Far beyond what the biped walks (the planner refuses
/// what its legs cannot reach); the bound only keeps the generated geometry sane.
pub const MAX_SLOPE_DEG: f64 = 45.0;
/// Thickness (m, normal to the incline) of the tilted slab that carries the incline's surface.
/// Only its top face is walked on; the landings' solid boxes fill in under its ends.
pub const SLAB_THICKNESS: f64 = 0.05;

/// An incline along +x, centred on y = 0, with a [`LANDING_LENGTH`] flat landing before it and
/// a platform after it: `transition` (m, horizontal) at half the gradient, `length` at the full
/// gradient tan(`angle`), `transition` at half the gradient again.
///
/// Why the transitions (like a ramp's): a sole straddling an edge between two faces rests on
/// one face and overhangs the other by up to half its length, a gap of overhang × the change
/// of gradient. Halving the change halves the gap (≈ 1.7 mm at 5°), which the loaded contact's
/// own sink nearly closes; with the full 5° change at once the overhanging toe of the stance
/// foot at the top of a descent rocked the sole about the edge and yawed the robot.
///
/// `Up`: the landing is at z = 0 and the platform at `rise()`; `Down` is the same slope walked
/// the other way (the landing on top). The faces meet exactly at their shared edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Slope {
    /// x (m) where the incline (its first transition) begins.
    pub start_x: f64,
    /// Horizontal length (m) of the full-gradient part.
    pub length: f64,
    /// Horizontal length (m) of each half-gradient transition (0 for none).
    pub transition: f64,
    /// Inclination (rad, > 0) of the full-gradient part.
    pub angle: f64,
    /// Width (m) along y of the incline and the landings.
    pub width: f64,
    /// Up or down along +x.
    pub direction: StairDirection,
}

impl Slope {
    /// Height difference (m) between the landings: `(length + transition) · tan(angle)`.
    pub fn rise(&self) -> f64 {
        (self.length + self.transition) * self.angle.tan()
    }

    /// The surface along +x as a polyline of (x, z) vertices: landing start, the edges between
    /// faces, platform end. Consecutive vertices bound one face.
    pub fn profile(&self) -> Vec<(f64, f64)> {
        let g = self.angle.tan();
        let (t, l) = (self.transition, self.length);
        let mut xs = vec![self.start_x - LANDING_LENGTH, self.start_x];
        let mut rises = vec![0.0, 0.0];
        if t > 0.0 {
            xs.push(self.start_x + t);
            rises.push(0.5 * g * t);
        }
        xs.push(self.start_x + t + l);
        rises.push(0.5 * g * t + g * l);
        if t > 0.0 {
            xs.push(self.start_x + 2.0 * t + l);
            rises.push(self.rise());
        }
        xs.push(self.start_x + 2.0 * t + l + LANDING_LENGTH);
        rises.push(self.rise());
        let z = |r: f64| match self.direction {
            StairDirection::Up => r,
            StairDirection::Down => self.rise() - r,
        };
        xs.into_iter().zip(rises).map(|(x, r)| (x, z(r))).collect()
    }

    /// Solid boxes for the landing and the platform (down to [`BOX_BOTTOM_Z`]) and a tilted
    /// slab of [`SLAB_THICKNESS`] under every inclined face.
    pub fn boxes(&self) -> Vec<TerrainBox> {
        let profile = self.profile();
        let last = profile.len() - 2;
        profile
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let ((x0, z0), (x1, z1)) = (w[0], w[1]);
                let mid = Vector3::new(0.5 * (x0 + x1), 0.0, 0.5 * (z0 + z1));
                if i == 0 || i == last {
                    let half_z = 0.5 * (z0 - BOX_BOTTOM_Z);
                    return TerrainBox::axis_aligned(
                        Vector3::new(mid.x, 0.0, z0 - half_z),
                        Vector3::new(0.5 * (x1 - x0), 0.5 * self.width, half_z),
                    );
                }
                // Rotating +x about y by −atan(gradient) makes it climb with the face.
                let pitch = -((z1 - z0) / (x1 - x0)).atan();
                let rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch);
                TerrainBox {
                    center: mid - rotation * Vector3::new(0.0, 0.0, 0.5 * SLAB_THICKNESS),
                    half_extents: Vector3::new(0.5 * (x1 - x0) / pitch.cos(), 0.5 * self.width, 0.5 * SLAB_THICKNESS),
                    rotation,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::Terrain;
    use super::*;

    fn terrain(direction: StairDirection) -> Terrain {
        let slope =
            Slope { start_x: 0.2, length: 0.6, transition: 0.0, angle: 5f64.to_radians(), width: 0.6, direction };
        let boxes = slope.boxes();
        let route = super::super::Route { start: [0.0, 0.0].into(), end: [1.0, 0.0].into() };
        Terrain { name: "s".into(), friction: 0.8, boxes, stairs: None, slope: Some(slope), patches: None, route }
    }

    /// Heights along the route: flat, then linear with tan 5° (hand value 0.6·tan 5° =
    /// 0.052493 m at the top), then flat; the normal tilts on the incline only.
    #[test]
    fn up_and_down_profiles() {
        let rise = 0.6 * 5f64.to_radians().tan();
        assert!((rise - 0.052493).abs() < 1e-6);
        let up = terrain(StairDirection::Up);
        for (x, z) in [(0.0, 0.0), (0.2, 0.0), (0.35, 0.15 * rise / 0.6), (0.8, rise), (1.0, rise)] {
            assert!((up.height_at(x, 0.1) - z).abs() < 1e-12, "up at {x}: {} vs {z}", up.height_at(x, 0.1));
        }
        assert_eq!(up.surface_at(0.1, 0.0).unwrap().normal, Vector3::z());
        let n = up.surface_at(0.5, 0.0).unwrap().normal;
        assert!((n.x + 5f64.to_radians().sin()).abs() < 1e-12, "{n}");
        let down = terrain(StairDirection::Down);
        for (x, z) in [(0.0, rise), (0.5, 0.5 * rise), (0.9, 0.0)] {
            assert!((down.height_at(x, 0.0) - z).abs() < 1e-12, "down at {x}");
        }
        assert!(down.surface_at(0.5, 0.0).unwrap().normal.x > 0.0);
    }

    /// With transitions: half the gradient over each, hand values for 5°, 0.3 m + 2 × 0.15 m:
    /// rise 0.45·tan 5° = 0.039370 m; at the end of the first transition 0.075·tan 5°.
    #[test]
    fn transitions_halve_the_gradient_at_the_edges() {
        let g = 5f64.to_radians().tan();
        let slope = Slope {
            start_x: 0.2,
            length: 0.3,
            transition: 0.15,
            angle: 5f64.to_radians(),
            width: 0.6,
            direction: StairDirection::Up,
        };
        assert!((slope.rise() - 0.039370).abs() < 1e-6);
        let t = Terrain { boxes: slope.boxes(), slope: Some(slope), ..terrain(StairDirection::Up) };
        assert_eq!(t.boxes.len(), 5);
        for (x, z) in
            [(0.2, 0.0), (0.275, 0.5 * g * 0.075), (0.35, 0.075 * g), (0.5, 0.075 * g + 0.15 * g), (0.8, 0.45 * g)]
        {
            assert!((t.height_at(x, 0.0) - z).abs() < 1e-12, "at {x}: {} vs {z}", t.height_at(x, 0.0));
        }
        let n = t.surface_at(0.3, 0.0).unwrap().normal;
        assert!((-n.x / n.z - 0.5 * g).abs() < 1e-12);
    }
}
