//! The TOML schema of a terrain file and its validation into a [`Terrain`].
use super::stairs::{StairDirection, Stairs};
use super::{Route, Terrain, TerrainBox, TerrainError};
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
        false => Err(TerrainError::invalid(field, format!("must be > 0, got {value}"))),
    }
}

impl TerrainToml {
    /// Checks every field and builds the terrain (stair boxes appended after explicit boxes).
    pub(super) fn validate(self) -> Result<Terrain, TerrainError> {
        positive("friction", self.friction)?;
        let mut boxes = Vec::with_capacity(self.boxes.len());
        for (i, b) in self.boxes.iter().enumerate() {
            finite(&format!("boxes[{i}].center"), &b.center)?;
            for (axis, s) in b.size.iter().enumerate() {
                positive(&format!("boxes[{i}].size[{axis}]"), *s)?;
            }
            boxes.push(TerrainBox { center: Vector3::from(b.center), half_extents: Vector3::from(b.size) * 0.5 });
        }
        let stairs = self.stairs.map(StairsToml::validate).transpose()?;
        if let Some(s) = &stairs {
            boxes.extend(s.boxes());
        }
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
        Ok(Terrain { name: self.name, friction: self.friction, boxes, stairs, route })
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
