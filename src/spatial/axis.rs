use nalgebra::{Matrix3, Vector3};

/// A coordinate axis (x, y or z) that a revolute joint turns about. A rotation about it has
/// four exact zeros, which these products skip (Pinocchio's `JointModelRX/RY/RZ` do the same).
///
/// Each product is the dense one with the zero terms left out: every remaining entry sums the
/// same non-zero terms, so the result is the dense product's bit for bit (up to the sign of a
/// zero). `r` must have the zero pattern of a rotation about this axis, as a joint's
/// [`axis_rotation`](crate::algorithm) about it has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoordinateAxis {
    /// The axis (0 = x).
    k: usize,
}

/// Calls `$f::<K>` for the axis' constant K.
macro_rules! dispatch {
    ($axis:expr, $f:ident($($arg:expr),*)) => {
        match $axis.k {
            0 => $f::<0>($($arg),*),
            1 => $f::<1>($($arg),*),
            _ => $f::<2>($($arg),*),
        }
    };
}

impl CoordinateAxis {
    /// The axis `axis` is exactly, if it is +x, +y or +z.
    pub fn of(axis: &Vector3<f64>) -> Option<Self> {
        let k = (0..3).find(|&k| axis[k] == 1.0)?;
        (axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0).then_some(Self { k })
    }

    /// Index of the axis (0 = x).
    #[inline]
    pub fn index(&self) -> usize {
        self.k
    }

    /// `r a`.
    #[inline(always)]
    pub fn mul(&self, r: &Matrix3<f64>, a: &Matrix3<f64>) -> Matrix3<f64> {
        // `(aᵀ rᵀ)ᵀ`: the transposes only move entries, and each entry multiplies the same
        // pairs in the same order.
        self.mul_right(&a.transpose(), &r.transpose()).transpose()
    }

    /// `a r`.
    #[inline(always)]
    pub fn mul_right(&self, a: &Matrix3<f64>, r: &Matrix3<f64>) -> Matrix3<f64> {
        dispatch!(self, mul_right_k(a, r))
    }

    /// `a rᵀ`.
    #[inline(always)]
    pub fn mul_right_transpose(&self, a: &Matrix3<f64>, r: &Matrix3<f64>) -> Matrix3<f64> {
        // The transpose only moves entries: the same products as `a r` in the same order.
        self.mul_right(a, &r.transpose())
    }

    /// `(r a) rᵀ`.
    #[inline(always)]
    pub fn congruence(&self, r: &Matrix3<f64>, a: &Matrix3<f64>) -> Matrix3<f64> {
        self.mul_right_transpose(&self.mul(r, a), r)
    }

    /// `r v`.
    #[inline(always)]
    pub fn mul_vector(&self, r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        dispatch!(self, mul_vector_k(r, v))
    }

    /// `rᵀ v`.
    #[inline(always)]
    pub fn tr_mul_vector(&self, r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        self.mul_vector(&r.transpose(), v)
    }
}

// The products for a constant axis K (I, J the others in cyclic order): with constant indices
// they compile to straight-line code.

#[inline(always)]
const fn others<const K: usize>() -> (usize, usize) {
    ((K + 1) % 3, (K + 2) % 3)
}

#[inline(always)]
fn mul_right_k<const K: usize>(a: &Matrix3<f64>, r: &Matrix3<f64>) -> Matrix3<f64> {
    let (i, j) = others::<K>();
    let mut out = Matrix3::zeros();
    for c in 0..3 {
        out[(c, K)] = a[(c, K)] * r[(K, K)];
        out[(c, i)] = a[(c, i)] * r[(i, i)] + a[(c, j)] * r[(j, i)];
        out[(c, j)] = a[(c, i)] * r[(i, j)] + a[(c, j)] * r[(j, j)];
    }
    out
}

#[inline(always)]
fn mul_vector_k<const K: usize>(r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let (i, j) = others::<K>();
    let mut out = Vector3::zeros();
    out[K] = r[(K, K)] * v[K];
    out[i] = r[(i, i)] * v[i] + r[(i, j)] * v[j];
    out[j] = r[(j, i)] * v[i] + r[(j, j)] * v[j];
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn sparse_products_equal_the_dense_ones_bit_for_bit() {
        let a = Matrix3::new(0.3, -1.2, 0.7, 2.1, 0.05, -0.4, 1.3, 0.9, -2.2);
        let v = Vector3::new(0.6, -0.35, 1.7);
        for (k, axis) in [Vector3::x(), Vector3::y(), Vector3::z()].iter().enumerate() {
            let ax = CoordinateAxis::of(axis).unwrap();
            assert_eq!(ax.index(), k);
            for angle in [0.3, -1.1, 2.9] {
                // Exact zeros off the axis' row and column, as the joint rotation has.
                let mut r = *Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), angle).matrix();
                for m in (0..3).filter(|&m| m != k) {
                    r[(k, m)] = 0.0;
                    r[(m, k)] = 0.0;
                }
                assert_eq!(ax.mul(&r, &a), r * a);
                assert_eq!(ax.mul_right(&a, &r), a * r);
                assert_eq!(ax.mul_right_transpose(&a, &r), a * r.transpose());
                assert_eq!(ax.mul_vector(&r, &v), r * v);
                assert_eq!(ax.tr_mul_vector(&r, &v), r.tr_mul(&v));
            }
        }
        assert_eq!(CoordinateAxis::of(&Vector3::new(0.0, -1.0, 0.0)), None);
        assert_eq!(CoordinateAxis::of(&Vector3::new(0.6, 0.8, 0.0)), None);
    }
}
