use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::Add;

use super::{skew, Force, Motion, Se3};

/// The spatial inertia of a rigid body in compact form: mass `m`, centre of mass `c` and
/// rotational inertia `I_c` about the centre of mass, all in one frame.
///
/// The 6×6 matrix it stands for (motion `[v; ω]` → momentum `[h; k]`) is
/// `[[m 1, −m [c]×], [m [c]×, I_c − m [c]×²]]`; it is only formed when a dense matrix is asked
/// for ([`Inertia::to_matrix`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass (kg·m²), axes of the frame.
    pub rotational: Matrix3<f64>,
}

impl Inertia {
    /// Builds an inertia from mass, centre of mass and rotational inertia about the COM.
    #[inline]
    pub const fn new(mass: f64, com: Vector3<f64>, rotational: Matrix3<f64>) -> Self {
        Self { mass, com, rotational }
    }

    /// True when the mass is positive and finite and `I_c` is symmetric positive definite,
    /// i.e. the body can be accelerated by finite forces, and a rigid body can have it
    /// ([`Inertia::satisfies_triangle_inequality`]).
    pub fn is_physical(&self) -> bool {
        self.is_positive_definite() && self.satisfies_triangle_inequality()
    }

    /// True when the mass is positive and finite and `I_c` is symmetric positive definite.
    pub fn is_positive_definite(&self) -> bool {
        let symmetric =
            (self.rotational - self.rotational.transpose()).norm() <= 1e-12 * self.rotational.norm().max(1e-300);
        self.mass.is_finite()
            && self.mass > 0.0
            && self.com.iter().all(|c| c.is_finite())
            && symmetric
            && self.rotational.cholesky().is_some()
    }

    /// True when the mass is positive and finite and `I_c` is symmetric positive
    /// *semi*-definite: a point mass (`I_c = 0`, as some real URDFs give their links) is
    /// allowed. Its joint still has a positive diagonal in the mass matrix through the
    /// armature and the bodies below it, so dynamics stay well posed.
    pub fn is_massive_body(&self) -> bool {
        let symmetric =
            (self.rotational - self.rotational.transpose()).norm() <= 1e-12 * self.rotational.norm().max(1e-300);
        // Rounding of a zero tensor's eigenvalues, at the scale of the body (1 kg·m² per kg).
        let tol = 1e-12 * (self.rotational.trace().abs() + self.mass);
        self.mass.is_finite()
            && self.mass > 0.0
            && self.com.iter().all(|c| c.is_finite())
            && symmetric
            && self.rotational.iter().all(|x| x.is_finite())
            && self.principal_moments()[0] >= -tol
    }

    /// True when there is no mass and no rotational inertia at all (an empty URDF `<link/>`).
    pub fn is_massless(&self) -> bool {
        self.mass == 0.0 && self.rotational == Matrix3::zeros()
    }

    /// The principal moments of `I_c` (its eigenvalues), ascending.
    pub fn principal_moments(&self) -> Vector3<f64> {
        let mut m = self.rotational.symmetric_eigenvalues();
        m.as_mut_slice().sort_by(f64::total_cmp);
        m
    }

    /// Whether every principal moment is at most the sum of the other two: `I_xx = ∫(y² + z²) dm`
    /// and its like make `I_a + I_b − I_c = 2∫c² dm ≥ 0` for any mass distribution, so a tensor
    /// that breaks it (e.g. 1, 1, 5) belongs to no rigid body. A flat plate is the equality
    /// case, so a relative 1e-9 of the trace is allowed for rounding.
    pub fn satisfies_triangle_inequality(&self) -> bool {
        let m = self.principal_moments();
        // The mass term: a point mass's zero moments come out as ±1e-20 (iCub has some).
        m[0] + m[1] >= m[2] - 1e-9 * m.sum().abs() - 1e-12 * self.mass
    }

    /// Momentum `I v` of the body moving with twist `v`:
    /// `h = m (v − c × ω)`, `k = I_c ω + c × h`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let linear = (v.linear - self.com.cross(&v.angular)) * self.mass;
        Force::new(linear, self.rotational * v.angular + self.com.cross(&linear))
    }

    /// The same inertia expressed in frame A, given the body frame's placement `ᴬX_B`.
    #[inline]
    pub fn transformed(&self, x: &Se3) -> Inertia {
        Inertia::new(self.mass, x.transform_point(&self.com), x.rotation * self.rotational * x.rotation.transpose())
    }

    /// The dense 6×6 spatial inertia, `[linear; angular]` ordering.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mc = skew(&self.com) * self.mass;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(self.mass);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mc));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&mc);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(self.rotational - mc * skew(&self.com)));
        out
    }
}

