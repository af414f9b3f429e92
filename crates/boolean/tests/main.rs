//! Smooth pieces of the published Cow against the authors' CGAL results.

use interlock_boolean::{ManifoldBoolean, mechanical_check, smooth_pieces};
use interlock_mesh::read_mesh;
use interlock_model::read_puzzle;
use interlock_testkit::reference_dir;

#[test]
fn cow_pieces_add_up_to_the_mesh_and_match_the_authors() {
    let dir = reference_dir().join("puzzles/fig_1_teaser/Cow_4x7x8_E1_K4_L6");
    let puzzle = read_puzzle(&dir.join("Cow_4x7x8_E1_K4_L6.puz")).expect("puzzle");
    let mesh = read_mesh(&reference_dir().join("meshes/Cow_after_optimization.obj")).expect("mesh");
    let pieces = smooth_pieces(&puzzle, &mesh, 0.0, &ManifoldBoolean).expect("boolean");
    assert_eq!(pieces.len(), 4);
    // The pieces hold the whole mesh but for the hidden E1 voxel, which is fully inside the
    // mesh and belongs to no piece.
    let total: f64 = pieces.iter().map(|p| p.volume()).sum();
    let hole = puzzle.voxel_size().iter().product::<f64>();
    let whole = mesh.volume() - hole;
    assert!((total - whole).abs() < 1e-3 * whole, "pieces {total} vs mesh minus the hole {whole}");
    for (i, p) in pieces.iter().enumerate() {
        assert!(p.topology().is_closed_manifold(), "piece {} {:?}", i + 1, p.topology());
        let theirs = dir.join(format!("smooth_piece{}.obj", i + 1));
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
