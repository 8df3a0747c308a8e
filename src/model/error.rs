use std::path::PathBuf;

/// Why a URDF could not be turned into a [`super::Model`]. Every message names the source
/// (the file path, or `<string>` for [`super::Model::from_urdf_str`]) and the offending item.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read (missing, unreadable, not UTF-8).
    #[error("cannot read URDF file `{}`: {source}", path.display())]
    Read {
        /// The path that was given.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The text is not well-formed XML or not a valid URDF document.
    #[error("malformed URDF in {origin}: {message}")]
    Malformed {
        /// File path or `<string>`.
        origin: String,
        /// The parser's description.
        message: String,
    },
    /// A moving link has no usable inertia (urdf-rs turns a missing `<inertial>` into zeros).
    #[error(
        "{origin}: link `{link}` has mass {mass} kg and/or an inertia tensor with a negative \
         moment; every moving link (with the fixed links merged into it) needs an <inertial> with \
         positive mass, or none at all between two joints"
    )]
    InvalidInertia {
        /// File path or `<string>`.
        origin: String,
        /// The link (after merging its fixed-joint children).
        link: String,
        /// Its mass.
        mass: f64,
    },
    /// A joint type other than revolute, continuous or fixed.
    #[error(
        "{origin}: joint `{joint}` has unsupported type `{kind}` \
         (only revolute, continuous and fixed are supported)"
    )]
    UnsupportedJoint {
        /// File path or `<string>`.
        origin: String,
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A revolute joint with a zero or non-finite axis.
    #[error("{origin}: joint `{joint}` has an invalid axis {axis:?}")]
    InvalidAxis {
        /// File path or `<string>`.
        origin: String,
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A collision geometry that has no [`super::Shape`] counterpart (mesh, capsule) or has
    /// non-positive dimensions.
    #[error("{origin}: link `{link}` has an unsupported collision geometry: {problem}")]
    UnsupportedGeometry {
        /// File path or `<string>`.
        origin: String,
        /// The link.
        link: String,
        /// What is wrong.
        problem: String,
    },
    /// A number outside its domain: not finite (NaN, ±inf, anywhere in an origin, an inertia,
    /// a mass, an axis, a limit or a damping), or a negative effort or velocity limit.
    #[error("{origin}: {item} has {field} {}, which must be {requirement}", show(values))]
    InvalidNumber {
        /// File path or `<string>`.
        origin: String,
        /// The link or joint, as "link `name`" or "joint `name`".
        item: String,
        /// The URDF field, e.g. `<origin xyz>` or `<limit effort>`.
        field: &'static str,
        /// Its values as read.
        values: Vec<f64>,
        /// What they must be (`finite`, `finite and non-negative`).
        requirement: &'static str,
    },
    /// A revolute joint whose lower position limit is above its upper one.
    #[error("{origin}: joint `{joint}` has <limit lower> {lower} above <limit upper> {upper}")]
    ReversedLimits {
        /// File path or `<string>`.
        origin: String,
        /// The joint.
        joint: String,
        /// Its lower limit (rad).
        lower: f64,
        /// Its upper limit (rad).
        upper: f64,
    },
    /// Something the loader does not take (xacro, SDF, a mimic joint that moves, ...).
    #[error("{origin}: unsupported: {what}")]
    Unsupported {
        /// File path or `<string>`.
        origin: String,
        /// What, and what to do instead.
        what: String,
    },
    /// A file the URDF refers to could not be found.
    #[error("{origin}: link `{link}`: {source}")]
    Resolve {
        /// File path or `<string>`.
        origin: String,
        /// The link whose geometry names the file.
        link: String,
        /// Where it was looked for.
        source: super::resolve::ResolveError,
    },
    /// A mesh file could not be used.
    #[error("{origin}: link `{link}`: {source}")]
    Mesh {
        /// File path or `<string>`.
        origin: String,
        /// The link whose geometry names the file.
        link: String,
        /// What is wrong with it.
        source: super::mesh::MeshError,
    },
    /// The links and joints do not form one tree with a single root.
    #[error("{origin}: links do not form a single tree: {problem}")]
    NotATree {
        /// File path or `<string>`.
        origin: String,
        /// What is wrong (names the links/joints involved).
        problem: String,
    },
}

/// One value as itself, several as a list: `NaN`, `[NaN, 0.0, 0.0]`.
fn show(values: &[f64]) -> String {
    match values {
        [one] => one.to_string(),
        _ => format!("{values:?}"),
    }
}
