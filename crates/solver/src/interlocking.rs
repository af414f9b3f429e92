//! Whether the assembled puzzle interlocks (docs/notes/solver.md §5).
//!
//! The authors' test looks at one-step freedom in the assembled state only: every subset of the
//! pieces without the last one (connected or not) is checked for a direction in which it can
//! take one step. The puzzle interlocks when exactly one single piece (the key) can move, no
//! subset of two or more pieces can, and the key moves along at most two axes-worth of
//! directions (1 or 2 directions, or 3 that include an opposite pair).

use interlock_model::DirectionSet;

use crate::expand::Workspace;

/// The lock state of an assembled puzzle, as the authors name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LockState {
    /// Nothing can move.
    DeadLock,
    /// Exactly one piece (the key) can move, and no group: the puzzle interlocks.
    Interlocking,
    /// A single piece can move, but not in the interlocking way (several movable pieces, a
    /// movable group as well, a key free in too many directions, or only two pieces).
    PieceMove,
    /// Only groups of two or more pieces can move.
    GroupMove,
}

impl std::fmt::Display for LockState {
    /// What the state means, for messages (the authors' names are in `Debug`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LockState::DeadLock => "no piece and no group can move at all",
            LockState::Interlocking => "only the key piece can move",
            LockState::PieceMove => {
                "more than a single key can move (two or more pieces, a group as well, or a key free in too many directions)"
            }
            LockState::GroupMove => "no single piece can move, only groups of pieces",
        })
    }
}

impl LockState {
    /// Its name in reports (`lock_state` of `analyze --json`): `dead_lock`, `interlocking`,
    /// `piece_move`, `group_move`.
    pub fn name(self) -> &'static str {
        match self {
            LockState::DeadLock => "dead_lock",
            LockState::Interlocking => "interlocking",
            LockState::PieceMove => "piece_move",
            LockState::GroupMove => "group_move",
        }
    }

    /// Whether this is [`LockState::Interlocking`].
    pub fn is_interlocking(self) -> bool {
        self == LockState::Interlocking
    }
}

/// The lock state of the configuration prepared in `ws` (the assembled one), `n` pieces.
pub(crate) fn lock_state(ws: &Workspace, n: usize) -> LockState {
    let mut movable_pieces = 0;
    let mut key_directions = DirectionSet::EMPTY;
    let mut movable_group = false;
    for group in 1u32..1 << n.saturating_sub(1) {
        let dirs = ws.movable_directions(group);
        if dirs.is_empty() {
            continue;
        }
        if group.count_ones() == 1 {
            movable_pieces += 1;
            key_directions = dirs;
            if movable_pieces == 2 {
                break;
            }
        } else {
            movable_group = true;
            break;
        }
    }
    match (movable_pieces, movable_group) {
        (0, false) => LockState::DeadLock,
        (0, true) => LockState::GroupMove,
        (1, false) if n >= 3 => {
            let opposite_pair = (0..3).any(|a| key_directions.0 >> (2 * a) & 3 == 3);
            match key_directions.len() {
                1 | 2 => LockState::Interlocking,
                3 if opposite_pair => LockState::Interlocking,
                _ => LockState::PieceMove,
            }
        }
        _ => LockState::PieceMove,
    }
}
