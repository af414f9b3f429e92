//! Piece shapes as bit masks along grid lines, the input of the movement cache.
//!
//! For every piece and axis, the piece's cells on each grid line parallel to that axis form a
//! 64-bit mask (bit `i` = the cell at coordinate `i` along the axis). Sliding distances between
//! two pieces then come from a few bit scans per line instead of a voxel-by-voxel sweep: this is
//! why the solver limits each grid dimension to 64.

use interlock_model::{Axis, Puzzle};

/// Largest grid size per axis the solver accepts (defined with the grid, so that what makes
/// grids can refuse larger ones without the solver).
pub use interlock_model::MAX_SOLVER_DIM;

/// "Never collides": the slide is unbounded.
pub(crate) const FREE: u16 = u16::MAX;

/// Line masks of one piece along one axis.
struct AxisLines {
    /// Size of the first and second perpendicular axis.
    nu: i32,
    nv: i32,
    /// Mask of the line at perpendicular coordinates (u, v), at `u + v·nu`; 0 where empty.
    dense: Vec<u64>,
    /// The non-empty lines as (u, v, mask).
    lines: Vec<(i32, i32, u64)>,
}

/// Line masks of every piece of a puzzle along every axis.
pub(crate) struct PieceShapes {
    pieces: Vec<[AxisLines; 3]>,
    /// The x lines of each piece before the last [`PieceShapes::rebuild`], to tell which pieces
    /// it changed (the x lines alone give a piece's cells).
    previous: Vec<Vec<(i32, i32, u64)>>,
    /// The grid size of the last rebuild.
    size: [i32; 3],
}

impl PieceShapes {
    /// The shapes of `puzzle`'s pieces; the caller has checked every dim is at most 64.
    pub(crate) fn new(puzzle: &Puzzle) -> PieceShapes {
        let mut shapes = PieceShapes { pieces: Vec::new(), previous: Vec::new(), size: [0; 3] };
        shapes.rebuild(puzzle);
        shapes
    }

    /// Replaces the shapes by those of `puzzle`, reusing the buffers, and returns the pieces
    /// whose cells changed as a bit set (bit `p` for piece `p`; every piece on another grid).
    pub(crate) fn rebuild(&mut self, puzzle: &Puzzle) -> u32 {
        let size = puzzle.dims().as_array().map(|s| s as i32);
        let k = puzzle.num_pieces();
        let same_grid = size == self.size;
        self.size = size;
        self.previous.resize_with(self.pieces.len().max(k), Vec::new);
        for (piece, previous) in self.pieces.iter_mut().zip(&mut self.previous) {
            std::mem::swap(&mut piece[0].lines, previous);
        }
        let had = self.pieces.len();
        self.pieces.truncate(k);
        while self.pieces.len() < k {
            self.pieces.push(std::array::from_fn(|_| AxisLines { nu: 0, nv: 0, dense: Vec::new(), lines: Vec::new() }));
        }
        for piece in &mut self.pieces {
            for (a, lines) in piece.iter_mut().enumerate() {
                let (u, v) = Axis::ALL[a].others();
                lines.nu = size[u.index()];
                lines.nv = size[v.index()];
                lines.dense.clear();
                lines.dense.resize((lines.nu * lines.nv) as usize, 0);
                lines.lines.clear();
            }
        }
        let dims = puzzle.dims();
        for (i, &label) in puzzle.labels().iter().enumerate() {
            if label == 0 {
                continue;
            }
            let c = dims.cell(i);
            for (a, lines) in self.pieces[label as usize - 1].iter_mut().enumerate() {
                let (u, v) = Axis::ALL[a].others();
                lines.dense[(c[u.index()] + c[v.index()] * lines.nu) as usize] |= 1u64 << c[a];
            }
        }
        for piece in &mut self.pieces {
            for lines in piece.iter_mut() {
                let nu = lines.nu;
                for (i, &m) in lines.dense.iter().enumerate() {
                    if m != 0 {
                        lines.lines.push((i as i32 % nu, i as i32 / nu, m));
                    }
                }
            }
        }
        let mut changed = 0;
        for (p, piece) in self.pieces.iter().enumerate() {
            if !same_grid || p >= had || piece[0].lines != self.previous[p] {
                changed |= 1 << p;
            }
        }
        changed
    }

