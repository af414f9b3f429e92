//! Why the solver could not finish.

/// A puzzle the solver cannot analyse, or a search that went over its budget.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SolveError {
    /// More configurations than the budget allows ([`crate::SolverOptions::max_configs`]); raise
    /// it or simplify the puzzle.
    #[error("disassembly graph too large: {explored} configurations explored, budget {budget}")]
    GraphTooLarge {
        /// Configurations created before giving up.
        explored: usize,
        /// The budget.
        budget: usize,
    },
    /// The deadline came first.
    #[error("stopped at the time limit after {:.1} s and {explored} configurations", *.millis as f64 / 1000.0)]
    TimeLimit {
        /// Configurations created before stopping.
        explored: usize,
        /// Milliseconds spent.
        millis: u64,
    },
    /// The cancel flag was raised ([`crate::SolverOptions::cancel`]).
    #[error("cancelled after {explored} configurations")]
    Cancelled {
        /// Configurations created before stopping.
        explored: usize,
    },
    /// Group enumeration is exponential in the number of pieces.
    #[error("{count} pieces: the solver handles at most {max}")]
    TooManyPieces {
        /// Pieces in the puzzle.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A grid dimension exceeds what the solver's line masks hold.
    #[error("dims {dims:?}: the solver handles at most {max} cells per axis")]
    GridTooLarge {
        /// The puzzle's dims.
        dims: [usize; 3],
        /// The limit.
        max: usize,
    },
}
