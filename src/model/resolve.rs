//! Finding the files a URDF names: `package://`, `file://` and plain paths.
//!
//! `package://NAME/path` is looked up as Pinocchio and Drake do it, in this order:
//! 1. each `--package-dir DIR` ([`PackageSearch::dirs`]): `DIR/NAME/path`, or `DIR/path` when
//!    `DIR/package.xml` names `NAME`;
//! 2. each entry of `ROS_PACKAGE_PATH`, the same way;
//! 3. the folders above the URDF, nearest first: `A/NAME/path`, or `A/path` when `A` is called
//!    `NAME` or its `package.xml` names it.
//!
//! `package:///path` (an empty name, a habit of some exporters) is `ROOT/path` for the same
//! roots. `file:///abs` and absolute paths are taken as they are; relative paths are relative
//! to the URDF's folder. When a file is not found exactly, a name that differs only in letter
//! case is taken (`foot.STL` for `foot.stl`): URDFs written on case-insensitive file systems
//! do this. Unlike ROS, no root is searched recursively: the error lists every place tried, so
//! a user sees at once which `--package-dir` to add.

use std::path::{Path, PathBuf};

/// Why a URDF's file reference could not be turned into a file.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ResolveError {
    /// No candidate exists; every path tried is listed.
    #[error("`{uri}` not found; tried {}", list(tried))]
    NotFound {
        /// The reference as the URDF writes it.
        uri: String,
        /// Every candidate, in the order tried.
        tried: Vec<PathBuf>,
    },
    /// No search root holds package `name`.
    #[error(
        "`{uri}`: unknown package `{name}` (no --package-dir, ROS_PACKAGE_PATH entry or folder above \
         the URDF holds it; looked in {})",
        list(roots)
    )]
    UnknownPackage {
        /// The reference as the URDF writes it.
        uri: String,
        /// The package's name.
        name: String,
        /// The roots looked in.
        roots: Vec<PathBuf>,
    },
    /// A scheme other than `package://` and `file://` (e.g. `http://`).
    #[error("`{uri}`: unsupported URI scheme (only package://, file:// and paths)")]
    Scheme {
        /// The reference as the URDF writes it.
        uri: String,
    },
}

fn list(paths: &[PathBuf]) -> String {
    match paths {
        [] => "nothing (no search roots)".to_owned(),
        _ => paths.iter().map(|p| format!("`{}`", p.display())).collect::<Vec<_>>().join(", "),
    }
}

/// Where `package://` references are looked up (see the module docs for the order).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PackageSearch {
    /// `--package-dir` folders, in the order given.
    pub dirs: Vec<PathBuf>,
    /// `ROS_PACKAGE_PATH` entries.
    pub ros: Vec<PathBuf>,
}

impl PackageSearch {
    /// The given folders, then `ROS_PACKAGE_PATH` from the environment.
    pub fn with_environment(dirs: Vec<PathBuf>) -> Self {
        let ros = std::env::var_os("ROS_PACKAGE_PATH")
            .map(|v| std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()).collect())
            .unwrap_or_default();
        Self { dirs, ros }
    }

    /// The file `uri` names, for a URDF in folder `urdf_dir`.
    pub fn resolve(&self, uri: &str, urdf_dir: &Path) -> Result<PathBuf, ResolveError> {
        if let Some(rest) = uri.strip_prefix("package://") {
            return self.package(uri, rest, urdf_dir);
        }
        let path = match uri.strip_prefix("file://") {
            Some(rest) => PathBuf::from(rest),
            None if uri.contains("://") => return Err(ResolveError::Scheme { uri: uri.to_owned() }),
            None => PathBuf::from(uri),
        };
        let path = if path.is_absolute() { path } else { urdf_dir.join(path) };
        existing(&path).ok_or_else(|| ResolveError::NotFound { uri: uri.to_owned(), tried: vec![path] })
    }

    fn package(&self, uri: &str, rest: &str, urdf_dir: &Path) -> Result<PathBuf, ResolveError> {
        let (name, path) = rest.split_once('/').unwrap_or((rest, ""));
        let path = path.trim_start_matches('/');
        let ancestors: Vec<PathBuf> = absolute(urdf_dir).ancestors().map(Path::to_path_buf).collect();
        let roots: Vec<&PathBuf> = self.dirs.iter().chain(&self.ros).chain(&ancestors).collect();
        let mut tried = Vec::new();
        let mut package_found = name.is_empty();
        for root in &roots {
            let candidates: Vec<PathBuf> = if name.is_empty() {
                vec![root.join(path)]
            } else {
                let mut c = vec![root.join(name).join(path)];
                package_found |= root.join(name).is_dir();
                if names_package(root, name) {
                    package_found = true;
                    c.push(root.join(path));
                }
                c
            };
            for candidate in candidates {
                if let Some(found) = existing(&candidate) {
                    return Ok(found);
                }
                tried.push(candidate);
            }
        }
        if !package_found {
            let roots = roots.into_iter().cloned().collect();
            return Err(ResolveError::UnknownPackage { uri: uri.to_owned(), name: name.to_owned(), roots });
        }
        Err(ResolveError::NotFound { uri: uri.to_owned(), tried })
    }
}

