//! Entity paths: the single place where the layout documented in [`super`] is spelled out.

/// Static terrain boxes.
pub const TERRAIN: &str = "world/terrain";
/// Static reference line (the paper's middle line).
pub const REFERENCE_LINE: &str = "world/reference_line";
/// Top view (2D, x forward to the right, y left drawn upwards): terrain outlines.
pub const TOP_TERRAIN: &str = "top/terrain";
/// Top view: reference line.
pub const TOP_REFERENCE_LINE: &str = "top/reference_line";
/// Root of the optimiser entities.
pub const OPTIMIZERS: &str = "optimizers";
/// Stabiliser's horizontal torso reference shift, under a controller's root.
pub const STABILIZER_TORSO: &str = "stabilizer/torso";
/// The ZMP the stabiliser measured, under a controller's root.
pub const STABILIZER_ZMP: &str = "stabilizer/zmp";

/// Transform entity of one link.
pub fn link(root: &str, link: &str) -> String {
    format!("{root}/robot/{link}")
}

/// Static shape `index` of one link (child of the link's transform).
pub fn link_shape(root: &str, link_name: &str, index: usize) -> String {
    format!("{}/shapes/{index}", link(root, link_name))
}

/// Static collision shape `index` of one link (child of the link's transform), for robots
/// drawn by their URDF visuals.
pub fn link_collision(root: &str, link_name: &str, index: usize) -> String {
    format!("{}/collision/{index}", link(root, link_name))
}

/// One scalar entity of one joint; `kind` is `error` or `torque`.
pub fn joint(root: &str, joint: &str, kind: &str) -> String {
    format!("{root}/joints/{joint}/{kind}")
}

/// Foot markers of a controller in the top view.
pub fn top_feet(root: &str) -> String {
    format!("top/{root}/feet")
}

/// Mean best-so-far cost of an optimiser.
pub fn best_cost(name: &str) -> String {
    format!("{OPTIMIZERS}/{name}/best_cost")
}

/// Torque histogram of an optimiser.
pub fn torque(name: &str) -> String {
    format!("{OPTIMIZERS}/{name}/torque")
}
