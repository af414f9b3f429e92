//! The page's grids: a shape or a puzzle as dimensions and one label per cell (x fastest, then
//! y, then z; 0 empty), checked against the studio's limits before anything else sees it.

use interlock_model::{Dims, Puzzle};
use serde::Deserialize;

use crate::{Refusal, StudioOptions};

/// A labelled grid as the page sends it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridInput {
    /// Cells along x, y and z.
    pub dims: [usize; 3],
    /// One label per cell, x fastest: 0 empty, `k` piece `k` (a shape uses 1 only).
    pub labels: Vec<u8>,
    /// A name for the downloads.
    #[serde(default)]
    pub name: Option<String>,
}

impl GridInput {
    /// The puzzle, or why not: over the limits, labels that do not fill the grid, no voxels,
    /// a missing piece number.
    pub(crate) fn to_puzzle(&self, options: &StudioOptions) -> Result<Puzzle, Refusal> {
        let [w, h, d] = self.dims;
        let max_dim = interlock_solver::MAX_SOLVER_DIM;
        if [w, h, d].iter().any(|&n| n == 0 || n > max_dim) {
            return Err(Refusal::unprocessable(format!("grid {w}×{h}×{d}: every side must be 1 to {max_dim} cells")));
        }
        check_cells(self.dims, options)?;
        let cells = w * h * d;
        if self.labels.len() != cells {
            return Err(Refusal::bad(format!("{} labels for a {w}×{h}×{d} grid of {cells} cells", self.labels.len())));
        }
        Puzzle::new(Dims::new(w, h, d), [1.0; 3], self.labels.clone())
            .map_err(|e| Refusal::unprocessable(e.to_string()))
    }
}

/// Refuses a grid of more cells than the studio takes (drawn, opened or voxelised alike).
pub(crate) fn check_cells(dims: [usize; 3], options: &StudioOptions) -> Result<(), Refusal> {
    let [w, h, d] = dims;
    let cells = w * h * d;
    if cells > options.max_cells {
        return Err(Refusal::unprocessable(format!(
            "grid {w}×{h}×{d} has {cells} cells; the studio takes at most {}",
            options.max_cells
        )));
    }
    Ok(())
}

/// Why an edited puzzle cannot stand: a piece in several parts (pieces must be one connected
/// part to be made), numbered from 1 as the page shows them.
pub(crate) fn edit_refusal(puzzle: &Puzzle) -> Option<Refusal> {
    let split = puzzle.disconnected_pieces();
    if split.is_empty() {
        return None;
    }
    let names: Vec<String> = split.iter().map(|p| (p + 1).to_string()).collect();
    let noun = if split.len() == 1 { "piece" } else { "pieces" };
    Some(Refusal::unprocessable(format!(
        "{noun} {} would fall into separate parts; every piece must stay one face-connected part",
        names.join(", ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(dims: [usize; 3], labels: Vec<u8>) -> GridInput {
        GridInput { dims, labels, name: None }
    }

    #[test]
    fn grids_over_the_limits_or_malformed_are_refused_with_the_reason() {
        let options = StudioOptions::default();
        let too_big = grid([64, 64, 64], Vec::new()).to_puzzle(&options).expect_err("refused");
        assert_eq!(too_big.status, 422);
        assert!(too_big.message.contains("at most"), "{}", too_big.message);
        let side = grid([65, 1, 1], vec![1; 65]).to_puzzle(&options).expect_err("refused");
        assert!(side.message.contains("1 to 64"), "{}", side.message);
        let short = grid([2, 2, 1], vec![1; 3]).to_puzzle(&options).expect_err("refused");
        assert_eq!(short.status, 400);
        let empty = grid([2, 1, 1], vec![0, 0]).to_puzzle(&options).expect_err("refused");
        assert_eq!(empty.status, 422);
        let gap = grid([2, 1, 1], vec![1, 3]).to_puzzle(&options).expect_err("refused");
        assert!(gap.message.contains('2'), "{}", gap.message);
        assert!(grid([2, 1, 1], vec![1, 2]).to_puzzle(&options).is_ok());
    }

    #[test]
    fn a_piece_in_two_parts_is_refused_and_named() {
        let options = StudioOptions::default();
        let split = grid([3, 1, 1], vec![1, 2, 1]).to_puzzle(&options).expect("valid labels");
        let refusal = edit_refusal(&split).expect("piece 1 is in two parts");
        assert!(refusal.message.contains("piece 1 "), "{}", refusal.message);
        let whole = grid([3, 1, 1], vec![1, 1, 2]).to_puzzle(&options).expect("valid");
        assert_eq!(edit_refusal(&whole), None);
    }
}
