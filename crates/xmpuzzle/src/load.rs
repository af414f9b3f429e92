//! A puzzle whatever file holds it: the authors' `.puz`/`.vol`, or one problem of a BurrTools
//! `.xmpuzzle`, placed by its saved assembly or, without one, by the first assembly the
//! assembler finds. Shared by every command, the viewer and (later) the studio and Python.

use std::path::{Path, PathBuf};

use interlock_assembler::{AssembleError, AssembleOptions, AssemblyProblem, Colours, assemble};
use interlock_model::{Dims, FileError, FileErrorKind, ParseError, Puzzle, read_puzzle};

use crate::{CellState, Part, XmError, XmPuzzle, read_xmpuzzle};

/// Why a puzzle file could not be loaded; every message starts with the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// An authors' `.puz`/`.vol` that cannot be read or parsed.
    #[error("{}", puz_message(.0))]
    Puz(FileError),
    /// A BurrTools file that cannot be read from disk.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A BurrTools file that is not valid, or a problem that cannot become a puzzle.
    #[error("{}: {source}", path.display())]
    Xm {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        source: XmError,
    },
    /// `problem` 0 was asked for.
    #[error("{}: problems are numbered from 1", path.display())]
    ProblemZero {
        /// The file.
        path: PathBuf,
    },
    /// A problem with piece ranges and no saved assembly: which pieces to use is not decided.
    #[error(
        "{}: problem {problem} has piece ranges (min < max) and no saved assembly; solve it in BurrTools first",
        path.display()
    )]
    Ranges {
        /// The file.
        path: PathBuf,
        /// 1-based.
        problem: usize,
    },
    /// The assembler could not look for an assembly.
    #[error("{}: problem {problem}: {source}", path.display())]
    Assemble {
        /// The file.
        path: PathBuf,
        /// 1-based.
        problem: usize,
        /// Why.
        source: AssembleError,
    },
    /// The pieces do not go into the result shape at all.
    #[error("{}: problem {problem}: the pieces do not assemble into the result shape", path.display())]
    NoAssembly {
        /// The file.
        path: PathBuf,
        /// 1-based.
        problem: usize,
    },
    /// The assembly found is not a valid puzzle.
    #[error("{}: problem {problem}: {source}", path.display())]
    Puzzle {
        /// The file.
        path: PathBuf,
        /// 1-based.
        problem: usize,
        /// Why.
        source: ParseError,
    },
}

fn puz_message(e: &FileError) -> String {
    match &e.kind {
        FileErrorKind::Io(io) => format!("{}: cannot read: {io}", e.path.display()),
        _ => e.to_string(),
    }
}

/// Whether `path` names a BurrTools file.
pub fn is_xmpuzzle(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("xmpuzzle"))
}

/// [`load_puzzle`], with the BurrTools piece group of every piece of the puzzle (in label
/// order; 0 for none; empty for a `.puz`, which has no groups), for the solver's `SolverOptions::groups`.
///
/// # Errors
/// As [`load_puzzle`].
pub fn load_puzzle_with_groups(path: &Path, problem: usize) -> Result<(Puzzle, Vec<u32>), LoadError> {
    if !is_xmpuzzle(path) {
        return Ok((read_puzzle(path).map_err(LoadError::Puz)?, Vec::new()));
    }
    let (xm, index) = read_problem(path, problem)?;
    let puzzle = xm.problem_as_puzzle(index, path)?;
    let p = &xm.problems[index];
    let groups: Vec<u32> = p.parts.iter().flat_map(Part::copy_groups).collect();
    // A saved assembly leaves its unplaced copies out of the puzzle's labels.
    let groups = match p.assemblies.first() {
        Some(a) => groups.into_iter().zip(a).filter(|(_, at)| at.is_some()).map(|(g, _)| g).collect(),
        None => groups,
    };
    Ok((puzzle, groups))
}

/// Reads `path`; `problem` (1-based) picks the problem of an `.xmpuzzle`.
///
/// # Errors
/// [`LoadError`], its message naming the file.
pub fn load_puzzle(path: &Path, problem: usize) -> Result<Puzzle, LoadError> {
    load_puzzle_with_groups(path, problem).map(|(puzzle, _)| puzzle)
}

