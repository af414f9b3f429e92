//! `interlock analyze`: JSON against expected.tsv, DOT counts, exit codes, bad input,
//! determinism across thread counts.

use interlock_testkit::expected_rows;
use serde_json::Value;

use crate::util::{arg, file, interlock};

fn all_reference_files() -> Vec<String> {
    expected_rows().iter().map(|r| arg(&r.path())).collect()
}

#[test]
fn json_of_all_published_puzzles_matches_expected_tsv() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut args = vec!["analyze".to_string(), "--json".to_string()];
    args.extend(all_reference_files());
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = interlock(dir.path(), &refs);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let lines: Vec<Value> = run.stdout.lines().map(|l| serde_json::from_str(l).expect("JSON line")).collect();
    let rows = expected_rows();
    assert_eq!(lines.len(), rows.len());
    for (row, v) in rows.iter().zip(&lines) {
        assert_eq!(v["file"], arg(&row.path()), "output keeps input order");
        assert_eq!(v["level"], row.level, "{}", row.name());
        assert_eq!(v["pieces"], row.pieces);
        assert_eq!(v["holes"], row.holes);
        assert_eq!(v["filled_voxels"], row.filled_voxels);
        assert_eq!(v["dims"].as_array().map(Vec::len), Some(3));
        let k = &v["kernel_graph"];
        assert_eq!([&k["nodes"], &k["edges"], &k["targets"]], row.kernel.map(Value::from).each_ref(), "{}", row.name());
        let c = &v["complete_graph"];
        assert_eq!([&c["nodes"], &c["edges"]], row.complete.map(Value::from).each_ref(), "{}", row.name());
        assert!(matches!(v["state"].as_str(), Some("interlocking" | "not_interlocking")));
        assert_eq!(v["disassemblable"], true);
        let plan = v["plan"].as_array().expect("plan");
        assert_eq!(plan.iter().position(|s| s["removed"] == true), Some(row.level - 1), "{}", row.name());
        assert_eq!(plan.iter().filter(|s| s["removed"] == true).count(), row.pieces - 1, "K−1 removals");
    }
}

#[test]
fn the_output_is_the_same_on_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let files = all_reference_files();
    let run_with = |jobs: &str| {
        let mut args = vec!["analyze", "--json", "--jobs", jobs];
        args.extend(files.iter().map(String::as_str));
        interlock(dir.path(), &args).stdout
    };
    let one = run_with("1");
    assert!(!one.is_empty());
    assert_eq!(one, run_with("2"));
}

/// Node and edge statements of a DOT file written by Interlock.
fn dot_counts(text: &str) -> (usize, usize) {
    let nodes = text.lines().filter(|l| l.contains(" [label = ")).count();
    let edges = text.lines().filter(|l| l.contains(" -- ")).count();
    (nodes, edges)
}

#[test]
fn dot_files_have_the_expected_counts_and_open_in_graphviz() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("graphs");
    let mut args = vec!["analyze".to_string(), "--dot".to_string(), arg(&out)];
    args.extend(all_reference_files());
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = interlock(dir.path(), &refs);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let mut seen = std::collections::HashMap::new();
    let graphviz = std::process::Command::new("dot").arg("-V").output().is_ok();
    for row in expected_rows() {
        let stem = row.path().file_stem().expect("stem").to_string_lossy().into_owned();
        let n = seen.entry(stem.clone()).or_insert(0);
        *n += 1;
        let name = if *n == 1 { stem } else { format!("{stem}_{n}") };
        let kernel = std::fs::read_to_string(out.join(format!("{name}_kernel_graph.dot"))).expect("kernel dot");
        let complete = std::fs::read_to_string(out.join(format!("{name}_complete_graph.dot"))).expect("complete dot");
        assert_eq!(dot_counts(&kernel), (row.kernel[0], row.kernel[1]), "{name} kernel");
        assert_eq!(dot_counts(&complete), (row.complete[0], row.complete[1]), "{name} complete");
        assert_eq!(kernel.matches("#1E96FF").count(), row.level, "{name}: the L blue edges of the path");
        if graphviz {
            for f in [format!("{name}_kernel_graph.dot"), format!("{name}_complete_graph.dot")] {
                let st = std::process::Command::new("dot")
                    .args(["-Tsvg", "-o", "/dev/null"])
                    .arg(out.join(&f))
                    .status()
                    .expect("dot runs");
                assert!(st.success(), "graphviz rejects {f}");
            }
        }
    }
}

