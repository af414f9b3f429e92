//! Pairwise slide limits, memoised by relative offset (BurrTools' movement cache,
//! docs/notes/solver.md §6).
//!
//! Whether and how far a group can slide depends only on how far each of its pieces can slide
//! relative to each piece outside it, and that depends only on the two pieces and their relative
//! offset. Configurations of one puzzle share most of those pairs, so each pair is computed once
//! from the line masks of [`PieceShapes`] and then looked up in a hash map.

use rustc_hash::FxHashMap;

use crate::shapes::PieceShapes;

/// Memoised slide limits of the pieces of one puzzle.
pub(crate) struct MovementCache {
    shapes: PieceShapes,
    limits: FxHashMap<u64, [u16; 6]>,
}

impl MovementCache {
    pub(crate) fn new(shapes: PieceShapes) -> MovementCache {
        MovementCache { shapes, limits: FxHashMap::default() }
    }

    /// Takes the shapes of `puzzle`, keeping the allocated memory and the limits between pieces
    /// whose cells did not change: a designer's candidate hands one voxel across a boundary, so
    /// the pairs of the other pieces stay valid at every offset.
    pub(crate) fn reset(&mut self, puzzle: &interlock_model::Puzzle) {
        let changed = self.shapes.rebuild(puzzle);
        if changed == 0 {
            return;
        }
        let all = (1u64 << puzzle.num_pieces()) - 1;
        let kept = all & !u64::from(changed);
        if kept == 0 {
            self.limits.clear();
        } else {
            self.limits.retain(|&key, _| (kept >> (key >> 56)) & 1 == 1 && (kept >> (key >> 48 & 0xff)) & 1 == 1);
        }
    }

    /// The piece shapes.
    pub(crate) fn shapes(&self) -> &PieceShapes {
        &self.shapes
    }

    /// How far piece `p` can slide in each direction before meeting piece `q`, where `q`'s
    /// offset minus `p`'s is `rel`.
    #[inline]
    pub(crate) fn limits(&mut self, p: u8, q: u8, rel: [i16; 3]) -> [u16; 6] {
        let key = (p as u64) << 56
            | (q as u64) << 48
            | (rel[0] as u16 as u64) << 32
            | (rel[1] as u16 as u64) << 16
            | rel[2] as u16 as u64;
        let shapes = &self.shapes;
        *self.limits.entry(key).or_insert_with(|| shapes.slide_limits(p as usize, q as usize, rel.map(i32::from)))
    }
}
