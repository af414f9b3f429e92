//! Voxelising the reference meshes: the search never does worse than the naive grid, the
//! lattice occupancy agrees with direct sampling, bad sizes are refused.

use interlock_deform::{GridSize, VoxelizeError, VoxelizeOptions, sampled_occupancy, voxelize};
use interlock_mesh::read_mesh;
use interlock_testkit::reference_mesh;

#[test]
fn the_search_beats_the_naive_grid_on_the_cow() {
    let cow = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow");
    let mut o = VoxelizeOptions::new(GridSize::Dims([4, 7, 8]));
    o.search = Some(interlock_deform::SearchLattice { sizes: 3, origins: 3 });
    let v = voxelize(&cow, &o).expect("voxelises");
    assert_eq!(v.grid.dims, [4, 7, 8]);
    assert!(v.candidates > 1 && v.candidates <= 1 + 3 * 27, "{}", v.candidates);
    assert!(v.spanning_candidates > 0 && v.spanning_candidates <= v.candidates);
    assert!(v.empty_outer_layers.is_empty(), "{:?}", v.empty_outer_layers);
    // At least as many voxels as the mesh's volume holds, and not many more (filled voxels hold
    // at least 0.135 of material each; the thin Cow fills many partly).
    let filled = v.labels.iter().filter(|&&l| l > 0).count() as f64;
    let expected = cow.volume() / v.grid.voxel_size.powi(3);
    assert!(filled > 0.9 * expected && filled < 2.0 * expected, "{filled} filled, volume says {expected}");
    // The lattice estimate and direct sampling agree voxel by voxel up to the lattice's
    // resolution.
    let direct = sampled_occupancy(&cow, &v.grid, 6);
    let lattice = interlock_deform::voxel_energy(
        &interlock_deform::InsideLattice::new(
            &cow,
            v.grid.origin,
            v.grid.cell_box([3, 6, 7]).1,
            v.grid.voxel_size / 10.0,
        ),
        &v.grid,
        0.5,
    )
    .occupancy;
    let worst = direct.iter().zip(&lattice).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 0.2, "lattice and direct occupancy differ by {worst}");
}

#[test]
fn bad_sizes_are_refused() {
    let cow = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow");
    let e = voxelize(&cow, &VoxelizeOptions::new(GridSize::Dims([0, 7, 8]))).expect_err("zero");
    assert!(matches!(e, VoxelizeError::BadSize(_)));
    assert!(voxelize(&cow, &VoxelizeOptions::new(GridSize::Resolution(0))).is_err());
}

#[test]
fn deforming_the_cow_empties_empty_voxels_and_keeps_filled_ones() {
    use interlock_deform::{DeformOptions, deform_best};
    let cow = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow");
    // The search at 5 lattice points per voxel (the default is 10, and takes twice as long):
    // what is tested here is the deformation of the voxelisation found.
    let mut options = VoxelizeOptions::new(GridSize::Dims([4, 7, 8]));
    options.lattice_per_voxel = 5;
    let v = voxelize(&cow, &options).expect("voxelises");
    let d = deform_best(&cow, &v, &DeformOptions::default(), &[0.05, 0.15], 6).expect("deforms");
    assert!(d.stats.max_empty <= 0.02, "{:?}", d.stats);
    assert!(d.stats.min_filled >= 0.25, "{:?}", d.stats);
    assert!(d.stats.ambiguous < v.stats.ambiguous, "{:?} vs {:?}", d.stats, v.stats);
    // The energies: the voxel term falls, the shape term starts at zero.
    let first = d.iterations[0];
    let last = *d.iterations.last().expect("iterations");
    assert!(first.1 < 1e-20);
    assert!(last.0 < first.0 / 4.0, "{:?}", d.iterations);
    assert!(d.arap_energy < 0.2);
    assert_eq!(d.mesh.triangles(), cow.triangles());
    // Refinement only adds voxels, and keeps the look within half a voxel.
    assert!(v.labels.iter().zip(&d.labels).all(|(&a, &b)| b >= a));
    assert!(d.hausdorff <= 0.5 * v.grid.voxel_size, "{} voxels", d.hausdorff / v.grid.voxel_size);
    assert_eq!(d.occupancy.len(), v.grid.cells());
}

#[test]
fn grid_index_of_finds_the_voxel_and_rejects_outside_points() {
    let g = interlock_deform::Grid { origin: [1.0, 2.0, 3.0], voxel_size: 0.5, dims: [2, 3, 4] };
    assert_eq!(g.index_of([1.1, 2.1, 3.1]), Some(0));
    assert_eq!(g.index_of([1.6, 3.2, 4.9]), Some(1 + 2 * 2 + 3 * 6));
    for p in [[0.9, 2.1, 3.1], [2.0, 2.1, 3.1], [1.1, 2.1, 5.0], [f64::NAN, 2.1, 3.1]] {
        assert_eq!(g.index_of(p), None, "{p:?}");
    }
    for i in 0..g.cells() {
        let (lo, hi) = g.cell_box(g.cell(i));
        assert_eq!(g.index_of([0, 1, 2].map(|a| (lo[a] + hi[a]) / 2.0)), Some(i));
    }
}

