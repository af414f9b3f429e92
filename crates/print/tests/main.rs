//! Print-ready pieces on reference puzzles: bevels and numbers only take material away and keep
//! every piece a closed solid that passes the mechanical check; plates fit their bed.

use interlock_mesh::{TriMesh, piece_mesh};
use interlock_model::{Dims, Puzzle, read_puzzle};
use interlock_print::{
    MeshFormat, PLATE_SPACING, PrintError, PrintOptions, largest_flat_face, lay_out, print_pieces, voxel_pieces,
};
use interlock_testkit::expected_rows;

fn reference(i: usize) -> Puzzle {
    read_puzzle(&expected_rows()[i].path()).expect("reference puzzle")
}

fn inside(mesh: &TriMesh, lo: [f64; 3], hi: [f64; 3]) -> bool {
    mesh.positions().iter().all(|p| (0..3).all(|a| p[a] >= lo[a] - 1e-9 && p[a] <= hi[a] + 1e-9))
}

#[test]
fn bevelled_and_numbered_pieces_stay_closed_inside_their_cells_and_pass_the_check() {
    // A few reference puzzles of different sizes and piece counts.
    for i in [0, 7, 20, 40] {
        let puzzle = reference(i);
        let options = PrintOptions { tolerance: 0.02, bevel: 0.08, engrave: true, ..PrintOptions::default() };
        let (meshes, check) = voxel_pieces(&puzzle, &options).expect("bevelled pieces");
        let check = check.expect("bevelled pieces are checked");
        assert!(check.passes, "{}: {check:?}", expected_rows()[i].name());
        for (p, m) in meshes.iter().enumerate() {
            assert!(m.topology().is_closed_manifold(), "piece {} {:?}", p + 1, m.topology());
            let plain = piece_mesh(&puzzle, p, 0.02).expect("plain piece");
            let (lo, hi) = plain.bounds();
            assert!(inside(m, lo, hi), "piece {} stays within its plain piece's bounds", p + 1);
            assert!(m.volume() < plain.volume(), "piece {}: bevels take material away", p + 1);
            assert!(m.volume() > 0.8 * plain.volume(), "piece {}: but not much", p + 1);
        }
    }
}

#[test]
fn a_bevel_cuts_each_convex_edge_by_the_expected_volume() {
    // One cube voxel, bevelled by b: 12 edges lose a prism of b²/2 each, the 8 corners a little
    // less than that (the three wedges overlap there).
    let puzzle = Puzzle::new(Dims::new(1, 1, 1), [1.0; 3], vec![1]).expect("one voxel");
    let b = 0.1;
    let (meshes, _) = voxel_pieces(&puzzle, &PrintOptions { tolerance: 0.0, bevel: b, ..PrintOptions::default() })
        .expect("bevelled cube");
    let removed = 1.0 - meshes[0].volume();
    let edges = 12.0 * b * b / 2.0 * (1.0 - 2.0 * b);
    assert!(removed > edges && removed < 12.0 * b * b / 2.0 + 1e-9, "removed {removed}, edges alone {edges}");
}

#[test]
fn options_out_of_range_name_the_option_that_fixes_them_in_no_front_ends_words() {
    use interlock_print::{PrintError, PrintOption};
    let puzzle = reference(0);
    let refusal = |o: PrintOptions| match voxel_pieces(&puzzle, &o) {
        Err(PrintError::BadOption { option, message }) => {
            assert!(!message.contains("--"), "a library message names no command-line flag: {message}");
            (option, message)
        }
        other => panic!("not refused: {:?}", other.map(|_| ())),
    };
    assert_eq!(refusal(PrintOptions { bevel: 0.4, ..PrintOptions::default() }).0, PrintOption::Bevel);
    let (option, message) = refusal(PrintOptions { tolerance: 0.3, bevel: 0.22, ..PrintOptions::default() });
    assert!(option == PrintOption::Bevel && message.contains("gap of 0.3"), "{message}");
    let (option, message) = refusal(PrintOptions { layout: Some([200.0, 200.0]), ..PrintOptions::default() });
    assert!(option == PrintOption::Layout && message.contains("voxel size in mm"), "{message}");
    assert_eq!(refusal(PrintOptions { tolerance: 0.7, ..PrintOptions::default() }).0, PrintOption::Tolerance);
}