/// Whether folder `dir` is package `name`: its `package.xml` says `<name>NAME</name>`, or,
/// without one, the folder is called `name`.
fn names_package(dir: &Path, name: &str) -> bool {
    match std::fs::read_to_string(dir.join("package.xml")) {
        Ok(xml) => xml.split("<name>").nth(1).and_then(|s| s.split("</name>").next()).is_some_and(|n| n.trim() == name),
        Err(_) => dir.file_name().is_some_and(|n| n == name),
    }
}

/// `path` made absolute against the current folder (for the ancestors walk).
fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// `path` when it is a file, else a file in its folder whose name differs only in case.
fn existing(path: &Path) -> Option<PathBuf> {
    if path.is_file() {
        return Some(path.to_path_buf());
    }
    let (dir, name) = (path.parent()?, path.file_name()?.to_str()?);
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .find(|e| e.file_name().to_str().is_some_and(|n| n.eq_ignore_ascii_case(name)) && e.path().is_file())
        .map(|e| e.path())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A folder tree: `root/share/pkg/meshes/Foot.STL`, `root/share/pkg/urdf/`, and
    /// `root/other/package.xml` naming `renamed`, with `root/other/m.obj`.
    fn tree() -> (PathBuf, PathBuf) {
        let root = std::env::temp_dir().join(format!(
            "gaitlab-resolve-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("share/pkg/meshes")).unwrap();
        std::fs::create_dir_all(root.join("share/pkg/urdf")).unwrap();
        std::fs::create_dir_all(root.join("other")).unwrap();
        std::fs::write(root.join("share/pkg/meshes/Foot.STL"), "solid").unwrap();
        std::fs::write(root.join("other/package.xml"), "<package><name> renamed </name></package>").unwrap();
        std::fs::write(root.join("other/m.obj"), "v 0 0 0").unwrap();
        let urdf_dir = root.join("share/pkg/urdf");
        (root, urdf_dir)
    }

    #[test]
    fn every_form_resolves_and_case_is_forgiven() {
        let (root, urdf_dir) = tree();
        let foot = root.join("share/pkg/meshes/Foot.STL");
        let search = PackageSearch { dirs: vec![root.join("other")], ros: vec![] };
        // The folders above the URDF hold `pkg`.
        assert_eq!(search.resolve("package://pkg/meshes/foot.stl", &urdf_dir).unwrap(), foot);
        // Empty package name: a root's own path.
        assert_eq!(search.resolve("package:///pkg/meshes/Foot.STL", &urdf_dir).unwrap(), foot);
        // A --package-dir whose package.xml names the package.
        assert_eq!(search.resolve("package://renamed/m.obj", &urdf_dir).unwrap(), root.join("other/m.obj"));
        // Plain relative, file:// absolute.
        assert_eq!(search.resolve("../meshes/Foot.STL", &urdf_dir).unwrap(), urdf_dir.join("../meshes/Foot.STL"));
        let uri = format!("file://{}", foot.display());
        assert_eq!(search.resolve(&uri, &urdf_dir).unwrap(), foot);
        std::fs::remove_dir_all(root).unwrap();
    }

    #[test]
    fn a_missing_file_names_every_place_tried_and_an_unknown_package_its_roots() {
        let (root, urdf_dir) = tree();
        let search = PackageSearch { dirs: vec![root.join("other")], ros: vec![root.join("ros")] };
        let err = search.resolve("package://pkg/meshes/hand.stl", &urdf_dir).unwrap_err();
        let ResolveError::NotFound { tried, .. } = &err else { panic!("{err}") };
        assert_eq!(tried[0], root.join("other/pkg/meshes/hand.stl"));
        assert_eq!(tried[1], root.join("ros/pkg/meshes/hand.stl"));
        assert!(tried.contains(&root.join("share/pkg/meshes/hand.stl")), "{err}");
        assert!(err.to_string().contains("other/pkg/meshes/hand.stl"), "{err}");
        let err = search.resolve("package://nobody/x.stl", &urdf_dir).unwrap_err();
        assert!(matches!(err, ResolveError::UnknownPackage { ref name, .. } if name == "nobody"), "{err}");
        assert!(err.to_string().contains("unknown package `nobody`"), "{err}");
        assert!(matches!(search.resolve("http://x/y.stl", &urdf_dir), Err(ResolveError::Scheme { .. })));
        std::fs::remove_dir_all(root).unwrap();
    }
}
