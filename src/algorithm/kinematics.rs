use nalgebra::{DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::model::{Data, Model};
use crate::spatial::{Force, Motion, OriginInertia, Se3};

/// Computes the world placement of every link, `data.omi[link]`, for configuration `q`.
///
/// # Panics
/// If `q.len() != model.nq()`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &DVector<f64>) {
    update_placements(model, data, q);
    for (omi, oxi) in data.omi.iter_mut().zip(&data.oxi) {
        *omi = oxi.to_isometry();
    }
}

/// Computes link world placements (`data.omi`) and link twists for `(q, v)`, for
/// [`point_velocity`]; the contact model needs both before [`aba`](crate::algorithm::aba).
///
/// # Panics
/// If `q.len() != model.nq()` or `v.len() != model.nv()`.
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) {
    forward_kinematics(model, data, q);
    update_velocities(model, data, Some(v));
}

/// World-frame velocity of the material point of `link` at world position `p`, from the twists
/// of the last [`forward_kinematics_velocity`] (or any algorithm that took `v`).
#[inline]
pub fn point_velocity(data: &Data, link: usize, p: &Vector3<f64>) -> Vector3<f64> {
    let x = &data.oxi[link];
    let tw = &data.v[link];
    let r_local = x.rotation.transpose() * (p - x.translation);
    x.rotation * (tw.linear + tw.angular.cross(&r_local))
}

/// Placement of the free-flyer base in the world from `q = [p, (x, y, z, w), …]`; the
/// quaternion is normalised here so a slightly drifted `q` still gives a rotation.
pub(crate) fn base_placement(q: &DVector<f64>) -> Se3 {
    let quat = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
    Se3::new(*quat.to_rotation_matrix().matrix(), Vector3::new(q[0], q[1], q[2]))
}

/// Rotation by `angle` about the unit `axis` (Rodrigues: `cos 1 + sin [a]× + (1 − cos) a aᵀ`).
/// `libm`'s sincos: glibc's saves and restores the rounding mode at every call, which made it a
/// twentieth of a simulation step.
#[inline]
fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = libm::sincos(angle);
    let (x, y, z) = (axis.x, axis.y, axis.z);
    let k = 1.0 - c;
    Matrix3::new(
        c + k * x * x,
        k * x * y - s * z,
        k * x * z + s * y,
        k * x * y + s * z,
        c + k * y * y,
        k * y * z - s * x,
        k * x * z - s * y,
        k * y * z + s * x,
        c + k * z * z,
    )
}

/// Fills `data.limi` (placement in the parent) and `data.oxi` (in the world) for `q`.
pub(crate) fn update_placements(model: &Model, data: &mut Data, q: &DVector<f64>) {
    update_placements_in_parents(model, data, q);
    data.oxi[0] = data.limi[0];
    for (j, frame) in model.frames.iter().enumerate() {
        let i = j + 1;
        let (op, x) = (&data.oxi[parent(model, i)], &data.limi[i]);
        data.oxi[i] = match frame.sparse {
            // The parent's rotation times a sparse one.
            Some(axis) => {
                let t = if frame.at_origin { op.translation } else { op.rotation * x.translation + op.translation };
                Se3::new(axis.mul_right(&op.rotation, &x.rotation), t)
            }
            None => *op * *x,
        };
    }
}

/// Fills `data.limi` alone (the CRBA works in link frames and needs no world placement).
pub(crate) fn update_placements_in_parents(model: &Model, data: &mut Data, q: &DVector<f64>) {
    assert_eq!(q.len(), model.nq(), "q has length {}, model nq is {}", q.len(), model.nq());
    data.limi[0] = if model.is_floating_base() { base_placement(q) } else { Se3::identity() };
    let q_joints = &q.as_slice()[model.base_nq()..];
    for (j, (joint, &angle)) in model.joints.iter().zip(q_joints).enumerate() {
        let link = &model.links[j + 1];
        let turn = axis_rotation(&joint.axis, angle);
        // An unrotated placement: `placement · turn` is (turn, t).
        data.limi[j + 1] = match model.frames[j].sparse {
            Some(_) => Se3::new(turn, link.placement.translation),
            None => link.placement * Se3::new(turn, Vector3::zeros()),
        };
    }
}

/// `limi[j + 1].act_inv_motion(m)` (`limi` = `data.limi`): a parent-frame motion in joint `j`'s child frame.
#[inline(always)]
pub(crate) fn motion_to_child(model: &Model, limi: &[Se3], j: usize, m: &Motion) -> Motion {
    let (x, frame) = (&limi[j + 1], &model.frames[j]);
    match frame.sparse {
        Some(axis) => {
            let linear = if frame.at_origin { m.linear } else { m.linear - x.translation.cross(&m.angular) };
            Motion::new(axis.tr_mul_vector(&x.rotation, &linear), axis.tr_mul_vector(&x.rotation, &m.angular))
        }
        None => x.act_inv_motion(m),
    }
}

