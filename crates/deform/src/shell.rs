//! ShellGeneration of Algorithm 1: the band the deformed surface must stay in.
//!
//! With F the filled voxels, D(x) is the signed distance to the boundary of their union
//! (positive outside, negative inside; cells outside the grid count as empty). The shell is
//! −(1 − β)·w ≤ D ≤ 0: no material outside the filled voxels, and every boundary voxel keeps at
//! least about β of its depth. Distances to an axis-aligned voxel union are exact: the nearest
//! point of the nearest box of the other kind, found among the voxels within two cells.

use crate::transformation_opt::Grid;

/// The shell of a voxelisation.
pub(crate) struct Shell {
    grid: Grid,
    filled: Vec<bool>,
    /// Inner limit: (1 − β)·w.
    depth: f64,
    /// Outer limit, inside the voxel surface by this much, so that the triangles between
    /// vertices on the limit do not bulge into empty voxels.
    margin: f64,
}

impl Shell {
    pub(crate) fn new(grid: Grid, labels: &[u8], beta: f64, margin: f64) -> Shell {
        let w = grid.voxel_size;
        Shell { grid, filled: labels.iter().map(|&l| l > 0).collect(), depth: (1.0 - beta) * w, margin: margin * w }
    }

    fn is_filled(&self, c: [i64; 3]) -> bool {
        let d = self.grid.dims;
        if (0..3).any(|a| c[a] < 0 || c[a] >= d[a] as i64) {
            return false;
        }
        self.filled[(c[0] as usize) + d[0] * (c[1] as usize + d[1] * c[2] as usize)]
    }

    /// D(x) and its gradient.
    pub(crate) fn signed_distance(&self, x: [f64; 3]) -> (f64, [f64; 3]) {
        let w = self.grid.voxel_size;
        let cell = [0, 1, 2].map(|a| ((x[a] - self.grid.origin[a]) / w).floor() as i64);
        let inside = self.is_filled(cell);
        let mut best = f64::INFINITY;
        let mut nearest = x;
        // Ring 1 first: a box two cells away is at least a voxel away, so a hit within a voxel
        // is final; otherwise look one ring further.
        for reach in [1i64, 2] {
            for dz in -reach..=reach {
                for dy in -reach..=reach {
                    for dx in -reach..=reach {
                        if reach == 2 && dx.abs().max(dy.abs()).max(dz.abs()) < 2 {
                            continue;
                        }
                        let c = [cell[0] + dx, cell[1] + dy, cell[2] + dz];
                        if self.is_filled(c) == inside {
                            continue;
                        }
                        let q = [0, 1, 2].map(|a| {
                            let lo = self.grid.origin[a] + c[a] as f64 * w;
                            x[a].clamp(lo, lo + w)
                        });
                        let d2 = (0..3).map(|a| (x[a] - q[a]).powi(2)).sum::<f64>();
                        if d2 < best {
                            best = d2;
                            nearest = q;
                        }
                    }
                }
            }
            if best <= w * w {
                break;
            }
        }
        if !best.is_finite() {
            // Nothing of the other kind within two cells: far from the surface.
            return (if inside { -2.0 * w } else { 2.0 * w }, [0.0; 3]);
        }
        let d = best.sqrt();
        if d == 0.0 {
            return (0.0, [0.0; 3]);
        }
        let away = [0, 1, 2].map(|a| (x[a] - nearest[a]) / d);
        if inside { (-d, away.map(|v| -v)) } else { (d, away) }
    }

    /// Distance from `x` to the shell and its gradient.
    pub(crate) fn distance(&self, x: [f64; 3]) -> (f64, [f64; 3]) {
        let (d, g) = self.signed_distance(x);
        if d > -self.margin {
            (d + self.margin, g)
        } else if d < -self.depth {
            (-self.depth - d, g.map(|v| -v))
        } else {
            (0.0, [0.0; 3])
        }
    }

    /// The nearest point of the shell to `x`.
    pub(crate) fn project(&self, x: [f64; 3]) -> [f64; 3] {
        let (d, g) = self.distance(x);
        [0, 1, 2].map(|a| x[a] - d * g[a])
    }
}
