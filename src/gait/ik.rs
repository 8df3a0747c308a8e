//! Analytic inverse kinematics of one 6-DOF leg and the matching forward kinematics.
//!
//! Chain (`assets/biped.urdf`): hip yaw (z) → roll (x) → pitch (y) intersecting at the hip centre, knee
//! pitch (y) after the thigh, ankle pitch (y) → roll (x) intersecting at the ankle after the
//! shank, sole `sole_depth` below the ankle. Because the three hip axes and the two ankle axes
//! intersect, the ankle-to-hip vector seen from the foot depends only on the knee and the two
//! ankle angles; the hip angles then follow from one rotation matrix (Kajita et al.,
//! *Introduction to Humanoid Robotics*, §2.5).
//!
//! # Reduction to the paper's eqs. 1–4
//! With the torso upright and the foot flat and parallel to it (the paper's Ω6 = Ω12 = 0, which
//! here means ankle pitch = −(hip pitch + knee) and ankle roll = −hip roll):
//! - **Sagittal plane** (foot under the hip in y). With L = forward and A = downward ankle
//!   offset from the hip, B4 = thigh, B3 = shank, the paper's absolute link angles are
//!   Ω4 = −hip_pitch (thigh) and Ω3 = Ω4 − β (shank), so eq. 1 / eq. 2 give
//!   β = knee = acos((A² + L² − B4² − B3²) / (2 B4 B3)) and
//!   Ω4 = asin((A B3 sin β + L (B4 + B3 cos β)) / ((B4 + B3 cos β)² + (B3 sin β)²)).
//!   (Eq. 1 as printed carries a stray `B1 cos β` factor on L; eq. 2, its stance-leg twin, does
//!   not, and only that form satisfies A = B4 cos Ω4 + B3 cos Ω3, L = B4 sin Ω4 + B3 sin Ω3.)
//!   We use atan2 forms that agree with the asin where it is defined (|Ω4| < π/2).
//! - **Frontal plane** (no forward offset): this does NOT follow eqs. 3–4 as printed. The paper
//!   gives Ω2 = Ω8 = atan(f_w / A1) (hip roll, eq. 3) and Ω5 = Ω11 = atan(0.5 f_w / A2) (ankle
//!   roll, eq. 4), with f_w the foot's width. Taken literally they cannot place a foot: (1) the
//!   foot's width is not where the foot goes, so with f_w = 0.08 m and A ≈ 0.2 m every step
//!   would get ≈ 22° of hip roll wherever it is planned; (2) the two factors (f_w, 0.5 f_w) and
//!   heights (A1, A2) differ, so the ankle roll does not undo the hip roll and the sole ends up
//!   tilted by ≈ 10° about x, against the flat foot (Ω6 = Ω12 = 0) assumed just before them;
//!   (3) they give both legs the same angles, whatever each leg's stance. The geometry they
//!   approximate is kept: with the lateral hip-to-ankle offset f that the footstep plan asks for
//!   and the vertical hip-to-ankle distance A, hip roll = atan(f / A), and the flat foot makes
//!   ankle roll = −hip roll (test `frontal_case_is_atan_of_the_lateral_offset_with_a_flat_foot`).
use super::geometry::{LegGeometry, Side, LEG_JOINT_NAMES};
use super::IkError;
use nalgebra::{Isometry3, Quaternion, Rotation3, Translation3, UnitQuaternion};

/// The turn by `angle` about coordinate axis `k` (0 x, 1 y, 2 z), from one `libm` sincos of the
/// half angle: the stabiliser solves and checks legs every control period, and glibc's
/// trigonometry (with its rounding-mode save and restore) cost more than the rest of the IK.
#[inline]
fn turn(k: usize, angle: f64) -> UnitQuaternion<f64> {
    let (s, c) = libm::sincos(0.5 * angle);
    let mut v = [0.0; 3];
    v[k] = s;
    UnitQuaternion::new_unchecked(Quaternion::new(c, v[0], v[1], v[2]))
}

/// Pose of the sole centre of `side` in the world for leg joint angles `q` (joint order: hip
/// yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll) and the torso pose `torso`.
pub fn leg_fk(geom: &LegGeometry, side: Side, torso: &Isometry3<f64>, q: &[f64; 6]) -> Isometry3<f64> {
    let (rot, x, y, z) = (turn, 0, 1, 2);
    let hip = torso * Isometry3::from_parts(Translation3::from(geom.hip_in_torso(side)), UnitQuaternion::identity());
    let thigh = hip * rot(z, q[0]) * rot(x, q[1]) * rot(y, q[2]);
    let knee = thigh * Translation3::new(0.0, 0.0, -geom.thigh) * rot(y, q[3]);
    let ankle = knee * Translation3::new(0.0, 0.0, -geom.shank) * rot(y, q[4]) * rot(x, q[5]);
    ankle * Translation3::new(0.0, 0.0, -geom.sole_depth)
}

