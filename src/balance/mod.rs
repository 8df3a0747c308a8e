//! Balance: measures from the contact forces (ZMP, support polygon, balance margin) and the
//! stabiliser that every joint controller shares.

pub mod stabilizer;
pub mod zmp;

pub use stabilizer::{Correction, Stabilizer, StabilizerGains};
pub use zmp::{measured_zmp, support_polygon, Balance};
