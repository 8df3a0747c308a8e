//! Contact detection with parry3d-f64 and the per-step contact forces.

use nalgebra::{Isometry3, Vector3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::details::contact_manifold_cuboid_cuboid;
use parry3d_f64::query::{self, ContactManifold, DefaultQueryDispatcher, PersistentQueryDispatcher};
use parry3d_f64::shape::{Cuboid, Shape, SharedShape};

use super::error::ContactError;
use super::force::{friction_force, normal_force, ContactParams};
use crate::terrain::Terrain;

/// A collision shape attached to a link.
#[derive(Clone)]
pub struct ContactBody {
    /// Index of the link that carries the shape.
    pub link: usize,
    /// Placement of the shape in the link frame.
    pub local: Isometry3<f64>,
    /// The shape itself.
    pub shape: SharedShape,
    /// The foot (0 left, 1 right) the body belongs to: feet get contact forces; any other
    /// body touching the terrain is a fall.
    pub foot: Option<usize>,
}

/// The static part of contact: the terrain boxes (oriented) and the robot's collision bodies.
#[derive(Clone)]
pub struct ContactGeometry {
    boxes: Vec<(Pose, Cuboid, Aabb)>,
    bodies: Vec<ContactBody>,
    /// Indices into `bodies` of the feet's bodies.
    feet: Vec<usize>,
    /// Per body: bounding sphere (centre in the link frame, radius). Its box is a cheap
    /// broad phase for [`Self::non_foot_touch`]: parry computes a cylinder's AABB from six
    /// support-map queries, which was a fifth of a walking step's time.
    spheres: Vec<(Vector3<f64>, f64)>,
}

/// The bounding volume [`ContactGeometry::broad_phase`] takes for a non-box body.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Bound {
    /// The bounding sphere: what "near the terrain" means ([`ContactGeometry::non_foot_near`]).
    Sphere,
    /// The shape's own box, where it has a closed form (a cylinder): the exact test's broad
    /// phase, which on the stairs lets a shank's sphere through most of the time.
    Tight,
}

/// Slack (m) of [`cylinder_aabb`] over the exact box: far above its rounding and parry's
/// intersection tolerance, far below anything that matters, so that the box rules out only
/// pairs that parry's exact test would rule out too.
const CYLINDER_AABB_SLACK: f64 = 1e-6;

/// Slack (m) of the bounding-sphere prefilter of [`ContactGeometry::broad_phase`] over the
/// sphere's box: the shape's own box (parry's, or [`cylinder_aabb`] with its slack) lies inside
/// the sphere's up to rounding, so the prefilter never rules out a pair the shape's box keeps.
const SPHERE_PREFILTER_SLACK: f64 = 1e-5;

/// World box of a parry cylinder (axis along its local y) placed at `pose`: along world axis
/// i it reaches `h·|a_i| + r·√(1 − a_i²)` from the centre, with `a` the axis in the world
/// (parry itself asks the support map six times, the cost this avoids).
fn cylinder_aabb(pose: &Isometry3<f64>, half_height: f64, radius: f64) -> Aabb {
    let axis = pose.rotation * Vector3::y();
    let c = pose.translation.vector;
    let reach = axis.map(|a| half_height * a.abs() + radius * (1.0 - a * a).max(0.0).sqrt() + CYLINDER_AABB_SLACK);
    Aabb::from_half_extents(Vector::new(c.x, c.y, c.z), Vector::new(reach.x, reach.y, reach.z))
}

/// A contact point with its force, for the episode's metrics and the recording.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPoint {
    /// Link the force acts on.
    pub link: usize,
    /// The foot the force acts on ([`ContactBody::foot`]).
    pub foot: usize,
    /// Contact point on the foot, world frame (m).
    pub position: Vector3<f64>,
    /// Unit normal pointing from the terrain into the foot.
    pub normal: Vector3<f64>,
    /// Penetration depth (m, positive inside).
    pub depth: f64,
    /// Force on the foot, world frame (N).
    pub force: Vector3<f64>,
}

/// Per-point friction anchor carried by parry's contact tracking.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Anchor {
    position: [f64; 3],
    active: bool,
}

