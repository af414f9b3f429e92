//! Rigid symmetries of the grid and relabellings of pieces, which must leave the level of a
//! puzzle unchanged (used by property tests, and later by assembly counting).

use crate::{Axis, Dims, Puzzle};

/// A transformation of a puzzle into an equivalent one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Symmetry {
    /// Reflect the grid along an axis (`x → W − 1 − x`).
    Mirror(Axis),
    /// A quarter turn about an axis (the two other axes swap, one of them reversed).
    QuarterTurn(Axis),
    /// Piece `p` (0-based) becomes piece `perm[p]`; `perm` must be a permutation of `0..K`.
    Relabel(Vec<usize>),
}

impl Symmetry {
    /// `puzzle` transformed; `None` when a relabelling is not a permutation of its pieces.
    pub fn apply(&self, puzzle: &Puzzle) -> Option<Puzzle> {
        let dims = puzzle.dims();
        let src = puzzle.labels();
        let (new_dims, labels) = match self {
            Symmetry::Relabel(perm) => {
                let k = puzzle.num_pieces();
                let mut seen = vec![false; k];
                for &p in perm {
                    if p >= k || std::mem::replace(&mut seen[p], true) {
                        return None;
                    }
                }
                if perm.len() != k {
                    return None;
                }
                let labels = src.iter().map(|&l| if l == 0 { 0 } else { perm[l as usize - 1] as u8 + 1 }).collect();
                (dims, labels)
            }
            Symmetry::Mirror(axis) => {
                let a = axis.index();
                let n = dims.as_array()[a] as i32;
                let mut labels = vec![0; src.len()];
                for (i, &l) in src.iter().enumerate() {
                    let mut c = dims.cell(i);
                    c[a] = n - 1 - c[a];
                    labels[dims.index(c).expect("mirror stays in the grid")] = l;
                }
                (dims, labels)
            }
            Symmetry::QuarterTurn(axis) => {
                // (u, v) → (v, n_u − 1 − u) in the plane of the two other axes.
                let (u, v) = axis.others();
                let mut size = dims.as_array();
                size.swap(u.index(), v.index());
                let new_dims = Dims::new(size[0], size[1], size[2]);
                let nu = dims.as_array()[u.index()] as i32;
                let mut labels = vec![0; src.len()];
                for (i, &l) in src.iter().enumerate() {
                    let c = dims.cell(i);
                    let mut t = c;
                    t[u.index()] = c[v.index()];
                    t[v.index()] = nu - 1 - c[u.index()];
                    labels[new_dims.index(t).expect("turn stays in the grid")] = l;
                }
                (new_dims, labels)
            }
        };
        Puzzle::new(new_dims, puzzle.voxel_size(), labels).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_quarter_turns_and_two_mirrors_are_the_identity() {
        let labels: Vec<u8> = (0..24).map(|i| (i % 3 + 1) as u8).collect();
        let p = Puzzle::new(Dims::new(2, 3, 4), [1.0; 3], labels).expect("valid");
        for axis in Axis::ALL {
            let mut q = p.clone();
            for _ in 0..4 {
                q = Symmetry::QuarterTurn(axis).apply(&q).expect("turn");
            }
            assert_eq!(q, p);
            let once = Symmetry::QuarterTurn(axis).apply(&p).expect("turn");
            assert_ne!(once.dims(), p.dims());
            let m = Symmetry::Mirror(axis).apply(&Symmetry::Mirror(axis).apply(&p).expect("m")).expect("m");
            assert_eq!(m, p);
        }
        assert!(Symmetry::Relabel(vec![0, 0, 1]).apply(&p).is_none());
        let r = Symmetry::Relabel(vec![1, 0, 2]).apply(&p).expect("perm");
        assert_eq!(r.piece_sizes(), vec![p.piece_sizes()[1], p.piece_sizes()[0], p.piece_sizes()[2]]);
    }
}
