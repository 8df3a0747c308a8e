//! Link geometry in plain data, and how it becomes Rerun archetypes.

use nalgebra::{Isometry3, Vector3};
use rerun::{Boxes3D, Cylinders3D, Ellipsoids3D, FillMode, Quaternion};

use super::chunks::send_static;
use super::error::Result;
use super::style::Rgba;

/// One visual shape of a link, expressed in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkShape {
    /// Box with `half_extents`, placed at `local` in the link frame.
    Cuboid {
        /// Placement in the link frame.
        local: Isometry3<f64>,
        /// Half sizes along the shape's x, y, z.
        half_extents: Vector3<f64>,
    },
    /// Cylinder along the shape's z axis.
    Cylinder {
        /// Placement in the link frame.
        local: Isometry3<f64>,
        /// Radius.
        radius: f64,
        /// Half of the length along z.
        half_length: f64,
    },
    /// Sphere.
    Sphere {
        /// Placement in the link frame.
        local: Isometry3<f64>,
        /// Radius.
        radius: f64,
    },
}

/// `f64` vector as Rerun's `f32` triple (the viewer is single precision).
pub(crate) fn vec3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Rotation of an isometry as Rerun's quaternion (x, y, z, w).
pub(crate) fn quat(iso: &Isometry3<f64>) -> Quaternion {
    let q = iso.rotation.coords;
    Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32])
}

/// Logs `shape` statically at `path` (a child of the link's transform entity).
pub(crate) fn log_shape(out: &super::outbox::Outbox, path: &str, shape: &LinkShape, color: Rgba) -> Result<()> {
    match shape {
        LinkShape::Cuboid { local, half_extents } => send_static(
            out,
            path,
            &Boxes3D::from_centers_and_half_sizes([vec3(&local.translation.vector)], [vec3(half_extents)])
                .with_quaternions([quat(local)])
                .with_colors([color])
                .with_fill_mode(FillMode::Solid),
        ),
        LinkShape::Cylinder { local, radius, half_length } => send_static(
            out,
            path,
            &Cylinders3D::from_lengths_and_radii([2.0 * *half_length as f32], [*radius as f32])
                .with_centers([vec3(&local.translation.vector)])
                .with_quaternions([quat(local)])
                .with_colors([color])
                .with_fill_mode(FillMode::Solid),
        ),
        LinkShape::Sphere { local, radius } => send_static(
            out,
            path,
            &Ellipsoids3D::from_centers_and_radii([vec3(&local.translation.vector)], [*radius as f32])
                .with_colors([color])
                .with_fill_mode(FillMode::Solid),
        ),
    }
}
