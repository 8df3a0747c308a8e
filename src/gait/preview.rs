//! ZMP preview control of the cart-table (linear inverted pendulum) model, one horizontal axis
//! at a time (Kajita et al., ICRA 2003; the integral/error formulation of Katayama et al., 1985).
//!
//! Discrete model with the CoM jerk u as input, state x = (c, ċ, c̈), sample time T:
//! x⁺ = A x + B u, ZMP p = C x with C = (1, 0, −z_c/g) (the cart-table ZMP for a CoM at constant
//! height z_c above the ZMP plane). The optimal preview law minimising
//! Σ Q_e e² + R Δu² (e = p − p_ref, Δu the input increment) over the 4-state augmented
//! system (summed error, Δx) is u_k = −G_i Σ e − G_x x_k − Σ_{j=1..N} G_p(j) p_ref(k + j).
use nalgebra::{Matrix3, Matrix4, RowVector3, RowVector4, Vector3, Vector4};

/// Preview sample time (s): 5 ms, fine enough to be linearly interpolated at the 1 kHz
/// simulation rate, coarse enough that a 15 s plan is 3000 samples.
pub const PREVIEW_DT: f64 = 0.005;
/// Preview horizon (s): about ten pendulum time constants √(z_c/g) ≈ 0.14 s, so the
/// truncated preview gains are negligible (Kajita used 1.6 s for a 0.8 m CoM).
pub const PREVIEW_HORIZON: f64 = 1.6;
/// Weight of the ZMP error.
pub const Q_ERROR: f64 = 1.0;
/// Weight of the jerk increment: small, so the ZMP tracks closely (Kajita's 1e-6 relative to
/// Q_e = 1).
pub const R_INPUT: f64 = 1e-6;
/// Standard gravity (m/s²), the model's |g|.
pub const GRAVITY: f64 = 9.81;

/// Preview controller for one axis (immutable gains).
#[derive(Debug, Clone)]
pub struct PreviewController {
    a: Matrix3<f64>,
    b: Vector3<f64>,
    c: RowVector3<f64>,
    gi: f64,
    gx: RowVector3<f64>,
    gp: Vec<f64>,
}

/// Solves the discrete algebraic Riccati equation P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA by
/// fixed-point iteration from P = Q (converges for a stabilisable, detectable pair).
fn solve_dare(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Matrix4<f64>, r: f64) -> Matrix4<f64> {
    let mut p = *q;
    for _ in 0..100_000 {
        let pb = p * b;
        let next = q + a.transpose() * p * a - a.transpose() * pb * pb.transpose() * a / (r + b.dot(&pb));
        let change = (next - p).abs().max();
        p = next;
        if change <= 1e-12 * p.abs().max() {
            break;
        }
    }
    p
}

impl PreviewController {
    /// Gains for CoM height `z_c` (m) above the ZMP plane, sample time `dt` (s) and preview
    /// horizon `horizon` (s).
    pub fn new(z_c: f64, dt: f64, horizon: f64) -> Self {
        let a = Matrix3::new(1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
        let b = Vector3::new(dt.powi(3) / 6.0, dt * dt / 2.0, dt);
        let c = RowVector3::new(1.0, 0.0, -z_c / GRAVITY);
        // Augmented system (summed ZMP error, state increment).
        let mut at = Matrix4::zeros();
        at[(0, 0)] = 1.0;
        at.fixed_view_mut::<1, 3>(0, 1).copy_from(&(c * a));
        at.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
        let bt = Vector4::new((c * b)[0], b.x, b.y, b.z);
        let q = Matrix4::from_diagonal(&Vector4::new(Q_ERROR, 0.0, 0.0, 0.0));
        let p = solve_dare(&at, &bt, &q, R_INPUT);
        let scale = 1.0 / (R_INPUT + bt.dot(&(p * bt)));
        let k: RowVector4<f64> = scale * bt.transpose() * p * at;
        let closed = at - bt * k;
        let n = (horizon / dt).round() as usize;
        let mut x = -closed.transpose() * p * Vector4::x();
        let mut gp = Vec::with_capacity(n);
        gp.push(-k[0]);
        for _ in 1..n {
            gp.push(scale * bt.dot(&x));
            x = closed.transpose() * x;
        }
        PreviewController { a, b, c, gi: k[0], gx: RowVector3::new(k[1], k[2], k[3]), gp }
    }

    /// CoM states (c, ċ, c̈) at every sample of `zmp_ref`, starting from `x0`; the reference is
    /// held at its last value beyond its end.
    pub fn track(&self, zmp_ref: &[f64], x0: Vector3<f64>) -> Vec<Vector3<f64>> {
        let last = zmp_ref.last().copied().unwrap_or(0.0);
        let reference = |i: usize| zmp_ref.get(i).copied().unwrap_or(last);
        let mut x = x0;
        let mut error_sum = 0.0;
        let mut out = Vec::with_capacity(zmp_ref.len());
        for k in 0..zmp_ref.len() {
            out.push(x);
            error_sum += (self.c * x)[0] - reference(k);
            let preview: f64 = self.gp.iter().enumerate().map(|(j, g)| g * reference(k + j + 1)).sum();
            let u = -self.gi * error_sum - (self.gx * x)[0] - preview;
            x = self.a * x + self.b * u;
        }
        out
    }

    /// ZMP of a CoM state: C x = c − (z_c/g) c̈.
    pub fn zmp(&self, x: &Vector3<f64>) -> f64 {
        (self.c * x)[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dare_residual_vanishes() {
        let a = Matrix4::new(1.0, 0.1, 0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0, 0.0, 0.9);
        let b = Vector4::new(0.0, 0.0, 0.0, 1.0);
        let q = Matrix4::identity();
        let p = solve_dare(&a, &b, &q, 0.5);
        let pb = p * b;
        let residual = q + a.transpose() * p * a - a.transpose() * pb * pb.transpose() * a / (0.5 + b.dot(&pb)) - p;
        assert!(residual.abs().max() < 1e-9 * p.abs().max());
    }

    /// A step of the reference: the CoM starts moving before it (preview), the ZMP then settles
    /// on the new value and the CoM comes to rest over it.
    #[test]
    fn tracks_a_zmp_step_with_anticipation() {
        let ctrl = PreviewController::new(0.2, PREVIEW_DT, PREVIEW_HORIZON);
        let reference: Vec<f64> = (0..1000).map(|i| if i < 400 { 0.0 } else { 0.05 }).collect();
        let states = ctrl.track(&reference, Vector3::zeros());
        assert!(states[390].x > 1e-4, "no anticipation: {}", states[390].x);
        let end = states.last().unwrap();
        assert!((end.x - 0.05).abs() < 1e-4 && end.y.abs() < 1e-4);
        assert!((ctrl.zmp(end) - 0.05).abs() < 1e-4);
        // The horizon truncates gains that have decayed by more than four orders of magnitude.
        assert!(ctrl.gp.last().unwrap().abs() < 1e-4 * ctrl.gp[0].abs());
    }
}
