//! `interlock export`: every format written and readable, closed manifold pieces, bad flags.

use interlock_mesh::read_mesh;
use interlock_testkit::expected_rows;
use interlock_testkit::reference_mesh;

use crate::util::{arg, interlock};

fn sofa() -> String {
    arg(&expected_rows().into_iter().find(|r| r.name() == "Sofa_7x8x6_K4_L8.puz").expect("row").path())
}

#[test]
fn every_format_is_written_and_reads_back_as_closed_manifolds() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (format, files) in [
        ("3mf", vec!["pieces.3mf"]),
        ("stl", vec!["piece1.stl", "piece2.stl", "piece3.stl", "piece4.stl"]),
        ("obj", vec!["piece1.obj", "piece4.obj", "pieces.obj"]),
    ] {
        let run = interlock(dir.path(), &["export", &sofa(), "--format", format, "--out", format]);
        assert_eq!(run.code, 0, "{format}: {}", run.stderr);
        assert_eq!(run.stdout.lines().count(), 4, "one line per piece");
        for f in files {
            let m = read_mesh(&dir.path().join(format).join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
            assert!(m.volume() > 0.0);
            if format != "stl" {
                // STL has no shared vertices of its own; OBJ and 3MF keep the mesh's.
                assert_eq!(m.topology().non_manifold_edges, 0, "{f}");
            }
        }
    }
}

#[test]
fn voxel_mm_scales_the_pieces() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = interlock(dir.path(), &["export", &sofa(), "--format", "obj", "--tolerance", "0", "--out", "a"]);
    let b = interlock(
        dir.path(),
        &["export", &sofa(), "--format", "obj", "--tolerance", "0", "--voxel-mm", "10", "--out", "b"],
    );
    assert_eq!((a.code, b.code), (0, 0));
    let va = read_mesh(&dir.path().join("a/piece1.obj")).expect("a").volume();
    let vb = read_mesh(&dir.path().join("b/piece1.obj")).expect("b").volume();
    let factor: f64 = 10.0 / 0.28; // Sofa's voxel size
    assert!((vb / va - factor.powi(3)).abs() < 1e-6 * factor.powi(3));
}

#[test]
fn bad_export_flags_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    for args in [["--tolerance", "0.5"], ["--tolerance", "-0.1"], ["--voxel-mm", "0"], ["--format", "dae"]] {
        let mut all = vec!["export", "--out", "x"];
        let s = sofa();
        all.push(&s);
        all.extend(args);
        let run = interlock(dir.path(), &all);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
    }
}

#[test]
fn smooth_pieces_are_cut_checked_and_written() {
    let dir = tempfile::tempdir().expect("tempdir");
    let reference = interlock_testkit::reference_dir();
    let puz = arg(&reference.join("puzzles/fig_1_teaser/Cow_4x7x8_E1_K4_L6/Cow_4x7x8_E1_K4_L6.puz"));
    let mesh = arg(&reference_mesh("Cow_after_optimization"));
    let run =
        interlock(dir.path(), &["export", &puz, "--mesh", &mesh, "--format", "stl", "--tolerance", "0", "--out", "s"]);
    // The authors' own pieces leave some voxels nearly empty: the check says which piece and why,
    // records it, and the export fails (exit 1) with every file written.
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stdout.contains("FAILS the mechanical check"), "{}", run.stdout);
    assert!(run.stderr.contains("smooth piece") && run.stderr.contains("almost no material"), "{}", run.stderr);
    let check: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s/check.json")).expect("check.json"))
            .expect("JSON");
    assert_eq!(check["passes"], false);
    let pieces = check["pieces"].as_array().expect("pieces");
    assert_eq!(pieces.len(), 4);
    assert!(pieces.iter().any(|p| p["passes"] == false && !p["thin_voxels"].as_array().expect("list").is_empty()));
    let mut total = 0.0;
    for i in 1..=4 {
        let m = read_mesh(&dir.path().join(format!("s/smooth_piece{i}.stl"))).expect("smooth piece");
        total += m.volume();
    }
    let whole = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow").volume();
    // All of the mesh but its hidden E1 voxel (0.25³), to STL's single precision.
    assert!((total - (whole - 0.25f64.powi(3))).abs() < 1e-3 * whole, "{total} vs {whole}");
}

#[test]
fn bevelled_numbered_pieces_and_a_plate_are_written_and_checked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(
        dir.path(),
        &["export", &sofa(), "--bevel", "0.06", "--engrave", "--voxel-mm", "12", "--layout", "250x250", "--out", "b"],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("plate"), "{}", run.stdout);
    let plate = read_mesh(&dir.path().join("b/plate.3mf")).expect("plate.3mf reads back");
    let (lo, hi) = plate.bounds();
    assert!(lo[2].abs() < 1e-3 && lo[0] >= 0.0 && lo[1] >= 0.0 && hi[0] <= 250.0 && hi[1] <= 250.0, "{lo:?} {hi:?}");
    let check: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b/voxel_check.json")).expect("check"))
            .expect("JSON");
    assert_eq!(check["passes"], true, "{check}");
    let plain = interlock(dir.path(), &["export", &sofa(), "--voxel-mm", "12", "--out", "p"]);
    assert_eq!(plain.code, 0);
    let (b, p) = (
        read_mesh(&dir.path().join("b/pieces.3mf")).expect("bevelled").volume(),
        read_mesh(&dir.path().join("p/pieces.3mf")).expect("plain").volume(),
    );
    assert!(b < p && b > 0.9 * p, "bevels take a little material: {b} vs {p}");
    // Errors name the flag that fixes them.
    for (args, flag) in [
        (vec!["--layout", "250x250"], "--voxel-mm"),
        (vec!["--layout", "30x30", "--voxel-mm", "12"], "--layout"),
        (vec!["--bevel", "0.4"], "--bevel"),
        (vec!["--layout", "big"], "--layout"),
    ] {
        let s = sofa();
        let mut all = vec!["export", &s, "--out", "x"];
        all.extend(args.iter().copied());
        let run = interlock(dir.path(), &all);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains(flag), "{args:?}: {}", run.stderr);
    }
}
