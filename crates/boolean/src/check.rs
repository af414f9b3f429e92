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
    /// Separate solids of the piece (1 = one solid): closed surfaces bounding material; the
    /// surface of a cavity inside it does not count.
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
            let (thin_voxels, min_material) = if mesh.triangles().is_empty() {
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
                .positions()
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
                components: solids(mesh),
                voxels: cells.len(),
                thin_voxels,
                min_material,
                outside_vertices,
            }
        })
        .collect()
}

/// Separate solids of `mesh`: its closed surfaces that bound material (positive signed volume).
/// A surface of negative volume is a cavity inside another (the hidden E1 voxel inside a
/// piece), not a part of its own.
fn solids(mesh: &TriMesh) -> usize {
    if mesh.triangles().is_empty() {
        return 0;
    }
    let parts = mesh.split_edge_components();
    if parts.len() == 1 {
        return 1;
    }
    parts.iter().filter(|p| p.volume() > 0.0).count()
}

/// Samples per voxel edge of the check that `interlock export` runs.
pub const CHECK_SAMPLES: usize = 5;
/// A voxel with less material than this fails the check: it no longer blocks what it blocked.
pub const MIN_MATERIAL: f64 = 0.05;

impl PieceCheck {
    /// What fails, in words (empty when the piece passes).
    pub fn failure_reasons(&self) -> Vec<String> {
        let mut reasons = Vec::new();
        if self.components != 1 {
            reasons.push(format!("{} separate parts instead of one solid", self.components));
        }
        if !self.thin_voxels.is_empty() {
            reasons.push(format!(
                "{} voxel(s) with almost no material ({:?}{}; least {:.2})",
                self.thin_voxels.len(),
                &self.thin_voxels[..self.thin_voxels.len().min(4)],
                if self.thin_voxels.len() > 4 { " ..." } else { "" },
                self.min_material
            ));
        }
        if self.outside_vertices > 0 {
            reasons.push(format!("{} vertices outside its cells", self.outside_vertices));
        }
        reasons
    }
}

/// One piece of a [`PrintCheck`], pieces numbered from 1 as in the files.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct PieceRecord {
    /// The piece, from 1.
    pub piece: usize,
    /// Whether it passes.
    pub passes: bool,
    /// Connected surfaces.
    pub parts: usize,
    /// Voxels of the piece.
    pub voxels: usize,
    /// Voxels with too little material.
    pub thin_voxels: Vec<[i32; 3]>,
    /// Least material in a voxel.
    pub least_material: f64,
    /// Vertices outside the piece's cells.
    pub vertices_outside_cells: usize,
    /// Specks dropped from the cut (see `without_specks`).
    pub specks_removed: usize,
    /// Why it fails, in words.
    pub reasons: Vec<String>,
}

/// The check.json of `interlock export`: the mechanical check of every smooth piece.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct PrintCheck {
    /// The smooth mesh the pieces were cut from.
    pub mesh: String,
    /// The fabrication gap, as a fraction of the voxel size.
    pub tolerance: f64,
    /// [`MIN_MATERIAL`].
    pub least_material_per_voxel: f64,
    /// Whether every piece passes.
    pub passes: bool,
    /// Per piece.
    pub pieces: Vec<PieceRecord>,
}

impl PrintCheck {
    /// The record of `checks` of the pieces cut from `mesh` with `tolerance`, `specks[i]` specks
    /// having been dropped from piece i.
    pub fn new(mesh: String, tolerance: f64, checks: &[PieceCheck], specks: &[usize]) -> PrintCheck {
        let pieces: Vec<PieceRecord> = checks
            .iter()
            .zip(specks)
            .map(|(c, &specks_removed)| PieceRecord {
                piece: c.piece + 1,
                passes: c.passes(),
                parts: c.components,
                voxels: c.voxels,
                thin_voxels: c.thin_voxels.clone(),
                least_material: c.min_material,
                vertices_outside_cells: c.outside_vertices,
                specks_removed,
                reasons: c.failure_reasons(),
            })
            .collect();
        PrintCheck {
            mesh,
            tolerance,
            least_material_per_voxel: MIN_MATERIAL,
            passes: pieces.iter().all(|p| p.passes),
            pieces,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_print_check_passes_only_when_every_piece_does_and_says_why_not() {
        let good = PieceCheck {
            piece: 0,
            components: 1,
            voxels: 4,
            thin_voxels: vec![],
            min_material: 0.3,
            outside_vertices: 0,
        };
        let bad = PieceCheck {
            piece: 1,
            components: 2,
            voxels: 6,
            thin_voxels: vec![[0, 0, 0]; 5],
            min_material: 0.01,
            outside_vertices: 3,
        };
        assert!(good.failure_reasons().is_empty());
        let reasons = bad.failure_reasons();
        assert_eq!(reasons.len(), 3, "{reasons:?}");
        assert!(
            reasons[0].starts_with("2 separate parts")
                && reasons[1].contains(" ...")
                && reasons[2].starts_with("3 vertices")
        );
        let both = PrintCheck::new("m.obj".into(), 0.1, &[good.clone(), bad], &[0, 2]);
        assert!(!both.passes);
        assert_eq!((both.pieces[1].piece, both.pieces[1].specks_removed, both.pieces[1].passes), (2, 2, false));
        assert!(PrintCheck::new("m.obj".into(), 0.1, &[good], &[0]).passes);
    }
}
