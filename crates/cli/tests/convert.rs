//! `interlock convert` and `interlock assemble`, and `.xmpuzzle` input to `analyze`.

use interlock_model::read_puzzle;
use interlock_testkit::expected_rows;
use serde_json::Value;

use crate::util::{arg, file, interlock};

/// `interlock assemble --json FILE` in `dir`, which must succeed: its record.
fn assembled(dir: &std::path::Path, file: &str) -> Value {
    let run = interlock(dir, &["assemble", "--json", file]);
    assert_eq!(run.code, 0, "{file}: {}", run.stderr);
    serde_json::from_str(run.stdout.trim()).expect("JSON")
}

#[test]
fn puz_to_xmpuzzle_and_back_keeps_the_puzzle_and_its_level() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    for row in expected_rows().iter().step_by(9) {
        let original = read_puzzle(&row.path()).expect("reads");
        let run = interlock(d, &["convert", &arg(&row.path()), "p.xmpuzzle"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let run = interlock(d, &["convert", "p.xmpuzzle", "back.puz"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let back = read_puzzle(&d.join("back.puz")).expect("reads back");
        assert_eq!(
            (back.labels(), back.dims(), back.voxel_size()),
            (original.labels(), original.dims(), original.voxel_size())
        );
        let run = interlock(d, &["analyze", "--json", "p.xmpuzzle"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let report: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
        assert_eq!(report["level"], row.level, "{}", row.name());
        let run = interlock(d, &["assemble", "--json", "p.xmpuzzle", &arg(&row.path())]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        for line in run.stdout.lines() {
            let r: Value = serde_json::from_str(line).expect("JSON");
            assert_eq!(
                (r["assemblies"].as_u64(), r["unique"].as_bool(), r["solutions"].as_u64()),
                (Some(1), Some(true), Some(1)),
                "{line}"
            );
            assert_eq!(r["per_assembly"][0]["level"], row.level);
        }
    }
}

#[test]
fn a_burrtools_file_without_an_assembly_is_assembled_first() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // An L tromino and a cube in a 2×2×1 square, two problems, no saved solution.
    let xml = r#"<?xml version="1.0"?><puzzle version="2"><gridType type="0"/><shapes>
<voxel x="2" y="2" z="1" type="0">####</voxel><voxel x="2" y="2" z="1" type="0">##_#</voxel><voxel x="1" y="1" z="1" type="0">#</voxel>
</shapes><problems><problem><shapes><shape id="1" count="1"/><shape id="2" count="1"/></shapes><result id="0"/></problem>
<problem><shapes><shape id="2" count="4"/></shapes><result id="0"/></problem></problems></puzzle>"#;
    file(d, "l.xmpuzzle", xml.as_bytes());
    let run = interlock(d, &["convert", "l.xmpuzzle", "l.puz"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let p = read_puzzle(&d.join("l.puz")).expect("reads");
    assert_eq!(p.piece_sizes(), [3, 1]);
    let run = interlock(d, &["convert", "l.xmpuzzle", "four.puz", "--problem", "2"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(read_puzzle(&d.join("four.puz")).expect("reads").piece_sizes(), [1, 1, 1, 1]);
    let run = interlock(d, &["assemble", "--json", "--problem", "2", "l.xmpuzzle"]);
    let r: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    assert_eq!(r["assemblies"], 1, "four identical cubes go in one way");
    assert_eq!(r["solutions"], 1);
    let run = interlock(d, &["convert", "l.xmpuzzle", "x.puz", "--problem", "3"]);
    assert_eq!(run.code, 2);
    assert!(run.stderr.contains("problem 3 does not exist"), "{}", run.stderr);
}

/// BurrTools semantics on a file written here: shape counts as ranges ("0 to n copies"), the
/// mirror rule said in the JSON, and a Latin-1 comment.
#[test]
fn burrtools_ranges_mirror_rule_and_latin1_are_read_as_burrtools_means_them() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // A 2×2×1 square from at most one L tromino and at most four cubes: T + cube, or four
    // cubes (nothing else fills four cells); ranges read as exactly n would give none.
    let xml = "<?xml version=\"1.0\"?><puzzle version=\"2\"><gridType type=\"0\"/><shapes>\
<voxel x=\"2\" y=\"2\" z=\"1\" type=\"0\">####</voxel><voxel x=\"2\" y=\"2\" z=\"1\" type=\"0\">##_#</voxel><voxel x=\"1\" y=\"1\" z=\"1\" type=\"0\">#</voxel>\
</shapes><problems><problem><shapes><shape id=\"1\" min=\"0\" max=\"1\"/><shape id=\"2\" min=\"0\" max=\"4\"/></shapes><result id=\"0\"/></problem>\
<problem><shapes><shape id=\"1\" count=\"1\"/><shape id=\"2\" min=\"3\" max=\"4\"/></shapes><result id=\"0\"/></problem></problems>\
<comment>caf\u{e9}</comment></puzzle>";
    let latin1: Vec<u8> = xml.chars().map(|c| c as u8).collect();
    file(d, "r.xmpuzzle", &latin1);
    let r = assembled(d, "r.xmpuzzle");
    assert_eq!(r["assemblies"], 2, "{r}");
    assert_eq!(r["solutions"], 2, "both come apart: {r}");
    assert_eq!(r["mirror_rule"], "merged");
    let (placements, pruned) = (r["placements"].as_u64(), r["placements_pruned"].as_u64());
    assert!(pruned.is_some() && pruned <= placements, "{r}");
    // The tromino and three or four cubes: five cells asked of four, so none.
    let run = interlock(d, &["assemble", "--json", "--problem", "2", "r.xmpuzzle"]);
    let r: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    assert_eq!(r["assemblies"], 0, "{r}");
    let run = interlock(d, &["assemble", "--json", "--keep-mirrors", "r.xmpuzzle"]);
    let r: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    assert_eq!(
        (r["assemblies"].as_u64(), r["mirror_rule"].as_str()),
        (Some(2), Some("kept")),
        "planar pieces: no new mirror images"
    );
}

/// BurrTools writes a `<pair>`'s colours from 0 (colour c as c − 1), voxels from 1. A 2×1×1
/// result coloured 1 then 2, and two unit cubes coloured 1 and 2: with the pairs (1 → 2) and
/// (2 → 1), written `0 1` and `1 0`, each cube goes only into the other colour's cell, one
/// assembly with cube 2 first. Read from 1, as Interlock read them before, the `0` was refused
/// and a file whose pairs are all ≥ 1 was misread silently.
#[test]
fn pair_colours_count_from_zero_as_burrtools_writes_them() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let xml = |pairs: &str| {
        format!(
            "<?xml version=\"1.0\"?><puzzle version=\"2\"><gridType type=\"0\"/><colors><color red=\"255\" green=\"0\" blue=\"0\"/><color red=\"0\" green=\"0\" blue=\"255\"/></colors><shapes>\
<voxel x=\"2\" y=\"1\" z=\"1\" type=\"0\">#1#2</voxel><voxel x=\"1\" y=\"1\" z=\"1\" type=\"0\">#1</voxel><voxel x=\"1\" y=\"1\" z=\"1\" type=\"0\">#2</voxel>\
</shapes><problems><problem><shapes><shape id=\"1\" count=\"1\"/><shape id=\"2\" count=\"1\"/></shapes><result id=\"0\"/><bitmap>{pairs}</bitmap></problem></problems></puzzle>"
        )
    };
    file(d, "swap.xmpuzzle", xml("<pair piece=\"0\" result=\"1\"/><pair piece=\"1\" result=\"0\"/>").as_bytes());
    let r = assembled(d, "swap.xmpuzzle");
    assert_eq!(r["assemblies"], 1, "{r}");
    // The same colours into the same colours (`0 0`, `1 1`): one assembly too, cube 1 first; and
    // with no pair at all no custom colour may go anywhere custom: none.
    file(d, "same.xmpuzzle", xml("<pair piece=\"0\" result=\"0\"/><pair piece=\"1\" result=\"1\"/>").as_bytes());
    let r = assembled(d, "same.xmpuzzle");
    assert_eq!(r["assemblies"], 1, "{r}");
    file(d, "none.xmpuzzle", xml("").as_bytes());
    let r = assembled(d, "none.xmpuzzle");
    assert_eq!(r["assemblies"], 0, "{r}");
    // Which cube lands where: converted, the first cell holds the cube coloured 2 in the swap.
    let run = interlock(d, &["convert", "swap.xmpuzzle", "swap.puz"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(d.join("swap.puz")).expect("puz");
    assert_eq!(text.split_whitespace().skip(6).collect::<Vec<_>>(), ["2", "1"], "{text}");
    // Past the 63 colours BurrTools has: refused, with the numbering said.
    file(d, "bad.xmpuzzle", xml("<pair piece=\"63\" result=\"0\"/>").as_bytes());
    let run = interlock(d, &["assemble", "bad.xmpuzzle"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("from 0 to 62"), "{}", run.stderr);
}

/// The same solid listed as two shapes: BurrTools counts them as different pieces. A domino and
/// two unit cubes in a line of four: with the cubes interchangeable the domino sits at an end
/// or in the middle, 2 assemblies; with two different cubes each of those has the cubes either
/// way, but the line turned end for end maps one end's two onto the other's: 3.
#[test]
fn the_same_solid_as_two_shapes_is_two_pieces_as_burrtools_counts() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let xml = |parts: &str| {
        format!(
            "<?xml version=\"1.0\"?><puzzle version=\"2\"><gridType type=\"0\"/><shapes>\
<voxel x=\"4\" y=\"1\" z=\"1\" type=\"0\">####</voxel><voxel x=\"2\" y=\"1\" z=\"1\" type=\"0\">##</voxel>\
<voxel x=\"1\" y=\"1\" z=\"1\" type=\"0\">#</voxel><voxel x=\"1\" y=\"1\" z=\"1\" type=\"0\">#</voxel>\
</shapes><problems><problem><shapes>{parts}</shapes><result id=\"0\"/></problem></problems></puzzle>"
        )
    };
    file(
        d,
        "two.xmpuzzle",
        xml("<shape id=\"1\" count=\"1\"/><shape id=\"2\" count=\"1\"/><shape id=\"3\" count=\"1\"/>").as_bytes(),
    );
    let r = assembled(d, "two.xmpuzzle");
    assert_eq!((r["assemblies"].as_u64(), r["identical_rule"].as_str()), (Some(3), Some("separate")), "{r}");
    assert_eq!(r["assemblies_identical_merged"], 2, "{r}");
    // One shape with two copies: interchangeable, as BurrTools has them too.
    file(d, "one.xmpuzzle", xml("<shape id=\"1\" count=\"1\"/><shape id=\"2\" count=\"2\"/>").as_bytes());
    let r = assembled(d, "one.xmpuzzle");
    assert_eq!((r["assemblies"].as_u64(), r["identical_rule"].as_str()), (Some(2), Some("merged")), "{r}");
    assert_eq!(r["assemblies_identical_merged"], Value::Null);
    // `convert` writes identical pieces as one shape with a count, so BurrTools (and the count
    // here) take them as interchangeable, as the `.puz` is counted: three dominoes in a 2×3
    // box (one along x at an end, two along y) give 2 assemblies either way (three along x, or
    // one along x at an end: a half turn takes one end to the other). As three shapes they
    // were 6: the three along x in 3 orders up to the half turns, the other tiling in 3.
    let puz = interlock_model::Puzzle::new(interlock_model::Dims::new(2, 3, 1), [1.0; 3], vec![1, 1, 2, 3, 2, 3])
        .expect("a puzzle");
    file(d, "dominoes.puz", interlock_model::puzzle_to_string(&puz).as_bytes());
    assert_eq!(interlock(d, &["convert", "dominoes.puz", "dominoes.xmpuzzle"]).code, 0);
    for r in ["dominoes.puz", "dominoes.xmpuzzle"].map(|f| assembled(d, f)) {
        assert_eq!((r["assemblies"].as_u64(), r["identical_rule"].as_str()), (Some(2), Some("merged")), "{r}");
    }
    let xm = interlock_xmpuzzle::read_xmpuzzle(&std::fs::read(d.join("dominoes.xmpuzzle")).expect("written"))
        .expect("reads");
    assert_eq!((xm.shapes.len(), xm.problems[0].parts[0].max), (2, 3), "the result and one domino, 3 copies");
    assert_eq!(interlock(d, &["convert", "dominoes.xmpuzzle", "back.puz"]).code, 0);
    assert_eq!(
        std::fs::read(d.join("back.puz")).expect("written"),
        std::fs::read(d.join("dominoes.puz")).expect("written")
    );
}

/// Piece groups: a cube caught in a cage, and a domino on top. With the cage and the cube in
/// one group (a `group` attribute, or a nested `<group>`) the assembly is a solution; without,
/// it is not (the cube never comes out).
#[test]
fn a_cage_whose_pieces_share_a_group_counts_as_solved() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let result = format!("{}{}{}___##____", "#".repeat(9), "#".repeat(9), "#".repeat(9));
    let cage = format!("{}####_####{}", "#".repeat(9), "#".repeat(9));
    let xml = format!(
        r#"<?xml version="1.0"?><puzzle version="2"><gridType type="0"/><shapes>
<voxel x="3" y="3" z="4" type="0">{result}</voxel><voxel x="3" y="3" z="3" type="0">{cage}</voxel>
<voxel x="1" y="1" z="1" type="0">#</voxel><voxel x="2" y="1" z="1" type="0">##</voxel></shapes><problems>
<problem><shapes><shape id="1" count="1" group="1"/><shape id="2" count="1" group="1"/><shape id="3" count="1"/></shapes><result id="0"/></problem>
<problem><shapes><shape id="1" count="1"/><shape id="2" count="1"/><shape id="3" count="1"/></shapes><result id="0"/></problem>
<problem><shapes><shape id="1" count="1"><group group="4" count="1"/></shape><shape id="2" count="1"><group group="4" count="1"/></shape><shape id="3" count="1"/></shapes><result id="0"/></problem>
</problems></puzzle>"#
    );
    file(d, "cage.xmpuzzle", xml.as_bytes());
    for (problem, solutions) in [("1", 1), ("2", 0), ("3", 1)] {
        let run = interlock(d, &["assemble", "--json", "--problem", problem, "cage.xmpuzzle"]);
        let r: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
        assert_eq!(r["assemblies"], 1, "problem {problem}: {r}");
        assert_eq!(r["solutions"], solutions, "problem {problem}: {r}");
        // `analyze` takes the groups from the file too.
        let run = interlock(d, &["analyze", "--json", "--problem", problem, "cage.xmpuzzle"]);
        let r: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
        assert_eq!((r["level"].as_u64(), r["disassemblable"].as_bool()), (Some(1), Some(solutions == 1)), "{r}");
        let kept =
            r["warnings"].as_array().is_some_and(|w| w.iter().any(|w| w.as_str().is_some_and(|w| w.contains("group"))));
        assert_eq!(kept, solutions == 1, "{r}");
    }
}

#[test]
fn bad_conversions_are_exit_2_with_a_message() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let puz = arg(&expected_rows()[0].path());
    file(d, "bad.xmpuzzle", b"<puzzle><gridType type=\"3\"/></puzzle>");
    file(d, "junk.xmpuzzle", &[0x1f, 0x8b, 1, 2, 3]);
    for (args, message) in [
        (vec!["convert", &puz, "out.txt"], "extensions"),
        (vec!["convert", &puz, "out.puz"], "between"),
        (vec!["convert", "bad.xmpuzzle", "o.puz"], "grid type 3"),
        (vec!["convert", "junk.xmpuzzle", "o.puz"], "gzip"),
        (vec!["convert", "missing.xmpuzzle", "o.puz"], "missing.xmpuzzle"),
        (vec!["analyze", "bad.xmpuzzle"], "grid type 3"),
        (vec!["assemble", "junk.xmpuzzle"], "gzip"),
    ] {
        let run = interlock(d, &args);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{args:?}: {}", run.stderr);
        assert!(!run.stderr.contains("panicked"));
    }
    assert!(!d.join("o.puz").exists(), "nothing written on failure");
    let run = interlock(d, &["assemble", "--json", "junk.xmpuzzle"]);
    let r: Value = serde_json::from_str(run.stdout.trim()).expect("a JSON error object");
    assert!(r["error"].as_str().is_some_and(|e| e.contains("gzip")), "{r}");
}

#[test]
fn design_reports_uniqueness_and_can_require_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let cube = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/volumes/cube5_hole.vol");
    let run =
        interlock(d, &["design", &arg(&cube), "--pieces", "3", "--level", "5", "--unique", "--quiet", "--out", "u"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("u/report.json")).expect("report")).expect("JSON");
    assert_eq!(report["unique"], true);
}

/// BurrTools' rotation settings on a file written here: a domino in a 3 × 3 square of
/// variable cells. Default: a domino at a corner or reaching the centre (2); kept: one lying
/// orientation of the domino in all six places (6); the expensive check: every place is a turn
/// or shift of every other (1). The two flags together are refused.
#[test]
fn burrtools_rotation_settings_are_flags_and_said_in_the_json() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let xml = "<?xml version=\"1.0\"?><puzzle version=\"2\"><gridType type=\"0\"/><shapes>\
<voxel x=\"3\" y=\"3\" z=\"1\" type=\"0\">+++++++++</voxel><voxel x=\"2\" y=\"1\" z=\"1\" type=\"0\">##</voxel>\
</shapes><problems><problem><shapes><shape id=\"1\" count=\"1\"/></shapes><result id=\"0\"/></problem></problems></puzzle>";
    file(d, "square.xmpuzzle", xml.as_bytes());
    for (flags, want, rule) in
        [(&[][..], 2, "merged"), (&["--keep-rotations"][..], 6, "kept"), (&["--complete-rotations"][..], 1, "complete")]
    {
        let mut args = vec!["assemble", "--json"];
        args.extend(flags);
        args.push("square.xmpuzzle");
        let run = interlock(d, &args);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let r: Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
        assert_eq!((r["assemblies"].as_u64(), r["rotation_rule"].as_str()), (Some(want), Some(rule)), "{r}");
    }
    let run = interlock(d, &["assemble", "--keep-rotations", "--complete-rotations", "square.xmpuzzle"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
}
