//! Whether an output file can be written: checked before any work starts, so that a typo in
//! an output path costs nothing. The one check behind every command's outputs and the
//! recordings' files.

use std::fs::OpenOptions;
use std::path::Path;

/// Fails with the OS error unless `path` can be created or written. An existing file is left
/// as it is (opened without truncation); a file created by the check is removed again.
pub fn check_writable(path: &Path) -> std::io::Result<()> {
    let existed = path.exists();
    OpenOptions::new().append(true).create(true).open(path)?;
    if !existed {
        std::fs::remove_file(path)?;
    }
    Ok(())
}

/// Longest name [`check_name`] accepts.
pub const MAX_NAME_LEN: usize = 64;

/// Checks a name that becomes part of output file names (a terrain's or a scenario's, e.g.
/// `compare-<terrain>.rrd`, `worst-<scenario>.rrd`): 1–64 ASCII letters, digits, `-`, `_` or
/// `.`, not starting with `.`. A `/` would put the file in another folder, a space or an empty
/// name makes files that shells and `rerun *.rrd` handle badly. Returns the reason it is not.
pub fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() || name.len() > MAX_NAME_LEN {
        return Err(format!("must be 1–{MAX_NAME_LEN} characters, got {} ({name:?})", name.len()));
    }
    if name.starts_with('.') || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)) {
        return Err(format!(
            "{name:?} must use only letters, digits, `-`, `_` and `.` (not first): it names output files"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_for_file_names() {
        for good in ["flat", "stairs-up-r20-t150", "uneven_4mm", "v1.2"] {
            assert_eq!(check_name(good), Ok(()), "{good}");
        }
        for bad in ["", "a/b", "../x", "a b", ".hidden", "é", &"x".repeat(65)] {
            assert!(check_name(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn a_writable_path_is_left_as_it_was_and_an_unwritable_one_fails() {
        let dir = std::env::temp_dir().join(format!("gaitlab-writable-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let new = dir.join("new.json");
        check_writable(&new).unwrap();
        assert!(!new.exists());
        let old = dir.join("old.json");
        std::fs::write(&old, "keep").unwrap();
        check_writable(&old).unwrap();
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "keep");
        assert!(check_writable(&old.join("under-a-file.json")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
