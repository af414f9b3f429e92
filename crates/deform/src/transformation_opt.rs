//! TransformationOpt of Algorithm 1 (supplementary §1; docs/notes/shape-optimization.md): the voxel grid
//! (origin and voxel size) under which the mesh's voxelisation is least ambiguous.
//!
//! E_voxel(t, w) = Σ_v min(occ(v), 1 − occ(v)) over the voxels of the grid with origin t and
//! voxel size w, plus the material outside the grid; it is 0 when every voxel is entirely inside
//! or outside. The grid must be *spanned*, as in the paper's volumes: every outer layer holds a
//! filled voxel. So the search tries voxel sizes only over the range at which that is possible
//! ([`size_range`]), and for each a lattice of origins within the room the grid leaves around
//! the mesh; `voxelize` keeps the spanning grid of least E_voxel · w² (ties to the first tried,
//! so the result is deterministic).

use interlock_mesh::Point;

use crate::VoxelizeError;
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SearchLattice {
    /// Voxel sizes tried, evenly over the range at which the mesh can span the grid.
    pub sizes: usize,
    /// Origins tried per axis, evenly over the room the grid leaves around the mesh.
    pub origins: usize,
}

impl Default for SearchLattice {
    fn default() -> Self {
        SearchLattice { sizes: 17, origins: 5 }
    }
}

/// The outer layers of a grid, in the order x = 0, x = W − 1, y = 0, y = H − 1, z = 0, z = D − 1.
pub const OUTER_LAYERS: usize = 6;

/// Which outer layers of `dims` hold no filled voxel: (axis, layer) pairs, in
/// [`OUTER_LAYERS`] order (a one-layer axis is listed once).
pub fn empty_outer_layers(dims: [usize; 3], labels: &[u8]) -> Vec<(usize, usize)> {
    let used = used_outer_layers(dims, labels.iter().map(|&l| l > 0));
    outer_layers(dims).filter(|&(k, _)| !used[k]).map(|(_, layer)| layer).collect()
}

/// The outer layers as (index in [`OUTER_LAYERS`] order, (axis, layer)), without repeats.
fn outer_layers(dims: [usize; 3]) -> impl Iterator<Item = (usize, (usize, usize))> {
    (0..OUTER_LAYERS).filter(move |k| k % 2 == 0 || dims[k / 2] > 1).map(move |k| {
        let a = k / 2;
        (k, (a, if k % 2 == 0 { 0 } else { dims[a] - 1 }))
    })
}

/// Whether each outer layer holds a filled voxel (`filled` in x-fastest order).
fn used_outer_layers(dims: [usize; 3], filled: impl Iterator<Item = bool>) -> [bool; OUTER_LAYERS] {
    let mut used = [false; OUTER_LAYERS];
    for (i, f) in filled.enumerate() {
        if !f {
            continue;
        }
        let c = [i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1])];
        for a in 0..3 {
            used[2 * a] |= c[a] == 0;
            used[2 * a + 1] |= c[a] + 1 == dims[a];
        }
    }
    used
}

/// How a candidate grid voxelises the mesh, from the lattice.
#[derive(Clone, Debug)]
pub struct Placement {
    /// E_voxel: Σ min(occ, 1 − occ) over the grid's voxels, plus the material that lies outside
    /// the grid (in voxels), which the deformation must move in as a whole.
    pub energy: f64,
    /// Fraction of material in each voxel, x fastest.
    pub occupancy: Vec<f64>,
    /// Outer layers without a voxel at least `threshold` full.
    pub empty_outer_layers: usize,
}

/// E_voxel of `grid` and the occupancy of each voxel, with voxels at least `threshold` full
/// counting as filled (for the outer layers).
pub fn voxel_energy(lattice: &InsideLattice, grid: &Grid, threshold: f64) -> Placement {
    let occupancy: Vec<f64> = (0..grid.cells())
        .map(|i| {
            let (b0, b1) = grid.cell_box(grid.cell(i));
            lattice.occupancy(b0, b1)
        })
        .collect();
    let inner: f64 = occupancy.iter().map(|&o| o.min(1.0 - o)).sum();
    let top = grid.cell_box(grid.dims.map(|d| d - 1)).1;
    let outside = lattice.inside_volume_outside(grid.origin, top) / grid.voxel_size.powi(3);
    let used = used_outer_layers(grid.dims, occupancy.iter().map(|&o| o >= threshold));
    let empty_outer_layers = outer_layers(grid.dims).filter(|&(k, _)| !used[k]).count();
    Placement { energy: inner + outside, occupancy, empty_outer_layers }
}

/// How far (in voxels, both ends together) the mesh may stick out of the grid along an axis:
/// the deformation moves that material in, so each end moves by at most a quarter voxel, well
/// within the half voxel the look may change by.
pub const MAX_OVERHANG: f64 = 0.5;

