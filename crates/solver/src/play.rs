//! One move asked for by a person (the viewer's play mode), checked with exactly the rules the
//! searches use, so that a game and the level agree: a group of pieces not containing the last
//! (pinned) one, connected by face contact, slides k ≥ 1 cells along an axis without meeting
//! another piece; a group that meets nothing along the way leaves for good. A group that
//! contains the last piece is the same move as the other pieces sliding the opposite way, and is
//! checked (and returned) as that.

use interlock_model::{Direction, DirectionSet};

use crate::Solver;
use crate::shapes::FREE;

/// What a legal move did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MoveOutcome {
    /// The new configuration (the last piece stays at offset 0).
    Moved(Vec<[i16; 3]>),
    /// The group can leave along this direction: the first subassembly is out.
    Removed {
        /// The pieces that leave (never containing the last piece), ascending.
        pieces: Vec<usize>,
        /// Every direction along which they could leave.
        directions: DirectionSet,
    },
}

/// Why a move is illegal, in words a player understands.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum IllegalMove {
    /// The configuration does not list one offset per piece.
    #[error("the configuration lists {got} offsets for {expected} pieces")]
    WrongLength {
        /// Offsets given.
        got: usize,
        /// Pieces of the puzzle.
        expected: usize,
    },
    /// The last piece must stay at offset 0.
    #[error("the last piece is the reference and stays at offset (0, 0, 0)")]
    MovedReference,
    /// Two pieces share a cell.
    #[error("pieces {0} and {1} overlap in this configuration")]
    Overlap(usize, usize),
    /// A piece index out of range: the index asked for (0-based) and the number of pieces. The
    /// message numbers from 1, widened so that the largest index does not wrap around to 0.
    #[error("there is no piece {asked} (pieces are numbered from 1 to {pieces})", asked = *.0 as u128 + 1, pieces = .1)]
    NoSuchPiece(usize, usize),
    /// No piece, or every piece, chosen.
    #[error("choose some of the pieces, not none or all of them")]
    BadGroup,
    /// Distance 0 or absurdly large.
    #[error("the distance must be between 1 and {MAX_DISTANCE} cells")]
    BadDistance,
    /// The group is not connected by face contact.
    #[error("pieces {0:?} do not hold together by face contact; move connected groups one at a time")]
    NotConnected(Vec<usize>),
    /// Something is in the way.
    #[error("blocked: the pieces can slide only {free} cell(s) {direction}")]
    Blocked {
        /// Free steps before the first collision.
        free: u16,
        /// The direction asked for.
        direction: Direction,
    },
}

/// Longest single slide accepted (offsets are 16-bit).
pub const MAX_DISTANCE: u32 = 1000;

impl Solver {
    /// Checks the move of `group` (0-based piece indices) by `distance` cells along
    /// `direction` from the configuration `offsets` (one per piece, the last at 0), and returns
    /// what it does. Piece numbers in the messages are 1-based, as in the files.
    ///
    /// # Errors
    /// [`IllegalMove`] for anything the searches would not do.
    pub fn try_move(
        &mut self,
        offsets: &[[i16; 3]],
        group: &[usize],
        direction: Direction,
        distance: u32,
    ) -> Result<MoveOutcome, IllegalMove> {
        let n = self.num_pieces;
        if offsets.len() != n {
            return Err(IllegalMove::WrongLength { got: offsets.len(), expected: n });
        }
        if offsets[n - 1] != [0; 3] {
            return Err(IllegalMove::MovedReference);
        }
        if let Some(&p) = group.iter().find(|&&p| p >= n) {
            return Err(IllegalMove::NoSuchPiece(p, n));
        }
        if distance == 0 || distance > MAX_DISTANCE {
            return Err(IllegalMove::BadDistance);
        }
        if offsets.iter().any(|o| o.iter().any(|&c| c.unsigned_abs() as u32 + MAX_DISTANCE > i16::MAX as u32)) {
            return Err(IllegalMove::BadDistance);
        }
        let all = (1u32 << n) - 1;
        let mut mask = group.iter().fold(0u32, |m, &p| m | 1 << p);
        if mask == 0 || mask == all {
            return Err(IllegalMove::BadGroup);
        }
        let asked = direction;
        let mut direction = direction;
        if mask & 1 << (n - 1) != 0 {
            mask = !mask & all;
            direction = direction.opposite();
        }
        for i in 0..n {
            for j in i + 1..n {
                let rel = [0, 1, 2].map(|a| i32::from(offsets[j][a]) - i32::from(offsets[i][a]));
                if self.cache.shapes().overlap(i, j, rel) {
                    return Err(IllegalMove::Overlap(i + 1, j + 1));
                }
            }
        }
        let pieces: Vec<u8> = (0..n as u8).collect();
        self.ws.prepare(&mut self.cache, &pieces, offsets);
        let members: Vec<usize> = (0..n).filter(|&p| mask & 1 << p != 0).collect();
        if !self.ws.is_connected(mask) {
            return Err(IllegalMove::NotConnected(members.iter().map(|p| p + 1).collect()));
        }
        let free = |d: Direction| {
            if self.ws.movable_directions(mask).contains(d) { self.ws.free_distance(mask, n, d.index()) } else { 0 }
        };
        let here = free(direction);
        if here == FREE {
            let directions =
                DirectionSet(Direction::ALL.iter().filter(|&&d| free(d) == FREE).fold(0, |s, d| s | 1 << d.index()));
            return Ok(MoveOutcome::Removed { pieces: members, directions });
        }
        if u32::from(here) < distance {
            return Err(IllegalMove::Blocked { free: here, direction: asked });
        }
        let u = direction.unit();
        let mut next = offsets.to_vec();
        for &p in &members {
            for a in 0..3 {
                next[p][a] += (u[a] * distance as i32) as i16;
            }
        }
        Ok(MoveOutcome::Moved(next))
    }
}
