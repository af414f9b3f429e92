//! Smooth puzzle pieces (docs/notes/fabrication.md): each piece is the smooth mesh
//! intersected with the piece's voxel cells shrunk by the fabrication gap, so that the printed
//! pieces look like the model and still move like the voxel pieces.
//!
//! The boolean is behind [`MeshBoolean`]; [`ManifoldBoolean`] is the pure-Rust port of Manifold
//! (manifold-rust), which the crate survey measured as the only library matching the authors'
//! CGAL results on the official data, self-intersecting meshes included (its `Auto` engine falls
//! back to the robust arrangement when an operand is a soup). [`mechanical_check`] then says
//! whether the printed pieces still behave like the designed ones.

mod check;

pub use check::{CHECK_SAMPLES, MIN_MATERIAL, PieceCheck, PieceRecord, PrintCheck, mechanical_check};

use interlock_mesh::{TriMesh, piece_mesh};
use interlock_model::Puzzle;
use manifold_rust::manifold::Manifold;
use manifold_rust::types::{BooleanEngine, Error as ManifoldError, MeshGL64};
use rayon::prelude::*;

/// Why a boolean failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BooleanError {
    /// An operand could not be made (a piece's mesh at a gap out of range).
    #[error(transparent)]
    Mesh(#[from] interlock_mesh::MeshError),
    /// An operand is not a closed, orientable surface, so inside and outside are undefined.
    #[error("{which} is not a closed orientable mesh ({detail})")]
    NotClosed {
        /// Which operand.
        which: &'static str,
        /// What the backend said.
        detail: String,
    },
    /// The backend failed on the operation itself.
    #[error("boolean failed: {0}")]
    Failed(String),
    /// The deadline came before every piece was cut.
    #[error("stopped at the time limit")]
    Stopped,
}

/// A backend that refuses to start an operation past a deadline.
struct Timed<'a> {
    backend: &'a dyn MeshBoolean,
    past: &'a (dyn Fn() -> bool + Sync),
}

impl MeshBoolean for Timed<'_> {
    fn intersect(&self, a: &TriMesh, b: &TriMesh) -> Result<TriMesh, BooleanError> {
        if (self.past)() {
            return Err(BooleanError::Stopped);
        }
        self.backend.intersect(a, b)
    }
}

/// Intersection of two closed meshes.
pub trait MeshBoolean: Sync {
    /// `a ∩ b`.
    ///
    /// # Errors
    /// [`BooleanError`].
    fn intersect(&self, a: &TriMesh, b: &TriMesh) -> Result<TriMesh, BooleanError>;
}

/// The manifold-rust backend.
pub struct ManifoldBoolean;

fn to_manifold(mesh: &TriMesh, which: &'static str) -> Result<Manifold, BooleanError> {
    let mesh = mesh.welded();
    let gl = MeshGL64 {
        num_prop: 3,
        vert_properties: mesh.positions().iter().flatten().copied().collect(),
        tri_verts: mesh.triangles().iter().flatten().map(|&i| i as u64).collect(),
        ..Default::default()
    };
    let m = Manifold::from_mesh_gl64_robust(&gl);
    match m.status() {
        ManifoldError::NoError => Ok(m),
        e => Err(BooleanError::NotClosed { which, detail: format!("{e:?}") }),
    }
}

fn from_manifold(r: &Manifold) -> Result<TriMesh, BooleanError> {
    if r.status() != ManifoldError::NoError {
        return Err(BooleanError::Failed(format!("{:?}", r.status())));
    }
    let gl = r.get_mesh_gl64(-1);
    let stride = gl.num_prop as usize;
    let positions = gl.vert_properties.chunks_exact(stride.max(3)).map(|c| [c[0], c[1], c[2]]).collect();
    let triangles = gl.tri_verts.chunks_exact(3).map(|t| [t[0] as u32, t[1] as u32, t[2] as u32]).collect();
    Ok(TriMesh::from_parts(positions, triangles)?)
}

impl MeshBoolean for ManifoldBoolean {
    fn intersect(&self, a: &TriMesh, b: &TriMesh) -> Result<TriMesh, BooleanError> {
        let (ma, mb) = (to_manifold(a, "the first mesh")?, to_manifold(b, "the second mesh")?);
        from_manifold(&ma.intersection_with_engine(&mb, BooleanEngine::Auto))
    }
}

impl ManifoldBoolean {
    /// `a` less every one of `cutters` (bevels and engraving taken off a printed piece), one
    /// subtraction after the other: each cutter is small, so each step costs about the size of
    /// `a`.
    ///
    /// # Errors
    /// [`BooleanError`] when an operand is not closed or a subtraction fails.
    pub fn subtract(&self, a: &TriMesh, cutters: &[TriMesh]) -> Result<TriMesh, BooleanError> {
        let mut m = to_manifold(a, "the piece")?;
        for c in cutters {
            m = m.boolean(&to_manifold(c, "a cutter")?, manifold_rust::types::OpType::Subtract);
            if m.status() != ManifoldError::NoError {
                return Err(BooleanError::Failed(format!("{:?}", m.status())));
            }
        }
        from_manifold(&m)
    }
}

