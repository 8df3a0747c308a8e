use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::AddAssign;

use super::{skew, CoordinateAxis, Force, Inertia, Motion, Se3};

/// A symmetric 6×6 articulated-body inertia stored as its three distinct 3×3 blocks
/// `[[ll, la], [laᵀ, aa]]` (`[linear; angular]` ordering), as used by the articulated-body
/// algorithm. Unlike [`Inertia`] it is not a rigid-body inertia after joint projections, so it
/// needs the general block form.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArticulatedInertia {
    /// Linear-linear block.
    pub ll: Matrix3<f64>,
    /// Linear-angular block (force from angular motion).
    pub la: Matrix3<f64>,
    /// Angular-angular block.
    pub aa: Matrix3<f64>,
}

impl From<&Inertia> for ArticulatedInertia {
    /// `[[m 1, −m [c]×], [m [c]×, I_c − m [c]×²]]`, with `−[c]×² = |c|² 1 − c cᵀ` written out (ABA
    /// converts every link's inertia at every call; the skew-matrix product cost a tenth of it).
    #[inline]
    fn from(i: &Inertia) -> Self {
        Self::rigid(i.mass, &i.com, &i.rotational)
    }
}

impl ArticulatedInertia {
    /// The rigid-body inertia of mass `mass`, centre of mass `com` and rotational inertia
    /// `rotational` about it, all in one frame, in articulated form (as [`From<&Inertia>`]).
    #[inline]
    pub fn rigid(mass: f64, com: &Vector3<f64>, rotational: &Matrix3<f64>) -> Self {
        let mc = com * mass;
        let aa = rotational + Matrix3::from_diagonal_element(mc.dot(com)) - mc * com.transpose();
        Self { ll: Matrix3::from_diagonal_element(mass), la: -skew(&mc), aa }
    }

    /// The product `Iᴬ m`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force::new(self.ll * m.linear + self.la * m.angular, self.la.tr_mul(&m.linear) + self.aa * m.angular)
    }

    /// Rank-one downdate `Iᴬ − u uᵀ / d`, the projection across a one-DOF joint with
    /// `u = Iᴬ S` and `d = Sᵀ Iᴬ S` (plus armature).
    #[inline]
    pub fn subtract_outer(&mut self, u: &Force, inv_d: f64) {
        let ul = u.linear * inv_d;
        let ua = u.angular * inv_d;
        // `ll` and `aa` stay symmetric: their six distinct entries, mirrored.
        subtract_symmetric_outer(&mut self.ll, &ul, &u.linear);
        self.la -= ul * u.angular.transpose();
        subtract_symmetric_outer(&mut self.aa, &ua, &u.angular);
    }

    /// The same inertia expressed in frame A given the placement `ᴬX_B`:
    /// `ᴬX_B* Iᴬ ᴮX_A`, computed block-wise (rotate, then shift by `[t]×`).
    #[inline]
    pub fn transformed(&self, x: &Se3) -> Self {
        let r = &x.rotation;
        let ll = r * self.ll * r.transpose();
        let la = r * self.la * r.transpose();
        let aa = r * self.aa * r.transpose();
        let s = skew(&x.translation);
        let sb = s * la;
        let sa = s * ll;
        Self {
            la: la + sa.transpose(), // B − A S = B + (S A)ᵀ since A is symmetric, S skew
            aa: aa + sb + sb.transpose() - sa * s,
            ll,
        }
    }

    /// [`ArticulatedInertia::transformed`] for a placement that rotates about `axis` (its
    /// rotation has that axis' zeros) and, when `at_origin`, does not translate: the same
    /// result with the zero terms skipped.
    #[inline]
    pub fn transformed_about(&self, x: &Se3, axis: CoordinateAxis, at_origin: bool) -> Self {
        let r = &x.rotation;
        let (ll, la, aa) = (axis.congruence(r, &self.ll), axis.congruence(r, &self.la), axis.congruence(r, &self.aa));
        if at_origin {
            return Self { ll, la, aa };
        }
        // `[t]× M` column by column and `M [t]×` row by row as cross products: the dense
        // products without their zero diagonal terms.
        let t = &x.translation;
        let cross_left = |m: &Matrix3<f64>| {
            let column = |c: usize| t.cross(&Vector3::new(m[(0, c)], m[(1, c)], m[(2, c)]));
            Matrix3::from_columns(&[column(0), column(1), column(2)])
        };
        let (sb, sa) = (cross_left(&la), cross_left(&ll));
        let row = |r: usize| Vector3::new(sa[(r, 0)], sa[(r, 1)], sa[(r, 2)]).cross(t).transpose();
        let sas = Matrix3::from_rows(&[row(0), row(1), row(2)]);
        Self { la: la + sa.transpose(), aa: aa + sb + sb.transpose() - sas, ll }
    }

    /// The dense symmetric 6×6 matrix.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.ll);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.la);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.la.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.aa);
        out
    }
}

