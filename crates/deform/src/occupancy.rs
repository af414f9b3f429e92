//! How much of a box lies inside a mesh, for many boxes at once.
//!
//! The inside/outside test (fast winding number > 0.5) runs once on a fine lattice of sample
//! points covering every grid the search may try; a 3D prefix sum over the lattice then gives the
//! fraction of inside samples of any axis-aligned box in O(1). This is the "sample reuse" of the
//! paper's TransformationOpt: trying another grid origin or voxel size costs a pass over the
//! voxels, not new winding numbers.

use interlock_mesh::{FastWindingNumber, Point, TriMesh};

use crate::{Grid, MAX_EMPTY, MIN_FILLED};
use rayon::prelude::*;

/// Inside flags of a regular lattice, with prefix sums for box queries.
pub struct InsideLattice {
    /// Centre of lattice point (0, 0, 0).
    first: Point,
    spacing: f64,
    dims: [usize; 3],
    /// `prefix[(i, j, k)]` = inside points with indices `< (i, j, k)`, over (dims + 1)³.
    prefix: Vec<u32>,
}

impl InsideLattice {
    /// Samples `[lo, hi]` every `spacing` with the winding number of `mesh`.
    pub fn new(mesh: &TriMesh, lo: Point, hi: Point, spacing: f64) -> InsideLattice {
        InsideLattice::new_until(mesh, lo, hi, spacing, None).unwrap_or_else(|| unreachable!("no deadline"))
    }

    /// [`InsideLattice::new`], or `None` once `deadline` has passed: the millions of winding
    /// numbers are evaluated in blocks, each of which looks at the clock first.
    pub fn new_until(
        mesh: &TriMesh,
        lo: Point,
        hi: Point,
        spacing: f64,
        deadline: Option<std::time::Instant>,
    ) -> Option<InsideLattice> {
        let fwn = FastWindingNumber::new(mesh, FastWindingNumber::DEFAULT_BETA);
        let dims = [0, 1, 2].map(|a| (((hi[a] - lo[a]) / spacing).ceil() as usize).max(1));
        let first = [0, 1, 2].map(|a| lo[a] + 0.5 * spacing);
        let (nx, ny, nz) = (dims[0], dims[1], dims[2]);
        let layer = nx * ny;
        // Each block of points looks at the clock before it starts, so the stop comes within one
        // block's work on one core (a winding number costs a few microseconds on a large mesh:
        // 2^12 of them take tens of milliseconds), whatever the load beside it.
        const BLOCK: usize = 1 << 12;
        let mut inside = vec![false; layer * nz];
        inside.par_chunks_mut(BLOCK).enumerate().try_for_each(|(b, block)| {
            if past(deadline) {
                return None;
            }
            for (k, out) in block.iter_mut().enumerate() {
                let i = b * BLOCK + k;
                let c = [i % nx, (i / nx) % ny, i / layer];
                *out = fwn.evaluate([0, 1, 2].map(|a| first[a] + c[a] as f64 * spacing)) > 0.5;
            }
            Some(())
        })?;
        let (px, py) = (nx + 1, ny + 1);
        let mut prefix = vec![0u32; px * py * (nz + 1)];
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let v = u32::from(inside[x + nx * (y + ny * z)]);
                    let at = |x: usize, y: usize, z: usize| x + px * (y + py * z);
                    prefix[at(x + 1, y + 1, z + 1)] =
                        v + prefix[at(x, y + 1, z + 1)] + prefix[at(x + 1, y, z + 1)] + prefix[at(x + 1, y + 1, z)]
                            - prefix[at(x, y, z + 1)]
                            - prefix[at(x, y + 1, z)]
                            - prefix[at(x + 1, y, z)]
                            + prefix[at(x, y, z)];
                }
            }
        }
        Some(InsideLattice { first, spacing, dims, prefix })
    }

    /// Number of lattice points.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the lattice has no points (never: at least one per axis).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Fraction of the lattice points in the box `[b0, b1)` that are inside the mesh (0 when the
    /// box holds no lattice point).
    pub fn occupancy(&self, b0: Point, b1: Point) -> f64 {
        let (inside, count) = self.count(b0, b1);
        if count == 0 { 0.0 } else { inside as f64 / count as f64 }
    }

    /// Volume of the mesh's inside (by the lattice) that lies outside the box `[b0, b1)`.
    pub fn inside_volume_outside(&self, b0: Point, b1: Point) -> f64 {
        let total = *self.prefix.last().unwrap_or(&0) as u64;
        (total - self.count(b0, b1).0) as f64 * self.spacing.powi(3)
    }

    /// Inside lattice points and all lattice points in the box `[b0, b1)`.
    fn count(&self, b0: Point, b1: Point) -> (u64, u64) {
        let range = |a: usize| -> (usize, usize) {
            let lo = ((b0[a] - self.first[a]) / self.spacing).ceil().max(0.0) as usize;
            let hi = (((b1[a] - self.first[a]) / self.spacing).ceil().max(0.0) as usize).min(self.dims[a]);
            (lo.min(hi), hi)
        };
        let ((x0, x1), (y0, y1), (z0, z1)) = (range(0), range(1), range(2));
        let count = (x1 - x0) * (y1 - y0) * (z1 - z0);
        if count == 0 {
            return (0, 0);
        }
        let (px, py) = (self.dims[0] + 1, self.dims[1] + 1);
        let p = |x: usize, y: usize, z: usize| self.prefix[x + px * (y + py * z)] as i64;
        let inside = p(x1, y1, z1) - p(x0, y1, z1) - p(x1, y0, z1) - p(x1, y1, z0)
            + p(x0, y0, z1)
            + p(x0, y1, z0)
            + p(x1, y0, z0)
            - p(x0, y0, z0);
        (inside as u64, count as u64)
    }
}

