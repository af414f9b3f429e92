//! From a smooth mesh to a voxel shape for puzzle design (Algorithm 1 of the paper's
//! supplementary material; our formulation in shape-optimization.md).
//!
//! [`voxelize`] samples the mesh's inside on a fine lattice once ([`InsideLattice`], fast
//! winding numbers), searches the grid placement that spans the grid (every outer layer used)
//! with the least ambiguous voxelisation (TransformationOpt, [`transformation_opt`](self)),
//! fills the voxels that hold at least [`FILL_THRESHOLD`] of the mesh, and measures the result
//! again by direct sampling.
//!
//! Then [`deform_to_shell`] moves the mesh into the shell of that voxelisation (ShellGeneration,
//! [`shell`](self)) as rigidly as possible ([`arap`](self) local/global steps with one
//! factorisation, then [`mesh_opt`](self) with L-BFGS), so that empty voxels hold no material
//! and filled ones keep about half of their depth. The outer loop of Algorithm 1 runs once: the
//! grid is not searched again for the deformed mesh.

mod arap;
mod cotmatrix;
mod mesh_opt;
mod occupancy;
mod refine;
mod shell;
mod transformation_opt;

pub use occupancy::InsideLattice;
pub use refine::deform_best;
pub use transformation_opt::{
    Grid, GridSize, OUTER_LAYERS, Placement, SearchLattice, empty_outer_layers, voxel_energy,
};

use interlock_mesh::{FastWindingNumber, TriMesh};
use rayon::prelude::*;

/// Why a mesh cannot be voxelised as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VoxelizeError {
    /// A dimension or the resolution is zero or too large.
    #[error("grid size {0}: each dimension must be between 1 and {max} (the largest grid the solver takes)", max = interlock_solver::MAX_SOLVER_DIM)]
    BadSize(String),
    /// No voxel holds enough of the mesh to be filled (is it closed and outward oriented?).
    #[error(
        "no voxel holds enough of the mesh to be filled; is it closed, outward oriented and large enough for the grid?"
    )]
    Empty,
    /// No voxel size lets the mesh use every layer of the asked grid.
    #[error(
        "the mesh ({:.3} x {:.3} x {:.3}) cannot span that grid with cubic voxels: at every voxel size some outer layer stays empty; its proportions suit {}x{}x{}",
        extent[0], extent[1], extent[2], suggestion[0], suggestion[1], suggestion[2]
    )]
    CannotSpan {
        /// The mesh's extent along x, y, z.
        extent: [f64; 3],
        /// Dims in the mesh's proportions, as many voxels along the longest side as asked.
        suggestion: [usize; 3],
    },
}

/// Settings of [`voxelize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoxelizeOptions {
    /// The grid size.
    pub size: GridSize,
    /// Lattice samples per voxel edge for the search.
    pub lattice_per_voxel: usize,
    /// Grids tried by TransformationOpt; `None` keeps the naive grid (smallest size that holds
    /// the mesh, centred), whose outer layers may then be empty.
    pub search: Option<SearchLattice>,
    /// Samples per voxel edge for the final occupancy report.
    pub report_samples: usize,
    /// A voxel is filled when at least this fraction of it is inside the mesh
    /// ([`FILL_THRESHOLD`] by default).
    pub fill_threshold: f64,
}

impl VoxelizeOptions {
    /// Defaults for `size`.
    pub fn new(size: GridSize) -> VoxelizeOptions {
        VoxelizeOptions {
            size,
            lattice_per_voxel: 10,
            search: Some(SearchLattice::default()),
            report_samples: 6,
            fill_threshold: FILL_THRESHOLD,
        }
    }
}

/// Occupancy figures of a voxelisation, by direct sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OccupancyStats {
    /// Smallest fraction of material in a filled voxel (the target is ≥ 0.25).
    pub min_filled: f64,
    /// Largest fraction of material in an empty voxel (the target is ≤ 0.02).
    pub max_empty: f64,
    /// Voxels that miss those targets.
    pub ambiguous: usize,
    /// Σ min(occ, 1 − occ).
    pub energy: f64,
}

