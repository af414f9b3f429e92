//! `.xmpuzzle` files: every published puzzle survives .puz → .xmpuzzle → .puz unchanged, files
//! as BurrTools writes them read (plain XML, several problems, hotspots, rotations, variable
//! cells, colours), and broken ones are refused with a reason.

use interlock_model::read_puzzle;
use interlock_testkit::expected_rows;
use interlock_xmpuzzle::{CellState, XmError, XmPuzzle, read_xmpuzzle, write_xmpuzzle};

#[test]
fn every_published_puzzle_round_trips() {
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let xm = XmPuzzle::from_puzzle(&puzzle, row.name());
        let bytes = write_xmpuzzle(&xm);
        assert_eq!(&bytes[..2], &[0x1f, 0x8b], "gzip, as BurrTools saves");
        let back = read_xmpuzzle(&bytes).expect("reads back");
        assert_eq!(back, xm, "{}", row.name());
        let again = back.to_puzzle(0, None).expect("converts");
        assert_eq!(again.labels(), puzzle.labels(), "{}", row.name());
        assert_eq!(again.dims(), puzzle.dims());
        assert_eq!(again.voxel_size(), puzzle.voxel_size());
    }
}

/// Identical pieces are one shape with a count, as BurrTools lists them (so its count takes
/// them as interchangeable): in a 2×2×2 cube of two L trominoes (labels 1 and 3, the second
/// turned) and a domino (label 2), the file has the result, the L with count 2 and the domino;
/// the placements go in part order (1, 3, 2), and the labels ride in the comment, so the round
/// trip gives the same `.puz`.
#[test]
fn identical_pieces_are_one_shape_with_a_count() {
    let labels = vec![1, 1, 1, 3, 2, 2, 3, 3];
    let puzzle =
        interlock_model::Puzzle::new(interlock_model::Dims::new(2, 2, 2), [1.0; 3], labels.clone()).expect("a puzzle");
    let xm = XmPuzzle::from_puzzle(&puzzle, "ls");
    assert_eq!(xm.shapes.len(), 3, "the result, the L, the domino");
    let counts: Vec<(usize, usize, usize)> = xm.problems[0].parts.iter().map(|p| (p.shape, p.min, p.max)).collect();
    assert_eq!(counts, [(1, 2, 2), (2, 1, 1)]);
    assert_eq!(xm.shapes[1].cells_in(CellState::Filled).len(), 3);
    let placed = &xm.problems[0].assemblies[0];
    assert_eq!(placed.len(), 3);
    assert!(placed[1].is_some_and(|p| p.transform != 0), "the second L is a turned copy: {placed:?}");
    let back = read_xmpuzzle(&write_xmpuzzle(&xm)).expect("reads back");
    assert_eq!(back, xm);
    assert_eq!(back.to_puzzle(0, None).expect("converts").labels(), labels);
    // Without the labels in the comment (a file edited elsewhere) the pieces are numbered in
    // part order; a comment whose labels are not a permutation is ignored the same way.
    for comment in [None, Some("interlock: piece labels 1 1 2".to_string())] {
        let plain = XmPuzzle { comment, ..xm.clone() };
        assert_eq!(plain.to_puzzle(0, None).expect("converts").labels(), [1, 1, 1, 2, 3, 3, 2, 2]);
    }
}

/// A file the way BurrTools writes one: plain XML, a colour list, two problems, a piece with a
/// hotspot placed rotated, a result with a variable cell and colour numbers.
const BURRTOOLS: &str = r##"<?xml version="1.0"?>
<puzzle version="2"><gridType type="0"/><colors><color red="255" green="0" blue="0"/></colors>
<shapes>
<voxel x="3" y="1" z="1" type="0" name="result">#1#+1</voxel>
<voxel x="1" y="2" z="1" hx="0" hy="1" hz="0" type="0">##</voxel>
<voxel x="1" y="1" z="1" type="0">#</voxel>
<voxel x="2" y="1" z="1" type="0">##</voxel>
</shapes>
<problems>
<problem name="first" state="2" assemblies="1" solutions="1" time="3"><shapes><shape id="1" count="1"/><shape id="2" count="1"/></shapes>
<result id="0"/><bitmap><pair piece="0" result="0"/></bitmap>
<solutions><solution asmNum="0" solNum="0"><assembly>1 0 0 16 0 0 0 0</assembly><separationInfo>2 1 0 0</separationInfo></solution></solutions>
</problem>
<problem name="second" state="0"><shapes><shape id="3" min="0" max="1"/><shape id="2" count="2"/></shapes><result id="0"/></problem>
</problems>
<comment popup="">made &amp; tested</comment>
</puzzle>
"##;