/// The mutable part of contact: one persistent manifold per (foot, terrain box) pair.
#[derive(Clone, Default)]
pub struct ContactState {
    manifolds: Vec<ContactManifold<(), Anchor>>,
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let r = iso.rotation.coords; // (i, j, k, w)
    Pose::from_parts(Vector::new(t.x, t.y, t.z), Rotation::from_xyzw(r.x, r.y, r.z, r.w))
}

fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

impl ContactGeometry {
    /// Builds the geometry from the terrain's boxes and the robot's collision bodies.
    ///
    /// A foot body may be any convex shape: a box sole (the shipped biped's) meets a terrain
    /// box through parry's box–box manifold, face to face with up to four points; spheres,
    /// cylinders and hulls through parry's general convex–convex manifolds.
    pub fn new(terrain: &Terrain, bodies: Vec<ContactBody>) -> Result<Self, ContactError> {
        let boxes = terrain
            .boxes
            .iter()
            .map(|b| {
                // Tilted boxes (slopes) keep their rotation: parry's cuboids are oriented boxes.
                let pose = to_pose(&Isometry3::from_parts(b.center.into(), b.rotation));
                let h = b.half_extents;
                let cuboid = Cuboid::new(Vector::new(h.x, h.y, h.z));
                let aabb = cuboid.compute_aabb(&pose);
                (pose, cuboid, aabb)
            })
            .collect();
        let mut feet = Vec::new();
        for (i, b) in bodies.iter().enumerate() {
            if b.foot.is_some() {
                if !b.shape.is_convex() {
                    return Err(ContactError::FootNotConvex { link: b.link });
                }
                feet.push(i);
            }
        }
        let spheres = bodies
            .iter()
            .map(|b| {
                let sphere = b.shape.compute_local_bounding_sphere();
                (b.local * nalgebra::Point3::from(to_na(sphere.center())), sphere.radius())
            })
            .map(|(c, r)| (c.coords, r))
            .collect();
        Ok(Self { boxes, bodies, feet, spheres })
    }

    /// The collision bodies, in the order given to [`ContactGeometry::new`].
    pub fn bodies(&self) -> &[ContactBody] {
        &self.bodies
    }

    /// Indices into [`ContactGeometry::bodies`] of the feet.
    pub fn feet(&self) -> &[usize] {
        &self.feet
    }

    /// A fresh contact state (no manifolds, no anchors).
    pub fn new_state(&self) -> ContactState {
        ContactState { manifolds: vec![ContactManifold::new(); self.feet.len() * self.boxes.len()] }
    }

    /// The first non-foot body that touches the terrain, if any (a fall).
    ///
    /// `link_pose[l]` is link `l`'s world placement.
    pub fn non_foot_touch(&self, link_pose: &[Isometry3<f64>]) -> Option<usize> {
        // The exact shape's pose only when the broad phase lets a box through.
        self.broad_phase(link_pose, 0.0, Bound::Tight, |body, (bpose, cuboid, _)| {
            let pose = to_pose(&(link_pose[body.link] * body.local));
            query::intersection_test(&pose, body.shape.as_ref(), bpose, cuboid).map(|r| r.intersecting).unwrap_or(true)
        })
        .map(|body| body.link)
    }

    /// Whether some non-foot body comes within `margin` (m) of the terrain by the broad phase
    /// (bounding spheres grown by `margin` against the boxes' bounding boxes): a cheap test that
    /// rules out [`Self::non_foot_touch`] at any placement less than `margin` away.
    pub fn non_foot_near(&self, link_pose: &[Isometry3<f64>], margin: f64) -> bool {
        self.broad_phase(link_pose, margin, Bound::Sphere, |_, _| true).is_some()
    }