/// The result of [`voxelize`].
#[derive(Clone, Debug)]
pub struct Voxelization {
    /// The chosen grid.
    pub grid: Grid,
    /// 1 for filled voxels, 0 for empty, x fastest.
    pub labels: Vec<u8>,
    /// E_voxel of the chosen grid (lattice estimate).
    pub energy: f64,
    /// The naive grid (the smallest voxel size that holds the mesh, centred).
    pub naive_grid: Grid,
    /// E_voxel of the naive grid.
    pub naive_energy: f64,
    /// Grids tried.
    pub candidates: usize,
    /// Of those, the grids whose voxelisation uses every outer layer.
    pub spanning_candidates: usize,
    /// Outer layers of the grid without a filled voxel, as (axis, layer): none unless the
    /// search was off (the naive grid).
    pub empty_outer_layers: Vec<(usize, usize)>,
    /// Voxels filled although less than half full, so that an outer layer is used: only when
    /// no grid of the search used them all (at least [`LAYER_FILL`] full each).
    pub layer_fills: Vec<[usize; 3]>,
    /// Lattice points sampled.
    pub lattice_points: usize,
    /// Fraction of material in every voxel of the chosen grid by direct sampling (x fastest).
    pub occupancy: Vec<f64>,
    /// The same, summed up.
    pub stats: OccupancyStats,
}

/// Least material of a filled voxel after the deformation.
pub const MIN_FILLED: f64 = 0.25;
/// Most material of an empty voxel after the deformation.
pub const MAX_EMPTY: f64 = 0.02;
/// A voxel is filled when it holds at least this much of the mesh: halfway between the two
/// targets, so the label of every voxel is the one that the deformation reaches by moving the
/// least material (filling it up to [`MIN_FILLED`] or emptying it down to [`MAX_EMPTY`]). The
/// rule "at least half full" of shape-optimization.md would empty voxels a third full, whose
/// material the deformation must then push out; the paper's own volumes fill voxels that hold
/// almost nothing (a fifth of the Cow's filled voxels hold under a tenth).
pub const FILL_THRESHOLD: f64 = (MIN_FILLED + MAX_EMPTY) / 2.0;

/// A voxel this full may be filled so that an outer layer no grid of the search fills is used
/// after all (the deformation then thickens it to the targets).
pub const LAYER_FILL: f64 = 0.15;

