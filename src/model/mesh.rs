//! Triangle meshes from STL (binary and ASCII), OBJ and Collada files, and the convex hulls
//! they collide as.
//!
//! Files are parsed by the `mesh-loader` crate. What it leaves to us: Collada's `<up_axis>`
//! (turned into our z-up frame here; its `<unit meter>` the crate applies), the URDF `scale`
//! (a mirroring scale, negative determinant, also flips each triangle's order so the outside
//! stays outside), and the checks that keep a bad file from reaching the simulation.
//!
//! A collision mesh collides as its convex hull, as in MuJoCo. A hull of more than
//! [`MAX_HULL_VERTICES`] vertices is simplified to the hull of that many of its vertices,
//! chosen by farthest-point sampling from the extreme points along the axes: the simplified
//! hull lies inside the true one, keeps its extent along x, y and z exactly, and contact with
//! it stays cheap (a real robot's foot mesh has hulls of a few hundred vertices).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Point3, Vector3};

/// Most vertices a collision hull keeps (see the module docs).
pub const MAX_HULL_VERTICES: usize = 64;

/// Most vertices a mesh file may have: a few times the largest mesh of the zoo robots (the
/// Talos torso, ≈ 60 k), far below what would take seconds to hull.
pub const MAX_MESH_VERTICES: usize = 2_000_000;

/// Why a mesh file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read or parsed (the parser's message, with its line when it has one).
    #[error("mesh `{}`: {message}", path.display())]
    Parse {
        /// The resolved file.
        path: PathBuf,
        /// What the reader or parser said.
        message: String,
    },
    /// The file holds no triangle.
    #[error("mesh `{}` has no triangles", path.display())]
    Empty {
        /// The resolved file.
        path: PathBuf,
    },
    /// A vertex is NaN or infinite, or a triangle names a vertex that does not exist.
    #[error("mesh `{}`: {problem}", path.display())]
    Invalid {
        /// The resolved file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// More vertices than [`MAX_MESH_VERTICES`].
    #[error("mesh `{}` has {vertices} vertices, more than the {MAX_MESH_VERTICES} accepted", path.display())]
    TooLarge {
        /// The resolved file.
        path: PathBuf,
        /// Its vertex count.
        vertices: usize,
    },
    /// The URDF `scale` is zero, NaN or infinite in some axis.
    #[error("mesh `{}`: scale {scale:?} must be finite and non-zero in every axis", path.display())]
    Scale {
        /// The resolved file.
        path: PathBuf,
        /// The scale as written.
        scale: [f64; 3],
    },
    /// The mesh is flat or a line, so it has no convex hull to collide as.
    #[error("mesh `{}` is flat (all vertices in one plane): it has no convex hull to collide as", path.display())]
    Degenerate {
        /// The resolved file.
        path: PathBuf,
    },
}

/// A triangle mesh in its file's frame (z up, metres, the URDF scale applied).
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// Vertex positions (m).
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// The file's own diffuse colour (linear RGBA), when its material gives one.
    pub color: Option<[f32; 4]>,
}

/// A convex hull: its vertices and triangles (for drawing it), in the link's shape frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Hull {
    /// Vertices (m).
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// How many vertices the full hull had before [`MAX_HULL_VERTICES`] applied.
    pub full_vertices: usize,
}

/// Loads the mesh at `path` with the URDF `scale`.
pub fn load(path: &Path, scale: [f64; 3]) -> Result<TriMesh, MeshError> {
    if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
        return Err(MeshError::Scale { path: path.to_path_buf(), scale });
    }
    let parse = |message: String| MeshError::Parse { path: path.to_path_buf(), message };
    let mut bytes = std::fs::read(path).map_err(|e| parse(e.to_string()))?;
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if !matches!(extension.as_str(), "stl" | "obj" | "dae") {
        return Err(parse(format!("unsupported mesh format `.{extension}` (STL, OBJ and Collada .dae are)")));
    }
    if extension == "stl" && is_binary_stl(&bytes) {
        // A binary STL whose free-text header starts with `solid` (7 of the G1's files, all of
        // Bolt's) is taken for ASCII by the parser: its header is only a comment, so blank it.
        bytes[..5].copy_from_slice(b"     ");
    }
    // The parsers index past the end of some truncated files: a panic there is a bad file.
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    let scene = std::panic::catch_unwind(|| loader.load_from_slice(&bytes, path))
        .map_err(|_| parse("the file is malformed (the parser gave up)".to_owned()))?
        .map_err(|e| parse(e.to_string()))?;
    let color = scene.materials.iter().find_map(|m| m.color.diffuse);
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for mesh in &scene.meshes {
        let base = vertices.len() as u64;
        for f in &mesh.faces {
            if f.iter().any(|&i| i as usize >= mesh.vertices.len()) {
                return Err(MeshError::Invalid {
                    path: path.to_path_buf(),
                    problem: format!(
                        "a triangle names vertex {} of {}",
                        f.iter().max().unwrap_or(&0),
                        mesh.vertices.len()
                    ),
                });
            }
            let index = |i: u32| u32::try_from(base + u64::from(i)).unwrap_or(u32::MAX);
            triangles.push(f.map(index));
        }
        vertices.extend(mesh.vertices.iter().map(|v| Point3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))));
    }
    if vertices.len() > MAX_MESH_VERTICES {
        return Err(MeshError::TooLarge { path: path.to_path_buf(), vertices: vertices.len() });
    }
    if triangles.is_empty() {
        return Err(MeshError::Empty { path: path.to_path_buf() });
    }
    if let Some(bad) = vertices.iter().find(|v| !v.iter().all(|x| x.is_finite())) {
        return Err(MeshError::Invalid { path: path.to_path_buf(), problem: format!("vertex {bad:?} is not finite") });
    }
    let up = if extension == "dae" { collada_up_axis(&bytes) } else { UpAxis::Z };
    let scale = Vector3::from(scale);
    for v in &mut vertices {
        *v = Point3::from(up.to_z_up(v.coords).component_mul(&scale));
    }
    if scale.product() < 0.0 {
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    Ok(TriMesh { vertices, triangles, color })
}

