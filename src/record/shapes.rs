//! Link geometry in plain data, and how it becomes Rerun archetypes.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};
use rerun::{Boxes3D, Cylinders3D, Ellipsoids3D, FillMode, Mesh3D, Quaternion};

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
    /// Triangle mesh (a URDF visual mesh, or a collision hull).
    Mesh {
        /// Placement in the link frame.
        local: Isometry3<f64>,
        /// The triangles, ready for the viewer.
        mesh: Arc<ViewerMesh>,
        /// Its own colour (the URDF material's), else the controller's.
        color: Option<Rgba>,
    },
}

/// A triangle mesh in the viewer's single precision, with smooth vertex normals.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewerMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Area-weighted vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl ViewerMesh {
    /// The mesh of `vertices` and `triangles` (indices checked by the loader).
    pub fn new(vertices: &[Point3<f64>], triangles: &[[u32; 3]]) -> Self {
        let mut normals = vec![Vector3::zeros(); vertices.len()];
        for t in triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            // The cross product's length is twice the area: larger faces weigh more.
            let n = (b - a).cross(&(c - a));
            for &i in t {
                normals[i as usize] += n;
            }
        }
        let unit = |n: &Vector3<f64>| n.try_normalize(1e-300).unwrap_or_else(Vector3::z);
        ViewerMesh {
            positions: vertices.iter().map(|p| vec3(&p.coords)).collect(),
            normals: normals.iter().map(|n| vec3(&unit(n))).collect(),
            triangles: triangles.to_vec(),
        }
    }
}

/// A linear RGBA colour in [0, 1] as the viewer's bytes.
pub fn rgba(c: [f32; 4]) -> Rgba {
    c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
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
        LinkShape::Mesh { local, mesh, color: own } => {
            // Vertices are placed by the caller's `local` here, so the link's transform entity
            // stays the only moving part.
            let at = local.cast::<f32>();
            let place = |p: &[f32; 3]| {
                let q = at * Point3::from(*p);
                [q.x, q.y, q.z]
            };
            let turn = |n: &[f32; 3]| {
                let v = at.rotation * Vector3::from(*n);
                [v.x, v.y, v.z]
            };
            send_static(
                out,
                path,
                &Mesh3D::new(mesh.positions.iter().map(place))
                    .with_vertex_normals(mesh.normals.iter().map(turn))
                    .with_triangle_indices(mesh.triangles.iter().copied())
                    .with_albedo_factor(own.unwrap_or(color)),
            )
        }
    }
}
