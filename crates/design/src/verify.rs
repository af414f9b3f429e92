//! The checks every designed puzzle must pass, done from scratch on the result (never from the
//! designer's own bookkeeping): same filled cells as the shape, exactly K pieces, each
//! 6-connected, interlocking (§2.10), fully disassemblable, level at least L.

use interlock_model::Puzzle;
use interlock_solver::{Analysis, Completion, Solver, SolverOptions};

/// What a designed puzzle was checked to be.
#[derive(Clone, Debug)]
pub struct Verified {
    /// Its level.
    pub level: usize,
    /// The solver's full analysis it was checked with (graphs, plan), for writing outputs.
    pub analysis: Analysis,
}

/// Checks `puzzle` against `shape`, `pieces` and `target_level`; the error says which check
/// failed.
pub fn verify_design(shape: &Puzzle, puzzle: &Puzzle, pieces: usize, target_level: usize) -> Result<Verified, String> {
    if puzzle.dims() != shape.dims() {
        return Err(format!("dims {:?} differ from the shape's {:?}", puzzle.dims(), shape.dims()));
    }
    if shape.labels().iter().zip(puzzle.labels()).any(|(&a, &b)| (a == 0) != (b == 0)) {
        return Err("the filled cells differ from the shape's".into());
    }
    if puzzle.num_pieces() != pieces {
        return Err(format!("{} pieces instead of {pieces}", puzzle.num_pieces()));
    }
    if let Some(&p) = puzzle.disconnected_pieces().first() {
        return Err(format!("piece {} is not 6-connected", p + 1));
    }
    let mut solver = Solver::new(puzzle, SolverOptions::default()).map_err(|e| e.to_string())?;
    if !solver.lock_state().is_interlocking() {
        return Err(format!("the assembled puzzle does not interlock ({:?})", solver.lock_state()));
    }
    let analysis = solver.analyze().map_err(|e| e.to_string())?;
    let level = analysis.level.ok_or("no group can ever be removed")?;
    match analysis.disassembly.as_ref().map(|d| &d.completion) {
        Some(Completion::Complete) => {}
        other => return Err(format!("not fully disassemblable: {other:?}")),
    }
    if level < target_level {
        return Err(format!("level {level} is below the target {target_level}"));
    }
    Ok(Verified { level, analysis })
}
