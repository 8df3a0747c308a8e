use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use super::mesh::{Hull, TriMesh};

/// A collision primitive, centred at the origin of its [`CollisionShape::placement`].
///
/// Axes follow parry3d so a shape maps one-to-one onto `parry3d_f64::shape`: a cylinder's axis
/// is the **local y axis** of its placement (the loader turns URDF's z-axis cylinders by 90°
/// about x to get there).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box with the given half side lengths (m).
    Cuboid {
        /// Half extents along the local x, y, z axes.
        half_extents: Vector3<f64>,
    },
    /// A solid cylinder along the local y axis.
    Cylinder {
        /// Half of the length along the axis (m).
        half_height: f64,
        /// Radius (m).
        radius: f64,
    },
    /// A ball.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// The convex hull of a collision mesh (vertices in the placement's frame).
    ConvexHull {
        /// The hull, shared by every clone of the model.
        hull: Arc<Hull>,
    },
}

/// A collision shape rigidly attached to a link.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionShape {
    /// The primitive.
    pub shape: Shape,
    /// Placement of the shape in the link frame.
    pub placement: Isometry3<f64>,
}

/// What a link looks like: one URDF `<visual>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// A primitive (same axis conventions as [`Shape`]) or a mesh.
    pub geometry: VisualGeometry,
    /// Placement in the link frame.
    pub placement: Isometry3<f64>,
    /// Linear RGBA colour: the URDF material's, else the mesh file's, else none.
    pub color: Option<[f32; 4]>,
}

/// The geometry of a [`Visual`].
#[derive(Clone, Debug, PartialEq)]
pub enum VisualGeometry {
    /// A box, cylinder or sphere.
    Primitive(Shape),
    /// A triangle mesh (the URDF scale applied), shared by every clone of the model.
    Mesh(Arc<TriMesh>),
}
