//! Why a design cannot start.

/// Bad input to [`crate::design`] or [`crate::modify`]; each says what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// Fewer than two pieces were asked for.
    #[error("{0} piece(s) asked for: a puzzle needs at least 2 pieces")]
    TooFewPieces(usize),
    /// More pieces than the shape can hold with at least two voxels each.
    #[error(
        "{pieces} pieces asked for: the shape has {voxels} voxels, enough for at most {max} pieces of 2 or more voxels"
    )]
    TooManyPieces {
        /// Asked for.
        pieces: usize,
        /// Filled voxels of the shape.
        voxels: usize,
        /// The most that fits.
        max: usize,
    },
    /// The target level is below 1.
    #[error("target level {0}: the level of difficulty is at least 1")]
    BadLevel(usize),
    /// A graph goal without a target level (a hunt).
    #[error("a graph goal keeps the level at least the target: give a target level, not max")]
    GraphWithoutLevel,
    /// A bound on the kernel graph's nodes without a graph goal.
    #[error("a bound on the kernel graph's nodes needs a graph goal (big or small)")]
    NodesWithoutGraph,
    /// The filled voxels are not one 6-connected shape.
    #[error("the shape is not 6-connected ({components} parts); pieces cut from it could not hold together")]
    ShapeNotConnected {
        /// Number of 6-connected parts.
        components: usize,
    },
    /// No key piece can move in the assembled shape: it has no hole or concavity to slide into,
    /// and no voxel is enclosed on all six sides that could be emptied for one (a solid box
    /// cannot interlock; the paper's cubes carry one empty voxel, "E1").
    #[error(
        "the shape has no hole or concavity for a key piece to slide into, and no voxel enclosed on all six sides to empty for one; make it thicker or cut a notch"
    )]
    NoRoomForKey,
    /// Proved: no interlocking puzzle can be cut from the shape, whatever K and L
    /// ([`crate::no_puzzle_possible`]).
    #[error("no interlocking puzzle can be cut from this shape: {0}; give it a hole, a notch or a tunnel")]
    Impossible(crate::Impossible),
    /// The puzzle to modify is not a valid starting point.
    #[error("the puzzle to modify is not valid: {0}")]
    InvalidStart(crate::VerifyError),
    /// The puzzle to modify has a graph over the search budget.
    #[error("the puzzle to modify has a disassembly graph over the budget of {budget} configurations")]
    StartTooLarge {
        /// The budget, in configurations.
        budget: usize,
    },
    /// The shape is not a valid voxel grid (no filled voxel, say).
    #[error("the shape is not valid: {0}")]
    Shape(interlock_model::ParseError),
    /// The solver cannot handle the puzzle.
    #[error(transparent)]
    Solver(#[from] interlock_solver::SolveError),
}