/// `deform` applied to a quick voxelisation of the Cow, on a pool of `threads` threads.
fn on_cow_with_threads<T: Send>(
    threads: usize,
    deform: impl Fn(&interlock_mesh::TriMesh, &interlock_deform::Voxelization) -> T + Send + Sync,
) -> T {
    let cow = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| {
        let mut o = VoxelizeOptions::new(GridSize::Dims([4, 7, 8]));
        o.search = Some(interlock_deform::SearchLattice { sizes: 2, origins: 2 });
        // A coarser lattice than the default (5 points per voxel, not 10): the threads must
        // agree on any, and this keeps the two runs of each test at seconds.
        o.lattice_per_voxel = 5;
        let v = voxelize(&cow, &o).expect("voxelises");
        deform(&cow, &v)
    })
}

#[test]
fn voxelising_and_deforming_give_the_same_bits_on_one_and_two_threads() {
    use interlock_deform::{DeformOptions, deform_to_shell};
    let run = |threads| {
        on_cow_with_threads(threads, |cow, v| {
            let options = DeformOptions { arap_iterations: 4, lbfgs_iterations: 8, ..DeformOptions::default() };
            let d = deform_to_shell(cow, v, &options, 3).expect("deforms");
            (v.labels.clone(), v.grid, d.mesh.positions().to_vec())
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn the_refined_fit_is_the_same_on_one_and_two_threads() {
    use interlock_deform::{DeformOptions, deform_best};
    let run = |threads| {
        on_cow_with_threads(threads, |cow, v| {
            let options = DeformOptions { arap_iterations: 6, lbfgs_iterations: 12, ..DeformOptions::default() };
            let d = deform_best(cow, v, &options, &[0.05], 3).expect("deforms");
            (d.labels, d.mesh.positions().to_vec(), d.hausdorff.to_bits())
        })
    };
    assert_eq!(run(1), run(2));
}

/// The mesh of a voxel shape, voxelised on the grid of that shape's bounding box, gives the shape
/// back: the search finds the grid the mesh was built on (E_voxel 0 there), on ten families of
/// shapes (L, T, U, plates, frames, tunnels, blobs, ...).
#[test]
fn voxel_meshes_of_generated_shapes_voxelise_back_to_their_shapes() {
    use interlock_testkit::generated_shape;
    for i in 0..10 {
        let (family, shape) = generated_shape(11, i);
        let cells = shape.piece_cells(0);
        let lo = [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().expect("cells"));
        let hi = [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).max().expect("cells"));
        let dims = [0, 1, 2].map(|a| (hi[a] - lo[a] + 1) as usize);
        let mesh = interlock_mesh::piece_mesh(&shape, 0, 0.0).expect("a valid gap");
        // Five lattice points per voxel (ten by default): the mesh lies on the planes of the
        // grid it was built on, which stays the best at a coarser lattice (seconds, not a minute).
        let options = VoxelizeOptions { lattice_per_voxel: 5, ..VoxelizeOptions::new(GridSize::Dims(dims)) };
        let v = voxelize(&mesh, &options).expect("voxelises");
        assert!(v.empty_outer_layers.is_empty(), "shape {i}: {:?}", v.empty_outer_layers);
        let mut expected = vec![0u8; dims.iter().product()];
        for c in &cells {
            let q = [0, 1, 2].map(|a| (c[a] - lo[a]) as usize);
            expected[q[0] + dims[0] * (q[1] + dims[1] * q[2])] = 1;
        }
        assert_eq!(v.labels, expected, "shape {i}, {family} ({dims:?}, voxel size {})", v.grid.voxel_size);
        assert!(v.stats.ambiguous == 0, "shape {i}: {:?}", v.stats);
    }
}

/// A mesh whose proportions cannot span the asked grid is refused with dims that fit it.
#[test]
fn a_grid_the_mesh_cannot_span_is_refused_with_dims_that_fit() {
    let (_, shape) = interlock_testkit::generated_shape(3, 4);
    let mesh = interlock_mesh::piece_mesh(&shape, 0, 0.0).expect("a valid gap");
    let (lo, hi) = mesh.bounds();
    let extent = [0, 1, 2].map(|a| hi[a] - lo[a]);
    let longest = (0..3).fold(0, |b, a| if extent[a] > extent[b] { a } else { b });
    let mut dims = [4; 3];
    dims[longest] = 1; // the longest side squeezed into one layer: no voxel size spans that
    match voxelize(&mesh, &VoxelizeOptions::new(GridSize::Dims(dims))) {
        Err(VoxelizeError::CannotSpan { suggestion, .. }) => {
            assert_eq!(suggestion[longest], 4, "{suggestion:?}");
            let v = voxelize(&mesh, &VoxelizeOptions::new(GridSize::Dims(suggestion))).expect("the suggestion works");
            assert!(v.empty_outer_layers.is_empty());
        }
        other => panic!("{dims:?}: {:?}", other.map(|v| v.grid)),
    }
}

/// The typed report of the whole voxelisation says what a designer must know: an open mesh is
/// named as such, the naive grid's empty layers are listed, the counts agree with the shape, and
/// the stages are announced in order.
#[test]
fn the_voxelize_report_is_typed_and_names_what_is_wrong() {
    use interlock_deform::{Stage, Warning, voxelize_mesh};
    let (_, shape) = interlock_testkit::generated_shape(11, 0);
    let closed = interlock_mesh::piece_mesh(&shape, 0, 0.0).expect("a valid gap");
    let mut triangles = closed.triangles().to_vec();
    triangles.pop();
    let open = interlock_mesh::TriMesh::new(closed.positions().to_vec(), triangles).expect("still a mesh");
    let cells = shape.piece_cells(0);
    let span = [0, 1, 2].map(|a| {
        let (l, h) = (cells.iter().map(|c| c[a]).min(), cells.iter().map(|c| c[a]).max());
        (h.expect("cells") - l.expect("cells") + 1) as usize
    });
    // Twice the voxels along x: the naive grid (voxel size set by y and z) leaves x layers empty.
    let dims = [2 * span[0] + 2, span[1], span[2]];
    let stages = std::sync::Mutex::new(Vec::new());
    let record = |s: Stage| stages.lock().expect("not poisoned").push(s);
    let run = voxelize_mesh(&open, "open.obj", GridSize::Dims(dims), false, 7, &record, None).expect("voxelises");
    let r = &run.report;
    assert_eq!(r.warnings[0], Warning::NotClosed { boundary_edges: 3, non_manifold_edges: 0 }, "{:?}", r.warnings);
    assert!(r.warnings.iter().any(|w| matches!(w, Warning::EmptyOuterLayers(l) if !l.is_empty())), "{:?}", r.warnings);
    assert!(!r.empty_outer_layers.is_empty());
    assert_eq!(r.filled_voxels, run.shape.filled_voxels());
    assert_eq!((r.dims, r.seed, r.deformed, r.optimized_grid), (dims, 7, false, false));
    assert!(r.iterations.is_none() && r.hausdorff.is_none());
    assert_eq!(*stages.lock().expect("not poisoned"), vec![Stage::Sampling { triangles: open.triangles().len() }]);
    // Warnings serialise as the sentences the CLI prints.
    let json = serde_json::to_value(r).expect("serialises");
    assert_eq!(json["warnings"][0], serde_json::json!(r.warnings[0].to_string()));
    assert!(r.warnings[0].to_string().contains("3 boundary"), "{}", r.warnings[0]);
    // The closed mesh on its own grid, searched and deformed: no warning at all.
    let stages = std::sync::Mutex::new(Vec::new());
    let record = |s: Stage| stages.lock().expect("not poisoned").push(s);
    let run = voxelize_mesh(&closed, "closed.obj", GridSize::Dims(span), true, 1, &record, None).expect("voxelises");
    assert!(run.report.warnings.is_empty(), "{:?}", run.report.warnings);
    assert!(run.report.deformed && run.report.iterations.as_ref().is_some_and(|i| !i.is_empty()));
    assert_eq!(run.shape.filled_voxels(), cells.len());
    assert_eq!(stages.lock().expect("not poisoned").last(), Some(&Stage::Deforming));
}

#[test]
fn the_winding_number_sampling_stops_at_its_deadline_and_agrees_without_one() {
    use interlock_deform::{InsideLattice, sampled_occupancy_until};
    let cow = read_mesh(&reference_mesh("Cow_after_optimization")).expect("cow");
    let mut naive = VoxelizeOptions::new(GridSize::Dims([4, 7, 8]));
    naive.search = None;
    let v = voxelize(&cow, &naive).expect("voxelises");
    let (lo, hi) = (v.grid.origin, v.grid.cell_box([3, 6, 7]).1);
    let spacing = v.grid.voxel_size / 10.0;
    let past = Some(std::time::Instant::now());
    assert!(InsideLattice::new_until(&cow, lo, hi, spacing, past).is_none(), "a passed deadline stops the lattice");
    assert!(sampled_occupancy_until(&cow, &v.grid, 6, past).is_none(), "and the sampling");
    // With a deadline far off, the same numbers as without one.
    let later = Some(std::time::Instant::now() + std::time::Duration::from_secs(3600));
    let until = InsideLattice::new_until(&cow, lo, hi, spacing, later).expect("in time");
    assert_eq!(until.len(), InsideLattice::new(&cow, lo, hi, spacing).len());
    assert_eq!(sampled_occupancy_until(&cow, &v.grid, 6, later).expect("in time"), sampled_occupancy(&cow, &v.grid, 6));
}