#[test]
fn motion_file_of_a_shipped_puzzle_is_byte_identical() {
    let dir = tempfile::tempdir().expect("tempdir");
    let row = expected_rows().into_iter().find(|r| r.name() == "Cube_5x5x5_E1_K4_L4.puz").expect("row");
    let run = interlock(dir.path(), &["analyze", &arg(&row.path()), "--motion", "m"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let ours = std::fs::read(dir.path().join("m/animation.motion.xml")).expect("motion written");
    let theirs = std::fs::read(row.path().with_file_name("animation.motion.xml")).expect("shipped motion");
    assert_eq!(String::from_utf8_lossy(&ours), String::from_utf8_lossy(&theirs));
}

#[test]
fn the_table_shows_level_graph_sizes_and_plan() {
    let dir = tempfile::tempdir().expect("tempdir");
    let row = expected_rows().into_iter().find(|r| r.name() == "Cube_5x5x5_E1_K4_L16.puz").expect("row");
    let run = interlock(dir.path(), &["analyze", "--plan", &arg(&row.path())]);
    assert_eq!(run.code, 0);
    assert!(run.stdout.contains("Cube_5x5x5_E1_K4_L16.puz"));
    assert!(run.stdout.contains(" 16 "), "{}", run.stdout);
    assert!(run.stdout.contains("64/82/14") && run.stdout.contains("63/83"), "{}", run.stdout);
    assert!(run.stdout.contains("16. remove"), "{}", run.stdout);
}

#[test]
fn malformed_files_exit_2_with_a_message_naming_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let cases: &[(&str, &[u8], &str)] = &[
        ("empty.puz", b"", "the file is empty"),
        ("missing.puz", b"2 1 1\n0.1 0.1 0.1\n1\n", "found 1 labels, but dims 2x1x1 call for 2"),
        ("extra.puz", b"2 1 1\n0.1 0.1 0.1\n1 2 2\n", "label count does not match the dims"),
        ("negative.puz", b"-3 1 1\n0.1 0.1 0.1\n1 2 2\n", "dims -3x1x1 are not usable"),
        ("absurd.puz", b"100000 100000 100000\n0.1 0.1 0.1\n", "are not usable"),
        ("word.puz", b"2 1 1\n0.1 0.1 0.1\n1 two\n", "line 3: expected an integer label, found \"two\""),
        ("binary.puz", b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "not a text file"),
        ("gap.puz", b"3 1 1\n0.1 0.1 0.1\n1 3 3\n", "piece 2 has no voxels"),
        ("volume.vol", b"2 1 1\n0.1 0.1 0.1\n1 1\n", "one piece only"),
        ("huge.puz", b"65 1 1\n0.1 0.1 0.1\n1 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2", "at most 64 cells per axis"),
        ("many.puz", b"21 1 1\n0.1 0.1 0.1\n1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21\n", "at most 20"),
    ];
    for (name, content, message) in cases {
        let path = file(d, name, content);
        let run = interlock(d, &["analyze", &arg(&path)]);
        assert_eq!(run.code, 2, "{name}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{name}: {}", run.stderr);
        assert!(run.stderr.contains(name), "{name}: the message names the file: {}", run.stderr);
        assert!(!run.stderr.contains("panicked"), "{name}");
        assert_eq!(run.stderr.lines().count(), 1, "{name}: one line: {}", run.stderr);
    }
    let run = interlock(d, &["analyze", "no-such-file.puz"]);
    assert_eq!(run.code, 2);
    assert!(run.stderr.contains("no-such-file.puz: cannot read"), "{}", run.stderr);
}

#[test]
fn one_bad_file_does_not_stop_the_others() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = file(dir.path(), "bad.puz", b"garbage");
    let good = arg(&expected_rows()[0].path());
    let run = interlock(dir.path(), &["analyze", "--json", &arg(&bad), &good]);
    assert_eq!(run.code, 2);
    let lines: Vec<Value> = run.stdout.lines().map(|l| serde_json::from_str(l).expect("JSON")).collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["state"], "error");
    assert!(lines[0]["error"].as_str().is_some_and(|e| e.contains("bad.puz")));
    assert_eq!(lines[1]["state"], "interlocking");
}

