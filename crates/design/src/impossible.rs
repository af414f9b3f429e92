//! Proofs that no valid puzzle can be cut from a shape, so that a request that cannot succeed
//! is refused with the reason instead of searching until its time limit (issue 29: a shape on
//! which no valid K-piece puzzle exists is reported as such, proved, not timed out).
//!
//! **Every first move is a removal on an orthogonally convex shape.** Say every line parallel to
//! an axis meets the shape in at most one run of cells. Let a group G take one step along a
//! direction d in the assembled state: each voxel v of G has v + d empty or in G. Follow v's line
//! along d: the cells of the run after v are all in G (each step lands in G or leaves the run),
//! and past the run the line is empty (one run). So nothing ever blocks G along d: its first
//! move already takes it out, no puzzle cut from the shape is interlocking (level 1 at most),
//! and the designer, which accepts only interlocking puzzles, cannot succeed with any K or L.
//! Boxes, plates, bars, L and T shapes are such; a hole, a notch or a tunnel breaks it. (A
//! shape with a voxel enclosed on all six sides is designed with that voxel emptied first, as
//! the paper's E1 models are, and the emptied shape is no longer convex.)

use interlock_model::{Dims, Direction, Puzzle};

/// Why no valid puzzle can be cut from a shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Impossible {
    /// Every line parallel to an axis meets the shape in one run: whatever the pieces, a group
    /// that can move can slide straight out (see the module's proof).
    OrthogonallyConvex,
}

impl std::fmt::Display for Impossible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Impossible::OrthogonallyConvex => write!(
                f,
                "every line along x, y or z meets the shape in one run, so any group that can move slides straight out: no piece can lock another"
            ),
        }
    }
}

/// The proof that no interlocking puzzle can be cut from the filled cells of `shape`, if one of
/// this module's applies.
pub fn no_puzzle_possible(shape: &Puzzle) -> Option<Impossible> {
    is_orthogonally_convex(shape).then_some(Impossible::OrthogonallyConvex)
}

/// Whether every line of cells parallel to an axis meets the filled cells in at most one run:
/// no line has two cells that start a run (filled, with the cell before them along the axis
/// empty or outside the grid).
fn is_orthogonally_convex(shape: &Puzzle) -> bool {
    let dims = shape.dims();
    let labels = shape.labels();
    let filled = |c| dims.index(c).is_some_and(|i| labels[i] != 0);
    let mut lines = std::collections::HashSet::new();
    (0..labels.len()).filter(|&i| labels[i] != 0).all(|i| {
        let c = dims.cell(i);
        Direction::ALL.iter().step_by(2).all(|&back| {
            // A line is its axis and the cell's other two coordinates.
            let mut line = c;
            line[back.axis().index()] = -1 - back.axis().index() as i32;
            filled(Dims::step(c, back)) || lines.insert(line)
        })
    })
}
