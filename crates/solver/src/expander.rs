//! One configuration's moves, for searches that keep their own visited set: the distributed
//! breadth-first search (`interlock-cluster`) partitions configurations over many workers, and
//! each worker expands its share with an [`Expander`], exactly as the kernel search here does
//! (the same moves in the same order, the same partial list at a removal-capable node).

use interlock_model::Puzzle;

use crate::SolveError;
use crate::expand::{Workspace, expand};
use crate::movement_cache::MovementCache;
use crate::shapes::PieceShapes;

/// Expands configurations of all pieces of one puzzle.
pub struct Expander {
    pieces: Vec<u8>,
    cache: MovementCache,
    ws: Workspace,
    neighbour: Vec<[i16; 3]>,
}

impl Expander {
    /// An expander for `puzzle`.
    ///
    /// # Errors
    /// As [`crate::Solver::new`].
    pub fn new(puzzle: &Puzzle) -> Result<Expander, SolveError> {
        crate::check_limits(puzzle)?;
        let n = puzzle.num_pieces();
        Ok(Expander {
            pieces: (0..n as u8).collect(),
            cache: MovementCache::new(PieceShapes::new(puzzle)),
            ws: Workspace::default(),
            neighbour: vec![[0; 3]; n],
        })
    }

    /// K.
    pub fn num_pieces(&self) -> usize {
        self.pieces.len()
    }

    /// The neighbours of `config` (each piece's offset from the assembled state), appended to
    /// `out` one after the other (K offsets each), in move order; whether a group can be
    /// removed from it, in which case the list holds only the moves found before that group,
    /// as the kernel graph records them.
    pub fn expand(&mut self, config: &[[i16; 3]], out: &mut Vec<[i16; 3]>) -> bool {
        self.ws.prepare(&mut self.cache, &self.pieces, config);
        let removal = expand(&mut self.ws, self.pieces.len());
        for m in &self.ws.moves {
            m.apply(config, &mut self.neighbour);
            out.extend_from_slice(&self.neighbour);
        }
        removal.is_some()
    }
}
