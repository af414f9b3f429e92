//! `interlock analyze --cluster` and the `interlock cluster` launcher: the same report as one
//! process, and clear errors for bad hostfiles, missing peers and mismatched processes.

use std::process::{Command, Stdio};

use crate::util::{arg, interlock};

fn without_file(json: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(json.lines().next().expect("a line")).expect("JSON");
    v.as_object_mut().expect("object").remove("file");
    v
}

#[test]
fn a_cluster_of_local_processes_reports_what_one_process_does() {
    let dir = tempfile::tempdir().expect("tempdir");
    for row in interlock_testkit::expected_rows().iter().step_by(17) {
        let p = arg(&row.path());
        let one = interlock(dir.path(), &["analyze", "--json", &p]);
        assert_eq!(one.code, 0, "{}", one.stderr);
        for (processes, workers) in [("2", "1"), ("3", "2")] {
            let many = interlock(
                dir.path(),
                &["cluster", "--processes", processes, "--workers", workers, "--", "analyze", "--json", &p],
            );
            assert_eq!(many.code, 0, "{}: {}", row.name(), many.stderr);
            assert_eq!(
                without_file(&many.stdout),
                without_file(&one.stdout),
                "{} on {processes}x{workers}",
                row.name()
            );
            assert!(many.stderr.contains("counted over"), "{}", many.stderr);
        }
    }
}

#[test]
fn bad_hostfiles_specs_and_launches_are_refused_with_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = arg(&interlock_testkit::expected_rows()[0].path());
    std::fs::write(dir.path().join("bad"), "127.0.0.1:1\nnot-an-address\n").expect("hostfile");
    std::fs::write(dir.path().join("two"), "127.0.0.2:39001\n127.0.0.1:39002\n").expect("hostfile");
    for (args, words) in [
        (vec!["analyze", &p, "--cluster", "bad", "--process", "0"], vec!["bad line 2", "host:port"]),
        (vec!["analyze", &p, "--cluster", "two", "--process", "2"], vec!["--process 2", "0 to 1"]),
        (vec!["analyze", &p, &p, "--cluster", "two", "--process", "0"], vec!["one FILE"]),
        (vec!["analyze", &p, "--cluster", "missing", "--process", "0"], vec!["missing"]),
        (vec!["cluster", "--processes", "2", "--", "design", "x.vol"], vec!["analyze"]),
        (vec!["cluster", "--processes", "2", "--", "analyze", &p, "--process", "1"], vec!["leave --cluster"]),
    ] {
        let run = interlock(dir.path(), &args);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        for w in words {
            assert!(run.stderr.contains(w), "{args:?}: {}", run.stderr);
        }
    }
    // Process 1 alone: process 0 (at 127.0.0.2, where nothing listens) never answers.
    let run = interlock(dir.path(), &["analyze", &p, "--cluster", "two", "--process", "1", "--connect-timeout", "2"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("could not reach"), "{}", run.stderr);
    // A process that fails ends the launch: a file that is not a puzzle.
    std::fs::write(dir.path().join("broken.puz"), "2 2 x").expect("file");
    let run = interlock(dir.path(), &["cluster", "--processes", "2", "--", "analyze", "broken.puz"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
}

#[test]
fn processes_started_with_different_settings_refuse_to_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = arg(&interlock_testkit::expected_rows()[3].path());
    let addresses = interlock_cluster::hostfile::loopback_hostfile(2).expect("ports");
    std::fs::write(dir.path().join("hosts"), addresses.join("\n")).expect("hostfile");
    let spawn = |process: &str, budget: &str| {
        Command::new(env!("CARGO_BIN_EXE_interlock"))
            .args(["analyze", &p, "--cluster", "hosts", "--process", process, "--max-configs", budget])
            .current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("starts")
    };
    let (a, b) = (spawn("0", "1000000"), spawn("1", "2000000"));
    for child in [a, b] {
        let out = child.wait_with_output().expect("ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("different inputs or settings"), "{stderr}");
        assert!(out.stdout.is_empty(), "nothing half-written on standard output");
    }
}
