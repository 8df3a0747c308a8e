use nalgebra::{Isometry3, Vector3};

/// A collision primitive, centred at the origin of its [`CollisionShape::placement`].
///
/// Axes follow parry3d so a shape maps one-to-one onto `parry3d_f64::shape`: a cylinder's axis
/// is the **local y axis** of its placement (the loader turns URDF's z-axis cylinders by 90°
/// about x to get there).
#[derive(Clone, Copy, Debug, PartialEq)]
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
}

/// A collision shape rigidly attached to a link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionShape {
    /// The primitive.
    pub shape: Shape,
    /// Placement of the shape in the link frame.
    pub placement: Isometry3<f64>,
}
