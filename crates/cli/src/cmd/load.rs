//! Reading a puzzle whatever its file: the authors' `.puz`/`.vol`, or a BurrTools `.xmpuzzle`
//! (one of its problems, placed by its saved assembly or, without one, by the first assembly
//! the assembler finds).

use std::path::Path;

use interlock_assembler::{AssembleOptions, AssemblyProblem, assemble};
use interlock_model::{Dims, FileErrorKind, Puzzle, read_puzzle};
use interlock_xmpuzzle::{CellState, XmPuzzle, read_xmpuzzle};

/// Whether `path` names a BurrTools file.
pub fn is_xmpuzzle(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("xmpuzzle"))
}

/// Reads `path`; `problem` (1-based) picks the problem of an `.xmpuzzle`. The message of an
/// error names the file.
pub fn load_puzzle(path: &Path, problem: usize) -> Result<Puzzle, String> {
    if !is_xmpuzzle(path) {
        return read_puzzle(path).map_err(|e| match &e.kind {
            FileErrorKind::Io(io) => format!("{}: cannot read: {io}", path.display()),
            _ => e.to_string(),
        });
    }
    let (xm, index) = read_problem(path, problem)?;
    xmpuzzle_to_puzzle(&xm, index).map_err(|e| format!("{}: {e}", path.display()))
}

/// The `.xmpuzzle` at `path` and the 0-based index of its 1-based `problem`, checked.
pub fn read_problem(path: &Path, problem: usize) -> Result<(XmPuzzle, usize), String> {
    let shown = path.display();
    let bytes = std::fs::read(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    let xm = read_xmpuzzle(&bytes).map_err(|e| format!("{shown}: {e}"))?;
    let index = problem.checked_sub(1).ok_or_else(|| format!("{shown}: problems are numbered from 1"))?;
    xm.problem(index).map_err(|e| format!("{shown}: {e}"))?;
    Ok((xm, index))
}

/// Problem `index` (0-based) of `xm` as BurrTools states it: its pieces into the result shape,
/// variable cells optional.
pub fn assembly_problem(xm: &XmPuzzle, index: usize) -> Result<AssemblyProblem, String> {
    let problem = xm.problem(index).map_err(|e| e.to_string())?;
    let result = &xm.shapes[problem.result];
    Ok(AssemblyProblem {
        dims: result.dims,
        required: result.cells_in(CellState::Filled),
        optional: result.cells_in(CellState::Variable),
        pieces: xm.pieces(problem).map_err(|e| e.to_string())?,
    })
}

/// Problem `index` (0-based) of `xm` as a puzzle.
pub fn xmpuzzle_to_puzzle(xm: &XmPuzzle, index: usize) -> Result<Puzzle, String> {
    let problem = xm.problem(index).map_err(|e| e.to_string())?;
    if !problem.assemblies.is_empty() {
        return xm.to_puzzle(index, None).map_err(|e| e.to_string());
    }
    if problem.parts.iter().any(|p| p.min != p.max) {
        return Err(format!(
            "problem {} has piece ranges (min < max) and no saved assembly; solve it in BurrTools first",
            index + 1
        ));
    }
    let assembly_problem = assembly_problem(xm, index)?;
    let found = assemble(&assembly_problem, &AssembleOptions { max: Some(1), ..AssembleOptions::default() })
        .map_err(|e| format!("problem {}: {e}", index + 1))?;
    let first = found
        .assemblies
        .first()
        .ok_or_else(|| format!("problem {}: the pieces do not assemble into the result shape", index + 1))?;
    let [w, h, d] = assembly_problem.dims;
    Puzzle::new(Dims::new(w, h, d), xm.voxel_size().unwrap_or([1.0; 3]), first.labels.clone())
        .map_err(|e| format!("problem {}: {e}", index + 1))
}
