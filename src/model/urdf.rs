//! URDF → [`Model`] conversion (tree building, fixed-joint merging, validation).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::f64::consts::FRAC_PI_2;

use super::{CollisionShape, Joint, JointFrame, JointLimits, Link, Model, ModelError, ModelOptions, Shape};
use crate::spatial::{Inertia, Se3};

/// Parses URDF text; `origin` names the source in error messages.
pub(super) fn parse(text: &str, origin: &str, options: &ModelOptions) -> Result<Model, ModelError> {
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| ModelError::Malformed { origin: origin.to_owned(), message: e.to_string() })?;
    Builder { robot: &robot, origin, options }.build()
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
    options: &'a ModelOptions,
}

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
        let [root] = roots[..] else {
            let names: Vec<&str> = roots.iter().map(|&i| robot.links[i].name.as_str()).collect();
            return Err(self.not_a_tree(format!("expected exactly one root link, found {names:?}")));
        };

        let mut links: Vec<Link> = Vec::new();
        let mut joints = Vec::new();
        // Depth-first walk with an explicit stack (no recursion limit on deep URDFs); the
        // order in which entries are popped is the model's link and joint order.
        let mut stack = vec![(root, Attach::Root)];
        let mut visited = 0;
        while let Some((urdf_link, attach)) = stack.pop() {
            visited += 1;
            let source = &robot.links[urdf_link];
            let (link, placement) = match attach {
                Attach::Merge { link, placement } => (link, placement),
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
        // A welded root never moves, so it may be massless (e.g. a `world` link).
        let moving = usize::from(!self.options.floating_base);
        for link in links.iter().skip(moving) {
            if !link.inertia.is_positive_definite() {
                return Err(ModelError::InvalidInertia {
                    origin: self.origin.to_owned(),
                    link: link.name.clone(),
                    mass: link.inertia.mass,
                });
            }
            if !link.inertia.satisfies_triangle_inequality() {
                return Err(ModelError::ImpossibleInertia {
                    origin: self.origin.to_owned(),
                    link: link.name.clone(),
                    moments: link.inertia.principal_moments().into(),
                });
            }
        }
        let frames = joints.iter().zip(&links[1..]).map(|(j, l)| JointFrame::of(j, &l.placement)).collect();
        Ok(Model {
            name: robot.name.clone(),
            frames,
            links,
            joints,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            floating_base: self.options.floating_base,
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
        for collision in &source.collision {
            let (shape, turn) = self.shape(&source.name, &collision.geometry)?;
            let placement = iso * pose_to_isometry(&collision.origin) * turn;
            link.shapes.push(CollisionShape { shape, placement });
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
            Geometry::Mesh { filename, .. } => Err(unsupported(format!("mesh `{filename}`"))),
        }
    }
}

/// Appends an empty model link (its URDF contents are merged next) and returns its index.
fn push_link(links: &mut Vec<Link>, source: &urdf_rs::Link, parent: Option<usize>, placement: Se3) -> usize {
    links.push(Link { name: source.name.clone(), parent, placement, inertia: Inertia::default(), shapes: Vec::new() });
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
        parse(text, "<string>", &ModelOptions::default())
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
