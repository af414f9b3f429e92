//! Voxel piece meshes of every published puzzle: closed, 2-manifold, with the right volume.

use interlock_mesh::{TriMesh, piece_mesh, write_3mf, write_obj, write_stl};
use interlock_model::{Dims, Puzzle, read_puzzle};
use interlock_testkit::expected_rows;

#[test]
fn every_reference_piece_is_a_closed_manifold_of_the_right_volume() {
    let mut failures = Vec::new();
    for row in expected_rows() {
        let p = read_puzzle(&row.path()).expect("reads");
        let [sx, sy, sz] = p.voxel_size();
        let sizes = p.piece_sizes();
        for (piece, &size) in sizes.iter().enumerate() {
            let exact = size as f64 * sx * sy * sz;
            for tolerance in [0.0, 0.02, 0.1] {
                let m = piece_mesh(&p, piece, tolerance);
                let topo = m.topology();
                let v = m.volume();
                let ok_volume = if tolerance == 0.0 {
                    (v - exact).abs() <= 1e-9 * exact
                } else {
                    v < exact && v > size as f64 * (sx * sy * sz) * (1.0 - 2.0 * tolerance).powi(3)
                };
                if !topo.is_closed_manifold() || !ok_volume {
                    failures.push(format!(
                        "{} piece {} t={tolerance}: {topo:?}, volume {v} vs {exact}",
                        row.name(),
                        piece + 1
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn coplanar_faces_are_merged() {
    // A 3x3x3 block as one piece (plus a second piece so labels are valid): 6 sides, each one
    // rectangle of 2 triangles, instead of 54 unit squares.
    let mut labels = vec![1u8; 27 + 9];
    for l in labels.iter_mut().skip(27) {
        *l = 2;
    }
    let p = Puzzle::new(Dims::new(3, 3, 4), [1.0; 3], labels).expect("valid");
    let m = piece_mesh(&p, 0, 0.0);
    assert!(m.topology().is_closed_manifold());
    assert!((m.volume() - 27.0).abs() < 1e-12);
    // The face against piece 2 is one rectangle too; no internal faces.
    assert_eq!(m.triangles.len(), 12, "{} triangles", m.triangles.len());
}

#[test]
fn pieces_touching_along_an_edge_or_a_corner_stay_manifold() {
    // Two cubes of piece 1 meeting along an edge, two meeting at a corner.
    let mut labels = vec![2u8; 8];
    labels[0] = 1;
    labels[3] = 1; // (1,1,0): edge contact with (0,0,0)
    let edge = Puzzle::new(Dims::new(2, 2, 2), [1.0; 3], labels).expect("valid");
    let m = piece_mesh(&edge, 0, 0.0);
    assert!(m.topology().is_closed_manifold(), "{:?}", m.topology());
    assert!((m.volume() - 2.0).abs() < 1e-12);
    let mut labels = vec![2u8; 8];
    labels[0] = 1;
    labels[7] = 1; // (1,1,1): corner contact
    let corner = Puzzle::new(Dims::new(2, 2, 2), [1.0; 3], labels).expect("valid");
    let m = piece_mesh(&corner, 0, 0.0);
    assert!(m.topology().is_closed_manifold(), "{:?}", m.topology());
    for t in [0.02, 0.2] {
        assert!(piece_mesh(&edge, 0, t).topology().is_closed_manifold());
        assert!(piece_mesh(&corner, 0, t).topology().is_closed_manifold());
    }
}

#[test]
fn files_are_written() {
    let p = read_puzzle(&expected_rows()[0].path()).expect("reads");
    let meshes: Vec<TriMesh> = (0..p.num_pieces()).map(|i| piece_mesh(&p, i, 0.02)).collect();
    let named: Vec<(String, &TriMesh)> =
        meshes.iter().enumerate().map(|(i, m)| (format!("piece{}", i + 1), m)).collect();
    let obj = write_obj(&named);
    assert_eq!(obj.matches("\no piece").count(), p.num_pieces());
    let stl = write_stl(&meshes[0]).expect("stl");
    assert_eq!(stl.len(), 84 + 50 * meshes[0].triangles.len(), "binary STL size");
    let three = write_3mf(&named).expect("3mf");
    assert_eq!(&three[..2], b"PK", "a zip archive");
}

mod files {
    use interlock_mesh::{MeshError, TriMesh, piece_mesh, read_mesh, write_3mf, write_obj, write_stl};
    use interlock_model::read_puzzle;
    use interlock_testkit::{expected_rows, reference_dir};

    fn write(dir: &std::path::Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, bytes).expect("write");
        p
    }

    #[test]
    fn every_reference_mesh_reads() {
        for name in ["Moai.obj", "Cow_after_optimization.obj", "AngryBird_after_optimization.obj"] {
            let m = read_mesh(&reference_dir().join("meshes").join(name)).expect(name);
            assert!(m.triangles.len() > 1000, "{name}");
            assert!(m.volume() > 0.0, "{name} is outward oriented");
        }
    }

    #[test]
    fn written_files_read_back() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = tmp.path().to_path_buf();
        let p = read_puzzle(&expected_rows()[0].path()).expect("reads");
        let m = piece_mesh(&p, 0, 0.02);
        let named = [("piece1".to_string(), &m)];
        for (name, bytes) in [
            ("a.obj", write_obj(&named).into_bytes()),
            ("a.stl", write_stl(&m).expect("stl")),
            ("a.3mf", write_3mf(&named).expect("3mf")),
        ] {
            let back: TriMesh = read_mesh(&write(&dir, name, &bytes)).expect(name);
            assert_eq!(back.triangles.len(), m.triangles.len(), "{name}");
            assert!((back.volume() - m.volume()).abs() < 1e-5 * m.volume(), "{name}");
        }
        let ply = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
        let back = read_mesh(&write(&dir, "q.ply", ply)).expect("ply");
        assert_eq!(back.triangles.len(), 2, "a quad becomes two triangles");
    }

    #[test]
    fn bad_mesh_files_are_refused_with_a_message() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = tmp.path().to_path_buf();
        assert!(matches!(read_mesh(&write(&dir, "e.obj", b"")), Err(MeshError::Empty)));
        assert!(matches!(
            read_mesh(&write(&dir, "n.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")),
            Err(MeshError::NotFinite { .. })
        ));
        assert!(matches!(
            read_mesh(&write(&dir, "d.obj", b"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n")),
            Err(MeshError::AllDegenerate)
        ));
        let e = read_mesh(&write(&dir, "g.stl", b"\x00\x01garbage")).expect_err("garbage").to_string();
        assert!(e.contains("g.stl"), "{e}");
        assert!(read_mesh(&write(&dir, "g.3mf", b"not a zip")).is_err());
        assert!(read_mesh(&write(&dir, "g.ply", b"ply\nnonsense")).is_err());
        assert!(matches!(read_mesh(&write(&dir, "x.dae", b"")), Err(MeshError::UnknownFormat(_))));
    }
}