#[test]
fn files_written_by_burrtools_read() {
    let xm = read_xmpuzzle(BURRTOOLS.as_bytes()).expect("reads");
    assert_eq!(xm.shapes.len(), 4);
    assert_eq!(xm.shapes[0].cells, [CellState::Filled, CellState::Filled, CellState::Variable]);
    assert_eq!(xm.shapes[1].hotspot, [0, 1, 0]);
    assert_eq!(xm.problems.len(), 2);
    assert_eq!(xm.problems[1].parts[0].min, 0);
    assert_eq!(xm.comment.as_deref(), Some("made & tested"));
    // Problem 1: the 1×2 piece, hotspot at its far end, turned by rotation 16 (y → -x) so its
    // cells land at x = 1 and x = 2; the cube at x = 0.
    let p = xm.to_puzzle(0, None).expect("converts");
    assert_eq!(p.labels(), [2, 1, 1]);
    assert_eq!(p.voxel_size(), [1.0; 3], "no size in the comment");
    // gzip of the same text reads the same.
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, BURRTOOLS.as_bytes()).expect("gzip");
    assert_eq!(read_xmpuzzle(&gz.finish().expect("gzip")).expect("reads"), xm);
    // A comment in Latin-1 (BurrTools writes the system's 8-bit encoding) reads as such.
    let latin1: Vec<u8> = BURRTOOLS.replace("made &amp; tested", "caf\u{e9}").chars().map(|c| c as u8).collect();
    assert!(std::str::from_utf8(&latin1).is_err(), "the test file is not UTF-8");
    let xm1 = read_xmpuzzle(&latin1).expect("Latin-1 reads");
    assert_eq!(xm1.comment.as_deref(), Some("caf\u{e9}"));
    assert_eq!(xm1.shapes, xm.shapes);
    // Problem 2 has no saved assembly; problem 3 does not exist.
    assert!(matches!(xm.to_puzzle(1, None), Err(XmError::Unsupported(m)) if m.contains("no saved assembly")));
    assert!(matches!(xm.to_puzzle(2, None), Err(XmError::NoSuchProblem { asked: 3, count: 2 })));
}

