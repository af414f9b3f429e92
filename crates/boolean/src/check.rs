//! The mechanical check (no peer tool has one): do the printed smooth pieces still behave like
//! the designed voxel pieces? A piece must be one connected solid (no island floating loose),
//! keep material in every one of its voxels (a nearly empty voxel no longer blocks what it
//! blocked in the design), and stay inside its own cells (or it would collide where the design
//! says it slides).

use interlock_mesh::{FastWindingNumber, TriMesh};
use interlock_model::Puzzle;
use rayon::prelude::*;

/// The verdict on one smooth piece.
#[derive(Clone, Debug, PartialEq)]
pub struct PieceCheck {
    /// The piece (0-based).
    pub piece: usize,
    /// Connected surfaces of the piece (1 = one solid).
    pub components: usize,
    /// Voxels of the piece.
    pub voxels: usize,
    /// Voxels whose sampled material fraction is below `min_material` (grid coordinates).
    pub thin_voxels: Vec<[i32; 3]>,
    /// Smallest material fraction over the piece's voxels.
    pub min_material: f64,
    /// Vertices that lie outside every cell of the piece.
    pub outside_vertices: usize,
}

impl PieceCheck {
    /// Whether the piece passes every test.
    pub fn passes(&self) -> bool {
        self.components == 1 && self.thin_voxels.is_empty() && self.outside_vertices == 0
    }
}

/// Checks `pieces` (the smooth pieces of `puzzle`, in the frame of the puzzle files) with
/// `samples³` points per voxel; a voxel with less than `min_material` of material is thin.
pub fn mechanical_check(puzzle: &Puzzle, pieces: &[TriMesh], samples: usize, min_material: f64) -> Vec<PieceCheck> {
    let dims = puzzle.dims().as_array();
    let size = puzzle.voxel_size();
    let corner = [0, 1, 2].map(|a| -(dims[a] as f64) * size[a] / 2.0);
    pieces
        .par_iter()
        .enumerate()
        .map(|(piece, mesh)| {
            let cells = puzzle.piece_cells(piece);
            let s = samples.max(1);
            let (thin_voxels, min_material) = if mesh.triangles.is_empty() {
                (cells.clone(), 0.0)
            } else {
                let fwn = FastWindingNumber::new(mesh, FastWindingNumber::DEFAULT_BETA);
                let mut thin = Vec::new();
                let mut min: f64 = 1.0;
                for c in &cells {
                    let inside = (0..s * s * s)
                        .filter(|&j| {
                            let k = [j % s, (j / s) % s, j / (s * s)];
                            let q =
                                [0, 1, 2].map(|a| corner[a] + (c[a] as f64 + (k[a] as f64 + 0.5) / s as f64) * size[a]);
                            fwn.evaluate(q) > 0.5
                        })
                        .count();
                    let m = inside as f64 / (s * s * s) as f64;
                    min = min.min(m);
                    if m < min_material {
                        thin.push(*c);
                    }
                }
                (thin, min)
            };
            let eps = 1e-6 * size.iter().copied().fold(0.0, f64::max);
            let outside_vertices = mesh
                .positions
                .iter()
                .filter(|p| {
                    let lo = [0, 1, 2].map(|a| ((p[a] - eps - corner[a]) / size[a]).floor() as i32);
                    let hi = [0, 1, 2].map(|a| ((p[a] + eps - corner[a]) / size[a]).floor() as i32);
                    let mut ok = false;
                    for x in lo[0]..=hi[0] {
                        for y in lo[1]..=hi[1] {
                            for z in lo[2]..=hi[2] {
                                ok |= puzzle.piece_at([x, y, z]) == Some(piece);
                            }
                        }
                    }
                    !ok
                })
                .count();
            PieceCheck {
                piece,
                components: if mesh.triangles.is_empty() { 0 } else { mesh.edge_components() },
                voxels: cells.len(),
                thin_voxels,
                min_material,
                outside_vertices,
            }
        })
        .collect()
}
