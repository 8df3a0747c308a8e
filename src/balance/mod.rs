//! Balance measures from the measured contact forces: ZMP, support polygon, balance margin.

pub mod zmp;

pub use zmp::{measured_zmp, support_polygon, Balance};