/// The range of voxel sizes at which a mesh of `extent` can use every layer of `size`: the
/// largest leaves each axis's extent at least (d − 1) voxels (a voxel at both ends at least
/// half full), the smallest lets it stick out of the grid by [`MAX_OVERHANG`] (that material the
/// deformation moves in, and the energy counts it).
fn size_range(size: GridSize, extent: Point) -> (f64, f64) {
    match size {
        GridSize::Dims(d) => {
            let lo = (0..3).map(|a| extent[a] / (d[a] as f64 + MAX_OVERHANG)).fold(0.0, f64::max);
            let hi = (0..3).filter(|&a| d[a] > 1).map(|a| extent[a] / (d[a] - 1) as f64).fold(f64::INFINITY, f64::min);
            (lo, if hi.is_finite() { hi } else { 2.0 * (0..3).map(|a| extent[a] / d[a] as f64).fold(0.0, f64::max) })
        }
        GridSize::Resolution(n) => {
            let longest = extent.iter().copied().fold(0.0, f64::max);
            (longest / (n as f64 + MAX_OVERHANG), if n > 1 { longest / (n - 1) as f64 } else { 2.0 * longest })
        }
    }
}

/// The dims of a grid of `size` with voxel size `w` for a mesh of `extent`: as asked, or with
/// `Resolution` the asked count along the longest side and as many voxels as the extent rounds
/// to along the others.
fn dims_for(size: GridSize, extent: Point, w: f64) -> [usize; 3] {
    match size {
        GridSize::Dims(d) => d,
        GridSize::Resolution(n) => {
            let longest = (0..3).fold(0, |b, a| if extent[a] > extent[b] { a } else { b });
            [0, 1, 2].map(|a| if a == longest { n } else { ((extent[a] / w).round() as usize).max(1) })
        }
    }
}

/// The naive grid: the smallest voxel size that holds the mesh, centred on it.
pub(crate) fn naive_grid(size: GridSize, lo: Point, hi: Point) -> Grid {
    let extent = [0, 1, 2].map(|a| hi[a] - lo[a]);
    let w = match size {
        GridSize::Dims(d) => (0..3).map(|a| extent[a] / d[a] as f64).fold(0.0, f64::max),
        GridSize::Resolution(n) => extent.iter().copied().fold(0.0, f64::max) / n as f64,
    };
    let dims = match size {
        GridSize::Dims(d) => d,
        GridSize::Resolution(_) => extent.map(|e| ((e / w - 1e-9).ceil() as usize).max(1)),
    };
    let origin = [0, 1, 2].map(|a| lo[a] - (dims[a] as f64 * w - extent[a]) / 2.0);
    Grid { origin, voxel_size: w, dims }
}

/// Dims in the proportions of `extent` with as many voxels along its longest side as `size`
/// asks along its longest axis.
pub(crate) fn proportional_dims(size: GridSize, extent: Point) -> [usize; 3] {
    let n = match size {
        GridSize::Dims(d) => d.iter().copied().max().unwrap_or(1),
        GridSize::Resolution(n) => n,
    };
    let longest = extent.iter().copied().fold(0.0, f64::max);
    extent.map(|e| if longest > 0.0 { ((e / longest * n as f64).round() as usize).max(1) } else { 1 })
}

/// Every grid the search tries: voxel sizes evenly over [`size_range`], and for each the
/// origins evenly over the room between the mesh's box and the grid's. `Err` when the range is
/// empty: the mesh's proportions cannot span the asked dims with cubic voxels.
pub(crate) fn candidates(
    size: GridSize,
    lo: Point,
    hi: Point,
    search: SearchLattice,
) -> Result<Vec<Grid>, VoxelizeError> {
    let extent = [0, 1, 2].map(|a| hi[a] - lo[a]);
    let (w_lo, w_hi) = size_range(size, extent);
    if !(w_lo <= w_hi && w_lo > 0.0) {
        return Err(VoxelizeError::CannotSpan { extent, suggestion: proportional_dims(size, extent) });
    }
    let sizes = search.sizes.max(1);
    let n = search.origins.max(1);
    let mut out = Vec::with_capacity(sizes * n * n * n);
    for k in 0..sizes {
        let w = if sizes == 1 { (w_lo + w_hi) / 2.0 } else { w_lo + (w_hi - w_lo) * k as f64 / (sizes - 1) as f64 };
        let dims = dims_for(size, extent, w);
        // Room along each axis: positive when the grid is longer than the mesh (its low end then
        // sits anywhere from 0 to that far above the grid's), negative when the mesh sticks out
        // (then equally at both ends).
        let room = [0, 1, 2].map(|a| dims[a] as f64 * w - extent[a]);
        for i in 0..n * n * n {
            let c = [i % n, (i / n) % n, i / (n * n)];
            if (0..3).any(|a| room[a] < 0.0 && c[a] > 0) {
                continue; // one centred origin along an axis the mesh sticks out of
            }
            let shift = |a: usize| {
                if n == 1 || room[a] < 0.0 { room[a] / 2.0 } else { room[a] * c[a] as f64 / (n - 1) as f64 }
            };
            out.push(Grid { origin: [0, 1, 2].map(|a| lo[a] - shift(a)), voxel_size: w, dims });
        }
    }
    Ok(out)
}