/// Leg joint angles (joint order) that put the sole centre of `side` at `sole` with the torso at
/// `torso` (both world poses), knee bent forward (knee ≥ 0).
///
/// # Errors
/// [`IkError::OutOfReach`] if the ankle is farther from the hip than the straight leg,
/// [`IkError::JointLimit`] naming the first joint outside `geom.leg_limits`.
pub fn leg_ik(
    geom: &LegGeometry,
    side: Side,
    torso: &Isometry3<f64>,
    sole: &Isometry3<f64>,
) -> Result<[f64; 6], IkError> {
    let q = leg_ik_unlimited(geom, torso, sole, side)?;
    let names = &LEG_JOINT_NAMES[side.leg_offset() / 6];
    for ((&value, &(lo, hi)), &joint) in q.iter().zip(&geom.leg_limits).zip(names) {
        if !(lo..=hi).contains(&value) {
            return Err(IkError::JointLimit { joint: joint.to_owned(), value, lo, hi });
        }
    }
    Ok(q)
}

/// [`leg_ik`] without the joint-limit check (the planner uses it to see how far a swing foot
/// must be tilted to keep the ankle in range).
pub(crate) fn leg_ik_unlimited(
    geom: &LegGeometry,
    torso: &Isometry3<f64>,
    sole: &Isometry3<f64>,
    side: Side,
) -> Result<[f64; 6], IkError> {
    let (a, b) = (geom.thigh, geom.shank);
    let hip = torso * nalgebra::Point3::from(geom.hip_in_torso(side));
    let ankle = sole * nalgebra::Point3::new(0.0, 0.0, geom.sole_depth);
    // Ankle-to-hip vector in the foot frame: a function of knee and ankle angles only.
    let r = sole.rotation.inverse() * (hip - ankle);
    let c = r.norm();
    if c > a + b {
        return Err(IkError::OutOfReach { distance: c, max: a + b });
    }
    let knee = libm::acos(((c * c - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0));
    let ankle_roll = libm::atan2(r.y, r.z);
    let in_plane = (r.y * r.y + r.z * r.z).sqrt().copysign(r.z);
    // Angle of the hip seen from the ankle in the leg plane = ankle pitch + knee-triangle angle.
    let (sin_knee, cos_knee) = libm::sincos(knee);
    let ankle_pitch = libm::atan2(-r.x, in_plane) - libm::atan2(a * sin_knee, b + a * cos_knee);
    // Rz(yaw)·Rx(roll)·Ry(pitch) = R_torsoᵀ R_foot Rx(−ankle_roll) Ry(−knee − ankle_pitch).
    let m: Rotation3<f64> =
        (torso.rotation.inverse() * sole.rotation * turn(0, -ankle_roll) * turn(1, -knee - ankle_pitch))
            .to_rotation_matrix();
    let m = m.matrix();
    let yaw = libm::atan2(-m[(0, 1)], m[(1, 1)]);
    let (sin_yaw, cos_yaw) = libm::sincos(yaw);
    let roll = libm::atan2(m[(2, 1)], -sin_yaw * m[(0, 1)] + cos_yaw * m[(1, 1)]);
    let pitch = libm::atan2(-m[(2, 0)], m[(2, 2)]);
    Ok([yaw, roll, pitch, knee, ankle_pitch, ankle_roll])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    /// Deterministic uniform numbers in [0, 1) (SplitMix64) so the test needs no rand crate.
    struct SplitMix(u64);
    impl SplitMix {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (z ^ (z >> 31)) as f64 / 2f64.powi(64)
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    fn upright(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
        Isometry3::new(Vector3::new(x, y, z), Vector3::z() * yaw)
    }

    #[test]
    fn ik_inverts_fk_over_the_workspace() {
        let geom = LegGeometry::default();
        let mut rng = SplitMix(7);
        let mut worst: f64 = 0.0;
        let mut solved = 0;
        for i in 0..2000 {
            let side = if i % 2 == 0 { Side::Left } else { Side::Right };
            let torso = Isometry3::new(
                Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(0.1, 0.3)),
                Vector3::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), rng.range(-3.0, 3.0)),
            );
            let q: [f64; 6] = std::array::from_fn(|j| {
                let (lo, hi) = geom.leg_limits[j];
                rng.range(lo.max(-1.0) + 0.05, hi.min(1.0) - 0.05).max(if j == 3 { 0.05 } else { -1.0 })
            });
            let sole = leg_fk(&geom, side, &torso, &q);
            let q_ik = leg_ik(&geom, side, &torso, &sole).expect("sampled inside the limits");
            let back = leg_fk(&geom, side, &torso, &q_ik);
            worst = worst.max((back.translation.vector - sole.translation.vector).norm());
            worst = worst.max(back.rotation.angle_to(&sole.rotation));
            for j in 0..6 {
                worst = worst.max((q_ik[j] - q[j]).abs());
            }
            solved += 1;
        }
        assert_eq!(solved, 2000);
        assert!(worst < 1e-9, "round-trip error {worst:e}");
    }

    #[test]
    fn sagittal_case_matches_eqs_1_and_2() {
        let geom = LegGeometry::default();
        let (b4, b3) = (geom.thigh, geom.shank);
        for &(l, a) in &[(0.03, 0.15), (-0.04, 0.17), (0.06, 0.12), (0.0, 0.2)] {
            let torso = upright(0.0, 0.0, 0.3, 0.0);
            let sole = upright(l, 0.05, 0.3 - a - geom.sole_depth, 0.0);
            let q = leg_ik(&geom, Side::Left, &torso, &sole).unwrap();
            let beta = ((a * a + l * l - b4 * b4 - b3 * b3) / (2.0 * b4 * b3)).acos();
            let k1 = b4 + b3 * beta.cos();
            let k2 = b3 * beta.sin();
            let omega4 = ((a * k2 + l * k1) / (k1 * k1 + k2 * k2)).asin(); // eq. 1 / eq. 2
            assert!((q[3] - beta).abs() < 1e-12, "knee {} vs β {}", q[3], beta);
            assert!((q[2] + omega4).abs() < 1e-12, "hip pitch {} vs −Ω4 {}", q[2], -omega4);
            assert!((q[4] - (omega4 - beta)).abs() < 1e-12, "flat foot: ankle = Ω3");
            assert!(q[0].abs() < 1e-12 && q[1].abs() < 1e-12 && q[5].abs() < 1e-12);
        }
    }

    #[test]
    fn frontal_case_is_atan_of_the_lateral_offset_with_a_flat_foot() {
        let geom = LegGeometry::default();
        for &(f, a) in &[(0.02, 0.15), (-0.03, 0.18), (0.05, 0.13)] {
            let torso = upright(0.0, 0.0, 0.3, 0.0);
            let sole = upright(0.0, -0.05 + f, 0.3 - a - geom.sole_depth, 0.0);
            let q = leg_ik(&geom, Side::Right, &torso, &sole).unwrap();
            let omega2 = (f / a).atan(); // eq. 3's form, with the planned offset f (not f_w)
            let omega5 = -(f / a).atan(); // flat foot: the ankle roll undoes the hip roll
            assert!((q[1] - omega2).abs() < 1e-12, "hip roll {} vs {}", q[1], omega2);
            assert!((q[5] - omega5).abs() < 1e-12, "ankle roll {} vs {}", q[5], omega5);
            assert!(q[0].abs() < 1e-12 && (q[2] + q[3] + q[4]).abs() < 1e-12);
        }
    }

    #[test]
    fn unreachable_targets_are_errors_not_nan() {
        let geom = LegGeometry::default();
        let torso = upright(0.0, 0.0, 0.3, 0.0);
        let far = upright(0.0, 0.05, 0.0, 0.0);
        assert!(matches!(leg_ik(&geom, Side::Left, &torso, &far), Err(IkError::OutOfReach { .. })));
        let close = upright(0.0, 0.05, 0.3 - 0.06 - geom.sole_depth, 0.0);
        match leg_ik(&geom, Side::Left, &torso, &close) {
            Err(IkError::JointLimit { joint, .. }) => assert_eq!(joint, "l_knee"),
            other => panic!("expected knee limit, got {other:?}"),
        }
        let twisted = Isometry3::new(Vector3::new(0.0, 0.05, 0.1), Vector3::z() * 1.2);
        match leg_ik(&geom, Side::Left, &torso, &twisted) {
            Err(IkError::JointLimit { joint, .. }) => assert_eq!(joint, "l_hip_yaw"),
            other => panic!("expected hip yaw limit, got {other:?}"),
        }
    }
}
