//! Smooth pieces of the published Cow against the authors' CGAL results.

use interlock_boolean::{ManifoldBoolean, mechanical_check, smooth_pieces};
use interlock_mesh::read_mesh;
use interlock_model::read_puzzle;
use interlock_testkit::{reference_dir, reference_mesh};

#[test]
fn cow_pieces_add_up_to_the_mesh_and_match_the_authors() {
    let dir = reference_dir().join("puzzles/fig_1_teaser/Cow_4x7x8_E1_K4_L6");
    let puzzle = read_puzzle(&dir.join("Cow_4x7x8_E1_K4_L6.puz")).expect("puzzle");
    let mesh = read_mesh(&reference_mesh("Cow_after_optimization")).expect("mesh");
    let cut = smooth_pieces(&puzzle, &mesh, 0.0, &ManifoldBoolean).expect("boolean");
    assert!(cut.iter().all(|(_, specks)| *specks == 0), "the authors' Cow cuts cleanly");
    let pieces: Vec<_> = cut.into_iter().map(|(m, _)| m).collect();
    assert_eq!(pieces.len(), 4);
    // The pieces hold the whole mesh but for the hidden E1 voxel, which is fully inside the
    // mesh and belongs to no piece.
    let total: f64 = pieces.iter().map(|p| p.volume()).sum();
    let hole = puzzle.voxel_size().iter().product::<f64>();
    let whole = mesh.volume() - hole;
    assert!((total - whole).abs() < 1e-3 * whole, "pieces {total} vs mesh minus the hole {whole}");
    for (i, p) in pieces.iter().enumerate() {
        assert!(p.topology().is_closed_manifold(), "piece {} {:?}", i + 1, p.topology());
        let theirs = dir.join(format!("smooth_piece{}.obj.gz", i + 1));
        if theirs.is_file() {
            let v = read_mesh(&theirs).expect("authors' piece").volume();
            assert!(
                (p.volume() - v).abs() < 1e-3 * v.abs().max(1e-9),
                "piece {}: {} vs authors' {v}",
                i + 1,
                p.volume()
            );
        }
    }
    let checks = mechanical_check(&puzzle, &pieces, 4, 0.02);
    for c in &checks {
        assert_eq!(c.outside_vertices, 0, "{c:?}");
    }
}

#[test]
fn self_intersections_are_detected() {
    use interlock_boolean::has_self_intersections;
    let bird = read_mesh(&reference_mesh("AngryBird_after_optimization")).expect("bird");
    assert_eq!(has_self_intersections(&bird), Some(true), "docs/notes/dependencies.md: AngryBird self-intersects");
    let cow = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow");
    assert_eq!(has_self_intersections(&cow), Some(false));
}

#[test]
fn every_reference_smooth_result_matches_the_authors_pieces() {
    let cases = [
        (
            "fig_13_results_smooth/Angry_bird_7x6x8_E1_K5_L10/Angry_bird_7x6x8_E1_K5_L10.puz",
            "AngryBird_after_optimization",
        ),
        ("fig_13_results_smooth/Pumpkin_9x9x9_E1_K5_L9/Pumpkin_9x9x9_E1_K5_L9.puz", "Pumpkin_after_optimization"),
        ("fig_13_results_smooth/Squirrel_6x9x8_E1_K3_L10/Squirrel_6x9x8_E1_K3_L10.puz", "Squirrel_after_optimization"),
    ];
    let mut report = Vec::new();
    for (puz, mesh) in cases {
        let path = reference_dir().join("puzzles").join(puz);
        let puzzle = read_puzzle(&path).expect("puzzle");
        let mesh = read_mesh(&reference_mesh(mesh)).expect("mesh");
        let pieces: Vec<_> = smooth_pieces(&puzzle, &mesh, 0.0, &ManifoldBoolean)
            .expect("boolean")
            .into_iter()
            .map(|(m, _)| m)
            .collect();
        let checks = mechanical_check(&puzzle, &pieces, 4, 0.02);
        for (i, p) in pieces.iter().enumerate() {
            assert!(p.topology().is_closed_manifold(), "{puz} piece {}", i + 1);
            assert_eq!(checks[i].outside_vertices, 0, "{puz} piece {}", i + 1);
            let theirs = path.with_file_name(format!("smooth_piece{}.obj.gz", i + 1));
            if let Ok(t) = read_mesh(&theirs) {
                let rel = (p.volume() - t.volume()).abs() / t.volume().abs();
                report.push(format!("{puz} piece {}: relative volume difference {rel:.1e}", i + 1));
                assert!(rel < 1e-3, "{puz} piece {}: {} vs authors' {}", i + 1, p.volume(), t.volume());
            }
        }
    }
    assert_eq!(report.len(), 13, "5 + 5 + 3 pieces: {report:?}");
}

/// Specks (closed surfaces of almost no volume) go, real parts stay, whatever their order.
#[test]
fn specks_are_dropped_and_parts_kept() {
    use interlock_boolean::without_specks;
    use interlock_model::{Dims, Puzzle};
    // Two separate unit cubes as one mesh, plus a speck: a cube a thousandth across.
    let puzzle = Puzzle::new(Dims::new(3, 1, 1), [1.0; 3], vec![1, 0, 1]).expect("puzzle");
    let two = interlock_mesh::piece_mesh(&puzzle, 0, 0.0).expect("a valid gap");
    let tiny = Puzzle::new(Dims::new(1, 1, 1), [1e-3; 3], vec![1]).expect("puzzle");
    let speck = interlock_mesh::piece_mesh(&tiny, 0, 0.0).expect("a valid gap");
    let n = two.positions().len() as u32;
    let (mut positions, mut triangles) = two.clone().into_parts();
    positions.extend(speck.positions().iter().map(|p| p.map(|c| c + 5.0)));
    triangles.extend(speck.triangles().iter().map(|t| t.map(|i| i + n)));
    let both = interlock_mesh::TriMesh::new(positions, triangles).expect("a mesh");
    assert_eq!(both.edge_components(), 3);
    let (clean, dropped) = without_specks(&both, 1e-4);
    assert_eq!(dropped, 1);
    assert_eq!(clean.edge_components(), 2);
    assert!((clean.volume() - 2.0).abs() < 1e-9, "{}", clean.volume());
    assert!(clean.topology().is_closed_manifold());
    assert_eq!(clean.positions().len(), two.positions().len());
    assert_eq!(without_specks(&two, 1e-4).1, 0);
}
