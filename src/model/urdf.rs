//! URDF → [`Model`] conversion (tree building, fixed-joint merging, validation).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use std::cell::RefCell;
use std::collections::HashMap;
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::mesh::{self, TriMesh};
use super::{
    CollisionShape, Joint, JointFrame, JointLimits, Link, Model, ModelError, ModelOptions, Shape, Visual,
    VisualGeometry,
};
use crate::spatial::{Inertia, Se3};

/// Parses URDF text; `origin` names the source in error messages, `dir` is the folder that
/// relative file references start from.
pub(super) fn parse(text: &str, origin: &str, dir: &Path, options: &ModelOptions) -> Result<Model, ModelError> {
    let head = text.trim_start();
    if head.contains("<sdf") && !head.contains("<robot") {
        return Err(ModelError::Unsupported {
            origin: origin.to_owned(),
            what: "an SDF file (only URDF is read; `gz sdf -p` converts the other way only)".to_owned(),
        });
    }
    let text = without_empty_textures(text);
    let robot = urdf_rs::read_from_string(&text)
        .map_err(|e| ModelError::Malformed { origin: origin.to_owned(), message: e.to_string() })?;
    Builder { robot: &robot, origin, dir, options, meshes: RefCell::default() }.build()
}

/// `text` without `<texture/>` elements that name no file (iCub's URDFs have 28): they carry
/// nothing, and urdf-rs refuses them for their missing `filename`.
fn without_empty_textures(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.contains("<texture") {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("<texture") {
        out.push_str(&rest[..at]);
        let tail = &rest[at..];
        match tail.find('>') {
            Some(end) if tail[..end].ends_with('/') && !tail[..end].contains("filename") => rest = &tail[end + 1..],
            _ => {
                out.push_str("<texture");
                rest = &tail["<texture".len()..];
            }
        }
    }
    out.push_str(rest);
    std::borrow::Cow::Owned(out)
}

/// How a URDF link reached in the depth-first walk attaches to the model.
enum Attach {
    /// The root link.
    Root,
    /// Rigidly part of model link `link`, at `placement` in that link's frame (fixed joints).
    Merge { link: usize, placement: Se3 },
    /// Starts a new model link below `parent`, moved by `joint`.
    NewLink { parent: usize, placement: Se3, joint: Joint },
}

struct Builder<'a> {
    robot: &'a urdf_rs::Robot,
    origin: &'a str,
    dir: &'a Path,
    options: &'a ModelOptions,
    /// Meshes loaded so far by (reference, scale bits): visual and collision often share one,
    /// and the files in URDF order for [`Model::files`].
    meshes: RefCell<(LoadedMeshes, Vec<(String, PathBuf)>)>,
}

/// Meshes by (reference, scale bits).
type LoadedMeshes = HashMap<(String, [u64; 3]), Arc<TriMesh>>;

