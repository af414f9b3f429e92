//! TransformationOpt of Algorithm 1 (supplementary §1; shape-optimization.md): the voxel grid
//! (origin and voxel size) under which the mesh's voxelisation is least ambiguous.
//!
//! E_voxel(t, w) = Σ_v min(occ(v), 1 − occ(v)) over the voxels of the grid with origin t and
//! voxel size w; it is 0 when every voxel is entirely inside or outside. The search tries a
//! lattice of voxel sizes (from the smallest that fits the mesh up to `size_range` larger) and,
//! for each, a lattice of origins within the slack the grid leaves around the mesh, and keeps the
//! minimum (ties to the first tried, so the result is deterministic).

use interlock_mesh::Point;

use crate::occupancy::InsideLattice;

/// How the grid size is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridSize {
    /// Exactly W × H × D voxels.
    Dims([usize; 3]),
    /// This many voxels along the mesh's longest side; the others as the mesh needs.
    Resolution(usize),
}

/// A placed voxel grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Minimum corner, in the mesh's frame.
    pub origin: Point,
    /// Edge length of a voxel.
    pub voxel_size: f64,
    /// W, H, D.
    pub dims: [usize; 3],
}

impl Grid {
    /// The box of voxel (x, y, z).
    pub fn cell_box(&self, c: [usize; 3]) -> (Point, Point) {
        let lo = [0, 1, 2].map(|a| self.origin[a] + c[a] as f64 * self.voxel_size);
        (lo, lo.map(|v| v + self.voxel_size))
    }

    /// Number of voxels.
    pub fn cells(&self) -> usize {
        self.dims.iter().product()
    }

    /// Voxel `i` in x-fastest order.
    pub fn cell(&self, i: usize) -> [usize; 3] {
        [i % self.dims[0], (i / self.dims[0]) % self.dims[1], i / (self.dims[0] * self.dims[1])]
    }

    /// The x-fastest index of the voxel holding `p`, if one does.
    pub fn index_of(&self, p: Point) -> Option<usize> {
        let mut index = 0;
        for a in (0..3).rev() {
            let c = ((p[a] - self.origin[a]) / self.voxel_size).floor();
            if !(c >= 0.0 && c < self.dims[a] as f64) {
                return None;
            }
            index = index * self.dims[a] + c as usize;
        }
        Some(index)
    }

    /// The centre of the grid.
    pub fn centre(&self) -> Point {
        [0, 1, 2].map(|a| self.origin[a] + self.dims[a] as f64 * self.voxel_size / 2.0)
    }
}

/// Search lattice of TransformationOpt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchLattice {
    /// Voxel sizes tried.
    pub sizes: usize,
    /// How much larger than the smallest fitting size the largest tried is (0.15 = 15 %).
    pub size_range: f64,
    /// Origins tried per axis.
    pub origins: usize,
}

impl Default for SearchLattice {
    fn default() -> Self {
        SearchLattice { sizes: 9, size_range: 0.15, origins: 5 }
    }
}

/// E_voxel of `grid` and the occupancy of each voxel.
pub fn voxel_energy(lattice: &InsideLattice, grid: &Grid) -> (f64, Vec<f64>) {
    let occ: Vec<f64> = (0..grid.cells())
        .map(|i| {
            let (b0, b1) = grid.cell_box(grid.cell(i));
            lattice.occupancy(b0, b1)
        })
        .collect();
    (occ.iter().map(|&o| o.min(1.0 - o)).sum(), occ)
}

/// The smallest voxel size for which a grid of `size` holds a box of extent `extent`, and the
/// dims of such a grid with voxel size `w`.
fn dims_for(size: GridSize, extent: Point, w: f64) -> [usize; 3] {
    match size {
        GridSize::Dims(d) => d,
        GridSize::Resolution(_) => extent.map(|e| ((e / w - 1e-9).ceil() as usize).max(1)),
    }
}

/// The smallest voxel size that fits.
pub(crate) fn smallest_size(size: GridSize, extent: Point) -> f64 {
    match size {
        GridSize::Dims(d) => (0..3).map(|a| extent[a] / d[a] as f64).fold(0.0, f64::max),
        GridSize::Resolution(n) => extent.iter().copied().fold(0.0, f64::max) / n as f64,
    }
}

/// Every grid the search tries, the naive one (smallest size, centred) first.
pub(crate) fn candidates(size: GridSize, lo: Point, hi: Point, search: SearchLattice) -> Vec<Grid> {
    let extent = [0, 1, 2].map(|a| hi[a] - lo[a]);
    let w0 = smallest_size(size, extent);
    let centred = |w: f64| {
        let dims = dims_for(size, extent, w);
        let origin = [0, 1, 2].map(|a| lo[a] - (dims[a] as f64 * w - extent[a]) / 2.0);
        Grid { origin, voxel_size: w, dims }
    };
    let mut out = vec![centred(w0)];
    for k in 0..search.sizes.max(1) {
        let w = w0 * (1.0 + search.size_range * k as f64 / (search.sizes.max(2) - 1) as f64);
        let dims = dims_for(size, extent, w);
        let slack = [0, 1, 2].map(|a| (dims[a] as f64 * w - extent[a]).max(0.0));
        let n = search.origins.max(1);
        for i in 0..n * n * n {
            let c = [i % n, (i / n) % n, i / (n * n)];
            let shift = |a: usize| if n == 1 { slack[a] / 2.0 } else { slack[a] * c[a] as f64 / (n - 1) as f64 };
            out.push(Grid { origin: [0, 1, 2].map(|a| lo[a] - shift(a)), voxel_size: w, dims });
        }
    }
    out
}