/// `limi[j + 1].act_force(f)`: a child-frame force of joint `j` in the parent frame.
#[inline(always)]
pub(crate) fn force_to_parent(model: &Model, limi: &[Se3], j: usize, f: &Force) -> Force {
    let (x, frame) = (&limi[j + 1], &model.frames[j]);
    match frame.sparse {
        Some(axis) => {
            let linear = axis.mul_vector(&x.rotation, &f.linear);
            let angular = axis.mul_vector(&x.rotation, &f.angular);
            Force::new(linear, if frame.at_origin { angular } else { angular + x.translation.cross(&linear) })
        }
        None => x.act_force(f),
    }
}

/// `limi[j + 1]` applied to an inertia about the child's origin: the same body about the
/// parent's origin, in its axes.
#[inline]
pub(crate) fn inertia_to_parent(model: &Model, limi: &[Se3], j: usize, inertia: &OriginInertia) -> OriginInertia {
    let (r, t) = (&limi[j + 1].rotation, &limi[j + 1].translation);
    match model.frames[j].sparse {
        Some(axis) => inertia.moved(t, |m| axis.congruence(r, m), |v| axis.mul_vector(r, v)),
        None => inertia.moved(t, |m| r * m * r.transpose(), |v| r * v),
    }
}

/// Fills `data.v` (link twists) from `data.limi` and `v`
/// (`None` = all zero). Requires [`update_placements`] first.
pub(crate) fn update_velocities(model: &Model, data: &mut Data, v: Option<&DVector<f64>>) {
    let Some(v) = v else {
        data.v.fill(Motion::zero());
        return;
    };
    assert_eq!(v.len(), model.nv(), "v has length {}, model nv is {}", v.len(), model.nv());
    data.v[0] = if model.is_floating_base() { base_motion(v) } else { Motion::zero() };
    for j in 0..model.njoints() {
        let i = j + 1;
        let s_qd = joint_motion(model, j, v[model.base_nv() + j]);
        data.v[i] = motion_to_child(model, &data.limi, j, &data.v[parent(model, i)]) + s_qd;
    }
}

/// The base block `[linear; angular]` of a `v`-like vector as a motion.
#[inline]
pub(crate) fn base_motion(v: &DVector<f64>) -> Motion {
    Motion::new(Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
}

/// Joint `j`'s motion subspace times a rate: `S q̇ = [0; axis q̇]` in the child frame.
#[inline]
pub(crate) fn joint_motion(model: &Model, j: usize, rate: f64) -> Motion {
    Motion::new(Vector3::zeros(), model.joints[j].axis.into_inner() * rate)
}

/// Projection `Sᵀ f` of a link-frame force on joint `j`'s axis.
#[inline]
pub(crate) fn joint_projection(model: &Model, j: usize, f: &Force) -> f64 {
    match model.frames[j].sparse {
        Some(axis) => f.angular[axis.index()],
        None => model.joints[j].axis.dot(&f.angular),
    }
}

/// Parent index of a non-root link (the loader guarantees every link but 0 has one).
#[inline]
pub(crate) fn parent(model: &Model, link: usize) -> usize {
    model.links[link].parent.unwrap_or(0)
}

/// External force on `link` in its own frame; `f_ext` is world-frame about the origin.
#[inline]
pub(crate) fn local_external_force(data: &Data, f_ext: &[Force], link: usize) -> Force {
    match f_ext.get(link) {
        // Most links carry none (the simulator passes one entry per link, the feet's non-zero).
        Some(f) if *f != Force::zero() => data.oxi[link].act_inv_force(f),
        _ => Force::zero(),
    }
}

/// Checks that `f_ext` is empty or has one entry per link.
pub(crate) fn check_external_forces(model: &Model, f_ext: &[Force]) {
    assert!(
        f_ext.is_empty() || f_ext.len() == model.nlinks(),
        "f_ext has {} entries; expected 0 or one per link ({})",
        f_ext.len(),
        model.nlinks()
    );
}

/// The gravity field as a spatial acceleration in the root frame, `[Rᵀ g; 0]`.
#[inline]
pub(crate) fn root_gravity(model: &Model, data: &Data) -> Motion {
    Motion::new(data.oxi[0].rotation.tr_mul(&model.gravity), Vector3::zeros())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Unit};

    #[test]
    fn axis_rotation_matches_nalgebra() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        let r = axis_rotation(&axis, 0.7);
        let reference = Rotation3::from_axis_angle(&axis, 0.7);
        assert!((r - reference.matrix()).norm() < 1e-15);
    }

    #[test]
    fn pitch_of_a_leg_swings_the_foot_backward() {
        // R_y(θ) applied to (0, 0, −1) gives (−sin θ, 0, −cos θ).
        let r = axis_rotation(&Vector3::y(), 0.4);
        let foot = r * Vector3::new(0.0, 0.0, -1.0);
        assert!((foot - Vector3::new(-(0.4f64).sin(), 0.0, -(0.4f64).cos())).norm() < 1e-15);
    }
}