/// `m −= a bᵀ` for an `m` that stays symmetric (`a ∥ b`): the upper triangle, mirrored.
#[inline(always)]
fn subtract_symmetric_outer(m: &mut Matrix3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) {
    let (xx, yy, zz) = (m.m11 - a.x * b.x, m.m22 - a.y * b.y, m.m33 - a.z * b.z);
    let (xy, xz, yz) = (m.m12 - a.x * b.y, m.m13 - a.x * b.z, m.m23 - a.y * b.z);
    *m = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
}

/// `r m rᵀ` for a symmetric `m`: `r m` in full, then the upper triangle of the product with
/// `rᵀ`, mirrored.
#[inline]
pub fn symmetric_congruence(r: &Matrix3<f64>, m: &Matrix3<f64>) -> Matrix3<f64> {
    let a = r * m;
    let e = |i: usize, c: usize| a[(i, 0)] * r[(c, 0)] + a[(i, 1)] * r[(c, 1)] + a[(i, 2)] * r[(c, 2)];
    let (xx, yy, zz, xy, xz, yz) = (e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2));
    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}

impl AddAssign for ArticulatedInertia {
    #[inline]
    fn add_assign(&mut self, rhs: Self) {
        self.ll += rhs.ll;
        self.la += rhs.la;
        self.aa += rhs.aa;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn block_transform_matches_dense_congruence() {
        let body = Inertia::new(
            0.8,
            Vector3::new(0.05, 0.02, -0.1),
            Matrix3::new(0.01, 0.0, 0.001, 0.0, 0.02, 0.0, 0.001, 0.0, 0.015),
        );
        let mut ia = ArticulatedInertia::from(&body);
        assert!((ia.to_matrix() - body.to_matrix()).norm() < 1e-16);
        // Make it non-rigid-body like, as after a joint projection.
        let u = ia.mul_motion(&Motion::new(Vector3::zeros(), Vector3::y()));
        ia.subtract_outer(&u, 0.5 / u.angular.y);
        let x = Se3::new(*Rotation3::from_euler_angles(0.2, -0.4, 0.9).matrix(), Vector3::new(0.1, -0.3, 0.25));
        // Dense reference: X* I X⁻¹ with X the motion transform of `x`.
        let mut xm = Matrix6::zeros();
        for k in 0..6 {
            let mut e = nalgebra::Vector6::zeros();
            e[k] = 1.0;
            xm.set_column(k, &x.act_motion(&Motion::from_vector(&e)).to_vector());
        }
        let xm_inv = xm.try_inverse().unwrap();
        let dense = xm_inv.transpose() * ia.to_matrix() * xm_inv;
        assert!((ia.transformed(&x).to_matrix() - dense).norm() < 1e-13);
        // About a coordinate axis, the sparse form gives the same result (with and without a
        // translation).
        for (k, t) in [(1, x.translation), (2, nalgebra::Vector3::zeros())] {
            let axis = CoordinateAxis::of(&nalgebra::Vector3::ith(k, 1.0)).unwrap();
            let turn = Rotation3::from_axis_angle(&nalgebra::Vector3::ith_axis(k), 0.7);
            let mut r = *turn.matrix();
            for m in (0..3).filter(|&m| m != k) {
                r[(k, m)] = 0.0;
                r[(m, k)] = 0.0;
            }
            let x = Se3::new(r, t);
            assert_eq!(ia.transformed_about(&x, axis, t == nalgebra::Vector3::zeros()), ia.transformed(&x));
        }
        // And a rigid-body inertia transforms like its compact form.
        let rigid = ArticulatedInertia::from(&body).transformed(&x).to_matrix();
        assert!((rigid - body.transformed(&x).to_matrix()).norm() < 1e-14);
    }

    #[test]
    fn symmetric_products_match_dense_ones() {
        let body = Inertia::new(
            0.8,
            Vector3::new(0.05, 0.02, -0.1),
            Matrix3::new(0.01, 0.0, 0.001, 0.0, 0.02, 0.0, 0.001, 0.0, 0.015),
        );
        let r = *Rotation3::from_euler_angles(0.2, -0.4, 0.9).matrix();
        let dense = r * body.rotational * r.transpose();
        let sym = symmetric_congruence(&r, &body.rotational);
        assert!((sym - dense).amax() < 1e-17, "{}", (sym - dense).amax());
        assert_eq!(sym, sym.transpose());
        let mut ia = ArticulatedInertia::from(&body).transformed(&Se3::new(r, Vector3::new(0.1, -0.3, 0.25)));
        let u = ia.mul_motion(&Motion::new(Vector3::new(0.1, 0.0, 0.2), Vector3::y()));
        let mut reference = ia.to_matrix();
        let uv = nalgebra::Vector6::new(u.linear.x, u.linear.y, u.linear.z, u.angular.x, u.angular.y, u.angular.z);
        reference -= uv * uv.transpose() * 0.5;
        ia.subtract_outer(&u, 0.5);
        assert!((ia.to_matrix() - reference).amax() < 1e-15);
        assert_eq!(ia.ll, ia.ll.transpose());
        assert_eq!(ia.aa, ia.aa.transpose());
    }
}