#[test]
fn a_plate_puts_every_piece_flat_on_the_bed_without_overlap() {
    for i in [0, 12, 30] {
        let puzzle = reference(i);
        let options = PrintOptions { voxel_mm: Some(10.0), ..PrintOptions::default() };
        let (meshes, _) = voxel_pieces(&puzzle, &options).expect("pieces");
        let scale = 10.0 / puzzle.voxel_size()[0];
        let meshes: Vec<TriMesh> = meshes.into_iter().map(|m| m.map_positions(|v| v.map(|c| c * scale))).collect();
        let bed = [250.0, 250.0];
        let plate = lay_out(&meshes, bed).expect("fits a 250 mm bed");
        let boxes: Vec<_> = plate.iter().map(TriMesh::bounds).collect();
        for (p, (lo, hi)) in boxes.iter().enumerate() {
            assert!(lo[2].abs() < 1e-9, "piece {} rests on the bed", p + 1);
            assert!(lo[0] >= PLATE_SPACING - 1e-9 && lo[1] >= PLATE_SPACING - 1e-9, "piece {}", p + 1);
            assert!(
                hi[0] <= bed[0] - PLATE_SPACING + 1e-9 && hi[1] <= bed[1] - PLATE_SPACING + 1e-9,
                "piece {}",
                p + 1
            );
            // Resting on its largest flat face: that face now points down.
            assert_eq!(largest_flat_face(&plate[p]), 4, "piece {} lies on its largest face", p + 1);
            assert!((plate[p].volume() - meshes[p].volume()).abs() < 1e-6 * meshes[p].volume(), "a rigid motion");
        }
        for a in 0..boxes.len() {
            for b in a + 1..boxes.len() {
                let apart =
                    (0..2).any(|k| boxes[a].1[k] <= boxes[b].0[k] + 1e-9 || boxes[b].1[k] <= boxes[a].0[k] + 1e-9);
                assert!(apart, "pieces {} and {} overlap", a + 1, b + 1);
            }
        }
        // A bed too small names the pieces that do not fit.
        let err = lay_out(&meshes, [40.0, 40.0]).expect_err("40 mm is too small");
        assert!(err.to_string().contains("do not fit on a 40×40 bed") && !err.to_string().contains("--"), "{err}");
    }
}

#[test]
fn print_pieces_writes_the_plate_and_the_voxel_check() {
    let puzzle = reference(3);
    let dir = tempfile::tempdir().expect("temp");
    let options = PrintOptions {
        voxel_mm: Some(12.0),
        bevel: 0.05,
        engrave: true,
        layout: Some([500.0, 500.0]),
        format: MeshFormat::Stl,
        ..PrintOptions::default()
    };
    let printed = print_pieces(&puzzle, &options, None, dir.path()).expect("printed");
    assert!(printed.passes());
    for f in ["piece1.stl", "plate.stl", "voxel_check.json"] {
        assert!(printed.files.iter().any(|n| n == f) && dir.path().join(f).is_file(), "{f} in {:?}", printed.files);
    }
    let err = print_pieces(&puzzle, &PrintOptions { layout: Some([30.0, 30.0]), ..options }, None, dir.path());
    assert!(matches!(err, Err(PrintError::Layout(_))), "{err:?}");
}

#[test]
fn a_piece_around_a_hidden_hole_is_one_solid_and_a_split_piece_is_two() {
    // A 3×3×3 cube with its centre empty: two shells (outside and cavity), one part.
    let mut labels = vec![1u8; 27];
    labels[13] = 0;
    let hollow = Puzzle::new(Dims::new(3, 3, 3), [1.0; 3], labels).expect("hollow cube");
    let (_, check) =
        voxel_pieces(&hollow, &PrintOptions { engrave: true, bevel: 0.05, ..PrintOptions::default() }).expect("pieces");
    let check = check.expect("numbered pieces are checked");
    assert!(check.passes && check.pieces[0].parts == 1, "{check:?}");
    // The authors' Moai has a piece in two parts (analyze warns: not 6-connected): said so.
    let moai = expected_rows().into_iter().position(|r| r.name() == "Moai_8x6x9_K3_L7.puz").expect("Moai");
    let (_, check) =
        voxel_pieces(&reference(moai), &PrintOptions { engrave: true, ..PrintOptions::default() }).expect("pieces");
    let parts: Vec<usize> = check.expect("checked").pieces.iter().map(|p| p.parts).collect();
    assert_eq!(parts, [1, 2, 1]);
}