/// The `.xmpuzzle` at `path` and the 0-based index of its 1-based `problem`, checked.
///
/// # Errors
/// [`LoadError::Read`], [`LoadError::Xm`], [`LoadError::ProblemZero`].
pub fn read_problem(path: &Path, problem: usize) -> Result<(XmPuzzle, usize), LoadError> {
    let xm_error = |source| LoadError::Xm { path: path.to_path_buf(), source };
    // A plain file holds at most the XML the reader takes; a compressed one less.
    let bytes = interlock_model::bounded::read_file_within(path, crate::read::MAX_XML_BYTES)
        .map_err(|source| LoadError::Read { path: path.to_path_buf(), source })?;
    let xm = read_xmpuzzle(&bytes).map_err(xm_error)?;
    let index = problem.checked_sub(1).ok_or_else(|| LoadError::ProblemZero { path: path.to_path_buf() })?;
    xm.problem(index).map_err(xm_error)?;
    Ok((xm, index))
}

impl XmPuzzle {
    /// Problem `index` (0-based) as BurrTools states it: its pieces into the result shape,
    /// variable cells optional.
    ///
    /// # Errors
    /// [`XmError`] for a missing problem or pieces with variable cells.
    pub fn assembly_problem(&self, index: usize) -> Result<AssemblyProblem, XmError> {
        let problem = self.problem(index)?;
        let result = &self.shapes[problem.result];
        Ok(AssemblyProblem {
            dims: result.dims,
            required: result.cells_in(CellState::Filled),
            optional: result.cells_in(CellState::Variable),
            pieces: self.pieces(problem)?,
            // The copies of a shape beyond its fewest may stay out (BurrTools' ranges).
            skippable: problem.parts.iter().flat_map(|p| (0..p.max).map(move |i| i >= p.min)).collect(),
            groups: problem.parts.iter().flat_map(Part::copy_groups).collect(),
            colours: self.colours(problem),
            // Copies of one entry are interchangeable; entries are different pieces (BurrTools).
            shape_entries: problem.parts.iter().flat_map(|p| std::iter::repeat_n(p.shape as u32, p.max)).collect(),
            max_holes: problem.max_holes,
        })
    }

    /// The colours of problem `problem`'s pieces (per copy, in part order) and result, with
    /// its colour constraints; `None` when no cell of them has a custom colour.
    fn colours(&self, problem: &crate::Problem) -> Option<Colours> {
        let result = &self.shapes[problem.result];
        let used = std::iter::once(result).chain(problem.parts.iter().map(|p| &self.shapes[p.shape]));
        if used.clone().all(|s| s.colours.iter().all(|&c| c == 0)) {
            return None;
        }
        Some(Colours {
            pieces: problem
                .parts
                .iter()
                .flat_map(|p| std::iter::repeat_n(self.shapes[p.shape].colours_in(CellState::Filled), p.max))
                .collect(),
            required: result.colours_in(CellState::Filled),
            optional: result.colours_in(CellState::Variable),
            allowed: problem.colour_pairs.clone(),
        })
    }

    /// Problem `index` (0-based) as a puzzle: by its saved assembly, or the first one the
    /// assembler finds. `path` names the file in errors.
    ///
    /// # Errors
    /// [`LoadError`].
    pub fn problem_as_puzzle(&self, index: usize, path: &Path) -> Result<Puzzle, LoadError> {
        let at = |source| LoadError::Xm { path: path.to_path_buf(), source };
        let problem = self.problem(index).map_err(at)?;
        if !problem.assemblies.is_empty() {
            return self.to_puzzle(index, None).map_err(at);
        }
        let number = index + 1;
        if problem.parts.iter().any(|p| p.min != p.max) {
            return Err(LoadError::Ranges { path: path.to_path_buf(), problem: number });
        }
        let assembly_problem = self.assembly_problem(index).map_err(at)?;
        let found = assemble(&assembly_problem, &AssembleOptions { max: Some(1), ..AssembleOptions::default() })
            .map_err(|source| LoadError::Assemble { path: path.to_path_buf(), problem: number, source })?;
        let first = found
            .assemblies
            .first()
            .ok_or_else(|| LoadError::NoAssembly { path: path.to_path_buf(), problem: number })?;
        let [w, h, d] = assembly_problem.dims;
        Puzzle::new(Dims::new(w, h, d), self.voxel_size().unwrap_or([1.0; 3]), first.labels.clone())
            .map_err(|source| LoadError::Puzzle { path: path.to_path_buf(), problem: number, source })
    }
}
