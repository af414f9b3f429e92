//! The canonical form of an assembly under the target's symmetries, as a fingerprint: equal
//! for assemblies that differ by a rotation of the whole (or, where mirror images count as one,
//! a reflection) or by swapping identical pieces, different otherwise.
//!
//! An assembly is encoded cell by cell over the target's cells in a fixed order: 0 for an
//! empty cell, else the piece's number in order of first appearance, its shape class and the
//! voxel's colour. Numbering by first appearance makes identical pieces interchangeable and
//! keeps two layouts of them apart (two tilings by dominoes). The canonical form is the
//! smallest encoding of the assembly's images under the symmetries; each image is compared
//! with the smallest so far while it is computed and dropped at its first larger cell, so most
//! images cost a few cells, not the whole grid (the sorted voxel lists compared before took
//! 262 k cells × 48 symmetries per assembly of a 64³ puzzle, minutes with no look at the clock).
//! The smallest encoding is kept as a 128-bit fingerprint ([`fingerprint`]): a set of them is
//! what tells a new assembly from one seen, 16 bytes each instead of the grid.

use std::hash::{Hash, Hasher};

use interlock_model::rotate;

use crate::placements::{Symmetry, isometry};
use crate::{AssemblyProblem, Cell};

/// A 128-bit fingerprint of `key`: two SipHash passes started apart. Two different keys share
/// one with probability 2^-128 per pair: among 10^9 assemblies, about 10^-21.
pub(crate) fn fingerprint<T: Hash + ?Sized>(key: &T) -> u128 {
    let half = |start: u8| {
        let mut h = std::hash::DefaultHasher::new();
        start.hash(&mut h);
        key.hash(&mut h);
        h.finish()
    };
    u128::from(half(0)) << 64 | u128::from(half(1))
}

/// One symmetry as the map from a cell of the image back to the cell it came from.
#[derive(Clone, Copy, Debug)]
struct Inverse {
    /// The inverse rotation.
    t: usize,
    flip: bool,
    shift: Cell,
}

impl Inverse {
    /// The inverse of `c ↦ rotate(t, flip ? mirror(c) : c) + shift`.
    fn of(t: usize, flip: bool, shift: Cell) -> Inverse {
        let probe = [1, 2, 3];
        let t_inverse = (0..24).find(|&u| rotate(u, rotate(t, probe)) == probe).unwrap_or(0);
        Inverse { t: t_inverse, flip, shift }
    }

    fn source(&self, c: Cell) -> Cell {
        let r = rotate(self.t, [c[0] - self.shift[0], c[1] - self.shift[1], c[2] - self.shift[2]]);
        if self.flip { [-r[0], r[1], r[2]] } else { r }
    }
}

/// The canonical form of the assemblies of one problem.
pub(crate) struct Canonical {
    /// The target's cells (required and optional), sorted: the order of the encoding.
    cells: Vec<Cell>,
    rotations: Vec<Inverse>,
    reflections: Vec<Inverse>,
    dims: [usize; 3],
}

impl Canonical {
    pub(crate) fn new(problem: &AssemblyProblem, symmetry: &Symmetry) -> Canonical {
        let mut cells: Vec<Cell> = problem.required.iter().chain(&problem.optional).copied().collect();
        cells.sort_unstable();
        cells.dedup();
        let inverses = |isometries: &[(usize, Cell)], flip: bool| -> Vec<Inverse> {
            isometries.iter().map(|&(t, shift)| Inverse::of(t, flip, shift)).collect()
        };
        // Check the inverses once: each maps the image of a cell back to it.
        debug_assert!(symmetry.rotations().iter().all(|&(t, s)| {
            let inv = Inverse::of(t, false, s);
            cells.iter().all(|&c| inv.source(isometry(c, t, false, s)) == c)
        }));
        Canonical {
            cells,
            rotations: inverses(symmetry.rotations(), false),
            reflections: inverses(symmetry.reflections(), true),
            dims: problem.dims,
        }
    }

