//! The immutable multibody model (links, joints, inertias, collision shapes, limits) and the
//! mutable [`Data`] workspace the algorithms write into.
//!
//! # Tree and ordering rule
//! Links are numbered depth-first from the root, visiting the joints below a link in the order
//! the URDF lists them; fixed joints are merged away (the child's inertia and shapes join the
//! parent). Every non-root link is moved by exactly one actuated (revolute or continuous)
//! joint, and joints are numbered in the same depth-first order, so joint `j` always moves link
//! `j + 1`, and a parent always has a smaller index than its children. `assets/biped.urdf`
//! lists its joints so that this order is the one of the crate docs (left leg, right leg, left arm,
//! right arm).

mod data;
mod error;
pub mod mesh;
pub mod resolve;
mod shape;
mod urdf;

pub use data::Data;
pub use error::ModelError;
pub use mesh::{Hull, TriMesh};
pub use resolve::PackageSearch;
pub use shape::{CollisionShape, Shape, Visual, VisualGeometry};

use nalgebra::{DVector, Unit, Vector3};
use std::path::{Path, PathBuf};

use crate::spatial::{CoordinateAxis, Inertia, Se3};

/// Number of configuration (`q`) coordinates of the free-flyer base: position + quaternion.
pub const BASE_NQ: usize = 7;
/// Number of velocity (`v`) coordinates of the free-flyer base: linear + angular.
pub const BASE_NV: usize = 6;

/// Options that are not in the URDF.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelOptions {
    /// Reflected rotor inertia added to every actuated joint's mass-matrix diagonal (kg·m²).
    /// Default 0.011: XM430 rotor ≈ 9e-8 kg·m² × gear ratio 353.5².
    pub armature: f64,
    /// Whether the root link is a free-flying base (6 DOF) or welded to the world at the
    /// origin.
    pub floating_base: bool,
    /// Where `package://` files are looked up (besides the folders above the URDF).
    pub packages: PackageSearch,
    /// Whether a link without `<collision>` elements collides with its `<visual>` geometry
    /// (meshes as their convex hulls), for URDFs that give only visuals (`--visual-collision`;
    /// example-robot-data's Alexander). Off by default: a URDF's collision geometry is what its
    /// authors chose to collide, and a link without any is meant not to.
    pub visual_collision: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self { armature: 0.011, floating_base: true, packages: PackageSearch::default(), visual_collision: false }
    }
}

/// A rigid link (after fixed-joint merging).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// URDF name.
    pub name: String,
    /// Parent link, `None` for the root.
    pub parent: Option<usize>,
    /// Placement of the joint frame (= this link's frame at zero joint angle) in the parent
    /// link frame; identity for the root.
    pub placement: Se3,
    /// Spatial inertia in the link frame.
    pub inertia: Inertia,
    /// Collision shapes in the link frame.
    pub shapes: Vec<CollisionShape>,
    /// Visual geometry in the link frame (empty when the URDF gives none).
    pub visuals: Vec<Visual>,
}

/// Position, effort and velocity limits of an actuated joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad), `-inf` for continuous joints.
    pub lower: f64,
    /// Upper position limit (rad), `+inf` for continuous joints.
    pub upper: f64,
    /// Maximum absolute torque (N·m).
    pub effort: f64,
    /// Maximum absolute rate (rad/s).
    pub velocity: f64,
}

/// An actuated one-DOF revolute joint; joint `j` moves link `j + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// URDF name.
    pub name: String,
    /// Rotation axis in the child link frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits from the URDF `<limit>`.
    pub limits: JointLimits,
    /// Viscous damping coefficient (N·m·s/rad) from `<dynamics damping>`.
    pub damping: f64,
    /// Reflected rotor inertia (kg·m²) from [`ModelOptions::armature`].
    pub armature: f64,
}

/// The immutable robot model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// URDF robot name.
    pub name: String,
    /// Links in depth-first order, root first.
    pub links: Vec<Link>,
    /// Actuated joints; `joints[j]` moves `links[j + 1]`.
    pub joints: Vec<Joint>,
    /// Gravity acceleration in the world frame (m/s²), default `(0, 0, −9.81)`.
    pub gravity: Vector3<f64>,
    floating_base: bool,
    /// Per joint, what the algorithms' sparse products may assume (found once, at loading).
    pub(crate) frames: Vec<JointFrame>,
    /// Every file the URDF referred to, as (reference as written, file found), in URDF order.
    pub files: Vec<(String, PathBuf)>,
    /// URDF links that are not model links, as (name, why): fixed children merged into their
    /// parent, or a massless `world` link dropped above a floating base.
    pub merged: Vec<(String, String)>,
    /// The user's joint map (`--joint-map`), applied wherever the robot map is found
    /// ([`crate::robot::RobotMap::find`]); part of the robot as the URDF is.
    pub joint_map: Option<crate::robot::JointMapFile>,
}