#[test]
fn broken_files_get_reasons() {
    let cases: Vec<(String, &str)> = vec![
        (String::new(), "no <puzzle>"),
        ("not xml at all".into(), "no <puzzle>"),
        ("<other/>".into(), "root element"),
        ("<puzzle><gridType type=\"2\"/></puzzle>".into(), "grid type 2"),
        ("<puzzle><shapes><voxel x=\"2\" y=\"1\" z=\"1\">#</voxel></shapes></puzzle>".into(), "needs 2 cells"),
        ("<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\">?</voxel></shapes></puzzle>".into(), "unexpected"),
        ("<puzzle><shapes><voxel x=\"-1\" y=\"1\" z=\"1\">#</voxel></shapes></puzzle>".into(), "not a number"),
        ("<puzzle><shapes><voxel x=\"99999\" y=\"99999\" z=\"99999\">#</voxel></shapes></puzzle>".into(), "at most"),
        ("<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\">#</voxel></shapes>".into(), "never closed"),
        ("<puzzle><problems><problem><result id=\"4\"/></problem></problems></puzzle>".into(), "no result shape"),
        (
            "<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\">#</voxel></shapes><problems><problem><shapes><shape id=\"0\" count=\"1\"/></shapes><result id=\"0\"/><solutions><solution><assembly>0 0 0 30</assembly></solution></solutions></problem></problems></puzzle>".into(),
            "mirrors",
        ),
        (
            "<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\">#</voxel></shapes><problems><problem><shapes><shape id=\"0\" count=\"1\"/></shapes><result id=\"0\"/><solutions><solution><assembly>0 0</assembly></solution></solutions></problem></problems></puzzle>".into(),
            "missing",
        ),
    ];
    for (text, want) in cases.into_iter().chain(crafted_but_valid_looking()) {
        let e = read_xmpuzzle(text.as_bytes()).expect_err(&text);
        assert!(e.to_string().contains(want), "{text}: {e}");
    }
    assert!(read_xmpuzzle(&[0x1f, 0x8b, 8, 0, 0]).expect_err("truncated gzip").to_string().contains("gzip"));
    // An error in an element says where the element is, as an editor counts lines and columns.
    let text = "<puzzle>\n<shapes>\n  <voxel x=\"one\" y=\"1\" z=\"1\">#</voxel>\n</shapes></puzzle>";
    match read_xmpuzzle(text.as_bytes()) {
        Err(e @ XmError::Malformed { at: Some(at), .. }) => {
            assert_eq!((at.line, at.column), (3, 3));
            assert!(e.to_string().contains("line 3, column 3: <voxel x=\"one\">"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let cut = "<puzzle>\n<shapes>\n<voxel x=\"1\" y=\"1\" z=\"1\">#</voxl></shapes></puzzle>";
    assert!(matches!(read_xmpuzzle(cut.as_bytes()), Err(XmError::Malformed { at: Some(at), .. }) if at.line == 3));
    // An assembly that leaves the result or overlaps is refused at conversion.
    let xm = read_xmpuzzle(BURRTOOLS.as_bytes()).expect("reads");
    let outside = [None, Some(interlock_xmpuzzle::Placement { position: [5, 0, 0], transform: 0 })];
    assert!(xm.to_puzzle(0, Some(&outside)).expect_err("outside").to_string().contains("outside"));
}

/// Files that are well-formed BurrTools XML but ask for absurd amounts: each is refused while
/// reading, before anything is copied (these once took 11 GB, panicked, or ran quadratically).
fn crafted_but_valid_looking() -> Vec<(String, &'static str)> {
    let problem = |shape: &str| {
        format!(
            "<puzzle><shapes><voxel x=\"2\" y=\"1\" z=\"1\">##</voxel><voxel x=\"1\" y=\"1\" z=\"1\">#</voxel></shapes><problems><problem><shapes>{shape}</shapes><result id=\"0\"/></problem></problems></puzzle>"
        )
    };
    let hotspot =
        |h: &str| format!("<puzzle><shapes><voxel x=\"2\" y=\"1\" z=\"1\" hx=\"{h}\">##</voxel></shapes></puzzle>");
    let many_attributes: String = (0..10_000).map(|i| format!(" a{i}=\"1\"")).collect();
    vec![
        (problem("<shape id=\"1\" count=\"100000000000\"/>"), "at most 4096"),
        (problem(&"<shape id=\"1\" count=\"1\"/>".repeat(interlock_xmpuzzle::MAX_PIECE_COPIES + 1)), "at most 4096"),
        (problem("<shape id=\"1\" min=\"0\" max=\"18446744073709551615\"/>"), "at most 4096"),
        (hotspot("-2147483648"), "beyond"),
        (hotspot("2147483647"), "beyond"),
        (format!("<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\"{many_attributes}>#</voxel></shapes></puzzle>"), "attributes"),
        (
            "<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\">#</voxel></shapes><problems><problem><shapes><shape id=\"0\" count=\"1\"/></shapes><result id=\"0\"/><solutions><solution><assembly>-2147483648 0 0 0</assembly></solution></solutions></problem></problems></puzzle>".into(),
            "beyond",
        ),
    ]
}

/// Colours after a voxel's state and the problem's colour pairs are read, carried into the
/// assembly problem, and written back.
#[test]
fn colours_and_colour_constraints_read_and_round_trip() {
    let xml = r#"<?xml version="1.0"?><puzzle version="2"><gridType type="0"/><shapes>
<voxel x="4" y="1" z="1" type="0">#12###</voxel><voxel x="2" y="1" z="1" type="0">#1#</voxel><voxel x="2" y="1" z="1" type="0">##</voxel>
</shapes><problems><problem><shapes><shape id="1" count="1"/><shape id="2" count="1"/></shapes><result id="0"/>
<bitmap><pair piece="0" result="11"/></bitmap></problem></problems></puzzle>"#;
    let xm = read_xmpuzzle(xml.as_bytes()).expect("reads");
    assert_eq!(xm.shapes[0].colours, [12, 0, 0, 0]);
    assert_eq!(xm.shapes[1].colours, [1, 0]);
    assert!(xm.shapes[2].colours.is_empty());
    assert_eq!(xm.problems[0].colour_pairs, [(1, 12)], "BurrTools writes colour c as c - 1");
    let problem = xm.assembly_problem(0).expect("a problem");
    let colours = problem.colours.as_ref().expect("coloured");
    assert_eq!((colours.required.as_slice(), colours.allowed.as_slice()), (&[12, 0, 0, 0][..], &[(1, 12)][..]));
    assert_eq!(colours.pieces, [vec![1, 0], vec![0, 0]]);
    let again = read_xmpuzzle(&write_xmpuzzle(&xm)).expect("reads back");
    assert_eq!(again.shapes, xm.shapes);
    // (Read as c + 1, so a writer that kept c would read back one higher.)
    assert_eq!(again.problems[0].colour_pairs, xm.problems[0].colour_pairs);
    // A colour beyond 63 is refused.
    let bad = xml.replace("#12###", "#64###");
    assert!(read_xmpuzzle(bad.as_bytes()).expect_err("64").to_string().contains("63"));
}

/// A colour after an empty cell, or only default colours, is no colouring: the file reads,
/// writes and reads back the same (a case the fuzzer found).
#[test]
fn colours_on_empty_cells_and_default_colours_round_trip() {
    let xml = r#"<?xml version="1.0"?><puzzle version="2"><gridType type="0"/><shapes>
<voxel x="4" y="1" z="1" type="0">#_0#0#</voxel><voxel x="2" y="1" z="1" type="0">_7#3</voxel></shapes></puzzle>"#;
    let xm = read_xmpuzzle(xml.as_bytes()).expect("reads");
    assert!(xm.shapes[0].colours.is_empty());
    assert_eq!(xm.shapes[1].colours, [0, 3]);
    assert_eq!(read_xmpuzzle(&write_xmpuzzle(&xm)).expect("reads back"), xm);
}