/// Voxelises `mesh` as `options` say: the grid spans the mesh (every outer layer holds a filled
/// voxel), and among such grids the least ambiguous one is kept.
///
/// # Errors
/// [`VoxelizeError`].
pub fn voxelize(mesh: &TriMesh, options: &VoxelizeOptions) -> Result<Voxelization, VoxelizeError> {
    // Designs need the solver, which takes at most this many cells per axis; larger grids would
    // also make the sampling below unreasonably slow.
    let max = interlock_solver::MAX_SOLVER_DIM;
    match options.size {
        GridSize::Dims(d) if d.iter().any(|&x| x == 0 || x > max) => {
            return Err(VoxelizeError::BadSize(format!("{}x{}x{}", d[0], d[1], d[2])));
        }
        GridSize::Resolution(n) if n == 0 || n > max => return Err(VoxelizeError::BadSize(n.to_string())),
        _ => {}
    }
    let (lo, hi) = mesh.bounds();
    let naive = transformation_opt::naive_grid(options.size, lo, hi);
    let mut grids = vec![naive];
    if let Some(search) = options.search {
        let found = transformation_opt::candidates(options.size, lo, hi, search)?;
        grids.extend(found.into_iter().filter(|g| g.dims.iter().all(|&d| d <= max)));
    }
    let w_max = grids.iter().map(|g| g.voxel_size).fold(0.0, f64::max);
    let w_min = grids.iter().map(|g| g.voxel_size).fold(f64::INFINITY, f64::min);
    // Keep the sample counts bounded on large grids (about 8 million lattice points and 4
    // million report samples at most).
    let cells = grids.iter().map(Grid::cells).max().unwrap_or(1).max(1) as f64;
    let per_voxel = |budget: f64, wanted: usize| ((budget / cells).cbrt().floor() as usize).clamp(2, wanted.max(2));
    let lattice_per_voxel = per_voxel(8e6, options.lattice_per_voxel);
    let report_samples = per_voxel(4e6, options.report_samples);
    let pad = w_max * 1.5;
    let lattice = InsideLattice::new(mesh, lo.map(|v| v - pad), hi.map(|v| v + pad), w_min / lattice_per_voxel as f64);
    let threshold = options.fill_threshold;
    let scores: Vec<(usize, f64)> = grids
        .par_iter()
        .map(|g| {
            let p = voxel_energy(&lattice, g, threshold);
            (p.empty_outer_layers, p.energy)
        })
        .collect();
    // With the search, the naive grid competes like any other: first the grids that use every
    // outer layer, then the least ambiguous per unit of surface (ties to the first tried:
    // deterministic). E_voxel counts voxels, and a surface crosses about area / w² of them, so
    // the raw sum always favours the largest voxels, that is the smallest model in the grid;
    // E_voxel · w² compares how well each grid fits the surface, whatever its voxel size.
    let key = |i: usize| (scores[i].0, scores[i].1 * grids[i].voxel_size.powi(2));
    let mut best = 0;
    for i in 1..grids.len() {
        let (k, b) = (key(i), key(best));
        if k.0 < b.0 || (k.0 == b.0 && k.1 < b.1) {
            best = i;
        }
    }
    let grid = grids[best];
    let placement = voxel_energy(&lattice, &grid, threshold);
    let mut labels: Vec<u8> = placement.occupancy.iter().map(|&o| u8::from(o >= threshold)).collect();
    if labels.iter().all(|&l| l == 0) {
        return Err(VoxelizeError::Empty);
    }
    // No grid used every layer: fill the fullest voxel of each unused one, if it holds enough.
    let mut layer_fills = Vec::new();
    if options.search.is_some() {
        for (axis, layer) in empty_outer_layers(grid.dims, &labels) {
            let fullest = (0..grid.cells())
                .filter(|&i| grid.cell(i)[axis] == layer)
                .max_by(|&a, &b| placement.occupancy[a].total_cmp(&placement.occupancy[b]).then(b.cmp(&a)));
            if let Some(i) = fullest.filter(|&i| placement.occupancy[i] >= LAYER_FILL) {
                labels[i] = 1;
                layer_fills.push(grid.cell(i));
            }
        }
        let empty = empty_outer_layers(grid.dims, &labels);
        if !empty.is_empty() {
            let extent = [0, 1, 2].map(|a| hi[a] - lo[a]);
            let suggestion = transformation_opt::proportional_dims(options.size, extent);
            return Err(VoxelizeError::CannotSpan { extent, suggestion });
        }
    }
    let occupancy = sampled_occupancy(mesh, &grid, report_samples);
    let stats = occupancy_stats(&occupancy, &labels);
    Ok(Voxelization {
        grid,
        empty_outer_layers: empty_outer_layers(grid.dims, &labels),
        layer_fills,
        labels,
        energy: placement.energy,
        naive_grid: naive,
        naive_energy: scores[0].1,
        candidates: grids.len(),
        spanning_candidates: scores.iter().filter(|s| s.0 == 0).count(),
        lattice_points: lattice.len(),
        occupancy,
        stats,
    })
}

/// Settings of [`deform_to_shell`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeformOptions {
    /// β: the shell keeps this fraction of a voxel's depth.
    pub beta: f64,
    /// Weight of the voxel term against the shape term (scaled to the mesh).
    pub stiffness: f64,
    /// Local/global ARAP iterations.
    pub arap_iterations: usize,
    /// L-BFGS iterations of MeshOpt after them.
    pub lbfgs_iterations: u64,
    /// The outer limit of the shell lies this fraction of a voxel inside the voxel surface.
    pub margin: f64,
}

impl Default for DeformOptions {
    fn default() -> Self {
        DeformOptions { beta: 0.5, stiffness: 5.0, arap_iterations: 30, lbfgs_iterations: 150, margin: 0.1 }
    }
}

