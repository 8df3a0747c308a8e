//! A straight staircase along +x and the walkable surfaces (treads) it generates.
use super::TerrainBox;
use nalgebra::Vector3;

/// Length (m, along x) of the generated landing before the first riser and of the platform
/// after the last one: long enough for the route's start/end stance and a 0.127 m foot.
pub const LANDING_LENGTH: f64 = 0.5;
/// z (m) of the bottom face of every generated box: boxes are solid, with no gaps under treads.
pub const BOX_BOTTOM_Z: f64 = -0.1;

/// Whether a staircase or a slope rises or descends when walked along +x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StairDirection {
    /// The floor is before the first riser, the top platform after the last.
    Up,
    /// The top platform is before the first riser (the same staircase walked the other way).
    Down,
}

/// A staircase of `count` risers spaced `tread` apart along +x, centred on y = 0.
///
/// Walking along +x one meets surface 0 (landing), then `count − 1` treads, then surface
/// `count` (platform): `count` tread changes in total.
#[derive(Debug, Clone, PartialEq)]
pub struct Stairs {
    /// x (m) of the first riser met along +x.
    pub start_x: f64,
    /// Height (m) of one riser.
    pub rise: f64,
    /// Depth (m) of one tread along x.
    pub tread: f64,
    /// Width (m) of every tread along y.
    pub width: f64,
    /// Number of risers.
    pub count: usize,
    /// Up or down along +x.
    pub direction: StairDirection,
}

/// One walkable surface of a staircase: its index along +x, x-range and top height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tread {
    /// 0 = landing before the first riser, `count` = surface after the last riser.
    pub index: usize,
    /// Lower x bound (m).
    pub x_min: f64,
    /// Upper x bound (m).
    pub x_max: f64,
    /// Top face height (m).
    pub z: f64,
}

impl Tread {
    /// Middle of the tread along x (where the footstep planner puts the feet).
    pub fn x_mid(&self) -> f64 {
        0.5 * (self.x_min + self.x_max)
    }
}

impl Stairs {
    /// Surface `index` (0..=count); `None` beyond the platform.
    pub fn tread(&self, index: usize) -> Option<Tread> {
        if index > self.count {
            return None;
        }
        let riser = |k: usize| self.start_x + k as f64 * self.tread;
        let x_min = if index == 0 { self.start_x - LANDING_LENGTH } else { riser(index - 1) };
        let x_max = if index == self.count { riser(self.count - 1) + LANDING_LENGTH } else { riser(index) };
        let level = match self.direction {
            StairDirection::Up => index,
            StairDirection::Down => self.count - index,
        };
        Some(Tread { index, x_min, x_max, z: level as f64 * self.rise })
    }

    /// The surface under (x, y), `None` outside the staircase's footprint. On a riser's x the
    /// higher surface is returned (a foot there rests on the nose).
    pub fn tread_at(&self, x: f64, y: f64) -> Option<Tread> {
        if y.abs() > 0.5 * self.width {
            return None;
        }
        self.treads().filter(|t| t.x_min <= x && x <= t.x_max).max_by(|a, b| a.z.total_cmp(&b.z))
    }

    /// All surfaces in order along +x.
    pub fn treads(&self) -> impl Iterator<Item = Tread> + '_ {
        (0..=self.count).filter_map(|i| self.tread(i))
    }

    /// One solid box per surface, from [`BOX_BOTTOM_Z`] up to its top face.
    pub fn boxes(&self) -> Vec<TerrainBox> {
        self.treads()
            .map(|t| {
                let half_z = 0.5 * (t.z - BOX_BOTTOM_Z);
                TerrainBox::axis_aligned(
                    Vector3::new(t.x_mid(), 0.0, t.z - half_z),
                    Vector3::new(0.5 * (t.x_max - t.x_min), 0.5 * self.width, half_z),
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stairs(direction: StairDirection) -> Stairs {
        Stairs { start_x: 0.15, rise: 0.03, tread: 0.16, width: 0.6, count: 4, direction }
    }

    #[test]
    fn up_treads_rise_by_one_riser_each() {
        let s = stairs(StairDirection::Up);
        let z: Vec<f64> = s.treads().map(|t| t.z).collect();
        assert_eq!(z.len(), 5);
        for (i, zi) in z.iter().enumerate() {
            assert!((zi - 0.03 * i as f64).abs() < 1e-12);
        }
        let t2 = s.tread_at(0.40, 0.1).unwrap();
        assert_eq!(t2.index, 2);
        assert!((t2.x_min - 0.31).abs() < 1e-12 && (t2.x_max - 0.47).abs() < 1e-12);
    }

    #[test]
    fn down_is_mirrored_and_riser_returns_higher() {
        let s = stairs(StairDirection::Down);
        assert!((s.tread(0).unwrap().z - 0.12).abs() < 1e-12);
        assert_eq!(s.tread(4).unwrap().z, 0.0);
        assert_eq!(s.tread_at(0.31, 0.0).unwrap().index, 1);
        assert!(s.tread_at(0.3, 0.31).is_none());
    }

    #[test]
    fn boxes_are_solid_to_the_bottom() {
        for b in stairs(StairDirection::Up).boxes() {
            assert!((b.center.z - b.half_extents.z - BOX_BOTTOM_Z).abs() < 1e-12);
        }
    }
}
