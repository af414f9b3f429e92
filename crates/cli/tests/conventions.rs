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

/// The file names of every Markdown page in the repository (build folders aside).
fn markdown_in(root: &std::path::Path) -> std::collections::BTreeSet<String> {
    let mut names = std::collections::BTreeSet::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            if path.is_dir() && !name.starts_with('.') && !["target", "node_modules"].contains(&name.as_str()) {
                stack.push(path);
            } else if name.ends_with(".md") {
                names.insert(name);
            }
        }
    }
    names
}

/// The Markdown file names (the `*.md` words) of `text`.
fn markdown_names(text: &str) -> Vec<String> {
    text.match_indices(".md")
        .filter(|(at, _)| !text[at + 3..].starts_with(|c: char| c.is_ascii_alphanumeric()))
        .filter_map(|(at, _)| {
            let start =
                text[..at].rfind(|c: char| !(c.is_ascii_alphanumeric() || "_-".contains(c))).map_or(0, |i| i + 1);
            (start < at).then(|| format!("{}.md", &text[start..at]))
        })
        .collect()
}

/// Whether the relative path `token`, taken from `crate_dir` (as `CARGO_MANIFEST_DIR`-relative
/// paths are), leads out of `root`.
fn escapes(root: &std::path::Path, crate_dir: &std::path::Path, token: &str) -> bool {
    let depth = |p: &std::path::Path| p.components().count() as i64;
    let Ok(crate_dir) = crate_dir.canonicalize() else { return false };
    let Ok(root) = root.canonicalize() else { return false };
    let mut level = depth(&crate_dir) - depth(&root);
    for part in token.split('/') {
        match part {
            ".." => level -= 1,
            "" | "." => {}
            _ => break,
        }
        if level < 0 {
            return true;
        }
    }
    false
}

/// Every `docs/notes/<page>.md §N` that a source file cites names a page of the repository and a
/// section `## N.` of it; every Markdown page a source names is in the repository, and no
/// relative path leads out of it.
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
    let markdown = markdown_in(&root);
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
        // Every Markdown page a source names is one the repository holds.
        for page in markdown_names(&joined) {
            if !markdown.contains(&page) {
                failures.push(format!("{} cites {page}, which the repository does not hold", path.display()));
            }
        }
        // No relative path leads out of the repository (to a folder beside the clone).
        let crate_dir = path.ancestors().find(|a| a.join("Cargo.toml").is_file()).unwrap_or(&root);
        for (at, _) in text.match_indices("../") {
            let token: String =
                text[at..].chars().take_while(|c| c.is_ascii_alphanumeric() || "./_-".contains(*c)).collect();
            if escapes(&root, crate_dir, &token) {
                failures.push(format!("{} names {token}, outside the repository", path.display()));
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
