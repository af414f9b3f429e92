//! `interlock analyze --cluster`, `design --cluster`, `modify --cluster` and the `interlock
//! cluster` launcher: the same report and the same puzzle as on one process, and clear errors
//! for bad hostfiles, missing peers, mismatched processes and interruptions.

use std::process::{Command, Stdio};

use crate::util::{arg, interlock};

fn without_file(json: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(json.lines().next().expect("a line")).expect("JSON");
    v.as_object_mut().expect("object").remove("file");
    v
}

/// [`without_file`], and without the kernel graph's maze statistics, which need the whole graph
/// on one machine (a cluster counts it, it does not hold it).
fn without_file_or_maze(json: &str) -> serde_json::Value {
    let mut v = without_file(json);
    v.as_object_mut().expect("object").remove("kernel_maze");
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
                without_file_or_maze(&one.stdout),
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
        (vec!["analyze", &p, "--cluster", "two", "--process", "2"], vec!["process 2", "0 to 1", "(change --process)"]),
        (vec!["analyze", &p, &p, "--cluster", "two", "--process", "0"], vec!["one FILE"]),
        (vec!["analyze", &p, "--cluster", "missing", "--process", "0"], vec!["missing"]),
        (
            vec!["analyze", &p, "--cluster", "two", "--process", "0", "--time-limit", "5"],
            vec!["--time-limit is not supported"],
        ),
        (vec!["cluster", "--processes", "2", "--", "render", "x.puz"], vec!["analyze, design, modify"]),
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
    let budget = |b: &str| vec!["analyze".to_string(), p.clone(), "--max-configs".into(), b.into()];
    for out in both_processes(dir.path(), [budget("1000000"), budget("2000000")]) {
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("different inputs or settings"), "{stderr}");
        assert!(out.stdout.is_empty(), "nothing half-written on standard output");
    }
}

/// Starts two processes in `dir` on a fresh loopback hostfile `hosts`, process i with
/// `commands[i]` and `--cluster hosts --process i`.
fn start_two(dir: &std::path::Path, commands: [Vec<String>; 2]) -> Vec<std::process::Child> {
    let addresses = interlock_cluster::hostfile::loopback_hostfile(2).expect("ports");
    std::fs::write(dir.join("hosts"), addresses.join("\n")).expect("hostfile");
    commands
        .iter()
        .enumerate()
        .map(|(i, args)| {
            Command::new(env!("CARGO_BIN_EXE_interlock"))
                .args(args)
                .args(["--cluster", "hosts", "--process", &i.to_string()])
                .current_dir(dir)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .expect("starts")
        })
        .collect()
}

/// [`start_two`], waiting for both.
fn both_processes(dir: &std::path::Path, commands: [Vec<String>; 2]) -> Vec<std::process::Output> {
    start_two(dir, commands).into_iter().map(|c| c.wait_with_output().expect("ends")).collect()
}

/// `child`'s output once it ends, within `seconds`.
fn ends_within(mut child: std::process::Child, seconds: u64) -> std::process::Output {
    let start = std::time::Instant::now();
    while child.try_wait().expect("waits").is_none() {
        if start.elapsed().as_secs() >= seconds {
            let _ = child.kill();
            panic!("still running {seconds} s after its peer was killed");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.wait_with_output().expect("ends")
}

/// A process killed mid-run (kill -9: no goodbye on the connection) stops the other within
/// seconds with one line naming the lost process, exit 1, no panic and nothing on standard
/// output; a design's best so far stays written and whole. Both ways: process 1 lost in a
/// design hunt, process 0 lost in a kernel count.
#[test]
fn a_killed_process_stops_the_other_with_a_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let hunt = |out: &str| -> Vec<String> {
        let args = ["design", &cube5(), "--pieces", "4", "--level", "max", "--time-limit", "600", "--quiet"];
        args.iter().map(|s| s.to_string()).chain(["--out".to_string(), out.to_string()]).collect()
    };
    let children = start_two(dir.path(), [hunt("out"), hunt("unused")]);
    let start = std::time::Instant::now();
    while !dir.path().join("out/puzzle.puz").exists() {
        assert!(start.elapsed().as_secs() < 120, "a first best is written");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    std::thread::sleep(std::time::Duration::from_secs(1));
    kill_one(children, 1);
    let level = report(&dir.path().join("out"))["level"].as_u64().expect("level");
    let analysed = interlock(dir.path(), &["analyze", "--json", "out/puzzle.puz"]);
    assert_eq!(without_file(&analysed.stdout)["level"].as_u64(), Some(level), "the written best is whole");

    let boxed = dir.path().join("box.puz");
    let puzzle = interlock_testkit::loose_cubes_in_box(6, 3);
    std::fs::write(&boxed, interlock_model::puzzle_to_string(&puzzle)).expect("write");
    let count: Vec<String> =
        ["analyze", "--json", "--max-configs", "100000000", &arg(&boxed)].iter().map(|s| s.to_string()).collect();
    let mut children = start_two(dir.path(), [count.clone(), count]);
    std::thread::sleep(std::time::Duration::from_secs(3));
    assert!(children[1].try_wait().expect("waits").is_none(), "the count is still running");
    let out = kill_one(children, 0);
    assert!(out.stdout.is_empty(), "nothing on standard output: {}", String::from_utf8_lossy(&out.stdout));
}

/// Kills process `killed` of two with kill -9; the other stops within 30 s with exit 1 and one
/// line naming the lost process, no panic and nothing of timely's. Its output.
fn kill_one(mut children: Vec<std::process::Child>, killed: usize) -> std::process::Output {
    children[killed].kill().expect("kill -9");
    let _ = children[killed].wait();
    let other = 1 - killed;
    let out = ends_within(children.remove(other), 30);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains(&format!("process {other}: lost the connection to process {killed}")), "{stderr}");
    assert!(!stderr.contains("panicked") && !stderr.contains("timely"), "{stderr}");
    out
}

fn cube5() -> String {
    arg(&interlock_testkit::reference_dir().join("volumes/tbl_2_cubes_compare/Cube_5x5x5_E1.vol"))
}

fn report(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("report")).expect("JSON")
}