/// Occupancy of every voxel of `grid` with `samples³` stratified points per voxel (cell
/// centres of a regular sub-grid), measured with fast winding numbers. A voxel that no
/// triangle's bounding box reaches is wholly inside or outside a closed mesh, so its centre
/// alone decides it (most voxels of a coarse grid; this halves the cost of every fit).
pub fn sampled_occupancy(mesh: &TriMesh, grid: &Grid, samples: usize) -> Vec<f64> {
    sampled_occupancy_until(mesh, grid, samples, None).unwrap_or_else(|| unreachable!("no deadline"))
}

/// [`sampled_occupancy`], or `None` once `deadline` has passed (each voxel looks at the clock
/// before its samples: at most `samples³` winding numbers between two looks).
pub fn sampled_occupancy_until(
    mesh: &TriMesh,
    grid: &Grid,
    samples: usize,
    deadline: Option<std::time::Instant>,
) -> Option<Vec<f64>> {
    let fwn = FastWindingNumber::new(mesh, FastWindingNumber::DEFAULT_BETA);
    let s = samples.max(1);
    let touched = touched_voxels(mesh, grid);
    (0..grid.cells())
        .into_par_iter()
        .map(|i| {
            if past(deadline) {
                return None;
            }
            let (b0, _) = grid.cell_box(grid.cell(i));
            let n = if touched[i] { s } else { 1 };
            let inside = (0..n * n * n)
                .filter(|&j| {
                    let c = [j % n, (j / n) % n, j / (n * n)];
                    let q = [0, 1, 2].map(|a| b0[a] + (c[a] as f64 + 0.5) / n as f64 * grid.voxel_size);
                    fwn.evaluate(q) > 0.5
                })
                .count();
            Some(inside as f64 / (n * n * n) as f64)
        })
        .collect()
}

/// Whether `deadline` has passed.
fn past(deadline: Option<std::time::Instant>) -> bool {
    deadline.is_some_and(|d| std::time::Instant::now() >= d)
}

/// The voxels that some triangle's bounding box overlaps.
fn touched_voxels(mesh: &TriMesh, grid: &Grid) -> Vec<bool> {
    let d = grid.dims;
    let mut touched = vec![false; grid.cells()];
    let cell = |x: f64, a: usize| ((x - grid.origin[a]) / grid.voxel_size).floor().clamp(-1.0, d[a] as f64) as i64;
    for t in mesh.triangles() {
        let p = t.map(|i| mesh.positions()[i as usize]);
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

pub(crate) fn occupancy_stats(occ: &[f64], labels: &[u8]) -> OccupancyStats {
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