impl Builder<'_> {
    fn build(&self) -> Result<Model, ModelError> {
        let robot = self.robot;
        // urdf-rs reads "nan" and "inf" as numbers: refuse them before they reach the model.
        self.check_numbers()?;
        let mut index = HashMap::new();
        for (i, link) in robot.links.iter().enumerate() {
            if index.insert(link.name.as_str(), i).is_some() {
                return Err(self.not_a_tree(format!("link `{}` is defined twice", link.name)));
            }
        }
        // Joints below each URDF link in file order, and each link's parent joint.
        let mut children = vec![Vec::new(); robot.links.len()];
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            let lookup = |name: &str| {
                index
                    .get(name)
                    .copied()
                    .ok_or_else(|| self.not_a_tree(format!("joint `{}` refers to unknown link `{name}`", joint.name)))
            };
            let (parent, child) = (lookup(&joint.parent.link)?, lookup(&joint.child.link)?);
            if let Some(other) = parent_joint[child].replace(j) {
                return Err(self.not_a_tree(format!(
                    "link `{}` is the child of both `{}` and `{}`",
                    joint.child.link, robot.joints[other].name, joint.name
                )));
            }
            children[parent].push(j);
        }
        let roots: Vec<usize> = (0..robot.links.len()).filter(|&i| parent_joint[i].is_none()).collect();
        let [mut root] = roots[..] else {
            let names: Vec<&str> = roots.iter().map(|&i| robot.links[i].name.as_str()).collect();
            return Err(self.not_a_tree(format!("expected exactly one root link, found {names:?}")));
        };
        self.check_mimics()?;
        // ROS habit: a massless `world` link welded above the base. A floating base starts
        // below it (Pinocchio does the same with a free-flyer root joint).
        let (mut merged, mut visited) = (Vec::new(), 0);
        let top = &robot.links[root];
        if let ([j], true) = (&children[root][..], self.options.floating_base) {
            let joint = &robot.joints[*j];
            let empty = top.inertial.mass.value == 0.0 && top.collision.is_empty() && top.visual.is_empty();
            if empty && joint.joint_type == urdf_rs::JointType::Fixed {
                merged.push((top.name.clone(), "massless link above the floating base, dropped".to_owned()));
                root = index[joint.child.link.as_str()];
                visited += 1;
            }
        }

        let mut links: Vec<Link> = Vec::new();
        let mut joints = Vec::new();
        // Depth-first walk with an explicit stack (no recursion limit on deep URDFs); the
        // order in which entries are popped is the model's link and joint order.
        let mut stack = vec![(root, Attach::Root)];
        while let Some((urdf_link, attach)) = stack.pop() {
            visited += 1;
            let source = &robot.links[urdf_link];
            let (link, placement) = match attach {
                Attach::Merge { link, placement } => {
                    merged.push((source.name.clone(), format!("fixed to `{}`, merged into it", links[link].name)));
                    (link, placement)
                }
                Attach::Root => (push_link(&mut links, source, None, Se3::identity()), Se3::identity()),
                Attach::NewLink { parent, placement, joint } => {
                    joints.push(joint);
                    (push_link(&mut links, source, Some(parent), placement), Se3::identity())
                }
            };
            self.merge_link(&mut links[link], source, &placement)?;
            // Reversed so that the first listed joint is popped first.
            for &j in children[urdf_link].iter().rev() {
                let joint = &robot.joints[j];
                let offset = placement * pose_to_se3(&joint.origin);
                let attach = match self.actuated_joint(joint)? {
                    None => Attach::Merge { link, placement: offset },
                    Some(joint) => Attach::NewLink { parent: link, placement: offset, joint },
                };
                stack.push((index[joint.child.link.as_str()], attach));
            }
        }
        if visited != robot.links.len() {
            return Err(self.not_a_tree(format!(
                "{} link(s) are not reachable from the root `{}` (cycle?)",
                robot.links.len() - visited,
                robot.links[root].name
            )));
        }
        // A welded root never moves, so it may be massless (e.g. a `world` link). Below the
        // root a link with no mass at all (an empty `<link/>` between two joints, as URDFs spell
        // a two- or three-axis joint: example-robot-data's human model) is allowed when the
        // joints have armature: its joint's mass-matrix diagonal is the armature plus the
        // bodies below, as Pinocchio loads it. A floating root must carry the robot's mass.
        let moving = usize::from(!self.options.floating_base);
        for (i, link) in links.iter().enumerate().skip(moving) {
            let massless = i > 0 && self.options.armature > 0.0 && link.inertia.is_massless();
            if !link.inertia.is_massive_body() && !massless {
                return Err(ModelError::InvalidInertia {
                    origin: self.origin.to_owned(),
                    link: link.name.clone(),
                    mass: link.inertia.mass,
                });
            }
        }
        let frames = joints.iter().zip(&links[1..]).map(|(j, l)| JointFrame::of(j, &l.placement)).collect();
        let files = std::mem::take(&mut self.meshes.borrow_mut().1);
        Ok(Model {
            name: robot.name.clone(),
            frames,
            links,
            joints,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            floating_base: self.options.floating_base,
            files,
            merged,
            joint_map: None,
        })
    }

    /// Every number the model is built from is finite (origins, masses, inertias, axes,
    /// limits, damping), effort and velocity limits are non-negative, and a revolute joint's
    /// lower limit is at most its upper one. Visuals are not checked: the model ignores them.
    fn check_numbers(&self) -> Result<(), ModelError> {
        for link in &self.robot.links {
            let item = || format!("link `{}`", link.name);
            let (inertial, i) = (&link.inertial, &link.inertial.inertia);
            self.check(item, "<inertial><origin xyz>", &inertial.origin.xyz.0)?;
            self.check(item, "<inertial><origin rpy>", &inertial.origin.rpy.0)?;
            self.check(item, "<mass value>", &[inertial.mass.value])?;
            self.check(item, "<inertia>", &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz])?;
            for c in &link.collision {
                self.check(item, "<collision><origin xyz>", &c.origin.xyz.0)?;
                self.check(item, "<collision><origin rpy>", &c.origin.rpy.0)?;
            }
        }
        for joint in &self.robot.joints {
            let item = || format!("joint `{}`", joint.name);
            self.check(item, "<origin xyz>", &joint.origin.xyz.0)?;
            self.check(item, "<origin rpy>", &joint.origin.rpy.0)?;
            self.check(item, "<axis xyz>", &joint.axis.xyz.0)?;
            let limit = &joint.limit;
            self.check(item, "<limit lower>", &[limit.lower])?;
            self.check(item, "<limit upper>", &[limit.upper])?;
            // Magnitudes: a negative one would make the torque clamp's interval empty.
            let magnitude = |x: f64| x.is_finite() && x >= 0.0;
            if !magnitude(limit.effort) {
                return Err(self.invalid(item(), "<limit effort>", &[limit.effort], "finite and non-negative"));
            }
            if !magnitude(limit.velocity) {
                return Err(self.invalid(item(), "<limit velocity>", &[limit.velocity], "finite and non-negative"));
            }
            if let Some(d) = &joint.dynamics {
                self.check(item, "<dynamics damping>", &[d.damping])?;
                self.check(item, "<dynamics friction>", &[d.friction])?;
            }
            // Only a revolute joint uses its position limits (a continuous one has none).
            if joint.joint_type == urdf_rs::JointType::Revolute && limit.lower > limit.upper {
                return Err(ModelError::ReversedLimits {
                    origin: self.origin.to_owned(),
                    joint: joint.name.clone(),
                    lower: limit.lower,
                    upper: limit.upper,
                });
            }
        }
        Ok(())
    }

    /// An error naming `item()` and `field` unless every one of `values` is finite.
    fn check(&self, item: impl Fn() -> String, field: &'static str, values: &[f64]) -> Result<(), ModelError> {
        match values.iter().all(|v| v.is_finite()) {
            true => Ok(()),
            false => Err(self.invalid(item(), field, values, "finite")),
        }
    }

    fn invalid(&self, item: String, field: &'static str, values: &[f64], requirement: &'static str) -> ModelError {
        ModelError::InvalidNumber { origin: self.origin.to_owned(), item, field, values: values.to_vec(), requirement }
    }

    /// A `mimic` on a fixed joint changes nothing and is ignored; one on a moving joint is
    /// refused (the model has no coupled joints), and so is one naming an unknown joint.
    fn check_mimics(&self) -> Result<(), ModelError> {
        for joint in &self.robot.joints {
            let Some(mimic) = &joint.mimic else { continue };
            if !self.robot.joints.iter().any(|j| j.name == mimic.joint) {
                return Err(ModelError::Unsupported {
                    origin: self.origin.to_owned(),
                    what: format!("joint `{}` mimics unknown joint `{}`", joint.name, mimic.joint),
                });
            }
            if joint.joint_type != urdf_rs::JointType::Fixed {
                return Err(ModelError::Unsupported {
                    origin: self.origin.to_owned(),
                    what: format!(
                        "joint `{}` mimics `{}`: coupled joints are not modelled (make it fixed, or a joint of its own)",
                        joint.name, mimic.joint
                    ),
                });
            }
        }
        Ok(())
    }

    /// The mesh `filename` names, scaled, loaded once per (file, scale).
    fn mesh(
        &self,
        link: &str,
        filename: &str,
        scale: Option<&urdf_rs::Vec3>,
    ) -> Result<(Arc<TriMesh>, PathBuf), ModelError> {
        let scale = scale.map_or([1.0; 3], |s| s.0);
        let path = self.options.packages.resolve(filename, self.dir).map_err(|source| ModelError::Resolve {
            origin: self.origin.to_owned(),
            link: link.to_owned(),
            source,
        })?;
        let key = (filename.to_owned(), scale.map(f64::to_bits));
        if let Some(found) = self.meshes.borrow().0.get(&key) {
            return Ok((found.clone(), path));
        }
        let loaded = Arc::new(mesh::load(&path, scale).map_err(|source| self.mesh_error(link, source))?);
        let mut meshes = self.meshes.borrow_mut();
        meshes.0.insert(key, loaded.clone());
        if !meshes.1.iter().any(|(f, _)| f == filename) {
            meshes.1.push((filename.to_owned(), path.clone()));
        }
        Ok((loaded, path))
    }

    fn mesh_error(&self, link: &str, source: mesh::MeshError) -> ModelError {
        ModelError::Mesh { origin: self.origin.to_owned(), link: link.to_owned(), source }
    }

    /// A `<visual>` of `link` placed at `iso` in the model link's frame.
    fn visual(&self, link: &str, visual: &urdf_rs::Visual, iso: &Isometry3<f64>) -> Result<Visual, ModelError> {
        let named = |m: &urdf_rs::Material| {
            m.color.as_ref().map(|c| c.rgba.0).or_else(|| {
                self.robot.materials.iter().find(|r| r.name == m.name).and_then(|r| r.color.as_ref().map(|c| c.rgba.0))
            })
        };
        let urdf_color = visual.material.as_ref().and_then(named).map(|c| c.map(|x| x as f32));
        let (geometry, turn, file_color) = match &visual.geometry {
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let (mesh, _) = self.mesh(link, filename, scale.as_ref())?;
                let color = mesh.color;
                (VisualGeometry::Mesh(mesh), Isometry3::identity(), color)
            }
            other => {
                let (shape, turn) = self.shape(link, other)?;
                (VisualGeometry::Primitive(shape), turn, None)
            }
        };
        Ok(Visual {
            geometry,
            placement: iso * pose_to_isometry(&visual.origin) * turn,
            color: urdf_color.or(file_color),
        })
    }

    fn not_a_tree(&self, problem: String) -> ModelError {
        ModelError::NotATree { origin: self.origin.to_owned(), problem }
    }

    /// `None` for a fixed joint, the actuated joint for revolute/continuous, else an error.
    fn actuated_joint(&self, joint: &urdf_rs::Joint) -> Result<Option<Joint>, ModelError> {
        use urdf_rs::JointType;
        let (lower, upper) = match joint.joint_type {
            JointType::Fixed => return Ok(None),
            JointType::Revolute => (joint.limit.lower, joint.limit.upper),
            JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            ref other => {
                return Err(ModelError::UnsupportedJoint {
                    origin: self.origin.to_owned(),
                    joint: joint.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                })
            }
        };
        let raw = joint.axis.xyz.0;
        let axis = Vector3::from(raw);
        if !axis.iter().all(|a| a.is_finite()) || axis.norm() < 1e-9 {
            return Err(ModelError::InvalidAxis {
                origin: self.origin.to_owned(),
                joint: joint.name.clone(),
                axis: raw,
            });
        }
        Ok(Some(Joint {
            name: joint.name.clone(),
            axis: Unit::new_normalize(axis),
            limits: JointLimits { lower, upper, effort: joint.limit.effort, velocity: joint.limit.velocity },
            damping: joint.dynamics.as_ref().map_or(0.0, |d| d.damping),
            armature: self.options.armature,
        }))
    }

    /// Adds a URDF link's inertia and collision shapes, placed at `placement`, to `link`.
    fn merge_link(&self, link: &mut Link, source: &urdf_rs::Link, placement: &Se3) -> Result<(), ModelError> {
        let inertial = &source.inertial;
        let i = &inertial.inertia;
        let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        // URDF gives the tensor in the <inertial><origin> frame, whose origin is the COM.
        let in_link =
            Inertia::new(inertial.mass.value, Vector3::zeros(), tensor).transformed(&pose_to_se3(&inertial.origin));
        link.inertia = link.inertia + in_link.transformed(placement);
        let iso = placement.to_isometry();
        let collisions: Vec<(&urdf_rs::Geometry, &urdf_rs::Pose)> =
            if self.options.visual_collision && source.collision.is_empty() {
                source.visual.iter().map(|v| (&v.geometry, &v.origin)).collect()
            } else {
                source.collision.iter().map(|c| (&c.geometry, &c.origin)).collect()
            };
        for (geometry, origin) in collisions {
            let (shape, turn) = match geometry {
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let (mesh, path) = self.mesh(&source.name, filename, scale.as_ref())?;
                    let hull =
                        mesh::convex_hull(&mesh.vertices, &path).map_err(|e| self.mesh_error(&source.name, e))?;
                    (Shape::ConvexHull { hull }, Isometry3::identity())
                }
                other => self.shape(&source.name, other)?,
            };
            let placement = iso * pose_to_isometry(origin) * turn;
            link.shapes.push(CollisionShape { shape, placement });
        }
        for visual in &source.visual {
            let v = self.visual(&source.name, visual, &iso)?;
            link.visuals.push(v);
        }
        Ok(())
    }

    /// The shape and the rotation from parry's axis convention to URDF's (cylinders: y → z).
    fn shape(&self, link: &str, geometry: &urdf_rs::Geometry) -> Result<(Shape, Isometry3<f64>), ModelError> {
        use urdf_rs::Geometry;
        let unsupported = |problem: String| ModelError::UnsupportedGeometry {
            origin: self.origin.to_owned(),
            link: link.to_owned(),
            problem,
        };
        let positive = |values: &[f64]| values.iter().all(|v| v.is_finite() && *v > 0.0);
        let identity = Isometry3::identity();
        match geometry {
            Geometry::Box { size } if positive(&size.0) => {
                Ok((Shape::Cuboid { half_extents: Vector3::from(size.0) / 2.0 }, identity))
            }
            Geometry::Cylinder { radius, length } if positive(&[*radius, *length]) => {
                let turn = Isometry3::rotation(Vector3::x() * FRAC_PI_2);
                Ok((Shape::Cylinder { half_height: length / 2.0, radius: *radius }, turn))
            }
            Geometry::Sphere { radius } if positive(&[*radius]) => Ok((Shape::Sphere { radius: *radius }, identity)),
            Geometry::Box { .. } | Geometry::Cylinder { .. } | Geometry::Sphere { .. } => {
                Err(unsupported(format!("non-positive dimensions in {geometry:?}")))
            }
            Geometry::Capsule { .. } => Err(unsupported("capsule".to_owned())),
            // Loaded by the callers; a primitive is what is asked for here.
            Geometry::Mesh { filename, .. } => {
                Err(unsupported(format!("mesh `{filename}` where a primitive is needed")))
            }
        }
    }
}

