//! The 24 rotations of the cube grid, as row-major 3×3 matrices (`p' = M p`), numbered as
//! BurrTools numbers them (`rotmatrix.inc`), so its files' placements (`x y z t`) read directly;
//! the assembler tries them in the same order. The matrices are just the 24 proper rotations,
//! checked in the tests (signed permutations, determinant 1, all distinct).

use crate::Cell;

/// `ROTATIONS[t]` maps a cell `p` to `M p`; `ROTATIONS[0]` is the identity.
pub const ROTATIONS: [[i32; 9]; 24] = [
    [1, 0, 0, 0, 1, 0, 0, 0, 1],
    [1, 0, 0, 0, 0, -1, 0, 1, 0],
    [1, 0, 0, 0, -1, 0, 0, 0, -1],
    [1, 0, 0, 0, 0, 1, 0, -1, 0],
    [0, 0, -1, 0, 1, 0, 1, 0, 0],
    [0, -1, 0, 0, 0, -1, 1, 0, 0],
    [0, 0, 1, 0, -1, 0, 1, 0, 0],
    [0, 1, 0, 0, 0, 1, 1, 0, 0],
    [-1, 0, 0, 0, 1, 0, 0, 0, -1],
    [-1, 0, 0, 0, 0, -1, 0, -1, 0],
    [-1, 0, 0, 0, -1, 0, 0, 0, 1],
    [-1, 0, 0, 0, 0, 1, 0, 1, 0],
    [0, 0, 1, 0, 1, 0, -1, 0, 0],
    [0, 1, 0, 0, 0, -1, -1, 0, 0],
    [0, 0, -1, 0, -1, 0, -1, 0, 0],
    [0, -1, 0, 0, 0, 1, -1, 0, 0],
    [0, -1, 0, 1, 0, 0, 0, 0, 1],
    [0, 0, 1, 1, 0, 0, 0, 1, 0],
    [0, 1, 0, 1, 0, 0, 0, 0, -1],
    [0, 0, -1, 1, 0, 0, 0, -1, 0],
    [0, 1, 0, -1, 0, 0, 0, 0, 1],
    [0, 0, -1, -1, 0, 0, 0, 1, 0],
    [0, -1, 0, -1, 0, 0, 0, 0, -1],
    [0, 0, 1, -1, 0, 0, 0, -1, 0],
];

/// `ROTATIONS[t] · p`.
pub fn rotate(t: usize, p: Cell) -> Cell {
    let m = &ROTATIONS[t];
    [0, 1, 2].map(|r| m[3 * r] * p[0] + m[3 * r + 1] * p[1] + m[3 * r + 2] * p[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_holds_the_24_distinct_proper_rotations() {
        let mut seen = std::collections::HashSet::new();
        for m in &ROTATIONS {
            let det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6])
                + m[2] * (m[3] * m[7] - m[4] * m[6]);
            assert_eq!(det, 1, "{m:?}");
            for r in 0..3 {
                assert_eq!((0..3).map(|c| m[3 * r + c].abs()).sum::<i32>(), 1, "a signed permutation");
            }
            assert!(seen.insert(*m), "{m:?} twice");
        }
        assert_eq!(rotate(0, [1, 2, 3]), [1, 2, 3]);
        assert_eq!(rotate(1, [0, 1, 0]), [0, 0, 1], "t = 1 turns y into z");
    }
}
