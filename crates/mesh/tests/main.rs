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
                let m = piece_mesh(&p, piece, tolerance).expect("a valid gap");
                let topo = m.topology();
                let v = m.volume();
                let ok_volume = if tolerance == 0.0 {
                    (v - exact).abs() <= 1e-9 * exact
                } else {
                    v < exact && v > size as f64 * (sx * sy * sz) * (1.0 - 2.0 * tolerance).powi(3)
                };
                if !topo.is_clean() || !ok_volume {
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
    let m = piece_mesh(&p, 0, 0.0).expect("a valid gap");
    assert!(m.topology().is_closed_manifold());
    assert!((m.volume() - 27.0).abs() < 1e-12);
    // The face against piece 2 is one rectangle too; no internal faces.
    assert_eq!(m.triangles().len(), 12, "{} triangles", m.triangles().len());
}

#[test]
fn pieces_touching_along_an_edge_or_a_corner_stay_manifold() {
    // Two cubes of piece 1 meeting along an edge, two meeting at a corner.
    let mut labels = vec![2u8; 8];
    labels[0] = 1;
    labels[3] = 1; // (1,1,0): edge contact with (0,0,0)
    let edge = Puzzle::new(Dims::new(2, 2, 2), [1.0; 3], labels).expect("valid");
    let m = piece_mesh(&edge, 0, 0.0).expect("a valid gap");
    assert!(m.topology().is_closed_manifold(), "{:?}", m.topology());
    assert!((m.volume() - 2.0).abs() < 1e-12);
    let mut labels = vec![2u8; 8];
    labels[0] = 1;
    labels[7] = 1; // (1,1,1): corner contact
    let corner = Puzzle::new(Dims::new(2, 2, 2), [1.0; 3], labels).expect("valid");
    let m = piece_mesh(&corner, 0, 0.0).expect("a valid gap");
    assert!(m.topology().is_closed_manifold(), "{:?}", m.topology());
    for t in [0.02, 0.2] {
        assert!(piece_mesh(&edge, 0, t).expect("a valid gap").topology().is_closed_manifold());
        assert!(piece_mesh(&corner, 0, t).expect("a valid gap").topology().is_closed_manifold());
    }
}

#[test]
fn files_are_written() {
    let p = read_puzzle(&expected_rows()[0].path()).expect("reads");
    let meshes: Vec<TriMesh> = (0..p.num_pieces()).map(|i| piece_mesh(&p, i, 0.02).expect("a valid gap")).collect();
    let named: Vec<(String, &TriMesh)> =
        meshes.iter().enumerate().map(|(i, m)| (format!("piece{}", i + 1), m)).collect();
    let obj = write_obj(&named);
    assert_eq!(obj.matches("\no piece").count(), p.num_pieces());
    let stl = write_stl(&meshes[0]).expect("stl");
    assert_eq!(stl.len(), 84 + 50 * meshes[0].triangles().len(), "binary STL size");
    let three = write_3mf(&named).expect("3mf");
    assert_eq!(&three[..2], b"PK", "a zip archive");
}

mod files {
    use interlock_mesh::{MeshError, TriMesh, piece_mesh, read_mesh, write_3mf, write_obj, write_stl};
    use interlock_model::read_puzzle;
    use interlock_testkit::{expected_rows, reference_mesh};

