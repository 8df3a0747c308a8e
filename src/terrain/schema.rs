//! The TOML schema of a terrain file and its validation into a [`Terrain`].
use super::patches::{Patches, MAX_PATCHES, MAX_PATCH_HEIGHT};
use super::slope::{Slope, MAX_SLOPE_DEG};
use super::stairs::{StairDirection, Stairs};
use super::{Route, Terrain, TerrainBox, TerrainError};
use crate::shown::Shown;
use nalgebra::{Vector2, Vector3};
use serde::Deserialize;

/// Top level of a terrain TOML file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TerrainToml {
    name: String,
    friction: f64,
    #[serde(default)]
    boxes: Vec<BoxToml>,
    stairs: Option<StairsToml>,
    slope: Option<SlopeToml>,
    patches: Option<PatchesToml>,
    route: RouteToml,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxToml {
    center: [f64; 3],
    size: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StairsToml {
    start_x: f64,
    rise: f64,
    tread: f64,
    width: f64,
    count: i64,
    direction: StairDirection,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SlopeToml {
    start_x: f64,
    length: f64,
    #[serde(default)]
    transition: f64,
    angle_deg: f64,
    width: f64,
    direction: StairDirection,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PatchesToml {
    /// Any TOML value, so that a float or a string gets an error naming the field.
    seed: toml::Value,
    size: f64,
    height: [f64; 2],
    extent_x: [f64; 2],
    extent_y: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RouteToml {
    start: [f64; 2],
    end: [f64; 2],
}

/// Largest coordinate or size accepted (m): a terrain is a lab floor, and the limit keeps
/// footstep and preview tables of absurd routes from exhausting memory.
pub const MAX_EXTENT_M: f64 = 1000.0;
/// Longest route accepted (m): 2000 footsteps, a gait plan of a few hundred MB at most.
pub const MAX_ROUTE_M: f64 = 100.0;
/// Most stair steps accepted.
pub const MAX_STEPS: i64 = 1000;

fn finite(field: &str, values: &[f64]) -> Result<(), TerrainError> {
    if !values.iter().all(|v| v.is_finite()) {
        return Err(TerrainError::invalid(field, "must be finite"));
    }
    match values.iter().all(|v| v.abs() <= MAX_EXTENT_M) {
        true => Ok(()),
        false => Err(TerrainError::invalid(field, format!("must be within ±{MAX_EXTENT_M} m"))),
    }
}

fn positive(field: &str, value: f64) -> Result<(), TerrainError> {
    finite(field, &[value])?;
    match value > 0.0 {
        true => Ok(()),
        false => Err(TerrainError::invalid(field, format!("must be > 0, got {}", Shown(value)))),
    }
}

/// A finite `[min, max]` pair with min < max (`strict`) or min ≤ max.
fn interval(field: &str, [lo, hi]: [f64; 2], strict: bool) -> Result<(), TerrainError> {
    finite(field, &[lo, hi])?;
    match lo < hi || (!strict && lo == hi) {
        true => Ok(()),
        false => Err(TerrainError::invalid(
            field,
            format!("must be [min, max] with min {} max, got [{lo}, {hi}]", if strict { "<" } else { "≤" }),
        )),
    }
}

impl TerrainToml {
    /// Every length multiplied by `scale` (angles, friction and counts unchanged) but the stair
    /// rises, multiplied by `rise_scale`, then each stair tread brought into `treads`
    /// (shortest, longest): a terrain sized for a robot `scale` times the shipped biped's leg
    /// length (see [`Terrain::sized_from_toml_str`]).
    pub(super) fn sized(mut self, scale: f64, rise_scale: f64, treads: (f64, f64)) -> TerrainToml {
        let all = |v: &mut [f64]| v.iter_mut().for_each(|x| *x *= scale);
        for b in &mut self.boxes {
            all(&mut b.center);
            all(&mut b.size);
        }
        all(&mut self.route.start);
        all(&mut self.route.end);
        if let Some(st) = &mut self.stairs {
            st.start_x *= scale;
            st.rise *= rise_scale;
            st.width *= scale;
            let tread = (st.tread * scale).min(treads.1).max(treads.0);
            // The route's end keeps its distance past the stairs' last riser.
            let count = st.count.max(0) as f64;
            self.route.end[0] += (count - 1.0).max(0.0) * (tread - st.tread * scale);
            st.tread = tread;
            // The generated landing is LANDING_LENGTH long whatever the scale (the slope's too,
            // below): the route starts and ends at least a shortest tread (longer than the foot)
            // onto the landing and the platform.
            let on_landing = st.start_x - super::LANDING_LENGTH + treads.0;
            self.route.start[0] = self.route.start[0].max(on_landing);
            let last_riser = st.start_x + (count - 1.0).max(0.0) * tread;
            let on_platform = last_riser + super::LANDING_LENGTH - treads.0;
            self.route.end[0] = self.route.end[0].min(on_platform);
        }
        if let Some(sl) = &mut self.slope {
            sl.start_x *= scale;
            sl.length *= scale;
            sl.transition *= scale;
            sl.width *= scale;
            let on_landing = sl.start_x - super::LANDING_LENGTH + treads.0;
            self.route.start[0] = self.route.start[0].max(on_landing);
            let on_platform = sl.start_x + 2.0 * sl.transition + sl.length + super::LANDING_LENGTH - treads.0;
            self.route.end[0] = self.route.end[0].min(on_platform);
        }
        if let Some(p) = &mut self.patches {
            p.size *= scale;
            all(&mut p.height);
            all(&mut p.extent_x);
            all(&mut p.extent_y);
        }
        self
    }

    /// Checks every field and builds the terrain (generated boxes appended after explicit ones).
    pub(super) fn validate(self) -> Result<Terrain, TerrainError> {
        crate::writable::check_name(&self.name).map_err(|reason| TerrainError::invalid("name", reason))?;
        // A coefficient, not a length: its own message, the lengths' bound.
        if !(self.friction.is_finite() && self.friction > 0.0 && self.friction <= MAX_EXTENT_M) {
            let reason = format!("must be a coefficient in (0, {MAX_EXTENT_M}], got {}", Shown(self.friction));
            return Err(TerrainError::invalid("friction", reason));
        }
        let mut boxes = Vec::with_capacity(self.boxes.len());
        for (i, b) in self.boxes.iter().enumerate() {
            finite(&format!("boxes[{i}].center"), &b.center)?;
            for (axis, s) in b.size.iter().enumerate() {
                positive(&format!("boxes[{i}].size[{axis}]"), *s)?;
            }
            boxes.push(TerrainBox::axis_aligned(Vector3::from(b.center), Vector3::from(b.size) * 0.5));
        }
        let kinds = [self.stairs.is_some(), self.slope.is_some(), self.patches.is_some()];
        if kinds.iter().filter(|&&k| k).count() > 1 {
            return Err(TerrainError::invalid("stairs/slope/patches", "at most one generated kind per terrain"));
        }
        let stairs = self.stairs.map(StairsToml::validate).transpose()?;
        let slope = self.slope.map(SlopeToml::validate).transpose()?;
        let patches = self.patches.map(PatchesToml::validate).transpose()?;
        boxes.extend(stairs.iter().flat_map(Stairs::boxes));
        boxes.extend(slope.iter().flat_map(Slope::boxes));
        boxes.extend(patches.iter().flat_map(Patches::boxes));
        finite("route.start", &self.route.start)?;
        finite("route.end", &self.route.end)?;
        let route = Route { start: Vector2::from(self.route.start), end: Vector2::from(self.route.end) };
        if route.length() <= 0.0 {
            return Err(TerrainError::invalid("route", "start and end must differ"));
        }
        if route.length() > MAX_ROUTE_M {
            return Err(TerrainError::invalid(
                "route",
                format!("is {:.0} m long, at most {MAX_ROUTE_M} m", route.length()),
            ));
        }
        Ok(Terrain { name: self.name, friction: self.friction, boxes, stairs, slope, patches, route })
    }
}

impl StairsToml {
    fn validate(self) -> Result<Stairs, TerrainError> {
        finite("stairs.start_x", &[self.start_x])?;
        positive("stairs.rise", self.rise)?;
        positive("stairs.tread", self.tread)?;
        positive("stairs.width", self.width)?;
        if !(1..=MAX_STEPS).contains(&self.count) {
            return Err(TerrainError::invalid("stairs.count", format!("must be 1 to {MAX_STEPS}, got {}", self.count)));
        }
        Ok(Stairs {
            start_x: self.start_x,
            rise: self.rise,
            tread: self.tread,
            width: self.width,
            count: self.count as usize,
            direction: self.direction,
        })
    }
}

impl SlopeToml {
    fn validate(self) -> Result<Slope, TerrainError> {
        finite("slope.start_x", &[self.start_x])?;
        positive("slope.length", self.length)?;
        positive("slope.width", self.width)?;
        finite("slope.transition", &[self.transition])?;
        if self.transition < 0.0 {
            return Err(TerrainError::invalid(
                "slope.transition",
                format!("must be ≥ 0, got {}", Shown(self.transition)),
            ));
        }
        let a = self.angle_deg;
        if !(a.is_finite() && a > 0.0 && a <= MAX_SLOPE_DEG) {
            let reason =
                format!("must be in (0, {MAX_SLOPE_DEG}] degrees (use `direction` for down), got {}", Shown(a));
            return Err(TerrainError::invalid("slope.angle_deg", reason));
        }
        let slope = Slope {
            start_x: self.start_x,
            length: self.length,
            transition: self.transition,
            angle: a.to_radians(),
            width: self.width,
            direction: self.direction,
        };
        finite("slope.length", &[slope.rise()])?;
        Ok(slope)
    }
}

impl PatchesToml {
    fn validate(self) -> Result<Patches, TerrainError> {
        let seed = match &self.seed {
            toml::Value::Integer(s) if *s >= 0 => *s as u64,
            other => {
                let reason = format!("must be a non-negative integer, got {other}");
                return Err(TerrainError::invalid("patches.seed", reason));
            }
        };
        positive("patches.size", self.size)?;
        if self.size < 0.01 {
            return Err(TerrainError::invalid("patches.size", format!("must be ≥ 0.01 m, got {}", Shown(self.size))));
        }
        interval("patches.height", self.height, false)?;
        if self.height.iter().any(|h| h.abs() > MAX_PATCH_HEIGHT) {
            let reason = format!("must be within ±{MAX_PATCH_HEIGHT} m (larger steps are stairs)");
            return Err(TerrainError::invalid("patches.height", reason));
        }
        interval("patches.extent_x", self.extent_x, true)?;
        interval("patches.extent_y", self.extent_y, true)?;
        let patches = Patches {
            seed,
            size: self.size,
            height_min: self.height[0],
            height_max: self.height[1],
            extent_x: self.extent_x,
            extent_y: self.extent_y,
        };
        let (nx, ny) = patches.counts();
        if nx.saturating_mul(ny) > MAX_PATCHES {
            let reason = format!("{nx} × {ny} patches, at most {MAX_PATCHES}: make them larger or the extent smaller");
            return Err(TerrainError::invalid("patches.size", reason));
        }
        Ok(patches)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::err;

    const SLOPE: &str = r#"
name = "s"
friction = 0.8
[slope]
start_x = 0.2
length = 0.6
angle_deg = 5.0
width = 0.6
direction = "up"
[route]
start = [0.0, 0.0]
end = [1.0, 0.0]
"#;

    const PATCHES: &str = r#"
name = "p"
friction = 0.8
[patches]
seed = 7
size = 0.08
height = [0.0, 0.004]
extent_x = [-0.3, 1.0]
extent_y = [-0.2, 0.2]
[route]
start = [0.0, 0.0]
end = [0.6, 0.0]
"#;

    #[test]
    fn slope_fields_are_checked_and_named() {
        assert!(super::super::Terrain::from_toml_str(SLOPE).is_ok());
        for bad in ["angle_deg = 0.0", "angle_deg = -5.0", "angle_deg = 50.0", "angle_deg = nan", "angle_deg = inf"] {
            let e = err(&SLOPE.replace("angle_deg = 5.0", bad));
            assert!(e.contains("slope.angle_deg") && !e.contains('\n'), "{bad}: {e}");
        }
        assert!(err(&SLOPE.replace("length = 0.6", "length = -1.0")).contains("slope.length"));
        assert!(err(&SLOPE.replace("width = 0.6", "width = 0.0")).contains("slope.width"));
        assert!(err(&SLOPE.replace("width = 0.6", "width = 0.6\ntransition = -0.1")).contains("slope.transition"));
        assert!(err(&SLOPE.replace("start_x = 0.2", "start_x = 1e9")).contains("slope.start_x"));
        assert!(err(&SLOPE.replace("direction = \"up\"", "direction = \"sideways\"")).contains("sideways"));
    }

    #[test]
    fn patch_fields_are_checked_and_named() {
        assert_eq!(super::super::Terrain::from_toml_str(PATCHES).unwrap().boxes.len(), 17 * 5);
        let cases = [
            ("seed = 7", "seed = 7.5", "patches.seed"),
            ("seed = 7", "seed = -1", "patches.seed"),
            ("seed = 7", "seed = \"x\"", "patches.seed"),
            ("size = 0.08", "size = 0.0", "patches.size"),
            ("size = 0.08", "size = 0.001", "patches.size"),
            ("size = 0.08", "size = nan", "patches.size"),
            ("height = [0.0, 0.004]", "height = [0.0, 0.5]", "patches.height"),
            ("height = [0.0, 0.004]", "height = [0.004, 0.0]", "patches.height"),
            ("height = [0.0, 0.004]", "height = [nan, 0.0]", "patches.height"),
            ("extent_x = [-0.3, 1.0]", "extent_x = [1.0, -0.3]", "patches.extent_x"),
            ("extent_y = [-0.2, 0.2]", "extent_y = [-0.2, inf]", "patches.extent_y"),
        ];
        for (from, to, field) in cases {
            let e = err(&PATCHES.replace(from, to));
            assert!(e.contains(field) && !e.contains('\n'), "{to}: {e}");
        }
        let many = PATCHES.replace("size = 0.08", "size = 0.01").replace("[-0.2, 0.2]", "[-5.0, 5.0]");
        assert!(err(&many).contains("at most 10000"));
        let both = format!(
            "{PATCHES}\n[slope]\nstart_x = 0.2\nlength = 0.6\nangle_deg = 5.0\nwidth = 0.6\ndirection = \"up\"\n"
        );
        assert!(err(&both).contains("at most one"));
    }
}
