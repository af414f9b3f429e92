//! The checks every designed puzzle must pass, done from scratch on the result (never from the
//! designer's own bookkeeping): same filled cells as the shape, exactly K pieces, each
//! 6-connected, interlocking (docs/notes/solver.md §5), fully disassemblable, level at least L.

use interlock_model::Puzzle;
use interlock_solver::{Analysis, Completion, LockState, Solver, SolverOptions};

/// What a designed puzzle was checked to be.
#[derive(Clone, Debug)]
pub struct Verified {
    /// Its level.
    pub level: usize,
    /// The solver's full analysis it was checked with (graphs, plan), for writing outputs.
    pub analysis: Analysis,
}

/// Which check a designed (or given) puzzle failed, in words a user can act on.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// Its grid is not the shape's.
    #[error("its grid {found} differs from the shape's {shape}")]
    Dims {
        /// The puzzle's grid, `WxHxD`.
        found: String,
        /// The shape's grid.
        shape: String,
    },
    /// It fills other cells than the shape.
    #[error("its filled cells differ from the shape's")]
    Cells,
    /// It has another number of pieces.
    #[error("it has {found} pieces instead of {wanted}")]
    PieceCount {
        /// Pieces it has.
        found: usize,
        /// Pieces asked for.
        wanted: usize,
    },
    /// A piece falls apart.
    #[error("piece {0} is not one 6-connected solid")]
    Disconnected(usize),
    /// The assembled puzzle does not interlock (docs/notes/solver.md §5).
    #[error("the assembled puzzle does not interlock: {0}")]
    NotInterlocking(LockState),
    /// No group can ever be taken out.
    #[error("no piece or group can ever be taken out")]
    NeverOpens,
    /// The pieces cannot all be taken apart (or the search ran out of budget first).
    #[error("it does not come fully apart ({0})")]
    NotDisassemblable(String),
    /// Below the level asked for.
    #[error("its level {level} is below the target {target}")]
    BelowTarget {
        /// Its level.
        level: usize,
        /// The target.
        target: usize,
    },
    /// The solver refused it (too large, too many pieces, over budget).
    #[error(transparent)]
    Solver(#[from] interlock_solver::SolveError),
}

/// Checks `puzzle` against `shape`, `pieces` and `target_level`.
///
/// # Errors
/// The first [`VerifyError`] check it fails.
pub fn verify_design(
    shape: &Puzzle,
    puzzle: &Puzzle,
    pieces: usize,
    target_level: usize,
) -> Result<Verified, VerifyError> {
    let grid = |p: &Puzzle| {
        let d = p.dims();
        format!("{}x{}x{}", d.w, d.h, d.d)
    };
    if puzzle.dims() != shape.dims() {
        return Err(VerifyError::Dims { found: grid(puzzle), shape: grid(shape) });
    }
    if shape.labels().iter().zip(puzzle.labels()).any(|(&a, &b)| (a == 0) != (b == 0)) {
        return Err(VerifyError::Cells);
    }
    if puzzle.num_pieces() != pieces {
        return Err(VerifyError::PieceCount { found: puzzle.num_pieces(), wanted: pieces });
    }
    if let Some(&p) = puzzle.disconnected_pieces().first() {
        return Err(VerifyError::Disconnected(p + 1));
    }
    let mut solver = Solver::new(puzzle, SolverOptions::default())?;
    if !solver.lock_state().is_interlocking() {
        return Err(VerifyError::NotInterlocking(solver.lock_state()));
    }
    let analysis = solver.analyze()?;
    let level = analysis.level.ok_or(VerifyError::NeverOpens)?;
    match analysis.disassembly.as_ref().map(|d| &d.completion) {
        Some(Completion::Complete) => {}
        Some(other) => return Err(VerifyError::NotDisassemblable(other.to_string())),
        None => return Err(VerifyError::NotDisassemblable("no disassembly was searched".into())),
    }
    if level < target_level {
        return Err(VerifyError::BelowTarget { level, target: target_level });
    }
    Ok(Verified { level, analysis })
}
