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

/// An incline of `angle` over a horizontal `length` along +x, centred on y = 0, with a
/// [`LANDING_LENGTH`] flat landing before it and a platform after it.
///
/// `Up`: the landing is at z = 0 and the platform at `rise()`; `Down` is the same slope walked
/// the other way (the landing on top). The incline's surface meets both flat surfaces exactly
/// at x = `start_x` and `start_x + length`.
#[derive(Debug, Clone, PartialEq)]
pub struct Slope {
    /// x (m) where the incline begins.
    pub start_x: f64,
    /// Horizontal length (m) of the incline.
    pub length: f64,
    /// Inclination (rad, > 0).
    pub angle: f64,
    /// Width (m) along y of the incline and the landings.
    pub width: f64,
    /// Up or down along +x.
    pub direction: StairDirection,
}

impl Slope {
    /// Height difference (m) between the landings: `length · tan(angle)`.
    pub fn rise(&self) -> f64 {
        self.length * self.angle.tan()
    }

    /// Heights (m) of the landing before and the platform after the incline.
    pub fn landing_heights(&self) -> (f64, f64) {
        match self.direction {
            StairDirection::Up => (0.0, self.rise()),
            StairDirection::Down => (self.rise(), 0.0),
        }
    }

    /// Signed gradient dz/dx of the incline along +x.
    pub fn gradient(&self) -> f64 {
        let (z0, z1) = self.landing_heights();
        (z1 - z0) / self.length
    }

    /// The landing, the tilted slab and the platform.
    pub fn boxes(&self) -> Vec<TerrainBox> {
        let (z0, z1) = self.landing_heights();
        let end_x = self.start_x + self.length;
        let flat = |x_min: f64, x_max: f64, z: f64| {
            let half_z = 0.5 * (z - BOX_BOTTOM_Z);
            TerrainBox::axis_aligned(
                Vector3::new(0.5 * (x_min + x_max), 0.0, z - half_z),
                Vector3::new(0.5 * (x_max - x_min), 0.5 * self.width, half_z),
            )
        };
        // Rotating +x about y by −atan(gradient) makes it climb with the gradient.
        let pitch = -self.gradient().atan();
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch);
        let top_mid = Vector3::new(self.start_x + 0.5 * self.length, 0.0, 0.5 * (z0 + z1));
        let slab = TerrainBox {
            center: top_mid - rotation * Vector3::new(0.0, 0.0, 0.5 * SLAB_THICKNESS),
            half_extents: Vector3::new(0.5 * self.length / pitch.cos(), 0.5 * self.width, 0.5 * SLAB_THICKNESS),
            rotation,
        };
        vec![flat(self.start_x - LANDING_LENGTH, self.start_x, z0), slab, flat(end_x, end_x + LANDING_LENGTH, z1)]
    }
}

#[cfg(test)]
mod tests {
    use super::super::Terrain;
    use super::*;

    fn terrain(direction: StairDirection) -> Terrain {
        let slope = Slope { start_x: 0.2, length: 0.6, angle: 5f64.to_radians(), width: 0.6, direction };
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
}