/// Whether `bytes` has exactly the size a binary STL's triangle count (bytes 80–84) implies.
fn is_binary_stl(bytes: &[u8]) -> bool {
    match bytes.get(80..84) {
        Some(n) => {
            let n = u32::from_le_bytes([n[0], n[1], n[2], n[3]]) as u64;
            bytes.len() as u64 == 84 + 50 * n
        }
        None => false,
    }
}

/// Collada's `<up_axis>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum UpAxis {
    X,
    Y,
    Z,
}

impl UpAxis {
    /// A vector of a file with this up axis in the z-up frame (COLLADA 1.4 spec, `up_axis`:
    /// Y_UP has x right, y up, z toward the viewer; X_UP has −y right, x up, z in).
    fn to_z_up(self, v: Vector3<f64>) -> Vector3<f64> {
        match self {
            UpAxis::Z => v,
            UpAxis::Y => Vector3::new(v.x, -v.z, v.y),
            UpAxis::X => Vector3::new(-v.y, -v.z, v.x),
        }
    }
}

/// The `<up_axis>` of a Collada document (Y_UP when absent, as the spec says).
fn collada_up_axis(bytes: &[u8]) -> UpAxis {
    let text = String::from_utf8_lossy(bytes);
    let axis = text.split("<up_axis>").nth(1).and_then(|s| s.split("</up_axis>").next()).map(str::trim);
    match axis {
        Some("Z_UP") => UpAxis::Z,
        Some("X_UP") => UpAxis::X,
        _ => UpAxis::Y,
    }
}

/// The convex hull of `points`, simplified to [`MAX_HULL_VERTICES`] (see the module docs).
pub fn convex_hull(points: &[Point3<f64>], path: &Path) -> Result<Arc<Hull>, MeshError> {
    let degenerate = || MeshError::Degenerate { path: path.to_path_buf() };
    let (full, _) = hull_of(points);
    if full.len() < 4 {
        return Err(degenerate());
    }
    let kept = if full.len() > MAX_HULL_VERTICES { farthest_points(&full, MAX_HULL_VERTICES) } else { full.clone() };
    let (vertices, triangles) = hull_of(&kept);
    if vertices.len() < 4 || !has_volume(&vertices, &triangles) {
        return Err(degenerate());
    }
    Ok(Arc::new(Hull { vertices, triangles, full_vertices: full.len() }))
}

fn hull_of(points: &[Point3<f64>]) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    use parry3d_f64::math::Vector;
    let pts: Vec<Vector> = points.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
    // parry's hull panics on fewer than 3 points and on some flat sets: both are flat meshes.
    match std::panic::catch_unwind(|| parry3d_f64::transformation::convex_hull(&pts)) {
        Ok((v, t)) => (v.into_iter().map(|p| Point3::new(p.x, p.y, p.z)).collect(), t),
        Err(_) => (Vec::new(), Vec::new()),
    }
}

/// Whether the hull encloses a volume: more than a millionth of its extent cubed (a flat
/// mesh's hull is two coincident sheets of zero volume).
fn has_volume(points: &[Point3<f64>], triangles: &[[u32; 3]]) -> bool {
    let extent = points.iter().fold(0.0_f64, |m, p| m.max((p - points[0]).norm()));
    let o = points[0];
    let volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize] - o);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum();
    extent > 0.0 && volume.abs() > 1e-6 * extent.powi(3)
}

