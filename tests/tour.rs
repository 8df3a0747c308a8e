//! The README's five-minute tour, run as a newcomer runs it: each command of its `sh` blocks in a
//! fresh folder, in order, and each printed line the README quotes found in what it printed.

mod common;

use std::ffi::OsStr;
use std::path::Path;
use std::process::Command;

/// One step of the tour: the command line as the README shows it, and the output lines it
/// quotes after it (lines with `…` stand for elided output and are not checked).
#[derive(Debug, PartialEq)]
struct Step {
    command: String,
    quoted: Vec<String>,
}

/// The steps of the README section `## A five-minute tour`.
fn tour(readme: &str) -> Vec<Step> {
    let section = readme.split("\n## A five-minute tour\n").nth(1).expect("README has no tour");
    let section = section.split("\n## ").next().unwrap_or(section);
    let mut steps: Vec<Step> = Vec::new();
    let mut block: Option<&str> = None;
    for line in section.lines() {
        match (block, line.trim_end()) {
            (None, fence) if fence.starts_with("```") => block = Some(&fence[3..]),
            (Some(_), "```") => block = None,
            (Some("sh"), command) if !command.is_empty() => {
                steps.push(Step { command: command.to_owned(), quoted: Vec::new() })
            }
            (Some("text"), out) if !out.contains('…') && !out.trim().is_empty() => {
                steps.last_mut().expect("output before a command").quoted.push(out.trim().to_owned())
            }
            _ => {}
        }
    }
    steps
}

#[test]
fn the_tour_is_read_from_the_readme() {
    let readme =
        "# x\n\n## A five-minute tour\n\n```sh\ncargo run --release\n```\n\n```text\nline one\n…\n  two  \n```\n\n\
                  ```sh\nrerun recordings/*.rrd\n```\n\n## Next\n\n```sh\nnot this\n```\n";
    let want = vec![
        Step { command: "cargo run --release".into(), quoted: vec!["line one".into(), "two".into()] },
        Step { command: "rerun recordings/*.rrd".into(), quoted: vec![] },
    ];
    assert_eq!(tour(readme), want);
}

/// The files in `dir` whose names match `pattern` with one `*` in it.
fn glob(dir: &Path, pattern: &str) -> Vec<std::path::PathBuf> {
    let (folder, name) = pattern.rsplit_once('/').unwrap_or(("", pattern));
    let (prefix, suffix) = name.split_once('*').unwrap_or((name, ""));
    let mut found: Vec<_> = std::fs::read_dir(dir.join(folder))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.starts_with(prefix) && n.ends_with(suffix) && n.len() >= prefix.len() + suffix.len()
        })
        .collect();
    found.sort();
    found
}

#[test]
fn the_readme_tour_runs_as_shown() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let steps = tour(&readme);
    assert!(steps.len() >= 4, "the tour has {} commands: {steps:?}", steps.len());
    // A fresh folder, as after a clone: the defaults write into recordings/ there.
    let dir = common::scratch_dir("tour");
    for step in &steps {
        let words: Vec<&str> = step.command.split_whitespace().collect();
        match words.as_slice() {
            ["cargo", "run", "--release", rest @ ..] => {
                let args = rest.strip_prefix(&["--"]).unwrap_or(rest);
                let out = Command::new(env!("CARGO_BIN_EXE_gaitlab")).args(args).current_dir(&dir).output().unwrap();
                let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
                assert!(out.status.success(), "`{}` failed: {stdout}{stderr}", step.command);
                for line in &step.quoted {
                    assert!(stdout.contains(line.as_str()), "`{}` did not print `{line}`:\n{stdout}", step.command);
                }
            }
            // The viewer itself needs a display; what it opens must be whole recordings.
            ["rerun", pattern] => {
                let files = glob(&dir, pattern);
                assert!(!files.is_empty(), "`{}`: no file matches", step.command);
                let mut args: Vec<&OsStr> = vec![OsStr::new("rrd"), OsStr::new("verify")];
                args.extend(files.iter().map(|f| f.as_os_str()));
                if let Some(out) = common::rerun_cli(&args) {
                    assert!(out.status.success(), "rerun rrd verify: {}", String::from_utf8_lossy(&out.stderr));
                }
            }
            _ => panic!("the tour's command `{}` is not one this test knows how to run", step.command),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
