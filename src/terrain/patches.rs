//! An uneven floor: square patches of random height, generated deterministically from a seed.
use super::stairs::BOX_BOTTOM_Z;
use super::TerrainBox;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};

/// Largest |patch height| accepted (m): a floor's unevenness, not a step (stairs are a terrain
/// kind of their own). The planner has its own, smaller limit on what a sole may bridge.
pub const MAX_PATCH_HEIGHT: f64 = 0.05;
/// Most patches accepted: every patch is a contact box the feet are tested against each step.
pub const MAX_PATCHES: usize = 10_000;

/// A grid of `size` × `size` patches tiling `[x_min, x_max] × [y_min, y_max]` (the last row
/// and column cut to fit), each a solid box whose top height is drawn uniformly from
/// `[height_min, height_max]` by Xoshiro256++ seeded with `seed`, patch by patch along x,
/// then y. The same seed gives the same floor on every machine.
#[derive(Debug, Clone, PartialEq)]
pub struct Patches {
    /// Seed of the heights.
    pub seed: u64,
    /// Side (m) of a square patch.
    pub size: f64,
    /// Lowest patch top (m).
    pub height_min: f64,
    /// Highest patch top (m).
    pub height_max: f64,
    /// Extent along x (m): `[min, max]`.
    pub extent_x: [f64; 2],
    /// Extent along y (m): `[min, max]`.
    pub extent_y: [f64; 2],
}

impl Patches {
    /// Number of patches along x and y.
    pub fn counts(&self) -> (usize, usize) {
        let n = |[lo, hi]: [f64; 2]| ((hi - lo) / self.size - 1e-9).ceil().max(1.0) as usize;
        (n(self.extent_x), n(self.extent_y))
    }

    /// The patch boxes, from [`BOX_BOTTOM_Z`] up to their random tops.
    pub fn boxes(&self) -> Vec<TerrainBox> {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(self.seed);
        let (nx, ny) = self.counts();
        let edges =
            |[lo, hi]: [f64; 2], i: usize| (lo + i as f64 * self.size, (lo + (i + 1) as f64 * self.size).min(hi));
        let mut boxes = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            let (y0, y1) = edges(self.extent_y, j);
            for i in 0..nx {
                let (x0, x1) = edges(self.extent_x, i);
                let z = rng.random_range(self.height_min..=self.height_max);
                let half_z = 0.5 * (z - BOX_BOTTOM_Z);
                boxes.push(TerrainBox::axis_aligned(
                    Vector3::new(0.5 * (x0 + x1), 0.5 * (y0 + y1), z - half_z),
                    Vector3::new(0.5 * (x1 - x0), 0.5 * (y1 - y0), half_z),
                ));
            }
        }
        boxes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn patches(seed: u64) -> Patches {
        Patches { seed, size: 0.1, height_min: -0.004, height_max: 0.006, extent_x: [0.0, 1.05], extent_y: [-0.2, 0.2] }
    }

    #[test]
    fn tiles_the_extent_with_seeded_heights_in_range() {
        let p = patches(3);
        assert_eq!(p.counts(), (11, 4));
        let boxes = p.boxes();
        assert_eq!(boxes.len(), 44);
        assert_eq!(boxes, p.boxes(), "same seed, same floor");
        assert_ne!(boxes, patches(4).boxes());
        let tops: Vec<f64> = boxes.iter().map(|b| b.center.z + b.half_extents.z).collect();
        assert!(tops.iter().all(|&z| (-0.004..=0.006).contains(&z)));
        // Not all equal: the floor is uneven.
        assert!(
            tops.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - tops.iter().cloned().fold(1.0, f64::min) > 0.005
        );
        let last = boxes[10];
        assert!((last.center.x + last.half_extents.x - 1.05).abs() < 1e-12, "last column cut to the extent");
        assert!((last.center.z - last.half_extents.z - BOX_BOTTOM_Z).abs() < 1e-12);
    }
}