    fn write(dir: &std::path::Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, bytes).expect("write");
        p
    }

    #[test]
    fn every_reference_mesh_reads() {
        for name in ["Moai", "Cow_after_optimization", "AngryBird_after_optimization"] {
            let m = read_mesh(&reference_mesh(name)).expect(name);
            assert!(m.triangles().len() > 1000, "{name}");
            assert!(m.volume() > 0.0, "{name} is outward oriented");
        }
    }

    #[test]
    fn written_files_read_back() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = tmp.path().to_path_buf();
        let p = read_puzzle(&expected_rows()[0].path()).expect("reads");
        let m = piece_mesh(&p, 0, 0.02).expect("a valid gap");
        let named = [("piece1".to_string(), &m)];
        for (name, bytes) in [
            ("a.obj", write_obj(&named).into_bytes()),
            ("a.stl", write_stl(&m).expect("stl")),
            ("a.3mf", write_3mf(&named).expect("3mf")),
        ] {
            let back: TriMesh = read_mesh(&write(&dir, name, &bytes)).expect(name);
            assert_eq!(back.triangles().len(), m.triangles().len(), "{name}");
            assert!((back.volume() - m.volume()).abs() < 1e-5 * m.volume(), "{name}");
        }
        let ply = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
        let back = read_mesh(&write(&dir, "q.ply", ply)).expect("ply");
        assert_eq!(back.triangles().len(), 2, "a quad becomes two triangles");
    }

    #[test]
    fn files_of_several_pieces_read_back_piece_by_piece() {
        use interlock_mesh::read_mesh_parts;
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = tmp.path().to_path_buf();
        let p = read_puzzle(&expected_rows()[0].path()).expect("reads");
        let meshes: Vec<TriMesh> = (0..p.num_pieces()).map(|i| piece_mesh(&p, i, 0.0).expect("a valid gap")).collect();
        let named: Vec<(String, &TriMesh)> =
            meshes.iter().enumerate().map(|(i, m)| (format!("piece{}", i + 1), m)).collect();
        for (name, bytes) in [("all.obj", write_obj(&named).into_bytes()), ("all.3mf", write_3mf(&named).expect("3mf"))]
        {
            let path = write(&dir, name, &bytes);
            let parts = read_mesh_parts(&path).expect(name);
            assert_eq!(parts.len(), meshes.len(), "{name}");
            for (a, b) in parts.iter().zip(&meshes) {
                assert_eq!(a.triangles().len(), b.triangles().len(), "{name}");
                assert!((a.volume() - b.volume()).abs() < 1e-5 * b.volume(), "{name}");
            }
            let whole = read_mesh(&path).expect(name);
            assert_eq!(whole.triangles().len(), meshes.iter().map(|m| m.triangles().len()).sum::<usize>());
        }
    }

    #[test]
    fn bad_mesh_files_are_refused_with_a_message() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = tmp.path().to_path_buf();
        // Every error names its file, around the cause.
        let cause = |name: &str, bytes: &[u8]| match read_mesh(&write(&dir, name, bytes)) {
            Err(e @ MeshError::InFile { .. }) => {
                assert!(e.to_string().starts_with(&dir.join(name).display().to_string()), "{e}");
                e.root().clone()
            }
            other => panic!("{name}: {other:?}"),
        };
        assert_eq!(cause("e.obj", b""), MeshError::Empty);
        assert!(matches!(cause("n.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), MeshError::NotFinite { .. }));
        assert_eq!(cause("d.obj", b"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n"), MeshError::AllDegenerate);
        assert!(matches!(cause("x.dae", b""), MeshError::UnknownFormat(_)));
        assert!(matches!(cause("x.gz", b""), MeshError::UnknownFormat(_)));
        assert!(matches!(cause("g.3mf", b"not a zip"), MeshError::Parse(_)));
        // PLY headers that promise more entries than the data holds (a fuzzed file once ran out
        // of memory on 5·10^15 vertices without properties).
        let huge = b"ply\nformat binary_little_endian 1.0\nelement vertex 5555555555555553\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n\x00\x01";
        assert_eq!(cause("h.ply", huge), MeshError::TooManyVertices { max: interlock_mesh::MAX_VERTICES });
        let bare = b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n\x00\x01";
        assert!(matches!(cause("b.ply", bare), MeshError::Parse(m) if m.contains("no properties")));
        let many = b"ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
        assert!(matches!(cause("m.ply", many), MeshError::Parse(m) if m.contains("claims 1000")));
        assert!(matches!(
            read_mesh(&dir.join("missing.obj")).map_err(|e| e.root().clone()),
            Err(MeshError::Io { kind: std::io::ErrorKind::NotFound, .. })
        ));
        let e = read_mesh(&write(&dir, "g.stl", b"\x00\x01garbage")).expect_err("garbage").to_string();
        assert!(e.contains("g.stl"), "{e}");
        assert!(read_mesh(&write(&dir, "g.3mf", b"not a zip")).is_err());
        assert!(read_mesh(&write(&dir, "g.ply", b"ply\nnonsense")).is_err());
        let e = read_mesh(&write(&dir, "bad.obj.gz", b"plain text, not gzip")).expect_err("not gzip").to_string();
        assert!(e.contains("bad.obj.gz") && e.contains("gzip"), "{e}");
    }

    /// A gzip-compressed mesh (the shipped reference meshes are) reads as the plain one does,
    /// whatever its inner format, and its format is told through the `.gz`.
    #[test]
    fn gzip_compressed_meshes_read_like_plain_ones() {
        use std::io::Write;
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = tmp.path().to_path_buf();
        let cube = piece_mesh(
            &interlock_model::Puzzle::new(interlock_model::Dims::new(1, 1, 1), [1.0; 3], vec![1]).expect("cube"),
            0,
            0.0,
        )
        .expect("a valid gap");
        for (name, bytes) in
            [("c.obj", write_obj(&[("c".to_string(), &cube)]).into_bytes()), ("c.stl", write_stl(&cube).expect("stl"))]
        {
            let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
            gz.write_all(&bytes).expect("compress");
            let packed = write(&dir, &format!("{name}.GZ"), &gz.finish().expect("compress"));
            let plain = read_mesh(&write(&dir, name, &bytes)).expect("plain");
            assert_eq!(read_mesh(&packed).expect("gzip"), plain, "{name}");
            assert_eq!(interlock_mesh::mesh_format(&packed), Some((name[2..].to_string(), true)));
        }
        let moai = read_mesh(&reference_mesh("Moai")).expect("the shipped Moai");
        assert!(moai.triangles().len() > 10_000);
    }
}

mod winding {
    use interlock_mesh::{FastWindingNumber, TriMesh, read_mesh, winding_number};
    use interlock_testkit::reference_mesh;

    /// A closed UV sphere of radius 1, outward oriented.
    fn sphere(rings: usize, segments: usize) -> TriMesh {
        let mut p = vec![[0.0, 0.0, 1.0]];
        for i in 1..rings {
            let th = std::f64::consts::PI * i as f64 / rings as f64;
            for j in 0..segments {
                let ph = 2.0 * std::f64::consts::PI * j as f64 / segments as f64;
                p.push([th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]);
            }
        }
        p.push([0.0, 0.0, -1.0]);
        let s = segments as u32;
        let ring = |i: u32, j: u32| 1 + (i - 1) * s + j % s;
        let mut t = Vec::new();
        for j in 0..s {
            t.push([0, ring(1, j), ring(1, j + 1)]);
        }
        for i in 1..rings as u32 - 1 {
            for j in 0..s {
                t.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
                t.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
            }
        }
        let south = p.len() as u32 - 1;
        for j in 0..s {
            t.push([south, ring(rings as u32 - 1, j + 1), ring(rings as u32 - 1, j)]);
        }
        TriMesh::new(p, t).expect("valid sphere")
    }

    fn cube() -> TriMesh {
        let p: Vec<[f64; 3]> = (0..8).map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64]).collect();
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let t = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        TriMesh::new(p, t).expect("valid cube")
    }

    /// Deterministic pseudo-random points in [-1.5, 1.5]³.
    fn points(n: usize) -> Vec<[f64; 3]> {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
        };
        (0..n).map(|_| [next(), next(), next()]).collect()
    }

    #[test]
    fn one_inside_zero_outside_a_sphere_and_a_cube() {
        let s = sphere(24, 48);
        assert!(s.volume() > 0.0 && s.topology().is_closed_manifold());
        let c = cube();
        assert!((c.volume() - 1.0).abs() < 1e-12);
        for (mesh, inside) in [
            (&s, &(|p: [f64; 3]| p.iter().map(|x| x * x).sum::<f64>() < 1.0) as &dyn Fn([f64; 3]) -> bool),
            (&c, &|p: [f64; 3]| p.iter().all(|x| (0.0..1.0).contains(x))),
        ] {
            let fast = FastWindingNumber::new(mesh, FastWindingNumber::DEFAULT_BETA);
            for q in points(400) {
                let r2: f64 = q.iter().map(|x| x * x).sum();
                if (r2.sqrt() - 1.0).abs() < 0.05 || q.iter().any(|x| x.abs() < 0.03 || (x - 1.0).abs() < 0.03) {
                    continue; // too close to a surface for a clean 0/1
                }
                let want = if inside(q) { 1.0 } else { 0.0 };
                let exact = winding_number(mesh, q);
                assert!(
                    (exact - want).abs() < 1e-2 || (mesh == &s && (exact - want).abs() < 0.02),
                    "exact {exact} at {q:?}"
                );
                let f = fast.evaluate(q);
                assert!((f - exact).abs() < 5e-2 && (f > 0.5) == (want > 0.5), "fast {f} vs exact {exact} at {q:?}");
            }
        }
    }

    /// A cylinder as CAD programs export it: each side a long, thin triangle from bottom to top.
    fn cad_cylinder(segments: usize) -> TriMesh {
        let mut p = Vec::new();
        for i in 0..segments {
            let a = 2.0 * std::f64::consts::PI * i as f64 / segments as f64;
            p.push([a.cos(), a.sin(), -1.0]);
            p.push([a.cos(), a.sin(), 1.0]);
        }
        p.push([0.0, 0.0, -1.0]);
        p.push([0.0, 0.0, 1.0]);
        let (bottom, top) = (2 * segments as u32, 2 * segments as u32 + 1);
        let mut t = Vec::new();
        for i in 0..segments as u32 {
            let j = (i + 1) % segments as u32;
            let (b0, t0, b1, t1) = (2 * i, 2 * i + 1, 2 * j, 2 * j + 1);
            t.extend([[b0, b1, t1], [b0, t1, t0], [bottom, b1, b0], [top, t0, t1]]);
        }
        TriMesh::new(p, t).expect("valid cylinder")
    }

    /// Long thin triangles once defeated the hierarchy (their bounding balls are huge, so every
    /// query summed them all exactly: a 4,000-triangle CAD cylinder voxelised as slowly as the
    /// brute-force sum). Split for the hierarchy, they are summed exactly only near the query,
    /// and the result still agrees with the exact sum.
    #[test]
    fn long_thin_triangles_go_through_the_expansion() {
        let mesh = cad_cylinder(1000);
        assert!(mesh.topology().is_closed_manifold() && mesh.volume() > 0.0);
        let fast = FastWindingNumber::new(&mesh, FastWindingNumber::DEFAULT_BETA);
        let (mut summed, mut worst) = (0usize, 0.0f64);
        let pts = points(200);
        for q in &pts {
            let (f, exact_terms) = fast.evaluate_counted(*q);
            worst = worst.max((f - winding_number(&mesh, *q)).abs());
            summed += exact_terms;
        }
        let per_query = summed as f64 / pts.len() as f64;
        assert!(per_query < 0.25 * mesh.triangles().len() as f64, "{per_query:.0} exact terms per query");
        assert!(worst < 0.05, "largest difference to the exact sum {worst}");
    }

    #[test]
    fn fast_agrees_with_exact_on_a_real_mesh() {
        let moai = read_mesh(&reference_mesh("Moai")).expect("Moai");
        let (lo, hi) = moai.bounds();
        let fast = FastWindingNumber::new(&moai, FastWindingNumber::DEFAULT_BETA);
        let mut worst: f64 = 0.0;
        let mut disagree = 0;
        let pts = points(300);
        for u in &pts {
            let q = [0, 1, 2].map(|a| lo[a] + (u[a] + 1.5) / 3.0 * (hi[a] - lo[a]));
            let (e, f) = (winding_number(&moai, q), fast.evaluate(q));
            worst = worst.max((e - f).abs());
            disagree += usize::from((e > 0.5) != (f > 0.5));
        }
        assert!(worst < 0.02, "largest difference {worst}");
        assert_eq!(disagree, 0, "inside/outside decisions agree");
    }
}