/// Rotational inertia of a point mass `m` at offset `d` about the origin: `m (|d|² 1 − d dᵀ)`.
#[inline]
fn parallel_axis(mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::from_diagonal_element(d.norm_squared()) - d * d.transpose()) * mass
}

impl Add for Inertia {
    type Output = Inertia;
    /// The inertia of two bodies rigidly joined (both expressed in the same frame).
    fn add(self, rhs: Inertia) -> Inertia {
        let mass = self.mass + rhs.mass;
        if mass == 0.0 {
            // Two massless bodies: nothing to weight the COM with; keep rotational terms.
            return Inertia::new(0.0, Vector3::zeros(), self.rotational + rhs.rotational);
        }
        let com = (self.com * self.mass + rhs.com * rhs.mass) / mass;
        let rotational = self.rotational
            + rhs.rotational
            + parallel_axis(self.mass, &(self.com - com))
            + parallel_axis(rhs.mass, &(rhs.com - com));
        Inertia::new(mass, com, rotational)
    }
}

/// A spatial inertia about its frame's origin, in the block form
/// `[[m 1, −[h]×], [[h]×, I_o]]` with first moment `h = m c` and `I_o = I_c − m [c]×²`.
///
/// Unlike the compact [`Inertia`], two of these in the same frame add entry by entry (no
/// parallel-axis step), which is what the CRBA's composite inertias need.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OriginInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment `m c` (kg·m).
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the origin (kg·m²).
    pub rotational: Matrix3<f64>,
}

impl OriginInertia {
    /// `inertia` about its own frame's origin.
    #[inline]
    pub fn from_inertia(inertia: &Inertia) -> OriginInertia {
        let c = inertia.com;
        OriginInertia {
            mass: inertia.mass,
            first_moment: c * inertia.mass,
            rotational: inertia.rotational + parallel_axis(inertia.mass, &c),
        }
    }

    /// The same inertia in frame A about A's origin, given this frame's placement `ᴬX_B` and
    /// the products with its rotation (`rotate(M) = R M Rᵀ`, `rotate_vector(v) = R v`, which a
    /// caller may compute sparsely): `h → R h + m t`, `I_o → R I_o Rᵀ + m(|t|² 1 − t tᵀ) +
    /// 2(t·R h) 1 − t (R h)ᵀ − (R h) tᵀ` (the parallel-axis step of a body whose first moment is
    /// not zero).
    #[inline]
    pub fn moved(
        &self,
        translation: &Vector3<f64>,
        rotate: impl Fn(&Matrix3<f64>) -> Matrix3<f64>,
        rotate_vector: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    ) -> OriginInertia {
        let h = rotate_vector(&self.first_moment);
        let rotational = rotate(&self.rotational);
        let t = translation;
        if *t == Vector3::zeros() {
            return OriginInertia { mass: self.mass, first_moment: h, rotational };
        }
        let th = t * h.transpose();
        let shift = parallel_axis(self.mass, t) + Matrix3::from_diagonal_element(2.0 * t.dot(&h)) - th - th.transpose();
        OriginInertia { mass: self.mass, first_moment: h + t * self.mass, rotational: rotational + shift }
    }

    /// Momentum `I v`: `h_lin = m v − h × ω`, `k = I_o ω + h × v`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force::new(
            v.linear * self.mass - self.first_moment.cross(&v.angular),
            self.rotational * v.angular + self.first_moment.cross(&v.linear),
        )
    }

    /// The dense 6×6 spatial inertia, `[linear; angular]` ordering.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let h = skew(&self.first_moment);
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(self.mass);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-h));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&h);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotational);
        out
    }
}