#[test]
fn a_design_on_three_processes_writes_the_puzzle_one_process_with_two_workers_writes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = cube5();
    let design = |processes: &str, workers: &str, out: &str| {
        let mut args = vec!["cluster", "--processes", processes, "--workers", workers, "--", "design", &v];
        args.extend(["--pieces", "4", "--level", "12", "--seed", "2", "--time-limit", "300", "--quiet", "--out", out]);
        interlock(dir.path(), &args)
    };
    let (a, b) = (design("1", "2", "a"), design("3", "1", "b"));
    assert_eq!((a.code, b.code), (0, 0), "{}\n{}", a.stderr, b.stderr);
    let puzzle = std::fs::read(dir.path().join("a/puzzle.puz")).expect("a");
    assert_eq!(puzzle, std::fs::read(dir.path().join("b/puzzle.puz")).expect("b"), "the same puzzle");
    let analysed = interlock(dir.path(), &["analyze", "--json", "b/puzzle.puz"]);
    let level = without_file(&analysed.stdout)["level"].as_u64().expect("a level");
    assert!(level >= 12, "level {level}");
    let (ra, rb) = (report(&dir.path().join("a")), report(&dir.path().join("b")));
    assert_eq!(ra["level"], rb["level"]);
    assert_eq!(ra["evaluations"], rb["evaluations"], "the same units of work");
    let cluster = &rb["cluster"];
    assert_eq!(cluster["processes"], 3);
    assert_eq!(cluster["lines"], 8);
    let per = cluster["per_process"].as_array().expect("per process");
    assert_eq!(per.len(), 3);
    let evaluations: u64 = per.iter().map(|p| p["evaluations"].as_u64().expect("count")).sum();
    assert_eq!(Some(evaluations), rb["evaluations"].as_u64());
    let mut lines: Vec<u64> =
        per.iter().flat_map(|p| p["lines"].as_array().expect("lines").iter().map(|l| l.as_u64().expect("l"))).collect();
    lines.sort_unstable();
    assert_eq!(lines, (0..8).collect::<Vec<u64>>(), "every line ran once");
    assert_eq!(ra["cluster"]["per_process"].as_array().map(Vec::len), Some(1));
    for p in ["1", "2"] {
        assert!(b.stderr.contains(&format!("process {p}: ")), "every process reports its share: {}", b.stderr);
    }
    // The processes share one stderr: each line must arrive whole, not spliced into another's.
    for line in b.stderr.lines() {
        let ours = line.matches("interlock: ").count();
        assert!(ours == 0 || (ours == 1 && line.starts_with("interlock: ")), "a spliced line: {line:?}\n{}", b.stderr);
    }
}

#[test]
fn modify_on_two_processes_raises_the_level_as_one_process_does() {
    let dir = tempfile::tempdir().expect("tempdir");
    let start = arg(&interlock_testkit::reference_dir()
        .join("puzzles/tbl_2_cubes_compare/Cube_4x4x4_E1_GA/Cube_4x4x4_E1_K4_L5/Cube_4x4x4_E1_K4_L5.puz"));
    let modify = |processes: &str, out: &str| {
        let args =
            ["cluster", "--processes", processes, "--", "modify", &start, "--level", "7", "--quiet", "--out", out];
        interlock(dir.path(), &args)
    };
    let (a, b) = (modify("1", "a"), modify("2", "b"));
    assert_eq!((a.code, b.code), (0, 0), "{}\n{}", a.stderr, b.stderr);
    let puzzle = std::fs::read(dir.path().join("a/puzzle.puz")).expect("a");
    assert_eq!(puzzle, std::fs::read(dir.path().join("b/puzzle.puz")).expect("b"));
    assert!(report(&dir.path().join("b"))["level"].as_u64().expect("level") >= 7);
}

