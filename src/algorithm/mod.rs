//! Rigid-body algorithms as free functions over `(&Model, &mut Data, …)`, Pinocchio style.
//!
//! The equation of motion they share (the paper's eq. 5 with a floating base, armature and
//! passive damping) is
//!
//! `M(q) v̇ + b(q, v) + D v = τ + Σᵢ Jᵢᵀ fᵢ`
//!
//! where `M` includes the armature on the joint diagonal, `b` holds Coriolis, centrifugal and
//! gravity terms, and `D = diag(0₆, damping)` is the URDF's viscous joint damping. **Damping is
//! part of the dynamics, not of `τ`**: `τ` is the actuator torque (zero on the 6 base rows),
//! [`rnea`] returns `M v̇ + b + D v`, [`aba`] solves for `v̇` given `τ`, so
//! `rnea(q, v, aba(q, v, τ)) = τ` holds exactly. External forces `fᵢ` are spatial forces on
//! link `i` expressed in the **world frame about the world origin** (see
//! [`Force::at_point`](crate::spatial::Force::at_point)); pass `&[]` for none, otherwise one
//! entry per link.

mod aba;
mod configuration;
mod crba;
mod energy;
mod kinematics;
mod rnea;

pub use aba::{aba, aba_after_kinematics};
pub use configuration::{difference, integrate, integrate_in_place};
pub use crba::crba;
pub use energy::{center_of_mass, center_of_mass_at, centroidal_momentum, kinetic_energy, momentum, potential_energy};
pub(crate) use kinematics::update_velocities;
pub use kinematics::{forward_kinematics, forward_kinematics_velocity, point_velocity};
pub use rnea::{gravity_torque, nonlinear_effects, rnea, rnea_with_forces};

#[cfg(test)]
mod test_models;
