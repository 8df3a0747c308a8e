//! Errors of the inverse kinematics and of the gait planner.

use crate::shown::shown;

/// Why a leg IK target was rejected (never a NaN joint angle).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// A target beyond the straight leg: the hip-to-ankle distance over the leg length (the
    /// closed form), or the first joint's distance to the sole target over what the straight
    /// chain reaches toward it (the numeric IK).
    #[error("IK target out of reach: {distance:.4} m from the hip, the straight leg reaches {max:.4} m")]
    OutOfReach { distance: f64, max: f64 },
    /// A joint angle outside its position limit.
    #[error("IK joint limit: {joint} = {value:.4} rad outside [{lo}, {hi}]")]
    JointLimit { joint: String, value: f64, lo: f64, hi: f64 },
    /// The numeric IK did not reach the target (a pose the leg cannot take, or a warm start
    /// too far from it); `residual` is the 6-D pose error left (m, rad).
    #[error("IK found no solution: pose error {residual:.2e} left")]
    NoSolution { residual: f64 },
}

/// Why a gait could not be planned (names the violated limit and the value).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// A stair riser higher than the legs reach at the given CoM height; `reason` is the
    /// formula of `limit`.
    #[error("stair rise {rise:.4} m exceeds the limit {limit:.4} m = {reason}")]
    RiseTooHigh { rise: f64, limit: f64, reason: &'static str },
    /// A stair tread (the stride of the step-to gait) the rear leg cannot span.
    #[error(
        "stair tread {stride:.4} m exceeds the limit {limit:.4} m = √((thigh + shank)² − h²), \
         h = com_height − com_offset.z − sole_depth (rear leg spanning a tread)"
    )]
    StrideTooLong { stride: f64, limit: f64 },
    /// A tread shorter than the foot plus the margins.
    #[error("stair tread {tread:.4} m shorter than the limit {limit:.4} m = foot_length + 2·nose_clearance")]
    TreadTooShort { tread: f64, limit: f64 },
    /// A descent tread so short that keeping the heel `descent_heel_gap` from the riser behind
    /// would leave more than a quarter of the foot over the lower nose.
    #[error(
        "stair tread {tread:.4} m going down shorter than the limit {limit:.4} m = descent_heel_gap + ¾·foot_length \
         (the toe may overhang the lower nose by a quarter of the foot)"
    )]
    DescentTreadTooShort { tread: f64, limit: f64 },
    /// The route does not suit the planner.
    #[error("route: {0}")]
    Route(String),
    /// Malformed gait-parameter TOML.
    #[error("gait parameters TOML: {0}")]
    ParamToml(String),
    /// A parameter out of its valid range.
    #[error("gait parameter `{name}` = {}: {reason}", shown(.value))]
    Param { name: &'static str, value: f64, reason: &'static str },
    /// A footstep lands where there is no terrain or not on a single surface.
    #[error("footstep {index} at x = {x:.4} m: {reason}")]
    Footstep { index: usize, x: f64, reason: &'static str },
    /// The legs cannot reach a planned pose.
    #[error("IK failed at t = {t:.3} s ({side:?} leg): {source}")]
    Ik { t: f64, side: crate::gait::Side, source: IkError },
}