#[test]
fn a_3mf_that_would_unpack_to_gigabytes_is_refused_before_unpacking() {
    let e = interlock_mesh::parse_mesh(&interlock_testkit::zip_claiming(u32::MAX), "3mf").expect_err("a bomb");
    assert!(matches!(e, interlock_mesh::MeshError::TooLarge { .. }), "{e}");
    // The same archive with an honest size gets past the guard and fails as a bad model.
    let e = interlock_mesh::parse_mesh(&interlock_testkit::zip_claiming(4), "3mf").expect_err("not a model");
    assert!(matches!(e, interlock_mesh::MeshError::Parse(_)), "{e}");
}

#[test]
fn a_3mf_is_counted_while_it_is_read() {
    // An honest archive of a model with one triangle more than the budget: refused at that
    // triangle, before the rest is kept.
    let mut model = String::from("<model><resources><object id=\"1\"><mesh><vertices>");
    model.push_str(
        "<vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"1\" y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"1\" z=\"0\"/>",
    );
    model.push_str("</vertices><triangles>");
    model.push_str(&"<triangle v1=\"0\" v2=\"1\" v3=\"2\"/>".repeat(interlock_mesh::MAX_TRIANGLES + 1));
    model.push_str("</triangles></mesh></object></resources></model>");
    let archive = interlock_testkit::zip_deflated("3D/3dmodel.model", model.as_bytes());
    let e = interlock_mesh::parse_mesh(&archive, "3mf").expect_err("over the budget");
    assert_eq!(e, interlock_mesh::MeshError::OverTriangleBudget { max: interlock_mesh::MAX_TRIANGLES });
    // The same archive of a small model reads, and a triangle without an index is named.
    let small = model.replacen(&"<triangle v1=\"0\" v2=\"1\" v3=\"2\"/>".repeat(interlock_mesh::MAX_TRIANGLES), "", 1);
    let mesh =
        interlock_mesh::parse_mesh(&interlock_testkit::zip_deflated("3D/3dmodel.model", small.as_bytes()), "3mf");
    assert_eq!(mesh.expect("one triangle").triangles().len(), 1);
    let broken = small.replace("v3=\"2\"", "");
    let e = interlock_mesh::parse_mesh(&interlock_testkit::zip_deflated("3D/3dmodel.model", broken.as_bytes()), "3mf");
    assert!(e.expect_err("no v3").to_string().contains("without v3"));
}

/// A gap outside `0 ≤ t < 0.5` is refused (it was clamped to 0.49 without a word).
#[test]
fn a_gap_out_of_range_is_refused() {
    let p = Puzzle::new(Dims::new(2, 1, 1), [1.0; 3], vec![1, 2]).expect("valid");
    for t in [0.5, 0.7, -0.01, f64::NAN] {
        assert!(matches!(piece_mesh(&p, 0, t), Err(interlock_mesh::MeshError::BadTolerance(_))), "{t}");
    }
    assert!(piece_mesh(&p, 0, 0.49).expect("in range").topology().is_closed_manifold());
}