/// The deformed mesh and how far it moved.
#[derive(Clone, Debug)]
pub struct Deformation {
    /// The mesh, same triangles, moved vertices.
    pub mesh: TriMesh,
    /// The voxels it was fitted to: those of the voxelisation, plus any that [`deform_best`]
    /// filled to keep thin features where they were.
    pub labels: Vec<u8>,
    /// Fraction of material in every voxel under the deformed mesh (x fastest).
    pub occupancy: Vec<f64>,
    /// E_shape / Σ w_ij |v0_i − v0_j|² (0 for a rigid motion).
    pub arap_energy: f64,
    /// Largest vertex displacement: an upper bound of the Hausdorff distance to the input,
    /// since both meshes share their triangles.
    pub max_displacement: f64,
    /// Symmetric Hausdorff distance between the vertex sets of the input and the deformed mesh
    /// (each vertex to the nearest vertex of the other): how far the look moved.
    pub hausdorff: f64,
    /// Occupancy of the voxels under the deformed mesh, by direct sampling.
    pub stats: OccupancyStats,
    /// (E_voxel = Σ a_i d_S(v_i)², normalised E_shape) after every ARAP iteration and after
    /// L-BFGS.
    pub iterations: Vec<(f64, f64)>,
}

/// Deforms `mesh` as rigidly as possible into the shell of `voxels` (Algorithm 1's
/// RigidTransformation and MeshOpt); `None` if the linear system cannot be factored.
pub fn deform_to_shell(
    mesh: &TriMesh,
    voxels: &Voxelization,
    options: &DeformOptions,
    report_samples: usize,
) -> Option<Deformation> {
    let solver = arap::ArapSolver::new(mesh, options.stiffness)?;
    Some(fit(mesh, &solver, &voxels.grid, &voxels.labels, options, &[], report_samples))
}

/// The deformation of `mesh` into the shell of `labels` on `grid`, from the rest positions;
/// vertex i with `anchors[i]` (empty: none) is pulled to that point instead of the shell.
pub(crate) fn fit(
    mesh: &TriMesh,
    solver: &arap::ArapSolver,
    grid: &Grid,
    labels: &[u8],
    options: &DeformOptions,
    anchors: &[Option<[f64; 3]>],
    report_samples: usize,
) -> Deformation {
    let shell = shell::Shell::new(*grid, labels, options.beta, options.margin);
    let mut v = mesh.positions.clone();
    let mut rotations = solver.rotations(&v);
    let mut iterations = Vec::new();
    let mut record = |v: &[[f64; 3]], r: &[arap::Rotation]| {
        let voxel: f64 = v.iter().zip(&solver.weights.areas).map(|(p, a)| a * shell.distance(*p).0.powi(2)).sum();
        let (e, norm) = solver.shape_energy(v, r);
        iterations.push((voxel, if norm > 0.0 { e / norm } else { 0.0 }));
    };
    record(&v, &rotations);
    for _ in 0..options.arap_iterations {
        let targets: Vec<[f64; 3]> = v
            .par_iter()
            .enumerate()
            .map(|(i, p)| anchors.get(i).copied().flatten().unwrap_or_else(|| shell.project(*p)))
            .collect();
        v = solver.solve(&rotations, &targets);
        rotations = solver.rotations(&v);
        record(&v, &rotations);
    }
    if options.lbfgs_iterations > 0 {
        v = mesh_opt::mesh_opt(solver, &shell, &rotations, anchors, v, options.lbfgs_iterations);
        rotations = solver.rotations(&v);
        record(&v, &rotations);
    }
    let (e, norm) = solver.shape_energy(&v, &rotations);
    let max_displacement = v
        .iter()
        .zip(&mesh.positions)
        .map(|(a, b)| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let cell = grid.voxel_size / 4.0;
    let hausdorff = vertex_hausdorff(&v, &mesh.positions, cell).max(vertex_hausdorff(&mesh.positions, &v, cell));
    let deformed = TriMesh { positions: v, triangles: mesh.triangles.clone() };
    let occupancy = sampled_occupancy(&deformed, grid, report_samples);
    let stats = occupancy_stats(&occupancy, labels);
    Deformation {
        mesh: deformed,
        labels: labels.to_vec(),
        occupancy,
        arap_energy: if norm > 0.0 { e / norm } else { 0.0 },
        max_displacement,
        hausdorff,
        stats,
        iterations,
    }
}

/// Largest distance from a point of `from` to its nearest point of `to` (hashed into cells of
/// size `cell`, searched ring by ring).
fn vertex_hausdorff(from: &[[f64; 3]], to: &[[f64; 3]], cell: f64) -> f64 {
    use std::collections::HashMap;
    let key = |p: &[f64; 3]| p.map(|c| (c / cell).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<[f64; 3]>> = HashMap::new();
    for p in to {
        grid.entry(key(p)).or_default().push(*p);
    }
    from.par_iter()
        .map(|p| {
            let k = key(p);
            let mut best = f64::INFINITY;
            for r in 0..64i64 {
                // A point in ring r is at least (r − 1)·cell away: stop once that is no closer.
                if r > 0 && best.sqrt() <= (r - 1) as f64 * cell {
                    break;
                }
                for dz in -r..=r {
                    for dy in -r..=r {
                        for dx in -r..=r {
                            if dx.abs().max(dy.abs()).max(dz.abs()) != r {
                                continue;
                            }
                            for q in grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]).map(Vec::as_slice).unwrap_or(&[]) {
                                best = best.min((0..3).map(|a| (p[a] - q[a]).powi(2)).sum());
                            }
                        }
                    }
                }
            }
            best.sqrt()
        })
        .reduce(|| 0.0, f64::max)
}