/// What the algorithms may assume of joint `j` and its placement `links[j + 1].placement`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointFrame {
    /// The joint's axis, when it is a coordinate axis and the placement does not rotate: then
    /// the joint's motion subspace is a unit vector and every rotation in the parent has the
    /// zeros of a rotation about that axis.
    pub sparse: Option<CoordinateAxis>,
    /// The placement does not translate (the joint's axis passes through the parent's joint
    /// origin, as the hip's and ankle's axes do).
    pub at_origin: bool,
}

impl JointFrame {
    /// The frame of `joint` placed at `placement` in its parent.
    pub(crate) fn of(joint: &Joint, placement: &Se3) -> Self {
        let turns_only = placement.rotation == nalgebra::Matrix3::identity();
        JointFrame {
            sparse: CoordinateAxis::of(&joint.axis).filter(|_| turns_only),
            at_origin: placement.translation == Vector3::zeros(),
        }
    }
}

impl Model {
    /// Loads a model from a URDF file; its mesh files are looked up from its folder (see
    /// [`resolve`]). xacro and SDF files are refused: they need a tool of their own first.
    pub fn from_urdf_file(path: impl AsRef<Path>, options: &ModelOptions) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let origin = format!("`{}`", path.display());
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("xacro")) {
            return Err(ModelError::Unsupported {
                origin,
                what: "a xacro file: expand it first (`xacro FILE.xacro > FILE.urdf`, ROS's xacro package)".to_owned(),
            });
        }
        let text =
            std::fs::read_to_string(path).map_err(|source| ModelError::Read { path: path.to_path_buf(), source })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        urdf::parse(&text, &origin, &dir, options)
    }

    /// Loads a model from URDF text (errors name the source `<string>`; relative file
    /// references are relative to the current folder).
    pub fn from_urdf_str(urdf: &str, options: &ModelOptions) -> Result<Model, ModelError> {
        urdf::parse(urdf, "<string>", Path::new("."), options)
    }

    /// The same model under another gravity vector (e.g. zero for free-flight tests).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Model {
        self.gravity = gravity;
        self
    }

    /// Whether the root is a free-flying base.
    pub fn is_floating_base(&self) -> bool {
        self.floating_base
    }

    /// Number of `q` coordinates: 7 (base) + joints, or joints alone for a fixed base.
    pub fn nq(&self) -> usize {
        self.base_nq() + self.joints.len()
    }

    /// Number of `v` coordinates: 6 (base) + joints, or joints alone for a fixed base.
    pub fn nv(&self) -> usize {
        self.base_nv() + self.joints.len()
    }

    /// Number of actuated joints.
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    /// Number of links.
    pub fn nlinks(&self) -> usize {
        self.links.len()
    }

    /// Index of joint 0's coordinate in `q` (7 with a floating base, else 0).
    pub fn base_nq(&self) -> usize {
        if self.floating_base {
            BASE_NQ
        } else {
            0
        }
    }

    /// Index of joint 0's coordinate in `v` (6 with a floating base, else 0).
    pub fn base_nv(&self) -> usize {
        if self.floating_base {
            BASE_NV
        } else {
            0
        }
    }

    /// Actuated joint names in index order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Index of the actuated joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the link called `name` (links merged by fixed joints are not found).
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The links whose principal moments of inertia (ascending) break the triangle inequality
    /// ([`crate::spatial::Inertia::satisfies_triangle_inequality`]): no rigid body has them, but
    /// they are positive definite, so the dynamics are well defined. Such a model is loaded as
    /// written, as Pinocchio loads it (Romeo's right shoulder has 0.00066, 0.00068 and
    /// 0.0066 kg·m²), and the commands say so in a warning; MuJoCo refuses them unless told to
    /// replace the moments by their mean (`balanceinertia`), which changes the robot.
    pub fn impossible_inertias(&self) -> Vec<(&str, [f64; 3])> {
        let moving = usize::from(!self.floating_base);
        self.links
            .iter()
            .skip(moving)
            .filter(|l| !l.inertia.satisfies_triangle_inequality())
            .map(|l| (l.name.as_str(), l.inertia.principal_moments().into()))
            .collect()
    }

    /// Sum of all link masses (kg).
    pub fn total_mass(&self) -> f64 {
        self.links.iter().map(|l| l.inertia.mass).sum()
    }

    /// The neutral configuration: base at the origin with identity orientation, all joint
    /// angles zero.
    pub fn neutral_configuration(&self) -> DVector<f64> {
        let mut q = DVector::zeros(self.nq());
        if self.floating_base {
            q[6] = 1.0; // quaternion w (stored x, y, z, w)
        }
        q
    }
}
