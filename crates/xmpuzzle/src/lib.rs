//! BurrTools' `.xmpuzzle` files (peers.md §2): gzip-compressed (or plain) XML holding voxel
//! shapes, problems (which shapes, how many, into which result) and saved assemblies.
//!
//! [`read_xmpuzzle`] takes what BurrTools writes for cube grids: several problems, variable
//! (`+`) cells, colours (ignored), hotspots, piece counts, saved solutions; other grids and piece
//! ranges without a saved assembly are refused with a reason. [`XmPuzzle::from_puzzle`] and
//! [`XmPuzzle::to_puzzle`] convert to and from the authors' `.puz`: one shape per piece, the
//! whole as the result, one problem and its assembly; the voxel size, which BurrTools has no
//! field for, rides in the comment so that a round trip gives the identical file.

mod convert;
mod load;
mod read;
mod write;

pub use load::{LoadError, is_xmpuzzle, load_puzzle, read_problem};
pub use read::{MAX_COORDINATE, MAX_PIECE_COPIES, read_xmpuzzle};
pub use write::write_xmpuzzle;

/// One cell of a BurrTools shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellState {
    /// `_`.
    Empty,
    /// `#`.
    Filled,
    /// `+`: may be filled or not (result shapes).
    Variable,
}

/// A voxel shape: a box of cells, x fastest.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shape {
    /// Its name, if it has one.
    pub name: Option<String>,
    /// Box size.
    pub dims: [usize; 3],
    /// The hotspot (placements put its transformed position at the given point).
    pub hotspot: [i32; 3],
    /// `dims` product cells.
    pub cells: Vec<CellState>,
}

impl Shape {
    /// Coordinates of the cells in `state`, in file order.
    pub fn cells_in(&self, state: CellState) -> Vec<[i32; 3]> {
        let [w, h, _] = self.dims;
        (0..self.cells.len())
            .filter(|&i| self.cells[i] == state)
            .map(|i| [(i % w) as i32, ((i / w) % h) as i32, (i / (w * h)) as i32])
            .collect()
    }
}

/// Where one piece goes: rotation `transform` (BurrTools' numbering, [`interlock_model::ROTATIONS`]) and the
/// point its hotspot lands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// Result coordinates of the transformed hotspot.
    pub position: [i32; 3],
    /// 0–23.
    pub transform: u8,
}

/// One part of a problem: a shape and how many copies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// Index into [`XmPuzzle::shapes`].
    pub shape: usize,
    /// Fewest copies.
    pub min: usize,
    /// Most copies.
    pub max: usize,
}

/// A problem: pieces into a result shape, with the assemblies BurrTools saved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Its name, if it has one.
    pub name: Option<String>,
    /// The parts, in file order; each copy is one piece.
    pub parts: Vec<Part>,
    /// Index of the result shape.
    pub result: usize,
    /// Saved assemblies: one entry per piece copy (in part order), `None` when not placed.
    pub assemblies: Vec<Vec<Option<Placement>>>,
}

/// A whole file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct XmPuzzle {
    /// All shapes.
    pub shapes: Vec<Shape>,
    /// All problems.
    pub problems: Vec<Problem>,
    /// The free-text comment.
    pub comment: Option<String>,
}

/// Why a file cannot be read or converted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum XmError {
    /// Not gzip, not XML, or not the structure BurrTools writes.
    #[error("not a readable .xmpuzzle file: {0}")]
    Malformed(String),
    /// A feature that has no equivalent here.
    #[error("cannot be represented: {0}")]
    Unsupported(String),
    /// The problem asked for does not exist.
    #[error("problem {asked} does not exist (the file has {count})")]
    NoSuchProblem {
        /// 1-based.
        asked: usize,
        /// Problems in the file.
        count: usize,
    },
}