/// Appends an empty model link (its URDF contents are merged next) and returns its index.
fn push_link(links: &mut Vec<Link>, source: &urdf_rs::Link, parent: Option<usize>, placement: Se3) -> usize {
    let (name, inertia) = (source.name.clone(), Inertia::default());
    links.push(Link { name, parent, placement, inertia, shapes: Vec::new(), visuals: Vec::new() });
    links.len() - 1
}

/// URDF `rpy` is extrinsic x-y-z, i.e. `R = Rz(yaw) Ry(pitch) Rx(roll)`, which is nalgebra's
/// `from_euler_angles(roll, pitch, yaw)`.
fn pose_rotation(pose: &urdf_rs::Pose) -> Rotation3<f64> {
    let [roll, pitch, yaw] = pose.rpy.0;
    Rotation3::from_euler_angles(roll, pitch, yaw)
}

fn pose_to_se3(pose: &urdf_rs::Pose) -> Se3 {
    Se3::new(*pose_rotation(pose).matrix(), Vector3::from(pose.xyz.0))
}

fn pose_to_isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(pose.xyz.0)),
        UnitQuaternion::from_rotation_matrix(&pose_rotation(pose)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-link robot whose `arm` link and revolute `elbow` joint carry the given fragments.
    fn robot(inertial: &str, collision: &str, joint: &str) -> String {
        let base =
            r#"<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>"#;
        format!(
            r#"<robot name="r"><link name="base">{base}</link><link name="arm">{inertial}{collision}</link>
            <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/>{joint}</joint></robot>"#
        )
    }

    const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>"#;
    const COLLISION: &str =
        r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>"#;
    const JOINT: &str = r#"<origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="4" velocity="5"/><dynamics damping="0.05" friction="0"/>"#;

    fn load(text: &str) -> Result<Model, ModelError> {
        parse(text, "<string>", Path::new("."), &ModelOptions::default())
    }

    #[test]
    fn the_valid_robot_loads() {
        let model = load(&robot(INERTIAL, COLLISION, JOINT)).unwrap();
        assert_eq!(model.joints[0].limits.effort, 4.0);
    }

    #[test]
    fn every_non_finite_number_is_refused_with_its_item_and_field() {
        let cases = [
            ("link `arm`", "<inertial><origin xyz>", INERTIAL.replace(r#"xyz="0 0 0""#, r#"xyz="nan 0 0""#), 0),
            ("link `arm`", "<inertial><origin rpy>", INERTIAL.replace(r#"rpy="0 0 0""#, r#"rpy="0 inf 0""#), 0),
            ("link `arm`", "<mass value>", INERTIAL.replace(r#"<mass value="1"/>"#, r#"<mass value="NaN"/>"#), 0),
            ("link `arm`", "<inertia>", INERTIAL.replace(r#"ixy="0""#, r#"ixy="-inf""#), 0),
            ("link `arm`", "<collision><origin xyz>", COLLISION.replace(r#"xyz="0 0 0""#, r#"xyz="0 0 nan""#), 1),
            ("link `arm`", "<collision><origin rpy>", COLLISION.replace(r#"rpy="0 0 0""#, r#"rpy="nan 0 0""#), 1),
            ("joint `elbow`", "<origin xyz>", JOINT.replace(r#"xyz="0 0 0.1""#, r#"xyz="nan 0 0.1""#), 2),
            ("joint `elbow`", "<origin rpy>", JOINT.replace(r#"rpy="0 0 0""#, r#"rpy="0 0 inf""#), 2),
            ("joint `elbow`", "<axis xyz>", JOINT.replace(r#"axis xyz="0 1 0""#, r#"axis xyz="0 nan 0""#), 2),
            ("joint `elbow`", "<limit lower>", JOINT.replace(r#"lower="-1""#, r#"lower="-inf""#), 2),
            ("joint `elbow`", "<limit upper>", JOINT.replace(r#"upper="1""#, r#"upper="nan""#), 2),
            ("joint `elbow`", "<limit effort>", JOINT.replace(r#"effort="4""#, r#"effort="nan""#), 2),
            ("joint `elbow`", "<limit effort>", JOINT.replace(r#"effort="4""#, r#"effort="-4""#), 2),
            ("joint `elbow`", "<limit velocity>", JOINT.replace(r#"velocity="5""#, r#"velocity="inf""#), 2),
            ("joint `elbow`", "<dynamics damping>", JOINT.replace(r#"damping="0.05""#, r#"damping="nan""#), 2),
            ("joint `elbow`", "<dynamics friction>", JOINT.replace(r#"friction="0""#, r#"friction="inf""#), 2),
        ];
        for (item, field, fragment, slot) in cases {
            let mut parts = [INERTIAL.to_owned(), COLLISION.to_owned(), JOINT.to_owned()];
            parts[slot] = fragment;
            let err = load(&robot(&parts[0], &parts[1], &parts[2])).unwrap_err();
            assert!(matches!(err, ModelError::InvalidNumber { .. }), "{field}: {err}");
            let text = err.to_string();
            assert!(text.contains(item) && text.contains(field), "{field}: {text}");
        }
    }

    #[test]
    fn reversed_limits_are_refused_but_equal_ones_lock_the_joint() {
        let reversed = JOINT.replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
        let err = load(&robot(INERTIAL, COLLISION, &reversed)).unwrap_err();
        assert!(
            matches!(err, ModelError::ReversedLimits { ref joint, lower: 1.0, upper: -1.0, .. } if joint == "elbow")
        );
        assert!(err.to_string().contains("joint `elbow`"), "{err}");
        let locked = JOINT.replace(r#"lower="-1" upper="1""#, r#"lower="0.5" upper="0.5""#);
        assert!(load(&robot(INERTIAL, COLLISION, &locked)).is_ok());
    }
}
