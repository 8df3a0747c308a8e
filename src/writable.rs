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

#[cfg(test)]
mod tests {
    use super::*;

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