    /// How far piece `p` can slide in each direction (indexed as [`interlock_model::Direction`])
    /// before it meets piece `q`, when `q` sits at offset `rel` relative to `p`.
    /// [`FREE`] means it never meets `q`.
    pub(crate) fn slide_limits(&self, p: usize, q: usize, rel: [i32; 3]) -> [u16; 6] {
        let mut out = [FREE; 6];
        for axis in Axis::ALL {
            let a = axis.index();
            let (u, v) = axis.others();
            let (ru, rv, ra) = (rel[u.index()], rel[v.index()], rel[a]);
            let lp = &self.pieces[p][a];
            let lq = &self.pieces[q][a];
            let (mut best_neg, mut best_pos) = (i32::MAX, i32::MAX);
            for &(pu, pv, pmask) in &lp.lines {
                // q's cell (qu, qv) lies at (qu + ru, qv + rv) in p's frame.
                let (qu, qv) = (pu - ru, pv - rv);
                if qu < 0 || qv < 0 || qu >= lq.nu || qv >= lq.nv {
                    continue;
                }
                let qmask = lq.dense[(qu + qv * lq.nu) as usize];
                if qmask == 0 {
                    continue;
                }
                let mut bits = pmask;
                while bits != 0 {
                    let i = bits.trailing_zeros() as i32;
                    bits &= bits - 1;
                    // +: the first q cell j with j + ra > i; the gap is j + ra − i − 1 free steps.
                    let t = i + 1 - ra;
                    let above = if t <= 0 {
                        qmask
                    } else if t >= 64 {
                        0
                    } else {
                        qmask >> t << t
                    };
                    if above != 0 {
                        best_pos = best_pos.min(above.trailing_zeros() as i32 + ra - i - 1);
                    }
                    // −: the last q cell j with j + ra < i.
                    let t = i - 1 - ra;
                    let below = if t < 0 {
                        0
                    } else if t >= 63 {
                        qmask
                    } else {
                        qmask & ((2u64 << t) - 1)
                    };
                    if below != 0 {
                        best_neg = best_neg.min(i - (63 - below.leading_zeros() as i32) - ra - 1);
                    }
                }
            }
            if best_neg != i32::MAX {
                out[a * 2] = best_neg.max(0) as u16;
            }
            if best_pos != i32::MAX {
                out[a * 2 + 1] = best_pos.max(0) as u16;
            }
        }
        out
    }
}

impl PieceShapes {
    /// Whether pieces `p` and `q` share a cell when `q` sits at offset `rel` relative to `p`.
    pub(crate) fn overlap(&self, p: usize, q: usize, rel: [i32; 3]) -> bool {
        let (u, v) = Axis::X.others();
        let (ru, rv, ra) = (rel[u.index()], rel[v.index()], rel[0]);
        let (lp, lq) = (&self.pieces[p][0], &self.pieces[q][0]);
        lp.lines.iter().any(|&(pu, pv, pmask)| {
            let (qu, qv) = (pu - ru, pv - rv);
            if qu < 0 || qv < 0 || qu >= lq.nu || qv >= lq.nv {
                return false;
            }
            // q's cell j lies at j + ra along x in p's frame.
            let qmask = lq.dense[(qu + qv * lq.nu) as usize];
            let shifted = match ra {
                0..64 => qmask << ra,
                -63..0 => qmask >> -ra,
                _ => 0,
            };
            shifted & pmask != 0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use interlock_model::Dims;

    #[test]
    fn slide_limits_on_a_line() {
        // P1 at x = 0, P2 at x = 3, along a 4-long line.
        let p = Puzzle::new(Dims::new(4, 1, 1), [1.0; 3], vec![1, 0, 0, 2]).expect("valid");
        let s = PieceShapes::new(&p);
        let l = s.slide_limits(0, 1, [0, 0, 0]);
        assert_eq!(l[1], 2, "+x: two free steps before touching");
        assert_eq!(l[0], FREE, "-x: nothing behind");
        assert_eq!(l[2..], [FREE; 4]);
        // q moved two to the left: touching.
        assert_eq!(s.slide_limits(0, 1, [-2, 0, 0])[1], 0);
        // q beyond p on the left: blocks -x.
        let l = s.slide_limits(0, 1, [-5, 0, 0]);
        assert_eq!((l[0], l[1]), (1, FREE));
        // q shifted off the line: never meets.
        assert_eq!(s.slide_limits(0, 1, [0, 1, 0]), [FREE; 6]);
        // Overlap: only when q is moved onto p's cell.
        assert!(s.overlap(0, 1, [-3, 0, 0]));
        assert!(!s.overlap(0, 1, [0, 0, 0]) && !s.overlap(0, 1, [-2, 0, 0]) && !s.overlap(0, 1, [-3, 1, 0]));
        assert!(!s.overlap(0, 1, [-100, 0, 0]) && !s.overlap(0, 1, [100, 0, 0]));
    }
}