/// Occupancy of every voxel of `grid` with `samples³` stratified points per voxel (cell
/// centres of a regular sub-grid), measured with fast winding numbers. A voxel that no
/// triangle's bounding box reaches is wholly inside or outside a closed mesh, so its centre
/// alone decides it (most voxels of a coarse grid; this halves the cost of every fit).
pub fn sampled_occupancy(mesh: &TriMesh, grid: &Grid, samples: usize) -> Vec<f64> {
    let fwn = FastWindingNumber::new(mesh, FastWindingNumber::DEFAULT_BETA);
    let s = samples.max(1);
    let touched = touched_voxels(mesh, grid);
    (0..grid.cells())
        .into_par_iter()
        .map(|i| {
            let (b0, _) = grid.cell_box(grid.cell(i));
            let n = if touched[i] { s } else { 1 };
            let inside = (0..n * n * n)
                .filter(|&j| {
                    let c = [j % n, (j / n) % n, j / (n * n)];
                    let q = [0, 1, 2].map(|a| b0[a] + (c[a] as f64 + 0.5) / n as f64 * grid.voxel_size);
                    fwn.evaluate(q) > 0.5
                })
                .count();
            inside as f64 / (n * n * n) as f64
        })
        .collect()
}

/// The voxels that some triangle's bounding box overlaps.
fn touched_voxels(mesh: &TriMesh, grid: &Grid) -> Vec<bool> {
    let d = grid.dims;
    let mut touched = vec![false; grid.cells()];
    let cell = |x: f64, a: usize| ((x - grid.origin[a]) / grid.voxel_size).floor().clamp(-1.0, d[a] as f64) as i64;
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.positions[i as usize]);
        let lo = [0, 1, 2].map(|a| cell(p[0][a].min(p[1][a]).min(p[2][a]), a).max(0));
        let hi = [0, 1, 2].map(|a| cell(p[0][a].max(p[1][a]).max(p[2][a]), a).min(d[a] as i64 - 1));
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    touched[x as usize + d[0] * (y as usize + d[1] * z as usize)] = true;
                }
            }
        }
    }
    touched
}

fn occupancy_stats(occ: &[f64], labels: &[u8]) -> OccupancyStats {
    let mut stats = OccupancyStats { min_filled: 1.0, max_empty: 0.0, ambiguous: 0, energy: 0.0 };
    for (&o, &l) in occ.iter().zip(labels) {
        stats.energy += o.min(1.0 - o);
        if l > 0 {
            stats.min_filled = stats.min_filled.min(o);
            stats.ambiguous += usize::from(o < MIN_FILLED);
        } else {
            stats.max_empty = stats.max_empty.max(o);
            stats.ambiguous += usize::from(o > MAX_EMPTY);
        }
    }
    stats
}
