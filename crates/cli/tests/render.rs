//! `interlock render`: the pictures a folder or puzzle gets, byte-stable.

use crate::util::{arg, interlock};

#[test]
fn render_writes_assembled_exploded_and_one_picture_per_step() {
    let dir = tempfile::tempdir().expect("tempdir");
    let row =
        interlock_testkit::expected_rows().into_iter().find(|r| r.name() == "Cube_5x5x5_E1_K4_L4.puz").expect("row");
    let run = interlock(dir.path(), &["render", &arg(&row.path()), "--size", "160x120", "--out", "a"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let names: Vec<String> = std::fs::read_dir(dir.path().join("a"))
        .expect("ls")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"assembled.png".to_string()) && names.contains(&"exploded.png".to_string()));
    // K4 L4: 3 moves and 3 removals.
    assert_eq!(names.iter().filter(|n| n.starts_with("step_")).count(), 6, "{names:?}");
    let again = interlock(dir.path(), &["render", &arg(&row.path()), "--size", "160x120", "--out", "b"]);
    assert_eq!(again.code, 0);
    for n in &names {
        assert_eq!(
            std::fs::read(dir.path().join("a").join(n)).expect("a"),
            std::fs::read(dir.path().join("b").join(n)).expect("b"),
            "{n}"
        );
    }
    let gif = interlock(dir.path(), &["render", &arg(&row.path()), "--size", "160x120", "--gif", "--out", "g"]);
    assert_eq!(gif.code, 0, "{}", gif.stderr);
    let bytes = std::fs::read(dir.path().join("g/disassembly.gif")).expect("gif written");
    assert_eq!(&bytes[..6], b"GIF89a");
    let bad = interlock(dir.path(), &["render", &arg(&row.path()), "--size", "10", "--out", "c"]);
    assert_eq!(bad.code, 2);
}

#[test]
fn render_sheet_writes_a_printable_pdf_that_opens() {
    let dir = tempfile::tempdir().expect("tempdir");
    let row =
        interlock_testkit::expected_rows().into_iter().find(|r| r.name() == "Cube_5x5x5_E1_K4_L4.puz").expect("row");
    let run = interlock(dir.path(), &["render", &arg(&row.path()), "--sheet", "--out", "s"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let pdf = dir.path().join("s/sheet.pdf");
    assert!(std::fs::read(&pdf).expect("sheet.pdf").starts_with(b"%PDF-"));
    // Poppler, when installed (CI installs it), must read it: a cover and one page of 6 steps.
    if let Ok(info) = std::process::Command::new("pdfinfo").arg(&pdf).output() {
        let text = String::from_utf8_lossy(&info.stdout);
        assert!(info.status.success(), "pdfinfo: {}", String::from_utf8_lossy(&info.stderr));
        assert!(text.lines().any(|l| l.starts_with("Pages:") && l.trim_end().ends_with(" 2")), "{text}");
        assert!(text.contains("A4") || text.contains("595 x 842"), "{text}");
    }
}
