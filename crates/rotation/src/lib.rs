//! Rotation moves: the level of a voxel puzzle when a group may also be turned a quarter turn
//! out of its place, as a printed puzzle (with its gap and bevels) can be
//! (docs/notes/rotation.md).
//!
//! The paper and every tool in the field analyse translations only. A printed piece that cannot
//! slide out may still hinge out of a notch about one of its edges. [`level_with_rotations`]
//! searches slides and quarter turns ([`Turn`]) breadth-first; a turn is a move only when the
//! turned cells land on free cells and, at every angle from 0 to 90°, the group's printed parts
//! ([`printed_parts`]: cells less the gap, chamfered by the bevel) meet no other piece's, which
//! [`sweep`] decides exactly up to 2·10⁻⁹ voxels (never by sampling angles).
//!
//! ```
//! use interlock_model::parse_puzzle;
//! use interlock_rotation::{RotationOptions, level_with_rotations};
//! // Two bars side by side: piece 1 slides out along ±z in one move, with or without turns.
//! let puzzle = parse_puzzle(b"2 2 1 1 1 1  1 1 2 2").unwrap();
//! let r = level_with_rotations(&puzzle, &RotationOptions::default()).unwrap();
//! assert_eq!(r.level, Some(1));
//! ```
//!
//! Out of scope: a partial turn followed by a slide, and motions that use the clearance's play.

mod pose;
mod printed;
mod search;
mod sweep;

pub use pose::{Pose, Turn};
pub use printed::{Part, printed_parts};
pub use search::{MAX_ROTATION_PIECES, RotationLevel, RotationOptions, Step, level_with_rotations};
pub use sweep::{EPS, Frame, MAX_STEPS, Verdict, sweep};

/// Why a rotation analysis gave no level.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RotationError {
    /// Groups are bit masks.
    #[error("{0} pieces: the rotation analysis takes at most {MAX_ROTATION_PIECES}")]
    TooManyPieces(usize),
    /// The configuration budget was reached.
    #[error("the search with turns passed its budget of {budget} configurations (raise --max-configs)")]
    TooLarge {
        /// Configurations created.
        configurations: usize,
        /// The budget.
        budget: usize,
    },
    /// The deadline passed.
    #[error("stopped at the time limit after {configurations} configurations")]
    Stopped {
        /// Configurations created.
        configurations: usize,
    },
    /// Turns map the grid to itself only with cubic voxels.
    #[error("voxels of {0:?}: turns need cubic voxels")]
    NotCubic([f64; 3]),
    /// A gap or bevel the pieces cannot have.
    #[error("{0}")]
    BadPrint(String),
}
