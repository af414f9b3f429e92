//! Voxelize: the grid that spans the mesh with the least ambiguity (TransformationOpt over the
//! inside lattice), its filled voxels, and their occupancy measured again.

use interlock_mesh::TriMesh;
use rayon::prelude::*;

use crate::occupancy::{OccupancyStats, occupancy_stats, sampled_occupancy_until};
use crate::{Grid, GridSize, InsideLattice, SearchLattice, empty_outer_layers, transformation_opt, voxel_energy};

/// Why a mesh cannot be voxelised as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VoxelizeError {
    /// A dimension or the resolution is zero or too large.
    #[error("grid size {0}: each dimension must be between 1 and {max} (the largest grid the solver takes)", max = interlock_model::MAX_SOLVER_DIM)]
    BadSize(String),
    /// No voxel holds enough of the mesh to be filled (is it closed and outward oriented?).
    #[error(
        "no voxel holds enough of the mesh to be filled; is it closed, outward oriented and large enough for the grid?"
    )]
    Empty,
    /// [`VoxelizeOptions::deadline`] came first.
    #[error("stopped at the time limit while choosing the grid")]
    Stopped,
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
    /// When the search must stop ([`VoxelizeError::Stopped`]): checked between the grids tried
    /// and the samplings.
    pub deadline: Option<std::time::Instant>,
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
            deadline: None,
        }
    }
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
/// rule "at least half full" of docs/notes/shape-optimization.md would empty voxels a third full, whose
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
    let max = interlock_model::MAX_SOLVER_DIM;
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
    let past_deadline = || options.deadline.is_some_and(|d| std::time::Instant::now() >= d);
    let spacing = w_min / lattice_per_voxel as f64;
    let lattice = InsideLattice::new_until(mesh, lo.map(|v| v - pad), hi.map(|v| v + pad), spacing, options.deadline)
        .ok_or(VoxelizeError::Stopped)?;
    let threshold = options.fill_threshold;
    let scores: Vec<Option<(usize, f64)>> = grids
        .par_iter()
        .map(|g| {
            if past_deadline() {
                return None;
            }
            let p = voxel_energy(&lattice, g, threshold);
            Some((p.empty_outer_layers, p.energy))
        })
        .collect();
    let Some(scores) = scores.into_iter().collect::<Option<Vec<(usize, f64)>>>() else {
        return Err(VoxelizeError::Stopped);
    };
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
    let occupancy =
        sampled_occupancy_until(mesh, &grid, report_samples, options.deadline).ok_or(VoxelizeError::Stopped)?;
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