#[test]
fn a_graph_over_budget_is_too_large_and_exits_1() {
    let dir = tempfile::tempdir().expect("tempdir");
    let row = expected_rows().into_iter().find(|r| r.name() == "Sofa_7x8x6_K4_L8.puz").expect("row");
    let run = interlock(dir.path(), &["analyze", "--json", "--max-configs", "100", &arg(&row.path())]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let v: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    assert_eq!(v["state"], "too_large");
    assert!(v["error"].as_str().is_some_and(|e| e.contains("budget 100")), "{v}");
    assert!(run.stderr.contains("raise --max-configs"));
}

#[test]
fn a_disconnected_piece_is_a_warning_and_a_field() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Piece 1 in two parts, separated by piece 2.
    let path = file(dir.path(), "split.puz", b"3 1 1\n1 1 1\n1 2 1\n");
    let run = interlock(dir.path(), &["analyze", "--json", &arg(&path)]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    assert_eq!(v["disconnected_pieces"], serde_json::json!([1]));
    assert!(run.stderr.contains("warning: piece 1 is not 6-connected"), "{}", run.stderr);
}

#[test]
fn usage_errors_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert_eq!(interlock(dir.path(), &["analyze"]).code, 2);
    assert_eq!(interlock(dir.path(), &["frobnicate"]).code, 2);
    assert_eq!(interlock(dir.path(), &["analyze", "--max-configs", "0", "x.puz"]).code, 2);
}