#[test]
fn a_graph_goal_on_two_processes_meets_its_bound_as_one_process_does() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = cube5();
    for (goal, bound) in [("big", 300), ("small", 15)] {
        let nodes_arg = bound.to_string();
        let design = |processes: &str, workers: &str, out: &str| {
            let mut args = vec!["cluster", "--processes", processes, "--workers", workers, "--", "design", &v];
            args.extend(["--pieces", "4", "--level", "8", "--graph", goal, "--graph-nodes", &nodes_arg]);
            args.extend(["--time-limit", "300", "--quiet", "--out", out]);
            interlock(dir.path(), &args)
        };
        let (one, two) = (format!("{goal}1"), format!("{goal}2"));
        let (a, b) = (design("1", "2", &one), design("2", "1", &two));
        assert_eq!((a.code, b.code), (0, 0), "{goal}: {}\n{}", a.stderr, b.stderr);
        let puzzle = std::fs::read(dir.path().join(&one).join("puzzle.puz")).expect("one");
        assert_eq!(puzzle, std::fs::read(dir.path().join(&two).join("puzzle.puz")).expect("two"), "{goal}");
        let r = report(&dir.path().join(&two));
        assert_eq!(r["graph"], goal);
        assert!(r["level"].as_u64().expect("level") >= 8, "{r}");
        let nodes = r["kernel_graph"]["nodes"].as_u64().expect("nodes");
        assert!(if goal == "big" { nodes >= bound } else { nodes <= bound }, "{goal}: {nodes} nodes");
        // Table 1's count, from the written puzzle.
        let analysed = interlock(dir.path(), &["analyze", "--json", &format!("{two}/puzzle.puz")]);
        assert_eq!(without_file(&analysed.stdout)["kernel_graph"]["nodes"].as_u64(), Some(nodes));
    }
}

#[test]
fn design_processes_started_differently_refuse_and_write_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = cube5();
    let seed = |seed: &str| {
        ["design", &v, "--pieces", "4", "--level", "30", "--seed", seed, "--out", "out", "--quiet"]
            .map(String::from)
            .to_vec()
    };
    let mut graph = seed("1");
    graph.extend(["--graph", "big"].map(String::from));
    let mut safe = seed("1");
    safe.extend(["--rotation-safe"].map(String::from));
    for out in both_processes(dir.path(), [seed("1"), seed("2")])
        .into_iter()
        .chain(both_processes(dir.path(), [seed("1"), graph]))
        .chain(both_processes(dir.path(), [seed("1"), safe]))
    {
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("different inputs or settings"), "{stderr}");
    }
    // The hostfile the two processes shared stays for the refusals below.
    assert!(!dir.path().join("out/puzzle.puz").exists(), "nothing written");
    // Inputs a cluster design refuses before connecting.
    let mesh = arg(&interlock_testkit::reference_mesh("Cow_after_optimization"));
    for (args, words) in [
        (vec!["design", &mesh, "--pieces", "3", "--level", "3", "--dims", "4x7x8"], "voxelise the mesh first"),
        (vec!["design", &v, "--pieces", "3", "--level", "3", "--lines", "0"], "--lines"),
    ] {
        let mut args = args;
        args.extend(["--out", "o", "--cluster", "hosts", "--process", "0", "--connect-timeout", "2"]);
        let run = interlock(dir.path(), &args);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(words), "{args:?}: {}", run.stderr);
    }
}

#[test]
fn an_interrupted_cluster_hunt_keeps_its_best_and_stops_every_process() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = cube5();
    let mut launcher = Command::new(env!("CARGO_BIN_EXE_interlock"))
        .args(["cluster", "--processes", "2", "--", "design", &v, "--pieces", "4", "--level", "max"])
        .args(["--time-limit", "600", "--quiet", "--out", "out"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let start = std::time::Instant::now();
    while !dir.path().join("out/puzzle.puz").exists() {
        assert!(start.elapsed().as_secs() < 120, "a first best is written");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    std::thread::sleep(std::time::Duration::from_secs(2));
    let pid = launcher.id().to_string();
    assert!(Command::new("kill").args(["-INT", &pid]).status().expect("kill runs").success());
    let sent = std::time::Instant::now();
    let status = loop {
        if let Some(status) = launcher.try_wait().expect("waits") {
            break status;
        }
        assert!(sent.elapsed().as_secs() < 60, "the cluster stops after an interrupt");
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut launcher.stderr.take().expect("stderr"), &mut stderr).expect("reads");
    assert_eq!(status.code(), Some(0), "a hunt ends with its best: {stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    let level = report(&dir.path().join("out"))["level"].as_u64().expect("level");
    let analysed = interlock(dir.path(), &["analyze", "--json", "out/puzzle.puz"]);
    assert_eq!(without_file(&analysed.stdout)["level"].as_u64(), Some(level), "the written best is whole");
}
