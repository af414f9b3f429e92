//! Hard cases built here (no other project's files): puzzles whose level is high, or whose
//! kernel graph is far larger than the search to the first removal, for the tests and the
//! `hard_cases` bench of the solver.

use interlock_model::{Dims, Puzzle};

/// Rows of one plane of [`serpentine_lock`].
const ROWS_PER_PLANE: usize = 15;

/// A unit-cube key in a one-cell-wide serpentine tunnel through a solid box (the box is the
/// last piece): `rows` corridors of `width` cells, stacked up to fifteen per plane, planes
/// joined at their ends; the last corridor runs out through the wall. Every corridor but the
/// last costs two moves (along it, then into the next), the last one move out: level
/// `2·rows − 1`, and the kernel graph is the key's ~`rows·width` places. The classic high-level
/// mechanism of sequential burrs, reduced to its core.
pub fn serpentine_lock(rows: usize, width: usize) -> Puzzle {
    let rows = rows.max(1);
    let width = width.max(2);
    let planes = rows.div_ceil(ROWS_PER_PLANE);
    let per_plane = rows.min(ROWS_PER_PLANE);
    let dims = Dims::new(width + 2, 2 * per_plane + 1, 2 * planes + 1);
    let mut labels = vec![2u8; dims.cells()];
    let index = |c: [usize; 3]| c[0] + dims.w * (c[1] + dims.h * c[2]);
    // The corners of the path, in order: each row runs the other way from the last.
    let mut corners: Vec<[usize; 3]> = Vec::new();
    for g in 0..rows {
        let plane = g / ROWS_PER_PLANE;
        let r = g % ROWS_PER_PLANE;
        let y = if plane.is_multiple_of(2) { 1 + 2 * r } else { 1 + 2 * (per_plane - 1 - r) };
        let z = 1 + 2 * plane;
        let (from, to) = if g.is_multiple_of(2) { (1, width) } else { (width, 1) };
        corners.push([from, y, z]);
        corners.push([to, y, z]);
    }
    // Out through the wall after the last row.
    let last = corners[corners.len() - 1];
    corners.push([if !rows.is_multiple_of(2) { width + 1 } else { 0 }, last[1], last[2]]);
    for pair in corners.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let axis = (0..3).find(|&k| a[k] != b[k]).unwrap_or(0);
        let (lo, hi) = (a[axis].min(b[axis]), a[axis].max(b[axis]));
        for v in lo..=hi {
            let mut c = a;
            c[axis] = v;
            labels[index(c)] = 0;
        }
    }
    labels[index(corners[0])] = 1;
    Puzzle::new(dims, [1.0; 3], labels).expect("invariant: a valid box")
}

/// `loose` unit cubes in a box with a `cavity`³ hollow and one hole in its top, above the
/// hollow's far corner (the box is the last piece). A cube is out in a few moves, but the kernel
/// graph is nearly every placement of the cubes in the hollow (10^7 for 6 and 3): what the
/// whole-graph analysis spends and the search to the first removal does not.
pub fn open_box_with_cubes(cavity: usize, loose: usize) -> Puzzle {
    let closed = crate::loose_cubes_in_box(cavity, loose);
    let n = cavity + 2;
    let mut labels = closed.labels().to_vec();
    labels[cavity + n * (cavity + n * (cavity + 1))] = 0;
    Puzzle::new(closed.dims(), [1.0; 3], labels).expect("invariant: a valid box")
}

/// A six-piece burr of 2×2×6 sticks (three pairs along x, y and z through a 6³ box) whose
/// shared cells are given to one of their sticks at random (`seed`), with `holes` of them left
/// empty; `None` when a stick would fall apart. Random notchings, for the corpus: most do not
/// come apart, some interlock.
pub fn six_piece_burr(seed: u64, holes: usize) -> Option<Puzzle> {
    let dims = Dims::new(6, 6, 6);
    // (axis, the two cross coordinates' low corners) of each stick.
    let sticks: [(usize, [usize; 2]); 6] =
        [(0, [2, 1]), (0, [2, 3]), (1, [1, 2]), (1, [3, 2]), (2, [2, 1]), (2, [2, 3])];
    let covers = |s: usize, c: [usize; 3]| {
        let (axis, lo) = sticks[s];
        let cross: Vec<usize> = (0..3).filter(|&a| a != axis).collect();
        (0..2).all(|k| (lo[k]..lo[k] + 2).contains(&c[cross[k]]))
    };
    let mut rng = crate::shapes::Draw(seed);
    // Draws until every stick stays in one piece (a few hundred tries at most).
    for _ in 0..400 {
        let mut labels = vec![0u8; dims.cells()];
        let mut shared = Vec::new();
        for (i, label) in labels.iter_mut().enumerate() {
            let c = [i % 6, (i / 6) % 6, i / 36];
            let owners: Vec<usize> = (0..6).filter(|&s| covers(s, c)).collect();
            if owners.len() > 1 {
                shared.push(i);
            }
            if !owners.is_empty() {
                *label = owners[rng.range(0, owners.len() - 1)] as u8 + 1;
            }
        }
        for _ in 0..holes.min(shared.len()) {
            let k = rng.range(0, shared.len() - 1);
            labels[shared.swap_remove(k)] = 0;
        }
        if let Ok(p) = Puzzle::new(dims, [1.0; 3], labels)
            && p.num_pieces() == 6
            && p.disconnected_pieces().is_empty()
        {
            return Some(p);
        }
    }
    None
}

