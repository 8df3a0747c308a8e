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

fn finite(field: &str, values: &[f64]) -> Result<(), TerrainError> {
    match values.iter().all(|v| v.is_finite()) {
        true => Ok(()),
        false => Err(TerrainError::invalid(field, "must be finite")),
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
            boxes.push(TerrainBox {
                center: Vector3::from(b.center),
                half_extents: Vector3::from(b.size) * 0.5,
            });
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
        Ok(Terrain { name: self.name, friction: self.friction, boxes, stairs, route })
    }
}

impl StairsToml {
    fn validate(self) -> Result<Stairs, TerrainError> {
        finite("stairs.start_x", &[self.start_x])?;
        positive("stairs.rise", self.rise)?;
        positive("stairs.tread", self.tread)?;
        positive("stairs.width", self.width)?;
        if self.count < 1 {
            return Err(TerrainError::invalid("stairs.count", format!("must be >= 1, got {}", self.count)));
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
