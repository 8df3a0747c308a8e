//! Helpers shared by the integration tests.

use std::ffi::OsStr;
use std::process::{Command, Output};

/// Runs the `rerun` CLI (`pip install rerun-sdk==0.36.3`) with `args`; see [`run_cli`]. CI is
/// recognised by the `CI` variable, which `.ci/run` and CI services set.
pub fn rerun_cli(args: &[&OsStr]) -> Option<Output> {
    run_cli("rerun", args, std::env::var_os("CI").is_some())
}

/// Runs `program` with `args`. If it cannot be started, a developer's run skips the check with
/// a note (`None`), but in CI (`ci`) the test fails: there a check must never pass silently.
pub fn run_cli(program: &str, args: &[&OsStr], ci: bool) -> Option<Output> {
    match Command::new(program).args(args).output() {
        Ok(out) => Some(out),
        Err(e) if ci => panic!("CI is set but `{program}` cannot be run ({e}): install rerun-sdk==0.36.3"),
        Err(_) => {
            eprintln!("note: `{program}` not on PATH, skipping `{program} {}`", args[0].to_string_lossy());
            None
        }
    }
}
