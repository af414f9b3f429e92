//! `interlock analyze --rotations`: the level with turns beside the level, its plan, the print
//! settings, bad input.

use serde_json::Value;

use crate::util::{arg, file, interlock};

fn shelf() -> String {
    let row =
        interlock_testkit::expected_rows().into_iter().find(|r| r.name().starts_with("Shelf")).expect("the Shelf");
    arg(&row.path())
}

/// The authors' text format of a 7×7×3 lock: the L key (piece 1) in a room of the middle
/// layer, turned about the centre line of (3, 3) it fits the slot in the top; the frame (piece
/// 2) holds the cell beside the axis voxel, which blocks the turn unless the gap is large.
fn l_lock() -> Vec<u8> {
    let mut labels = [2u8; 7 * 7 * 3];
    let at = |x: usize, y: usize, z: usize| x + 7 * (y + 7 * z);
    for x in 2..5 {
        for y in 2..5 {
            labels[at(x, y, 1)] = 0;
        }
    }
    labels[at(4, 3, 1)] = 2;
    for (x, y) in [(3, 1), (3, 5), (1, 3)] {
        labels[at(x, y, 1)] = 0;
    }
    for (x, y) in [(2, 3), (3, 3), (3, 4)] {
        labels[at(x, y, 1)] = 1;
    }
    for (x, y) in [(3, 2), (3, 3), (2, 3)] {
        labels[at(x, y, 2)] = 0;
    }
    let body: Vec<String> = labels.iter().map(u8::to_string).collect();
    format!("7 7 3\n1 1 1\n{} ", body.join(" ")).into_bytes()
}

fn json(run: &crate::util::Run) -> Value {
    serde_json::from_str(run.stdout.lines().next().expect("a line")).expect("JSON")
}

#[test]
fn the_shelf_falls_from_15_to_11_with_a_turn() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(dir.path(), &["analyze", "--json", "--rotations", &shelf()]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v = json(&run);
    assert_eq!(v["level"], 15);
    assert_eq!(v["level_with_rotations"], 11);
    let r = &v["rotations"];
    assert_eq!(r["gap"], 0.02);
    assert_eq!(r["status"], "done");
    assert_eq!(r["shortens"], true);
    let plan = r["plan"].as_array().expect("plan");
    assert_eq!(plan.len(), 11, "the level counts the moves, the removal included");
    assert_eq!(plan.last().expect("a step")["kind"], "remove");
    let turn = plan.iter().find(|s| s["kind"] == "turn").expect("a turn");
    assert!(turn["axis"].is_string() && turn["angle"].as_i64().is_some_and(|a| a.abs() == 90), "{turn}");
    assert!(turn["text"].as_str().is_some_and(|t| t.contains("turns") && t.contains("90° about")), "{turn}");
    // The table says it in a line, the plan with --plan.
    let run = interlock(dir.path(), &["analyze", "--rotations", "--plan", &shelf()]);
    assert!(run.stdout.contains("with turns (gap 0.02): level 11: turns take 4 moves off"), "{}", run.stdout);
    assert!(run.stdout.contains("piece 1 turns -90° about x"), "{}", run.stdout);
    // Without --rotations, none of it.
    let run = interlock(dir.path(), &["analyze", "--json", &shelf()]);
    assert!(json(&run).get("level_with_rotations").is_none());
}

#[test]
fn the_gap_decides_whether_the_key_turns_out() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lock = arg(&file(dir.path(), "lock.puz", &l_lock()));
    let run = interlock(dir.path(), &["analyze", "--json", "--rotations", &lock]);
    let v = json(&run);
    assert_eq!(v["level"], Value::Null, "no slide takes the key out");
    assert_eq!(v["level_with_rotations"], Value::Null, "the corner of the axis voxel meets the frame");
    assert_eq!(v["rotations"]["shortens"], false);
    let run = interlock(dir.path(), &["analyze", "--json", "--rotations", "--tolerance", "0.1", &lock]);
    let v = json(&run);
    assert_eq!(v["level_with_rotations"], 2, "{}", run.stdout);
    assert_eq!(v["rotations"]["plan"][0]["text"], "piece 1 turns +90° about z through (3.5, 3.5)");
    assert_eq!(v["rotations"]["plan"][0]["through"], serde_json::json!([3.5, 3.5]));
    let run = interlock(dir.path(), &["analyze", "--rotations", "--tolerance", "0.04", "--bevel", "0.25", &lock]);
    assert!(
        run.stdout.contains("with turns (gap 0.04, bevel 0.25): level 2: only turns get a piece out"),
        "{}",
        run.stdout
    );
}

#[test]
fn print_settings_the_pieces_cannot_have_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (args, says) in [
        (vec!["--rotations", "--tolerance", "-0.1"], "gap -0.1"),
        (vec!["--rotations", "--tolerance", "0.5"], "gap 0.5"),
        (vec!["--rotations", "--bevel", "0.3"], "bevel 0.3"),
        (vec!["--rotations", "--tolerance", "0.3", "--bevel", "0.25"], "under half a voxel"),
        (vec!["--tolerance", "0.1"], "--rotations"),
    ] {
        let mut all = vec!["analyze"];
        all.extend(&args);
        let s = shelf();
        all.push(&s);
        let run = interlock(dir.path(), &all);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(says) && !run.stderr.contains("panicked"), "{args:?}: {}", run.stderr);
    }
}

#[test]
fn a_rotation_safe_design_reports_its_level_with_turns_as_analyze_finds_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let cube = arg(&interlock_testkit::reference_dir().join("volumes/tbl_2_cubes_compare/Cube_5x5x5_E1.vol"));
    let args = [
        "design",
        &cube,
        "--pieces",
        "4",
        "--level",
        "10",
        "--rotation-safe",
        "--bevel",
        "0.06",
        "--quiet",
        "--out",
        "o",
    ];
    let run = interlock(d, &args);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains("with turns (gap 0.02, bevel 0.06)") && run.stderr.contains("rotation-safe"),
        "{}",
        run.stderr
    );
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("o/report.json")).expect("report")).expect("JSON");
    let r = &report["rotations"];
    assert_eq!(
        (r["gap"].as_f64(), r["bevel"].as_f64(), r["safe"].as_bool()),
        (Some(0.02), Some(0.06), Some(true)),
        "{r}"
    );
    let turns = r["level_with_rotations"].as_u64().expect("a level");
    assert!(turns >= 10, "{r}");
    let puz = arg(&d.join("o/puzzle.puz"));
    let run = interlock(d, &["analyze", "--json", "--rotations", "--bevel", "0.06", &puz]);
    assert_eq!(json(&run)["level_with_rotations"].as_u64(), Some(turns), "analyze agrees");
    // Bad print settings are refused before any search.
    for bad in [vec!["--rotation-safe", "--tolerance", "0.6"], vec!["--bevel", "0.1"]] {
        let mut all = vec!["design", &cube, "--pieces", "4", "--level", "10", "--quiet", "--out", "b"];
        all.extend(&bad);
        let run = interlock(d, &all);
        assert_eq!(run.code, 2, "{bad:?}: {}", run.stderr);
        assert!(!d.join("b/puzzle.puz").exists());
    }
}