/// Whether `mesh` intersects itself (an ARAP-deformed mesh can; booleans then need the robust
/// engine, and the winding-number occupancy stays valid). `None` when the mesh is not a closed
/// orientable surface at all.
pub fn has_self_intersections(mesh: &TriMesh) -> Option<bool> {
    to_manifold(mesh, "the mesh").ok().map(|m| m.has_self_intersections())
}

/// A closed surface of a cut holding less than this fraction of a voxel is a speck, not a part:
/// where the mesh grazes a cell wall the boolean leaves slivers of a few triangles (on Moai, a
/// few thousandths of a voxel across and no volume), which would print as loose crumbs. A
/// real detached feature holds far more, stays, and fails the mechanical check.
pub const SPECK: f64 = 1e-4;

/// The smooth pieces of `puzzle` cut from `mesh` (in the frame of the puzzle files: grid
/// centred at the origin), each the mesh ∩ the piece's voxel cells shrunk by `tolerance`
/// (a fraction of the voxel size), without [`SPECK`]s, with how many were dropped. A piece the
/// mesh misses entirely comes out empty.
///
/// # Errors
/// [`BooleanError`] from the first piece that fails.
pub fn smooth_pieces(
    puzzle: &Puzzle,
    mesh: &TriMesh,
    tolerance: f64,
    backend: &dyn MeshBoolean,
) -> Result<Vec<(TriMesh, usize)>, BooleanError> {
    let voxel = puzzle.voxel_size().iter().product::<f64>();
    (0..puzzle.num_pieces())
        .into_par_iter()
        .map(|p| backend.intersect(&piece_mesh(puzzle, p, tolerance)?, mesh).map(|m| without_specks(&m, SPECK * voxel)))
        .collect()
}

/// Smooth pieces with their mechanical check, as `interlock export --mesh` and the studio
/// write them.
#[derive(Clone, Debug)]
pub struct CheckedPieces {
    /// The pieces, in the puzzle's frame and units.
    pub pieces: Vec<TriMesh>,
    /// The check of each.
    pub checks: Vec<PieceCheck>,
    /// The record of the check (check.json), naming the mesh as given.
    pub record: PrintCheck,
}

/// [`smooth_pieces`] with the [`ManifoldBoolean`] and the [`mechanical_check`] at
/// [`CHECK_SAMPLES`] and [`MIN_MATERIAL`]; `shown` names the mesh in the record. Past
/// `deadline` (looked at before each piece's cut and before the check), [`BooleanError::Stopped`].
///
/// # Errors
/// [`BooleanError`] from the first piece that fails.
pub fn checked_smooth_pieces(
    puzzle: &Puzzle,
    mesh: &TriMesh,
    tolerance: f64,
    shown: &str,
    deadline: Option<std::time::Instant>,
) -> Result<CheckedPieces, BooleanError> {
    let past = || deadline.is_some_and(|d| std::time::Instant::now() >= d);
    let on_time = Timed { backend: &ManifoldBoolean, past: &past };
    let cut = smooth_pieces(puzzle, mesh, tolerance, &on_time)?;
    if past() {
        return Err(BooleanError::Stopped);
    }
    let specks: Vec<usize> = cut.iter().map(|(_, s)| *s).collect();
    let pieces: Vec<TriMesh> = cut.into_iter().map(|(m, _)| m).collect();
    let checks = mechanical_check(puzzle, &pieces, CHECK_SAMPLES, MIN_MATERIAL);
    let record = PrintCheck::new(shown.to_string(), tolerance, &checks, &specks);
    Ok(CheckedPieces { pieces, checks, record })
}

/// `mesh` without its closed surfaces of less than `min_volume` (by absolute volume), and how
/// many those were.
pub fn without_specks(mesh: &TriMesh, min_volume: f64) -> (TriMesh, usize) {
    let parts = mesh.split_edge_components();
    if parts.len() <= 1 {
        return (mesh.clone(), 0);
    }
    let (kept, dropped): (Vec<TriMesh>, Vec<TriMesh>) = parts.into_iter().partition(|p| p.volume().abs() >= min_volume);
    // Keep the vertices the kept triangles use, in their order (no welding: distinct sheets
    // that touch keep their own vertices).
    let mut remap = vec![u32::MAX; mesh.positions().len()];
    let mut positions = Vec::new();
    let triangles = kept
        .into_iter()
        .flat_map(|p| p.into_parts().1)
        .map(|t| {
            t.map(|i| {
                if remap[i as usize] == u32::MAX {
                    remap[i as usize] = positions.len() as u32;
                    positions.push(mesh.positions()[i as usize]);
                }
                remap[i as usize]
            })
        })
        .collect();
    let kept = TriMesh::from_parts(positions, triangles).expect("invariant: the kept triangles use the kept vertices");
    (kept, dropped.len())
}
