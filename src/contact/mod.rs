//! Foot–terrain contact: parry3d (f64) contact manifolds and a compliant force law.
//!
//! Detection ([`detect`]) keeps one persistent parry [`ContactManifold`] per (foot shape,
//! terrain box) pair, so that parry's feature-id matching carries each contact point's friction
//! anchor from one step to the next. The force law ([`force`]) is a spring–damper in the normal
//! direction that never pulls, and spring-anchored Coulomb friction: each contact point is tied
//! to an anchor on the terrain by a tangential spring–damper whose force is capped at μ·f_n; when
//! the cap is reached the anchor slides (the contact slips). Spring-anchored friction holds a
//! standing robot exactly still (regularised viscous friction lets it creep) and stays stable
//! at the 1 ms step.
//!
//! [`ContactManifold`]: parry3d_f64::query::ContactManifold

pub mod detect;
mod error;
pub mod force;

pub use detect::{ContactBody, ContactGeometry, ContactPoint, ContactState};
pub use error::ContactError;
pub use force::ContactParams;
