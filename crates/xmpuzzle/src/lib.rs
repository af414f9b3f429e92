//! BurrTools' `.xmpuzzle` files (docs/notes/formats.md §4): gzip-compressed (or plain) XML holding voxel
//! shapes, problems (which shapes, how many, into which result) and saved assemblies.
//!
//! [`read_xmpuzzle`] takes what BurrTools writes for cube grids: several problems, variable
//! (`+`) cells, colours and colour constraints, hotspots, piece counts, saved solutions; other grids and piece
//! ranges without a saved assembly are refused with a reason. [`XmPuzzle::from_puzzle`] and
//! [`XmPuzzle::to_puzzle`] convert to and from the authors' `.puz`: one shape per distinct
//! solid with a count for identical pieces (so BurrTools takes them as interchangeable), the
//! whole as the result, one problem and its assembly; the voxel size, which BurrTools has no
//! field for, and each placement's `.puz` label ride in the comment so that a round trip gives
//! the identical file.

mod convert;
mod load;
mod read;
mod write;

pub use load::{LoadError, is_xmpuzzle, load_puzzle, load_puzzle_with_groups, read_problem};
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
    /// Per cell, its custom colour (1..=63; 0 the default colour, which matches anything);
    /// empty when no cell has one.
    pub colours: Vec<u8>,
}

impl Shape {
    /// The colour of cell `i` (0: the default colour).
    pub fn colour(&self, i: usize) -> u8 {
        self.colours.get(i).copied().unwrap_or(0)
    }

    /// The colours of the cells in `state`, in file order (as [`Shape::cells_in`]).
    pub fn colours_in(&self, state: CellState) -> Vec<u8> {
        (0..self.cells.len()).filter(|&i| self.cells[i] == state).map(|i| self.colour(i)).collect()
    }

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
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// Index into [`XmPuzzle::shapes`].
    pub shape: usize,
    /// Fewest copies.
    pub min: usize,
    /// Most copies.
    pub max: usize,
    /// Piece groups of the copies, as (group, copies) in order: a `group` attribute puts every
    /// copy in it, nested `<group group="g" count="c"/>` elements c copies each; copies not
    /// named are in no group (BurrTools' group 0).
    pub groups: Vec<(u32, usize)>,
}

impl Part {
    /// The group of each of the `max` copies (0: none).
    pub fn copy_groups(&self) -> Vec<u32> {
        let mut out: Vec<u32> = self.groups.iter().flat_map(|&(g, n)| std::iter::repeat_n(g, n)).collect();
        out.resize(self.max, 0);
        out
    }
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
    /// Colour constraints (`<bitmap>`): a piece voxel of custom colour p may fill a result
    /// voxel of custom colour r when (p, r) is listed; the default colour always matches.
    pub colour_pairs: Vec<(u8, u8)>,
    /// BurrTools' `maxHoles`: at most this many variable cells of the result stay empty.
    pub max_holes: Option<usize>,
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

/// A place in the XML text of a file (after unpacking), 1-based as editors count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line.
    pub line: usize,
    /// Column, in characters.
    pub column: usize,
}

impl Location {
    /// The location of byte `offset` of `text` (the end when past it).
    pub fn of(text: &str, offset: usize) -> Location {
        let mut end = offset.min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let before = &text[..end];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Location { line: before.matches('\n').count() + 1, column: before[line_start..].chars().count() + 1 }
    }
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

impl XmError {
    /// A [`XmError::Malformed`] without a location.
    pub fn malformed(message: impl Into<String>) -> XmError {
        XmError::Malformed { message: message.into(), at: None }
    }

    /// This error, placed at `at` unless it already has a place.
    pub fn located(self, at: Location) -> XmError {
        match self {
            XmError::Malformed { message, at: None } => XmError::Malformed { message, at: Some(at) },
            other => other,
        }
    }
}

/// Why a file cannot be read or converted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum XmError {
    /// Not gzip, not XML, or not the structure BurrTools writes.
    #[error("not a readable .xmpuzzle file: {}{message}", at.map_or(String::new(), |a| format!("{a}: ")))]
    Malformed {
        /// What is wrong.
        message: String,
        /// Where in the XML, when the problem is in one element.
        at: Option<Location>,
    },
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
