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
