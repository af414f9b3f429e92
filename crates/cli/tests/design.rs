//! `interlock design` / `interlock modify`: outputs, exit codes, determinism, bad input.

use interlock_testkit::reference_mesh;
use serde_json::Value;

use crate::util::{arg, file, interlock};

fn cube(n: usize) -> String {
    let p = interlock_testkit::reference_dir().join(format!("volumes/tbl_2_cubes_compare/Cube_{n}x{n}x{n}_E1.vol"));
    arg(&p)
}

fn report(dir: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("report written")).expect("JSON")
}

#[test]
fn design_writes_a_verified_puzzle_and_its_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run =
        interlock(dir.path(), &["design", &cube(5), "--pieces", "4", "--level", "6", "--seed", "3", "--out", "out"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let out = dir.path().join("out");
    for f in ["puzzle.puz", "report.json", "kernel_graph.dot", "complete_graph.dot", "animation.motion.xml"] {
        assert!(out.join(f).is_file(), "{f} written");
    }
    let r = report(&out);
    assert_eq!(r["reached"], true);
    assert!(r["level"].as_u64().is_some_and(|l| l >= 6));
    assert_eq!(r["pieces"], 4);
    assert_eq!(r["seed"], 3);
    assert_eq!(r["piece_sizes"].as_array().map(Vec::len), Some(4));
    assert!(r["history"].as_array().is_some_and(|h| !h.is_empty()));
    // The written puzzle analyses to the reported level.
    let a = interlock(dir.path(), &["analyze", "--json", "out/puzzle.puz"]);
    let v: Value = serde_json::from_str(a.stdout.trim()).expect("JSON");
    assert_eq!(v["level"], r["level"]);
    assert_eq!(v["state"], "interlocking");
    assert_eq!(v["kernel_graph"], r["kernel_graph"]);
}

#[test]
fn design_is_deterministic_across_jobs() {
    let dir = tempfile::tempdir().expect("tempdir");
    for jobs in ["1", "2"] {
        let run = interlock(
            dir.path(),
            &["design", &cube(4), "--pieces", "3", "--level", "5", "--jobs", jobs, "--out", jobs],
        );
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    let a = std::fs::read(dir.path().join("1/puzzle.puz")).expect("written");
    assert_eq!(a, std::fs::read(dir.path().join("2/puzzle.puz")).expect("written"));
}

#[test]
fn an_unreachable_level_exits_1_within_the_time_limit_and_keeps_the_best() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(
        dir.path(),
        &["design", &cube(4), "--pieces", "3", "--level", "60", "--time-limit", "2", "--out", "o"],
    );
    assert_eq!(run.code, 1, "{}", run.stderr);
    let r = report(&dir.path().join("o"));
    assert_eq!(r["reached"], false);
    assert!(r["seconds"].as_f64().is_some_and(|s| s < 6.0), "{r}");
    assert!(dir.path().join("o/puzzle.puz").is_file(), "the best valid puzzle is written");
    assert!(r["message"].as_str().is_some_and(|m| m.contains("time limit")));
}

#[test]
fn modify_raises_the_level_of_a_designed_puzzle() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(dir.path(), &["design", &cube(5), "--pieces", "4", "--level", "4", "--out", "a"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let level = report(&dir.path().join("a"))["level"].as_u64().expect("level");
    let target = (level + 3).to_string();
    let run = interlock(dir.path(), &["modify", "a/puzzle.puz", "--level", &target, "--out", "b"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let r = report(&dir.path().join("b"));
    assert!(r["level"].as_u64().is_some_and(|l| l >= level + 3));
    assert_eq!(r["command"], "modify");
}

#[test]
fn bad_design_requests_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let blobs = file(d, "blobs.vol", b"5 1 1\n1 1 1\n1 1 0 1 1 ");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--pieces".into(), "1".into(), "--level".into(), "3".into(), cube(4)],
            "at least 2 pieces (change --pieces)",
        ),
        (
            vec!["--pieces".into(), "40".into(), "--level".into(), "3".into(), cube(4)],
            "enough for at most 31 pieces of 2 or more voxels (change --pieces)",
        ),
        (vec!["--pieces".into(), "3".into(), "--level".into(), "0".into(), cube(4)], "at least 1"),
        (vec!["--pieces".into(), "2".into(), "--level".into(), "2".into(), arg(&blobs)], "not 6-connected"),
        (vec!["--pieces".into(), "2".into(), "--level".into(), "2".into(), "missing.vol".into()], "missing.vol"),
        (
            vec![
                "--pieces".into(),
                "3".into(),
                "--level".into(),
                "3".into(),
                "--time-limit".into(),
                "-1".into(),
                cube(4),
            ],
            "time-limit",
        ),
    ];
    for (args, message) in cases {
        let mut all = vec!["design".to_string(), "--out".into(), "x".into()];
        all.extend(args);
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        let run = interlock(d, &refs);
        assert_eq!(run.code, 2, "{all:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{all:?}: {}", run.stderr);
        assert!(!run.stderr.contains("panicked"));
    }
    let split = file(d, "split.puz", b"3 1 1\n1 1 1\n1 2 3 ");
    let run = interlock(d, &["modify", &arg(&split), "--level", "3", "--out", "y"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("not valid"), "{}", run.stderr);
    // Errors speak plainly: no internal state names (this said "does not interlock (DeadLock)").
    let stuck = file(d, "stuck.puz", b"3 1 1\n1 1 1\n1 2 2 ");
    let run = interlock(d, &["modify", &arg(&stuck), "--level", "3", "--out", "y"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("does not interlock: "), "{}", run.stderr);
    for internal in ["DeadLock", "PieceMove", "GroupMove", "Interlocking", "Some(", "TooLarge"] {
        assert!(!run.stderr.contains(internal), "{internal}: {}", run.stderr);
    }
}

#[test]
fn a_mesh_becomes_a_printable_puzzle_in_one_command() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cow = arg(&reference_mesh("Cow_after_optimization"));
    let run =
        interlock(dir.path(), &["design", &cow, "--dims", "4x7x8", "--pieces", "3", "--level", "3", "--out", "cow"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    for f in [
        "voxelize/volume.vol",
        "voxelize/optimized.obj",
        "puzzle.puz",
        "report.json",
        "print/pieces.3mf",
        "print/smooth_pieces.3mf",
        "print/check.json",
    ] {
        assert!(dir.path().join("cow").join(f).is_file(), "{f} written");
    }
    for stage in ["[1/3]", "[2/3]", "[3/3]"] {
        assert!(run.stderr.contains(stage), "{}", run.stderr);
    }
    // Every smooth piece passes the mechanical check, and the report says so.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("cow/report.json")).expect("report"))
            .expect("JSON");
    assert_eq!(report["mechanical_check"]["passes"], true, "{}", report["mechanical_check"]);
    assert_eq!(report["mechanical_check"]["pieces"].as_array().map(Vec::len), Some(3));
    // The check names the mesh where the user finds it, not the folder it was staged in.
    assert_eq!(report["mechanical_check"]["mesh"], "cow/voxelize/optimized.obj");
    let smooth = interlock_mesh::read_mesh(&dir.path().join("cow/print/smooth_pieces.3mf")).expect("3mf reads");
    assert!(smooth.volume() > 0.0);
    let no_size = interlock(dir.path(), &["design", &cow, "--pieces", "3", "--level", "3", "--out", "x"]);
    assert_eq!(no_size.code, 2);
    assert!(no_size.stderr.contains("--dims"), "{}", no_size.stderr);
}

#[test]
fn a_solid_shape_gets_an_enclosed_voxel_emptied_and_the_report_says_which() {
    let dir = tempfile::tempdir().expect("tempdir");
    let solid = |name: &str, dims: [usize; 3]| {
        let mut text = format!("{} {} {}\n1 1 1\n", dims[0], dims[1], dims[2]);
        text.push_str(&"1 ".repeat(dims.iter().product()));
        arg(&file(dir.path(), name, text.as_bytes()))
    };
    for extra in [None, Some("--e1")] {
        let mut args = vec!["design", "--pieces", "3", "--level", "3", "--out", "a"];
        let cube = solid("solid.vol", [5, 5, 5]);
        args.push(&cube);
        args.extend(extra);
        let run = interlock(dir.path(), &args);
        assert_eq!(run.code, 0, "{extra:?}: {}", run.stderr);
        assert!(run.stderr.contains("[2, 2, 2]"), "the centre is emptied and said so: {}", run.stderr);
        assert_eq!(report(&dir.path().join("a"))["emptied_voxel"], serde_json::json!([2, 2, 2]));
        let a = interlock(dir.path(), &["analyze", "--json", "a/puzzle.puz"]);
        let v: Value = serde_json::from_str(a.stdout.trim()).expect("JSON");
        assert_eq!(v["filled_voxels"], 124);
    }
    // A shape with room for a key keeps every voxel.
    let run = interlock(dir.path(), &["design", &cube(4), "--pieces", "3", "--level", "3", "--out", "c"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(report(&dir.path().join("c"))["emptied_voxel"], Value::Null);
    // Too thin to enclose a voxel, and convex along every axis: proved to hold no puzzle, refused
    // at once with the reason and what would help.
    let bar = solid("bar.vol", [2, 2, 6]);
    let refused = interlock(dir.path(), &["design", &bar, "--pieces", "3", "--level", "3", "--out", "b"]);
    assert_eq!(refused.code, 2);
    assert!(
        refused.stderr.contains("no interlocking puzzle can be cut")
            && refused.stderr.contains("one run")
            && refused.stderr.contains("a hole, a notch or a tunnel"),
        "{}",
        refused.stderr
    );
    assert!(!dir.path().join("b").exists(), "nothing written");
}

#[test]
fn a_hunt_keeps_raising_the_level_and_exits_0_with_the_best() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(
        dir.path(),
        &["design", &cube(5), "--pieces", "4", "--level", "max", "--time-limit", "3", "--quiet", "--out", "h"],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let r = report(&dir.path().join("h"));
    assert_eq!(r["target_level"], "max");
    assert_eq!(r["reached"], true);
    assert!(r.get("in_progress").is_none(), "the final report replaces the hunt's: {r}");
    let history = r["history"].as_array().expect("history");
    assert!(history.len() >= 2, "the level went up during the hunt: {r}");
    let level = r["level"].as_u64().expect("level");
    assert_eq!(history.last().map(|h| h["level"].as_u64()), Some(Some(level)));
    assert!(level >= 8, "a 3 s hunt on the 5x5x5 cube reaches level 8: {level}");
    let a = interlock(dir.path(), &["analyze", "--json", "h/puzzle.puz"]);
    let v: Value = serde_json::from_str(a.stdout.trim()).expect("JSON");
    assert_eq!(v["level"], level);
    for bad in ["0", "maximum", "-3"] {
        let run = interlock(dir.path(), &["design", &cube(4), "--pieces", "3", "--level", bad, "--out", "x"]);
        assert_eq!(run.code, 2, "--level {bad}");
        assert!(run.stderr.contains("--level"), "{}", run.stderr);
    }
}

#[test]
fn a_hunt_that_finds_no_valid_puzzle_exits_1_and_says_why() {
    // A flat ring: every piece can always lift off along z, so nothing ever interlocks.
    let dir = tempfile::tempdir().expect("tempdir");
    let ring = file(dir.path(), "ring.vol", b"3 3 1\n1 1 1\n1 1 1 1 0 1 1 1 1 ");
    let run = interlock(
        dir.path(),
        &["design", &arg(&ring), "--pieces", "2", "--level", "max", "--time-limit", "1", "--quiet", "--out", "r"],
    );
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("no valid puzzle"), "{}", run.stderr);
    assert_eq!(report(&dir.path().join("r"))["level"], Value::Null);
    assert!(!dir.path().join("r/puzzle.puz").exists());
    // Over an earlier run's folder, the outputs stay one set: the old puzzle and graphs go with
    // the new report that says none was found (they once stayed beside it).
    let good = interlock(dir.path(), &["design", &cube(4), "--pieces", "3", "--level", "2", "--quiet", "--out", "r"]);
    assert_eq!(good.code, 0, "{}", good.stderr);
    assert!(dir.path().join("r/kernel_graph.dot").exists());
    let run = interlock(
        dir.path(),
        &["design", &arg(&ring), "--pieces", "2", "--level", "max", "--time-limit", "1", "--quiet", "--out", "r"],
    );
    assert_eq!(run.code, 1, "{}", run.stderr);
    let mut left: Vec<String> = std::fs::read_dir(dir.path().join("r"))
        .expect("ls")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, [interlock_output::MARKER, "report.json"]);
}

/// Starts a hunt in `dir/out` and waits until its first best puzzle is on disk.
fn start_hunt(dir: &std::path::Path, seconds: &str) -> std::process::Child {
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_interlock"))
        .args(["design", &cube(5), "--pieces", "4", "--level", "max", "--time-limit", seconds, "--out", "out"])
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    let start = std::time::Instant::now();
    while !dir.join("out/puzzle.puz").is_file() {
        assert!(start.elapsed().as_secs() < 60, "a first puzzle within a minute");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child
}

#[test]
fn a_hunt_killed_at_any_moment_leaves_a_whole_valid_puzzle() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (i, wait_ms) in [0u64, 3, 20, 70, 150, 400].into_iter().enumerate() {
        let sub = dir.path().join(i.to_string());
        std::fs::create_dir_all(&sub).expect("dir");
        let mut child = start_hunt(&sub, "60");
        std::thread::sleep(std::time::Duration::from_millis(wait_ms));
        child.kill().expect("killed");
        child.wait().expect("ended");
        let a = interlock(&sub, &["analyze", "--json", "out/puzzle.puz"]);
        assert_eq!(a.code, 0, "{}", a.stderr);
        let v: Value = serde_json::from_str(a.stdout.trim()).expect("JSON");
        assert_eq!(v["state"], "interlocking", "killed after {wait_ms} ms");
        assert_eq!(v["pieces"], 4);
        assert_eq!(v["filled_voxels"], 124);
        assert_eq!(v["disassemblable"], true);
    }
}

#[test]
fn ctrl_c_ends_a_hunt_like_its_time_limit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let child = start_hunt(dir.path(), "600");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let sent = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill runs");
    assert!(sent.success());
    let start = std::time::Instant::now();
    let out = child.wait_with_output().expect("ends");
    assert!(start.elapsed().as_secs() < 20, "Ctrl-C ends the hunt promptly");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
    let r = report(&dir.path().join("out"));
    assert_eq!(r["reached"], true);
    assert!(r["seconds"].as_f64().is_some_and(|s| s < 30.0), "{r}");
}

/// `--graph big|small`: a 5³ cube, K4, level 8 with a kernel graph of at least 300 nodes (the
/// paper's SOFA has 307, its CUBE_L8 11) and one of at most 15, each stopping at its bound well
/// within a minute; the same seed gives the same puzzle on one thread or all; the report says
/// the goal; a goal without a target level, or a bound without a goal, is refused.
#[test]
fn a_design_for_a_big_or_a_small_kernel_graph() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let cube5 = cube(5);
    // One seed of the slow goal (the design bench measures more); two of the quick one.
    for (goal, bound, seed) in [("big", "300", "1"), ("small", "15", "1"), ("small", "15", "3")] {
        let mut args = vec!["design", &cube5, "--pieces", "4", "--level", "8", "--graph", goal];
        args.extend(["--graph-nodes", bound, "--seed", seed, "--time-limit", "120", "--quiet"]);
        let mut puzzles = Vec::new();
        for (jobs, out) in [("1", "one"), ("2", "two")] {
            let mut all = args.clone();
            all.extend(["--jobs", jobs, "--out", out]);
            let run = interlock(d, &all);
            assert_eq!(run.code, 0, "{goal} {seed}: {}", run.stderr);
            puzzles.push(std::fs::read(d.join(out).join("puzzle.puz")).expect("written"));
        }
        assert_eq!(puzzles[0], puzzles[1], "{goal} seed {seed}: the same puzzle on one thread or two");
        let r = report(&d.join("one"));
        let nodes = r["kernel_graph"]["nodes"].as_u64().expect("kernel nodes");
        let bound: u64 = bound.parse().expect("a number");
        assert!(if goal == "big" { nodes >= bound } else { nodes <= bound }, "{goal} seed {seed}: {nodes} nodes");
        assert!(r["level"].as_u64().is_some_and(|l| l >= 8), "{r}");
        assert_eq!((r["graph"].as_str(), r["graph_nodes"].as_u64()), (Some(goal), Some(bound)));
        let analysed = interlock(d, &["analyze", "--json", "one/puzzle.puz"]);
        let line: Value = serde_json::from_str(analysed.stdout.lines().next().expect("a line")).expect("JSON");
        assert_eq!(line["kernel_graph"]["nodes"].as_u64(), Some(nodes), "an independent analysis agrees");
        assert!(line["kernel_maze"]["dead_ends"].is_u64(), "{line}");
    }
    for (args, message) in [
        (vec!["--level", "max", "--graph", "big"], "give a target level"),
        (vec!["--level", "8", "--graph-nodes", "30"], "needs a graph goal"),
        (vec!["--level", "8", "--graph", "sideways"], "big, small or any"),
    ] {
        let mut all = vec!["design", &cube5, "--pieces", "4", "--out", "x"];
        all.extend(args);
        let run = interlock(d, &all);
        assert_eq!(run.code, 2, "{all:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{all:?}: {}", run.stderr);
    }
}
