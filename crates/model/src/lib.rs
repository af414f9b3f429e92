//! What an interlocking voxel puzzle is.
//!
//! A [`Puzzle`] is a `W × H × D` grid ([`Dims`]) whose cells are empty or carry one of K piece
//! labels; it is built only through [`Puzzle::new`], which checks the labels, so the solver and
//! the designer can trust it. [`Direction`] and [`Axis`] name the six sliding directions in the
//! order the authors' solver tries them. [`read_puzzle`] / [`puzzle_to_string`] read and write
//! the authors' `.vol`/`.puz` files byte for byte (docs/notes/formats.md §1).
//!
//! ```
//! use interlock_model::{parse_puzzle, puzzle_to_string};
//! let text = "3 1 1\n0.500000 0.500000 0.500000\n1 1 2 ";
//! let puzzle = parse_puzzle(text.as_bytes()).unwrap();
//! assert_eq!(puzzle.num_pieces(), 2);
//! assert_eq!(puzzle.piece_sizes(), vec![2, 1]);
//! assert_eq!(puzzle_to_string(&puzzle), text);
//! ```
//!
//! This crate depends on no other Interlock crate.

pub mod bounded;
mod contact;
mod direction;
mod error;
mod folder;
mod grid;
mod puzzle;
mod rotation;
mod symmetry;
mod vol;

pub use contact::group_is_connected;
pub use direction::{Axis, Direction, DirectionSet};
pub use error::{FileError, FileErrorKind, ParseError};
pub use folder::{FolderError, puzzle_in};
pub use grid::{Cell, Dims, MAX_SOLVER_DIM};
pub use puzzle::{MAX_PIECES, Puzzle, VOXEL_SIZE_RANGE};
pub use rotation::{ROTATIONS, rotate};
pub use symmetry::Symmetry;
pub use vol::{
    LabelLayout, MAX_CELLS, MAX_DIM, MAX_PUZZLE_BYTES, parse_puzzle, puzzle_to_string, read_puzzle, read_volume,
};
