//! Test helpers shared by Interlock's crates: the published reference data, its expected
//! numbers, random small puzzles, and an independent checker for disassembly plans.

mod agreement;
mod bombs;
mod chain;
mod expected;
mod hard;
mod maze;
mod random;
mod replay;
mod shapes;
mod wide_shapes;

pub use agreement::best_agreement;
pub use bombs::{gzip_repeated, zip_claiming, zip_deflated};
pub use chain::{ChainedLock, shipped_locks};
pub use expected::{ExpectedRow, expected_rows};
pub use hard::{box_cells, open_box_with_cubes, pentomino_pieces, serpentine_lock, six_piece_burr, soma_pieces};
pub use maze::{PlateMaze, slider_lock, twin_slider_locks};
pub use random::{perturb_puzzle, random_puzzle};
pub use replay::{ReplayError, ReplayStep, replay_plan, replay_solver_plan};
pub use shapes::{SHAPE_FAMILIES, generated_shape, loose_cubes_in_box};
pub use wide_shapes::{WIDE_FAMILIES, WIDE_VOXELS, wide_shape};

use std::path::PathBuf;

/// The reference data shipped with the repository (`data/reference`: the authors' published
/// puzzles, volumes and meshes, large files gzip-compressed; see its README), or the folder
/// `INTERLOCK_REFERENCE` names.
///
/// # Panics
/// With a message saying where it was looked for, when it is missing.
pub fn reference_dir() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::var_os("INTERLOCK_REFERENCE").map(PathBuf::from).unwrap_or_else(|| root.join("data/reference"));
    assert!(
        dir.join("expected.tsv").is_file(),
        "reference data not found at {} (it ships in data/reference; INTERLOCK_REFERENCE overrides it)",
        dir.display()
    );
    dir
}

/// The reference mesh `name` (`Cow_after_optimization`, `Moai`, ...: the files of
/// `meshes/`, gzip-compressed OBJ, which `interlock_mesh::read_mesh` reads as they are).
pub fn reference_mesh(name: &str) -> PathBuf {
    reference_dir().join("meshes").join(format!("{name}.obj.gz"))
}