    /// The first non-foot body (in body order) with a terrain box (in box order) that its
    /// bounding box grown by `margin` overlaps and that `accept`s the pair. A plain loop rather
    /// than an iterator chain: both checks run every step (the exact one whenever a body is
    /// near, half the steps of a flat walk), and the chain's adapters, and asking every body's
    /// shape for its type, cost as much as the tests.
    fn broad_phase(
        &self,
        link_pose: &[Isometry3<f64>],
        margin: f64,
        bound: Bound,
        mut accept: impl FnMut(&ContactBody, &(Pose, Cuboid, Aabb)) -> bool,
    ) -> Option<&ContactBody> {
        for (body, (center, radius)) in self.bodies.iter().zip(&self.spheres).filter(|(b, _)| b.foot.is_none()) {
            let c = link_pose[body.link] * nalgebra::Point3::from(*center);
            let sphere = Aabb::from_half_extents(Vector::new(c.x, c.y, c.z), Vector::splat(radius + margin));
            // The sphere's box holds the shape's own box, so a body whose sphere misses every
            // terrain box is out without computing its pose (most bodies, most steps: the
            // upper body is far from the ground). The slack covers the two boxes' roundings.
            let prefilter = sphere.loosened(SPHERE_PREFILTER_SLACK);
            if !self.boxes.iter().any(|(_, _, b)| prefilter.intersects(b)) {
                continue;
            }
            // A box's own AABB is cheap and much tighter than its sphere's (the ankle cubes'
            // spheres reach within 4 mm of the sole); other shapes use the sphere, or for the
            // exact test a cylinder its own box.
            let aabb = match (body.shape.as_cuboid(), body.shape.as_cylinder(), bound) {
                (Some(cuboid), _, _) => {
                    cuboid.compute_aabb(&to_pose(&(link_pose[body.link] * body.local))).loosened(margin)
                }
                (None, Some(cylinder), Bound::Tight) => {
                    cylinder_aabb(&(link_pose[body.link] * body.local), cylinder.half_height, cylinder.radius)
                        .loosened(margin)
                }
                _ => sphere,
            };
            for pair in &self.boxes {
                if aabb.intersects(&pair.2) && accept(body, pair) {
                    return Some(body);
                }
            }
        }
        None
    }

