//! What command-line users expect of a tool: a version, shell completions and manual pages
//! that follow the flags, and errors that name the flag to change.

use crate::util::interlock;

#[test]
fn version_completions_and_man_pages_come_from_the_flags() {
    let dir = tempfile::tempdir().expect("tempdir");
    let version = interlock(dir.path(), &["--version"]);
    assert_eq!(version.code, 0);
    assert_eq!(version.stdout.trim(), format!("interlock {}", env!("CARGO_PKG_VERSION")));
    for (shell, marker) in [("bash", "complete -F"), ("zsh", "#compdef interlock"), ("fish", "complete -c interlock")] {
        let run = interlock(dir.path(), &["completions", shell]);
        assert_eq!(run.code, 0, "{shell}: {}", run.stderr);
        assert!(run.stdout.contains(marker), "{shell}");
        // Every subcommand and a flag added this release are completed.
        for word in ["design", "studio", "bevel", "layout"] {
            assert!(run.stdout.contains(word), "{shell} completes {word}");
        }
    }
    assert_eq!(interlock(dir.path(), &["completions", "tcsh"]).code, 2, "an unknown shell is a usage error");
    let man = interlock(dir.path(), &["man"]);
    assert_eq!(man.code, 0);
    assert!(man.stdout.contains(".TH interlock 1") && man.stdout.contains("design"), "a roff page");
    let pages = interlock(dir.path(), &["man", "--out", "man"]);
    assert_eq!(pages.code, 0, "{}", pages.stderr);
    for page in ["interlock.1", "interlock-design.1", "interlock-export.1", "interlock-studio.1"] {
        let text = std::fs::read_to_string(dir.path().join("man").join(page)).expect(page);
        assert!(text.starts_with(".ie") || text.contains(".TH"), "{page}");
    }
    let export = std::fs::read_to_string(dir.path().join("man/interlock-export.1")).expect("export page");
    assert!(export.contains("bevel") && export.contains("layout"), "the export page lists its flags");
}

#[test]
fn errors_name_the_flag_that_fixes_them() {
    let dir = tempfile::tempdir().expect("tempdir");
    let puz = crate::util::arg(&interlock_testkit::expected_rows()[0].path());
    for (args, flag) in [
        (vec!["analyze", "--max-configs", "0", puz.as_str()], "--max-configs"),
        (vec!["design", "missing.vol", "--pieces", "3", "--level", "0", "--out", "o"], "--level"),
        (vec!["export", puz.as_str(), "--tolerance", "0.6", "--out", "o"], "--tolerance"),
        (vec!["render", puz.as_str(), "--size", "3x3", "--out", "o"], "--size"),
    ] {
        let run = interlock(dir.path(), &args);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(flag), "{args:?}: {}", run.stderr);
    }
    let moai = crate::util::arg(&interlock_testkit::reference_mesh("Moai"));
    let run = interlock(dir.path(), &["voxelize", &moai, "--dims", "1x1x40", "--out", "v"]);
    assert_eq!(run.code, 2);
    assert!(run.stderr.contains("--dims") && run.stderr.contains("--resolution"), "{}", run.stderr);
    std::fs::write(dir.path().join("cube.vol"), format!("4 4 4\n1 1 1\n{}", "1 ".repeat(64))).expect("cube");
    let run = interlock(
        dir.path(),
        &["design", "cube.vol", "--pieces", "4", "--level", "60", "--time-limit", "0.5", "--quiet", "--out", "d"],
    );
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("--time-limit") && run.stderr.contains("--seed"), "{}", run.stderr);
}

/// Every `docs/notes/<page>.md §N` that a source file cites names a page of the repository and a
/// section `## N.` of it, and no file cites a design document from outside the repository.
#[test]
fn every_design_note_the_code_cites_is_in_the_repository() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut sources = Vec::new();
    let mut stack = vec![root.join("crates"), root.join("python/src")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("a source folder").flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                sources.push(path);
            }
        }
    }
    let mut cited = 0;
    let mut failures = Vec::new();
    // This file names the patterns it looks for.
    let this = root.join("crates/cli/tests/conventions.rs");
    for path in sources.iter().filter(|p| p.canonicalize().ok() != this.canonicalize().ok()) {
        let text = std::fs::read_to_string(path).expect("source");
        // Doc comments wrap: join the lines of a comment before looking for references.
        let joined: String = text
            .lines()
            .map(|l| l.trim_start().trim_start_matches("//!").trim_start_matches("///").trim_start_matches("//"))
            .collect::<Vec<_>>()
            .join(" ");
        for outside in ["official-implementation.md", "peers.md", "rust-crates.md", "../shared"] {
            if joined.contains(outside) {
                failures.push(format!("{} cites {outside}, which a clone does not have", path.display()));
            }
        }
        for (at, _) in joined.match_indices("docs/notes/") {
            let rest = &joined[at + "docs/notes/".len()..];
            let page: String =
                rest.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '.').collect();
            let page = page.trim_end_matches('.').to_string();
            let Ok(note) = std::fs::read_to_string(root.join("docs/notes").join(&page)) else {
                failures.push(format!("{}: docs/notes/{page} does not exist", path.display()));
                continue;
            };
            cited += 1;
            let after = rest[page.len()..].trim_start();
            if let Some(section) = after.strip_prefix('§') {
                let number: String = section.chars().take_while(char::is_ascii_digit).collect();
                if !note.lines().any(|l| l.starts_with(&format!("## {number}."))) {
                    failures.push(format!("{}: docs/notes/{page} has no section {number}", path.display()));
                }
            }
        }
    }
    assert!(cited >= 25, "only {cited} references found: is the pattern still the one the code uses?");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The longest time limit is the library's (`interlock_design::MAX_TIME_LIMIT`, 10^9 s) on every
/// command that takes one; just above it is a usage error, as in Python.
#[test]
fn time_limits_are_the_librarys() {
    let dir = tempfile::tempdir().expect("tempdir");
    let puz = crate::util::arg(&interlock_testkit::expected_rows()[0].path());
    let max = format!("{:e}", interlock_design::MAX_TIME_LIMIT);
    let over = format!("{:e}", interlock_design::MAX_TIME_LIMIT * 1.1);
    for command in ["analyze", "assemble"] {
        let run = interlock(dir.path(), &[command, puz.as_str(), "--time-limit", &max]);
        assert_eq!(run.code, 0, "{command} --time-limit {max}: {}", run.stderr);
        let run = interlock(dir.path(), &[command, puz.as_str(), "--time-limit", &over]);
        assert_eq!(run.code, 2, "{command} --time-limit {over}: {}", run.stderr);
    }
    for args in [
        vec!["design", puz.as_str(), "--pieces", "2", "--level", "1", "--out", "d"],
        vec!["modify", puz.as_str(), "--level", "1", "--out", "m"],
        vec!["export", puz.as_str(), "--out", "e"],
    ] {
        let mut args: Vec<&str> = args.clone();
        args.extend(["--time-limit", over.as_str()]);
        let run = interlock(dir.path(), &args);
        assert!(run.code == 2 && run.stderr.contains("at most 1e9"), "{args:?}: {}", run.stderr);
    }
}
