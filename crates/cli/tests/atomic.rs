//! Outputs are written as one set: a run killed at any moment leaves its output folder exactly
//! as the previous run left it or exactly as the new run makes it, never a mixture, and the next
//! run clears what the killed one left beside it.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::util::{arg, interlock};

/// Every file under `dir` with its bytes.
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(dir).expect("ls").flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        out.insert(name, std::fs::read(entry.path()).expect("read"));
    }
    out
}

/// Names in `dir` other than `keep`: staging folders and temporaries.
fn others(dir: &Path, keep: &str) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("ls")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != keep)
        .collect()
}

fn render(puzzle: &Path, size: &str, out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_interlock"));
    c.args(["render", &arg(puzzle), "--size", size, "--out", &arg(out)]).stdout(Stdio::null()).stderr(Stdio::null());
    c
}

#[test]
fn killing_a_render_leaves_the_old_set_or_the_new_one() {
    let rows = interlock_testkit::expected_rows();
    let (short, long) =
        (rows.iter().min_by_key(|r| r.level).expect("rows"), rows.iter().max_by_key(|r| r.level).expect("rows"));
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("pictures");
    // The old set: a puzzle with many steps. The new: one with few, so a mixture would show as
    // stale step pictures or a new assembled.png beside old steps.
    assert!(render(&long.path(), "320x240", &out).status().expect("runs").success());
    let old = contents(&out);
    assert!(render(&short.path(), "1600x1200", &out).status().expect("runs").success());
    let new = contents(&out);
    assert!(new.len() < old.len(), "the new set has fewer pictures");
    let mut interrupted = 0;
    for extra_ms in [0u64, 0, 1, 2, 3, 5, 8, 12, 20, 40, 80, 160] {
        assert!(render(&long.path(), "320x240", &out).status().expect("runs").success());
        let mut child = render(&short.path(), "1600x1200", &out).spawn().expect("starts");
        // Wait until the run has begun writing its staging folder beside the output.
        let start = std::time::Instant::now();
        while others(dir.path(), "pictures").is_empty() && start.elapsed() < Duration::from_secs(60) {
            if child.try_wait().expect("status").is_some() {
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        std::thread::sleep(Duration::from_millis(extra_ms));
        if child.try_wait().expect("status").is_none() {
            interrupted += 1;
        }
        let _ = child.kill();
        let _ = child.wait();
        let now = contents(&out);
        assert!(now == old || now == new, "a mixture after a kill at +{extra_ms} ms: {:?}", now.keys());
    }
    assert!(interrupted > 0, "no run was interrupted; the test proved nothing");
    // The next run removes what the killed ones left beside the folder.
    let run = interlock(dir.path(), &["render", &arg(&short.path()), "--out", "pictures"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(others(dir.path(), "pictures"), Vec::<String>::new());
}

#[test]
fn output_folders_are_checked_first_and_never_take_a_users_files() {
    let row = &interlock_testkit::expected_rows()[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    std::fs::create_dir(d.join("notes")).expect("mkdir");
    std::fs::write(d.join("notes/thesis.tex"), "mine").expect("write");
    let vol = d.join("cube.vol");
    std::fs::write(&vol, format!("4 4 4\n1 1 1\n{}", "1 ".repeat(64))).expect("write");
    // A design into a folder of the user's fails at once (not after the search), exit 2.
    let started = std::time::Instant::now();
    let run =
        interlock(d, &["design", &arg(&vol), "--pieces", "3", "--level", "99", "--time-limit", "60", "--out", "notes"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("did not write"), "{}", run.stderr);
    assert!(started.elapsed() < Duration::from_secs(30), "refused before the search");
    // Another command's folder is refused too.
    assert_eq!(interlock(d, &["render", &arg(&row.path()), "--out", "pics"]).code, 0);
    let run = interlock(d, &["export", &arg(&row.path()), "--out", "pics"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("outputs of `interlock render`"), "{}", run.stderr);
    assert_eq!(std::fs::read_to_string(d.join("notes/thesis.tex")).expect("kept"), "mine");
}

/// A folder that cannot be written is a failure to write (exit 3), not bad input. `/proc`
/// refuses new folders even to root, like a read-only mount.
#[cfg(target_os = "linux")]
#[test]
fn a_write_failure_has_its_own_exit_code() {
    let row = &interlock_testkit::expected_rows()[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(dir.path(), &["render", &arg(&row.path()), "--out", "/proc/self/interlock-pictures"]);
    assert_eq!(run.code, 3, "{}", run.stderr);
    assert!(run.stderr.contains("cannot write"), "{}", run.stderr);
}

/// The commands that write, each into its own `out…` (a folder, or a file for `convert`).
fn writers(puzzle: &str, out: &str) -> Vec<Vec<String>> {
    let cow = arg(&interlock_testkit::reference_mesh("Cow_after_optimization"));
    let [e, r, d, v, a] = ["e", "r", "d", "v", "a"].map(|k| format!("{out}{k}"));
    let runs: Vec<Vec<&str>> = vec![
        vec!["export", puzzle, "--format", "obj", "--out", &e],
        vec!["render", puzzle, "--size", "320x240", "--out", &r],
        vec!["design", puzzle, "--pieces", "3", "--level", "2", "--quiet", "--out", &d],
        vec!["voxelize", &cow, "--dims", "4x7x8", "--no-optimize", "--out", &v],
        vec!["analyze", puzzle, "--dot", &a],
    ];
    let mut runs: Vec<Vec<String>> = runs.into_iter().map(|r| r.into_iter().map(String::from).collect()).collect();
    runs.push(vec!["convert".into(), puzzle.into(), format!("{out}.xmpuzzle")]);
    runs
}

/// Every write refused by a full disk or a file-size limit ends with exit 3, one line naming
/// what could not be written and why, once, and nothing left beside the output.
fn check_refused(run: &crate::util::Run, dir: &Path, what: &str, says: &str) -> Vec<String> {
    let mut failures = Vec::new();
    let lines: Vec<&str> =
        run.stderr.lines().filter(|l| l.starts_with("interlock: ") && !l.contains("warning")).collect();
    let reason_once = lines.len() == 1 && lines[0].matches(says).count() == 1;
    if run.code != 3 || !reason_once || !lines[0].contains("cannot write") || lines[0].contains("interlock-tmp") {
        failures.push(format!("{what}: exit {}, {:?}", run.code, run.stderr));
    }
    let left: Vec<String> = others(dir, "").into_iter().filter(|n| n.contains("interlock-tmp")).collect();
    if !left.is_empty() {
        failures.push(format!("{what}: left {left:?}"));
    }
    failures
}

/// A file-size limit (`ulimit -f`) makes every write fail with EFBIG: exit 3 and the path, not
/// death by SIGXFSZ (exit 153, no message).
#[cfg(unix)]
#[test]
fn a_file_size_limit_is_a_write_failure_with_its_path() {
    let row = &interlock_testkit::expected_rows()[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let mut failures = Vec::new();
    for (i, args) in writers(&arg(&row.path()), "out").into_iter().enumerate() {
        let out = std::process::Command::new("sh")
            .arg("-c")
            .arg("ulimit -f 1; exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_interlock"))
            .args(&args)
            .current_dir(dir.path())
            .output()
            .expect("sh runs");
        let run = crate::util::Run {
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        };
        failures.extend(check_refused(&run, dir.path(), &format!("{i}: {}", args[0]), "File too large"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A full disk: a 64 KiB tmpfs filled to its last pages, then each writer (exit 3, one line,
/// nothing left). Needs the right to mount (root in CI); skipped, and said so, without it.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_a_write_failure_and_leaves_nothing() {
    struct Mounted(std::path::PathBuf);
    impl Drop for Mounted {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(&self.0).status();
        }
    }
    let row = &interlock_testkit::expected_rows()[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let disk = dir.path().join("disk");
    std::fs::create_dir(&disk).expect("mkdir");
    let mounted = Command::new("mount").args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"]).arg(&disk).status();
    if !mounted.is_ok_and(|s| s.success()) {
        eprintln!("skipped: cannot mount a tmpfs here (not root?)");
        return;
    }
    let _guard = Mounted(disk.clone());
    let mut failures = Vec::new();
    for fill in [60 << 10, 64 << 10] {
        let _ = std::fs::remove_file(disk.join("fill"));
        let _ = std::fs::write(disk.join("fill"), vec![0u8; fill]);
        for (i, args) in writers(&arg(&row.path()), &format!("out{fill}")).into_iter().enumerate() {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let run = interlock(&disk, &args);
            failures.extend(check_refused(&run, &disk, &format!("{i} ({fill} B full): {}", args[0]), "No space left"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