    /// Detects foot contacts and computes their forces, appending them to `out` (cleared first).
    ///
    /// `link_pose[l]` is link `l`'s world placement, `link_velocity(l, p)` the world velocity of
    /// the material point of link `l` at world position `p`. Friction anchors in `state` are
    /// updated (they slide when a point slips).
    pub fn contact_forces(
        &self,
        params: &ContactParams,
        friction: f64,
        state: &mut ContactState,
        link_pose: &[Isometry3<f64>],
        link_velocity: impl Fn(usize, &Vector3<f64>) -> Vector3<f64>,
        out: &mut Vec<ContactPoint>,
    ) {
        out.clear();
        let nb = self.boxes.len();
        for (fi, &bi) in self.feet.iter().enumerate() {
            let body = &self.bodies[bi];
            let foot = body.foot.unwrap_or_default();
            let foot_iso = link_pose[body.link] * body.local;
            let pose1 = to_pose(&foot_iso);
            let cuboid1 = body.shape.as_cuboid();
            let aabb1 = match cuboid1 {
                Some(c) => c.compute_aabb(&pose1),
                None => body.shape.compute_aabb(&pose1),
            }
            .loosened(params.prediction);
            for (k, (pose2, cuboid2, aabb2)) in self.boxes.iter().enumerate() {
                let manifold = &mut state.manifolds[fi * nb + k];
                if !aabb1.intersects(aabb2) {
                    manifold.clear();
                    continue;
                }
                let pos12 = pose1.inv_mul(pose2);
                match cuboid1 {
                    Some(c) => contact_manifold_cuboid_cuboid(&pos12, c, cuboid2, params.prediction, manifold),
                    None => {
                        // Every pair of convex shapes is supported, so this cannot fail; a
                        // pair it could not handle would simply give no contact.
                        let dispatcher = DefaultQueryDispatcher;
                        if dispatcher
                            .contact_manifold_convex_convex(
                                &pos12,
                                body.shape.as_ref(),
                                cuboid2,
                                None,
                                None,
                                params.prediction,
                                manifold,
                            )
                            .is_err()
                        {
                            manifold.clear();
                        }
                    }
                }
                let n_foot_out = to_na(pose1.rotation * manifold.local_n1);
                let normal = -n_foot_out; // from the terrain into the foot
                for pt in manifold.points.iter_mut() {
                    let depth = -pt.dist;
                    if depth <= 0.0 {
                        pt.data.active = false;
                        continue;
                    }
                    let position = to_na(pose1 * pt.local_p1);
                    let vel = link_velocity(body.link, &position);
                    let v_n = vel.dot(&normal);
                    let v_t = vel - normal * v_n;
                    let f_n = normal_force(params, depth, -v_n);
                    let mut anchor = if pt.data.active { Vector3::from(pt.data.position) } else { position };
                    let f_t = if f_n > 0.0 {
                        friction_force(params, &position, &mut anchor, &v_t, &normal, friction, f_n)
                    } else {
                        anchor = position;
                        Vector3::zeros()
                    };
                    pt.data = Anchor { position: anchor.into(), active: true };
                    out.push(ContactPoint {
                        link: body.link,
                        foot,
                        position,
                        normal,
                        depth,
                        force: normal * f_n + f_t,
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A floor (top at z = 0) and a lying cylinder (radius 0.02, along y) on link 0.
    fn geometry() -> ContactGeometry {
        let terrain = Terrain::from_toml_str(
            "name = \"t\"\nfriction = 0.8\n[[boxes]]\ncenter = [0.0, 0.0, -0.05]\nsize = [1.0, 1.0, 0.1]\n\
             [route]\nstart = [0.0, 0.0]\nend = [0.3, 0.0]\n",
        )
        .unwrap();
        let body = ContactBody {
            link: 0,
            local: Isometry3::translation(0.0, 0.0, 0.01),
            shape: SharedShape::cylinder(0.05, 0.02),
            foot: None,
        };
        ContactGeometry::new(&terrain, vec![body]).unwrap()
    }

    #[test]
    fn closed_form_cylinder_box_is_parrys_within_its_slack() {
        let cylinder = parry3d_f64::shape::Cylinder::new(0.055, 0.022);
        for (k, axis) in [Vector3::x(), Vector3::new(0.3, -0.5, 0.8), Vector3::new(-1.0, 2.0, 0.1)].iter().enumerate() {
            let pose = Isometry3::new(Vector3::new(0.1, -0.2, 0.3 * k as f64), axis * (0.4 + k as f64));
            let ours = cylinder_aabb(&pose, cylinder.half_height, cylinder.radius);
            let parry = cylinder.compute_aabb(&to_pose(&pose));
            for i in 0..3 {
                let (lo, hi) = (parry.mins[i] - ours.mins[i], ours.maxs[i] - parry.maxs[i]);
                assert!((0.0..=2.0 * CYLINDER_AABB_SLACK).contains(&lo), "axis {i}: {lo}");
                assert!((0.0..=2.0 * CYLINDER_AABB_SLACK).contains(&hi), "axis {i}: {hi}");
            }
        }
    }

    #[test]
    fn a_non_foot_body_touching_the_floor_is_found_and_one_above_it_is_not() {
        let g = geometry();
        // Axis at z = 0.01 + h: the cylinder's lowest line is at h - 0.01.
        assert_eq!(g.non_foot_touch(&[Isometry3::translation(0.0, 0.0, 0.005)]), Some(0));
        assert_eq!(g.non_foot_touch(&[Isometry3::translation(0.0, 0.0, 0.0115)]), None);
        // Stood up on its end (parry's y axis turned to z; the offset then points along -y),
        // the half height 0.05 matters, not the radius.
        let upright = Isometry3::new(Vector3::new(0.0, 0.0, 0.045), Vector3::x() * std::f64::consts::FRAC_PI_2);
        assert_eq!(g.non_foot_touch(&[upright]), Some(0));
        let upright = Isometry3::new(Vector3::new(0.0, 0.0, 0.055), Vector3::x() * std::f64::consts::FRAC_PI_2);
        assert_eq!(g.non_foot_touch(&[upright]), None);
        // Far off the floor's side: the broad phase alone rejects it.
        assert_eq!(g.non_foot_touch(&[Isometry3::translation(2.0, 0.0, 0.0)]), None);
        // Near: within the margin of the floor's box (its top at 0; the sphere's radius is
        // sqrt(0.05² + 0.02²) ≈ 0.0539 about z = 0.01 + h).
        let at = |h: f64| [Isometry3::translation(0.0, 0.0, h)];
        assert!(!g.non_foot_near(&at(0.05), 0.0) && g.non_foot_near(&at(0.05), 0.01));
        assert!(!g.non_foot_near(&at(0.08), 0.01));
    }
}