/// Every cell of a `dims` box, x fastest: the target of packing problems.
pub fn box_cells(dims: [usize; 3]) -> Vec<[i32; 3]> {
    let [w, h, d] = dims.map(|v| v as i32);
    (0..d).flat_map(|z| (0..h).flat_map(move |y| (0..w).map(move |x| [x, y, z]))).collect()
}

/// The seven pieces of Piet Hein's Soma cube (3 + 6 × 4 = 27 cells of a 3³ box): the V
/// tromino, the L, T and S tetrominoes, the two screw tetracubes (each other's mirror image)
/// and the tripod. 240 assemblies up to rotation and reflection, the classic count.
pub fn soma_pieces() -> Vec<Vec<[i32; 3]>> {
    let corner = [[0, 0, 0], [1, 0, 0], [0, 1, 0]];
    let with = |extra: [i32; 3]| corner.iter().copied().chain([extra]).collect::<Vec<_>>();
    vec![
        corner.to_vec(),
        vec![[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]],
        vec![[0, 0, 0], [1, 0, 0], [2, 0, 0], [1, 1, 0]],
        vec![[0, 0, 0], [1, 0, 0], [1, 1, 0], [2, 1, 0]],
        with([0, 1, 1]),
        with([1, 0, 1]),
        with([0, 0, 1]),
    ]
}

/// The twelve pentominoes F, I, L, N, P, T, U, V, W, X, Y, Z, flat in the plane z = 0 (60
/// cells). Classic counts, up to the symmetries of the box: 2 in 3 × 20, 368 in 4 × 15, 1,010 in
/// 5 × 12, 2,339 in 6 × 10; 12 in the box 2 × 3 × 10, 264 in 2 × 5 × 6, 3,940 in 3 × 4 × 5.
pub fn pentomino_pieces() -> Vec<Vec<[i32; 3]>> {
    let flat = |cells: [[i32; 2]; 5]| cells.iter().map(|&[x, y]| [x, y, 0]).collect::<Vec<_>>();
    vec![
        flat([[1, 0], [2, 0], [0, 1], [1, 1], [1, 2]]),
        flat([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0]]),
        flat([[0, 0], [0, 1], [0, 2], [0, 3], [1, 3]]),
        flat([[0, 0], [1, 0], [1, 1], [2, 1], [3, 1]]),
        flat([[0, 0], [1, 0], [0, 1], [1, 1], [0, 2]]),
        flat([[0, 0], [1, 0], [2, 0], [1, 1], [1, 2]]),
        flat([[0, 0], [2, 0], [0, 1], [1, 1], [2, 1]]),
        flat([[0, 0], [0, 1], [0, 2], [1, 2], [2, 2]]),
        flat([[0, 0], [0, 1], [1, 1], [1, 2], [2, 2]]),
        flat([[1, 0], [0, 1], [1, 1], [2, 1], [1, 2]]),
        flat([[0, 0], [1, 0], [2, 0], [3, 0], [1, 1]]),
        flat([[0, 0], [1, 0], [1, 1], [1, 2], [2, 2]]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_serpentine_is_one_tunnel_with_the_key_at_its_start() {
        for (rows, width) in [(1, 3), (2, 4), (15, 5), (16, 6), (40, 8)] {
            let p = serpentine_lock(rows, width);
            assert_eq!(p.num_pieces(), 2);
            assert_eq!(p.piece_sizes()[0], 1);
            assert!(p.disconnected_pieces().is_empty(), "{rows}x{width}: the box is one piece");
            // Tunnel cells: the rows, the joints between them, the way out.
            let tunnel = p.empty_voxels();
            assert_eq!(tunnel + 1, rows * width + rows, "{rows}x{width}");
        }
    }

    #[test]
    fn six_piece_burrs_are_six_sticks_of_the_burr_shape() {
        let burrs: Vec<Puzzle> = (0..40).filter_map(|seed| six_piece_burr(seed, 0)).collect();
        assert!(burrs.len() >= 10, "{} of 40 seeds give a burr", burrs.len());
        for p in &burrs {
            // Six sticks of 24 cells, 3 pairs crossing: the union has 6·24 − the shared cells.
            assert_eq!(p.filled_voxels(), 104, "{:?}", p.piece_sizes());
        }
        let holey: Vec<Puzzle> = (0..40).filter_map(|seed| six_piece_burr(seed, 3)).collect();
        assert!(holey.iter().all(|p| p.filled_voxels() == 101), "three holes each");
        assert_ne!(six_piece_burr(1, 0), six_piece_burr(2, 0).or(six_piece_burr(3, 0)), "seeds differ");
    }

    #[test]
    fn the_open_box_has_one_hole() {
        let p = open_box_with_cubes(4, 2);
        assert_eq!(p.empty_voxels() + p.filled_voxels(), 6 * 6 * 6);
        assert_eq!(p.empty_voxels(), 4 * 4 * 4 - 2 + 1);
        assert_eq!(p.holes(), 0, "the hollow is open to the outside");
    }
}