/// `n` of `points`: the extremes along ±x, ±y, ±z first, then each time the point farthest
/// from those already taken.
fn farthest_points(points: &[Point3<f64>], n: usize) -> Vec<Point3<f64>> {
    let mut taken: Vec<usize> = Vec::with_capacity(n);
    for axis in 0..3 {
        let by = |a: &&Point3<f64>, b: &&Point3<f64>| a[axis].total_cmp(&b[axis]);
        for i in [
            points.iter().enumerate().min_by(|a, b| by(&a.1, &b.1)).map(|e| e.0),
            points.iter().enumerate().max_by(|a, b| by(&a.1, &b.1)).map(|e| e.0),
        ]
        .into_iter()
        .flatten()
        {
            if !taken.contains(&i) {
                taken.push(i);
            }
        }
    }
    let mut nearest: Vec<f64> = points
        .iter()
        .map(|p| taken.iter().map(|&t| (p - points[t]).norm_squared()).fold(f64::INFINITY, f64::min))
        .collect();
    while taken.len() < n {
        let Some((far, d)) = nearest.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else { break };
        if *d <= 0.0 {
            break;
        }
        taken.push(far);
        let p = points[far];
        for (m, q) in nearest.iter_mut().zip(points) {
            *m = m.min((q - p).norm_squared());
        }
    }
    taken.into_iter().map(|i| points[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, contents: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gaitlab-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, contents).unwrap();
        path
    }

    /// A unit tetrahedron as ASCII STL.
    const TETRA: &str = "solid t\n\
        facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n\
        facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n\
        facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n\
        facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n";

    #[test]
    fn an_ascii_stl_loads_scaled_and_a_mirroring_scale_flips_the_triangles() {
        let path = temp("tetra.stl", TETRA.as_bytes());
        let plain = load(&path, [1.0, 1.0, 1.0]).unwrap();
        assert_eq!(plain.triangles.len(), 4);
        let mirrored = load(&path, [-2.0, 1.0, 1.0]).unwrap();
        let max_x = mirrored.vertices.iter().map(|v| v.x).fold(f64::NEG_INFINITY, f64::max);
        let min_x = mirrored.vertices.iter().map(|v| v.x).fold(f64::INFINITY, f64::min);
        assert_eq!((min_x, max_x), (-2.0, 0.0));
        let (a, b) = (plain.triangles[0], mirrored.triangles[0]);
        assert_eq!([a[0], a[2], a[1]], b);
    }

    #[test]
    fn an_obj_and_a_y_up_collada_load_in_the_z_up_frame() {
        let obj = temp("tri.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        assert_eq!(load(&obj, [1.0; 3]).unwrap().vertices[2], Point3::new(0.0, 1.0, 0.0));
        // One triangle with a vertex at y = 1 in a Y_UP file, in centimetres.
        let dae = r##"<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="0.01"/><up_axis>Y_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>"##;
        let mesh = load(&temp("tri.dae", dae.as_bytes()), [1.0; 3]).unwrap();
        let top = mesh.vertices.iter().map(|v| v.z).fold(f64::NEG_INFINITY, f64::max);
        assert!((top - 0.01).abs() < 1e-9, "{:?}", mesh.vertices);
    }

    #[test]
    fn bad_meshes_are_refused_by_name() {
        let empty = temp("empty.stl", b"solid e\nendsolid e\n");
        assert!(matches!(load(&empty, [1.0; 3]), Err(MeshError::Empty { .. })));
        let nan = temp("nan.obj", b"v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        assert!(matches!(load(&nan, [1.0; 3]), Err(MeshError::Invalid { .. }) | Err(MeshError::Parse { .. })));
        let garbage = temp("garbage.stl", b"\x00\x01 this is no stl");
        let err = load(&garbage, [1.0; 3]).unwrap_err();
        assert!(err.to_string().contains("garbage.stl"), "{err}");
        let bad_dae = temp("bad.dae", b"<COLLADA><library_geometries><geometry>");
        assert!(load(&bad_dae, [1.0; 3]).is_err());
        let tetra = temp("t.stl", TETRA.as_bytes());
        assert!(matches!(load(&tetra, [0.0, 1.0, 1.0]), Err(MeshError::Scale { .. })));
        assert!(matches!(load(&tetra, [f64::NAN, 1.0, 1.0]), Err(MeshError::Scale { .. })));
        let flat =
            load(&temp("flat.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"), [1.0; 3]).unwrap();
        assert!(matches!(convex_hull(&flat.vertices, Path::new("flat.obj")), Err(MeshError::Degenerate { .. })));
    }

    #[test]
    fn a_big_hull_is_capped_inside_the_full_one_with_its_extent_kept() {
        // 2000 points on a sphere of radius 0.1: every one is a hull vertex.
        let points: Vec<Point3<f64>> = (0..2000)
            .map(|i| {
                let (z, a) = (1.0 - 2.0 * (i as f64 + 0.5) / 2000.0, i as f64 * 2.399963);
                let r = (1.0 - z * z).sqrt();
                Point3::new(0.1 * r * a.cos(), 0.1 * r * a.sin(), 0.1 * z)
            })
            .collect();
        let hull = convex_hull(&points, Path::new("ball")).unwrap();
        assert_eq!(hull.full_vertices, 2000);
        assert!(hull.vertices.len() <= MAX_HULL_VERTICES && hull.vertices.len() >= 32);
        assert!(hull.vertices.iter().all(|v| v.coords.norm() <= 0.1 + 1e-12));
        let top = hull.vertices.iter().map(|v| v.z).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(top, points.iter().map(|v| v.z).fold(f64::NEG_INFINITY, f64::max));
    }
}
