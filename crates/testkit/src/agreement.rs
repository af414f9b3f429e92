//! How alike two voxelisations of one grid are, after the best shift of one against the other
//! (two voxelisers may place the same model a layer apart).

/// The largest share of the cells of `dims` on which `a` and `b` (labels, x fastest, non-zero =
/// filled) agree when `b` is shifted by up to `reach` cells along each axis (cells shifted in
/// from outside count as empty), and that shift.
pub fn best_agreement(a: &[u8], b: &[u8], dims: [usize; 3], reach: i64) -> (f64, [i64; 3]) {
    let cells = dims.iter().product::<usize>();
    assert!(a.len() == cells && b.len() == cells, "labels of {} and {} cells for {dims:?}", a.len(), b.len());
    let at = |c: [i64; 3]| -> bool {
        (0..3).all(|k| c[k] >= 0 && c[k] < dims[k] as i64)
            && b[c[0] as usize + dims[0] * (c[1] as usize + dims[1] * c[2] as usize)] > 0
    };
    let mut best = (-1.0, [0; 3]);
    for sz in -reach..=reach {
        for sy in -reach..=reach {
            for sx in -reach..=reach {
                let same = (0..cells)
                    .filter(|&i| {
                        let c = [
                            (i % dims[0]) as i64 + sx,
                            ((i / dims[0]) % dims[1]) as i64 + sy,
                            (i / (dims[0] * dims[1])) as i64 + sz,
                        ];
                        (a[i] > 0) == at(c)
                    })
                    .count();
                let share = same as f64 / cells.max(1) as f64;
                // Ties go to the smallest shift, then the first in order.
                let size = |s: [i64; 3]| s.iter().map(|v| v.abs()).sum::<i64>();
                if share > best.0 || (share == best.0 && size([sx, sy, sz]) < size(best.1)) {
                    best = (share, [sx, sy, sz]);
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::best_agreement;

    #[test]
    fn a_shifted_copy_agrees_fully_at_the_opposite_shift() {
        let dims = [4, 3, 2];
        let mut a = vec![0u8; 24];
        let mut b = vec![0u8; 24];
        for (x, y, z) in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (1, 1, 1)] {
            a[x + 4 * (y + 3 * z)] = 1;
            b[(x + 2) + 4 * (y + 3 * z)] = 1;
        }
        assert_eq!(best_agreement(&a, &b, dims, 2), (1.0, [2, 0, 0]));
        assert_eq!(best_agreement(&a, &a, dims, 1), (1.0, [0, 0, 0]));
        let empty = vec![0u8; 24];
        assert_eq!(best_agreement(&a, &empty, dims, 1).0, 20.0 / 24.0);
    }
}
