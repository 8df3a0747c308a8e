//! The documentation against the code: the command reference `docs/cli.md` is what the clap
//! definitions generate, and the README's length and links hold.

use std::path::Path;
use std::process::Command;

/// The command that regenerates `docs/cli.md`, as the failure message and the docs give it.
const REGENERATE: &str = "cargo run --release -- docs-cli > docs/cli.md";

fn repo(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The Markdown that `gaitlab docs-cli` prints now.
fn generated_reference() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitlab")).arg("docs-cli").output().unwrap();
    assert!(out.status.success(), "gaitlab docs-cli failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// The first line where `a` and `b` differ (1-based) and the two lines.
fn first_difference(a: &str, b: &str) -> Option<(usize, String, String)> {
    let (mut x, mut y) = (a.lines(), b.lines());
    for n in 1.. {
        match (x.next(), y.next()) {
            (None, None) => return None,
            (l, r) if l != r => return Some((n, l.unwrap_or("").to_owned(), r.unwrap_or("").to_owned())),
            _ => {}
        }
    }
    None
}

#[test]
fn the_checked_in_command_reference_is_what_the_code_generates() {
    let generated = generated_reference();
    let checked_in = std::fs::read_to_string(repo("docs/cli.md")).unwrap_or_default();
    if let Some((line, have, want)) = first_difference(&checked_in, &generated) {
        panic!(
            "docs/cli.md is not what the command line generates (line {line}: the file has `{have}`, the code \
             `{want}`): regenerate it with `{REGENERATE}` and commit it"
        );
    }
    // Every command is in it, with its examples.
    for command in ["simulate", "compare", "train", "optimizers", "reproduce", "merge", "slurm evaluate", "evaluate"] {
        assert!(generated.contains(&format!("## `gaitlab {command}`")), "no section for {command}");
    }
    assert!(generated.matches("Examples:").count() >= 14, "a command lacks its examples");
    assert!(!generated.contains("docs-cli"), "the hidden docs-cli command is documented");
}

#[test]
fn the_difference_is_found_on_the_line_it_is() {
    assert_eq!(first_difference("a\nb\n", "a\nb\n"), None);
    assert_eq!(first_difference("a\nb\n", "a\nc\n"), Some((2, "b".into(), "c".into())));
    assert_eq!(first_difference("a\n", "a\n--new-flag\n"), Some((2, String::new(), "--new-flag".into())));
}

/// The README stays a newcomer's page: short, opening with the picture and the two set-up
/// commands, every relative link pointing at a file that exists.
#[test]
fn the_readme_is_short_and_its_links_resolve() {
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(lines <= 200, "README.md has {lines} lines (at most 200: move the rest into docs/)");
    let head: Vec<&str> = readme.lines().take(12).collect();
    assert!(head.iter().any(|l| l.starts_with("![") && l.contains("docs/")), "README does not open with the picture");
    assert!(
        head.iter().any(|l| l.starts_with("cargo run --release")),
        "README does not open with `cargo run --release`"
    );
    assert!(head.iter().any(|l| l.starts_with("cargo test")), "README does not open with the test command");
    let mut docs: Vec<std::path::PathBuf> = vec![repo("README.md")];
    docs.extend(
        std::fs::read_dir(repo("docs"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "md")),
    );
    for doc in docs {
        let text = std::fs::read_to_string(&doc).unwrap();
        // Each docs page (the generated reference aside) opens with its one-paragraph summary.
        let name = doc.file_name().unwrap().to_string_lossy().into_owned();
        if doc.parent() == Some(repo("docs").as_path()) && name != "cli.md" {
            let opening: Vec<&str> = text.lines().skip(1).filter(|l| !l.is_empty()).take(1).collect();
            assert!(opening.iter().any(|l| l.starts_with("**Summary.**")), "docs/{name} does not open with a summary");
        }
        for target in links(&text) {
            let file = target.split('#').next().unwrap_or("");
            if file.is_empty() || file.contains("://") {
                continue;
            }
            let resolved = doc.parent().unwrap().join(file);
            assert!(resolved.exists(), "{}: the link `{target}` points at nothing", doc.display());
        }
    }
}

/// The targets of the Markdown links `[text](target)` and images `![alt](target)` in `text`.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        if let Some(j) = rest.find(')') {
            out.push(rest[..j].to_owned());
            rest = &rest[j..];
        }
    }
    out
}

#[test]
fn links_are_read_from_markdown() {
    assert_eq!(links("see [a](docs/a.md#x) and ![p](docs/p.png), (not this)"), ["docs/a.md#x", "docs/p.png"]);
}