impl std::ops::AddAssign for OriginInertia {
    /// Rigidly joins another body (same frame).
    #[inline]
    fn add_assign(&mut self, rhs: OriginInertia) {
        self.mass += rhs.mass;
        self.first_moment += rhs.first_moment;
        self.rotational += rhs.rotational;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn sample() -> Inertia {
        Inertia::new(
            1.7,
            Vector3::new(0.1, -0.2, 0.3),
            Matrix3::new(0.03, 0.001, -0.002, 0.001, 0.02, 0.0005, -0.002, 0.0005, 0.025),
        )
    }

    #[test]
    fn compact_product_matches_dense_matrix() {
        let i = sample();
        let v = Motion::new(Vector3::new(0.4, -1.0, 0.2), Vector3::new(1.0, 0.5, -2.0));
        let dense = i.to_matrix() * v.to_vector();
        assert!((i.mul_motion(&v).to_vector() - dense).norm() < 1e-14);
        assert!(i.to_matrix().cholesky().is_some(), "spatial inertia must be SPD");
    }

    #[test]
    fn transformed_inertia_gives_same_kinetic_energy() {
        let i = sample();
        let x = Se3::new(*Rotation3::from_euler_angles(0.5, 0.1, -0.9).matrix(), Vector3::new(0.3, 0.0, -0.4));
        let v_b = Motion::new(Vector3::new(0.4, -1.0, 0.2), Vector3::new(1.0, 0.5, -2.0));
        let v_a = x.act_motion(&v_b);
        let e_b = v_b.dot(&i.mul_motion(&v_b));
        let e_a = v_a.dot(&i.transformed(&x).mul_motion(&v_a));
        assert!((e_a - e_b).abs() < 1e-13);
    }

    #[test]
    fn two_point_masses_combine_by_parallel_axis() {
        // Two 1 kg points at x = ±1: COM at 0, Iyy = Izz = 2, Ixx = 0.
        let a = Inertia::new(1.0, Vector3::x(), Matrix3::zeros());
        let b = Inertia::new(1.0, -Vector3::x(), Matrix3::zeros());
        let s = a + b;
        assert_eq!(s.mass, 2.0);
        assert_eq!(s.com, Vector3::zeros());
        assert_eq!(s.rotational, Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0)));
        assert!(!s.is_physical(), "a rod of points has a singular inertia");
        assert!(sample().is_physical());
    }

    #[test]
    fn principal_moments_that_break_the_triangle_inequality_are_not_physical() {
        let diag = |a, b, c| Inertia::new(1.0, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::new(a, b, c)));
        let impossible = diag(1.0, 1.0, 5.0);
        assert!(impossible.is_positive_definite() && !impossible.satisfies_triangle_inequality());
        assert!(!impossible.is_physical());
        // A thin square plate (1, 1, 2) is the limit case; a box is inside.
        assert!(diag(1.0, 1.0, 2.0).is_physical());
        assert!(diag(0.0074, 0.00584, 0.00356).is_physical());
        // Rotated, the same impossible tensor is still caught (the check uses eigenvalues).
        let r = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let rotated = Inertia::new(1.0, Vector3::zeros(), r * impossible.rotational * r.transpose());
        assert!(!rotated.satisfies_triangle_inequality());
        assert!((rotated.principal_moments() - Vector3::new(1.0, 1.0, 5.0)).norm() < 1e-12);
    }

    #[test]
    fn origin_form_matches_compact_form() {
        // Moved from its own frame into A: the compact form's dense matrix and momentum, and
        // the sum of two equals the compact sum.
        let x = Se3::new(*Rotation3::from_euler_angles(0.5, 0.1, -0.9).matrix(), Vector3::new(0.3, 0.0, -0.4));
        let (a, b) = (sample(), Inertia::new(0.4, Vector3::new(-0.3, 0.1, 0.0), Matrix3::from_diagonal_element(0.01)));
        let r = &x.rotation;
        let place =
            |i: &Inertia| OriginInertia::from_inertia(i).moved(&x.translation, |m| r * m * r.transpose(), |v| r * v);
        let oa = place(&a);
        assert!((oa.to_matrix() - a.transformed(&x).to_matrix()).norm() < 1e-14);
        assert!((OriginInertia::from_inertia(&a).to_matrix() - a.to_matrix()).norm() < 1e-15);
        let v = Motion::new(Vector3::new(0.4, -1.0, 0.2), Vector3::new(1.0, 0.5, -2.0));
        assert!((oa.mul_motion(&v).to_vector() - oa.to_matrix() * v.to_vector()).norm() < 1e-14);
        let mut sum = oa;
        sum += place(&b);
        let compact = a.transformed(&x) + b.transformed(&x);
        assert!((sum.to_matrix() - compact.to_matrix()).norm() < 1e-14);
    }
}