/// A kernel graph over `--kernel-budget` is not built: the level and plan still come (from the
/// search to the first removal), the JSON says why the graph sizes are missing, and `max`
/// builds it whole, within --max-configs.
#[test]
fn a_kernel_graph_over_its_budget_is_skipped_and_said_so() {
    let dir = tempfile::tempdir().expect("tempdir");
    let open_box = interlock_testkit::open_box_with_cubes(8, 3);
    let path = file(dir.path(), "box.puz", interlock_model::puzzle_to_string(&open_box).as_bytes());
    let run = interlock(dir.path(), &["analyze", "--json", "--dot", "g", &arg(&path)]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    assert_eq!(v["level"], 3);
    assert_eq!(v["kernel_graph"], Value::Null);
    assert_eq!(v["complete_graph"], Value::Null);
    assert_eq!(v["kernel_graph_status"], "over_kernel_budget");
    assert_eq!(v["plan"].as_array().map(Vec::len), Some(9), "three moves per cube, {v}");
    assert!(run.stderr.contains("raise --kernel-budget"), "{}", run.stderr);
    assert!(!dir.path().join("g/box_kernel_graph.dot").exists());
    let table = interlock(dir.path(), &["analyze", "--kernel-budget", "200000", &arg(&path)]);
    assert!(table.stdout.contains("not built"), "{}", table.stdout);
    let whole =
        interlock(dir.path(), &["analyze", "--json", "--kernel-budget", "max", "--max-configs", "100000", &arg(&path)]);
    assert_eq!(whole.code, 1, "{}", whole.stderr);
    let v: Value = serde_json::from_str(whole.stdout.trim()).expect("JSON");
    assert_eq!(v["state"], "too_large");
    // A puzzle whose kernel graph fits is reported as before, with no status.
    let row = &expected_rows()[0];
    let small = interlock(dir.path(), &["analyze", "--json", "--kernel-budget", "1000", &arg(&row.path())]);
    let v: Value = serde_json::from_str(small.stdout.trim()).expect("JSON");
    assert_eq!(v["kernel_graph"]["nodes"], row.kernel[0]);
    assert!(v.get("kernel_graph_status").is_none());
    let bad = interlock(dir.path(), &["analyze", "--kernel-budget", "lots", &arg(&row.path())]);
    assert_eq!(bad.code, 2);
}

/// By default (`--kernel-budget auto`) `analyze` decides as it builds whether the kernel graph
/// is worth it: two slider locks side by side, a quick one (level 33) beside a long maze, have a
/// kernel graph of 72,797 configurations, 4 times past what the level needs, so it is dropped
/// (`beyond_level`, "beyond level" in the table) with the level and plan kept; a number, `max`
/// or --dot asks for the graph, which is then built whole.
#[test]
fn a_kernel_graph_far_beyond_its_level_is_built_only_when_asked() {
    use interlock_testkit::PlateMaze;
    let dir = tempfile::tempdir().expect("tempdir");
    let twin = interlock_testkit::twin_slider_locks(&PlateMaze::square_wave(2, 9), &PlateMaze::random(7, 30, 30));
    let path = file(dir.path(), "twin.puz", interlock_model::puzzle_to_string(&twin).as_bytes());
    let json = |extra: &[&str]| -> Value {
        let mut a = vec!["analyze", "--json"];
        a.extend_from_slice(extra);
        let p = arg(&path);
        a.push(&p);
        let run = interlock(dir.path(), &a);
        assert_eq!(run.code, 0, "{extra:?}: {}", run.stderr);
        serde_json::from_str(run.stdout.trim()).expect("JSON")
    };
    let auto = json(&[]);
    assert_eq!(
        (auto["level"].as_u64(), auto["kernel_graph_status"].as_str()),
        (Some(33), Some("beyond_level")),
        "{auto}"
    );
    assert_eq!(auto["kernel_graph"], Value::Null);
    assert_eq!(auto["plan"].as_array().map(Vec::len).map(|n| n > 33), Some(true));
    for asked in [&["--kernel-budget", "max"][..], &["--kernel-budget", "200000"], &["--dot", "g"]] {
        let whole = json(asked);
        assert_eq!(whole["kernel_graph"]["nodes"], 72_797, "{asked:?}");
        assert!(whole.get("kernel_graph_status").is_none(), "{asked:?}");
        assert_eq!(whole["plan"], auto["plan"], "{asked:?}: the same plan");
    }
    assert!(dir.path().join("g/twin_kernel_graph.dot").exists());
    let table = interlock(dir.path(), &["analyze", &arg(&path)]);
    assert!(table.stdout.contains("beyond level"), "{}", table.stdout);
}

/// The shipped locks (`examples/puzzles`) are the testkit's, and `analyze` and `assemble` give
/// them the level their mazes have (97 and 187: three pieces, two moving in turn; 107: four
/// pieces, three moving).
#[test]
fn the_shipped_locks_have_their_maze_level() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/puzzles");
    let dir = tempfile::tempdir().expect("tempdir");
    for (name, puzzle, level) in interlock_testkit::shipped_locks() {
        let path = root.join(name);
        let shipped = std::fs::read_to_string(&path).expect("shipped");
        assert_eq!(shipped, interlock_model::puzzle_to_string(&puzzle), "{name} is the generator's");
        let run = interlock(dir.path(), &["analyze", "--json", &arg(&path)]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let v: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
        assert_eq!(v["level"], level, "{name}");
        assert_eq!(v["disassemblable"], true, "{name}");
        let run = interlock(dir.path(), &["assemble", "--json", &arg(&path)]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let v: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
        assert_eq!(v["assemblies"], 1, "{name}: {v}");
    }
}