    /// The fingerprint of the canonical form of the assembly `labels` (pieces' `classes`,
    /// `colours` per cell when coloured) in the target's box. With `mirrored` classes (see
    /// [`crate::placements::mirror_classes`]) mirror images count as the same assembly where
    /// every piece used has its mirror image among the pieces. `None` when `stop` said so
    /// between two images.
    pub(crate) fn key(
        &self,
        labels: &[u8],
        colours: &[u8],
        classes: &[u8],
        mirrored: Option<&[u8]>,
        stop: &dyn Fn() -> bool,
    ) -> Option<u128> {
        let [w, h, d] = self.dims.map(|v| v as i32);
        let at = |c: Cell| -> Option<usize> {
            ((0..w).contains(&c[0]) && (0..h).contains(&c[1]) && (0..d).contains(&c[2]))
                .then(|| (c[0] + w * (c[1] + h * c[2])) as usize)
        };
        let class_of = |l: u8| classes.get(usize::from(l).wrapping_sub(1)).copied().unwrap_or(0);
        let mirror = mirrored.filter(|m| {
            labels.iter().filter(|&&l| l != 0).all(|&l| m.get(usize::from(class_of(l))).is_some_and(|&k| k != 0))
        });
        let mut best: Vec<u32> = Vec::with_capacity(self.cells.len());
        let mut number = vec![0u32; 256];
        let images = self
            .rotations
            .iter()
            .map(|i| (i, false))
            .chain(self.reflections.iter().filter(|_| mirror.is_some()).map(|i| (i, true)));
        for (inverse, mirrored) in images {
            if stop() {
                return None;
            }
            number.fill(0);
            let mut next = 0u32;
            // Writing: this image is the smallest so far from here on.
            let mut writing = best.is_empty();
            for (i, &c) in self.cells.iter().enumerate() {
                let source = at(inverse.source(c));
                let l = source.map_or(0, |s| labels[s]);
                let v = if l == 0 {
                    0
                } else {
                    let n = &mut number[usize::from(l)];
                    if *n == 0 {
                        next += 1;
                        *n = next;
                    }
                    let class = class_of(l);
                    let class = if mirrored { mirror.map_or(class, |m| m[usize::from(class)]) } else { class };
                    let colour = source.and_then(|s| colours.get(s)).copied().unwrap_or(0);
                    *n << 16 | u32::from(class) << 8 | u32::from(colour)
                };
                if writing {
                    if i < best.len() {
                        best[i] = v;
                    } else {
                        best.push(v);
                    }
                } else if v < best[i] {
                    best[i] = v;
                    writing = true;
                } else if v > best[i] {
                    break;
                }
            }
        }
        Some(fingerprint(&best))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::shape_classes;

    /// The pieces of the labelled `dims` box into its own cells.
    fn problem(dims: [usize; 3], labels: &[u8]) -> AssemblyProblem {
        let p = interlock_model::Puzzle::new(
            interlock_model::Dims::new(dims[0], dims[1], dims[2]),
            [1.0; 3],
            labels.to_vec(),
        );
        AssemblyProblem::from_puzzle(&p.expect("a valid puzzle"))
    }

    #[test]
    fn turned_and_swapped_assemblies_share_a_key_and_other_layouts_do_not() {
        // Two dominoes in a 2 × 2 × 1 box.
        let p = problem([2, 2, 1], &[1, 1, 2, 2]);
        let symmetry = Symmetry::of(&p);
        let canonical = Canonical::new(&p, &symmetry);
        let classes = shape_classes(&p);
        let never = || false;
        let key = |labels: &[u8]| canonical.key(labels, &[], &classes, None, &never).expect("not stopped");
        // Rows along x, swapped pieces, and the same turned by 90° (columns along y).
        let rows = key(&[1, 1, 2, 2]);
        assert_eq!(rows, key(&[2, 2, 1, 1]));
        assert_eq!(rows, key(&[1, 2, 1, 2]), "a quarter turn of the square");
        // A stop before the first image gives no key.
        assert_eq!(canonical.key(&[1, 1, 2, 2], &[], &classes, None, &|| true), None);
        // Two dominoes and two cubes in a 3 × 2 × 1 box: layouts of the same pieces.
        let q = problem([3, 2, 1], &[1, 1, 3, 2, 2, 4]);
        let symmetry = Symmetry::of(&q);
        let canonical = Canonical::new(&q, &symmetry);
        let classes = shape_classes(&q);
        let key = |labels: &[u8]| canonical.key(labels, &[], &classes, None, &never).expect("not stopped");
        let a = key(&[1, 1, 3, 2, 2, 4]);
        assert_eq!(a, key(&[3, 1, 1, 4, 2, 2]), "a half turn about y");
        assert_eq!(a, key(&[2, 2, 4, 1, 1, 3]), "the dominoes swapped");
        assert_ne!(a, key(&[1, 1, 3, 4, 2, 2]), "the cubes on opposite corners");
    }
}
