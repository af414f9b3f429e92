//! What a printed piece loses: 45° chamfers along its convex edges (`--bevel`) and its number
//! engraved in one outer face (`--engrave`), as closed solids to subtract from the piece mesh.
//!
//! Both only take material away, so a bevelled, numbered piece stays inside its cells shrunk by
//! the gap, and the pieces still go together; the mechanical check then confirms that each
//! piece is still one solid with material in every voxel. (Slicers and puzzlecad bevel the same
//! way: a chamfer on every outer edge so that pieces slide and the first layer does not flare.)
//!
//! Coordinates are the puzzle's frame (grid centred at the origin; cell `c` spans
//! `corner + c·size .. corner + (c+1)·size`), in the puzzle's units.

use interlock_mesh::TriMesh;
use interlock_model::{Cell, Direction, Puzzle};

/// How far a cutter reaches past the surface it cuts, as a fraction of the voxel: enough that no
/// cutter face lies on a piece face (a coplanar cut leaves slivers).
const OVERSHOOT: f64 = 0.05;

/// The frame of a puzzle: cell bounds in its coordinates.
pub(crate) struct Frame {
    corner: [f64; 3],
    size: [f64; 3],
}

impl Frame {
    pub(crate) fn of(puzzle: &Puzzle) -> Frame {
        let dims = puzzle.dims().as_array();
        let size = puzzle.voxel_size();
        Frame { corner: [0, 1, 2].map(|a| -(dims[a] as f64) * size[a] / 2.0), size }
    }

    /// The low (`high = false`) or high bound of cell `c` along axis `a`.
    fn bound(&self, c: Cell, a: usize, high: bool) -> f64 {
        self.corner[a] + (c[a] as f64 + f64::from(u8::from(high))) * self.size[a]
    }
}

/// A closed convex solid: the convex hull of `points` given as a prism, `bottom` (a polygon,
/// counter-clockwise seen from outside below) swept by `offset`.
fn prism(bottom: &[[f64; 3]], offset: [f64; 3]) -> TriMesh {
    let n = bottom.len() as u32;
    let mut positions: Vec<[f64; 3]> = bottom.to_vec();
    positions.extend(bottom.iter().map(|p| [0, 1, 2].map(|a| p[a] + offset[a])));
    let mut triangles = Vec::new();
    for k in 1..n - 1 {
        triangles.push([0, k + 1, k]);
        triangles.push([n, n + k, n + k + 1]);
    }
    for k in 0..n {
        let j = (k + 1) % n;
        triangles.push([k, j, n + j]);
        triangles.push([k, n + j, n + k]);
    }
    let mesh = TriMesh::from_parts(positions.clone(), triangles.clone()).expect("invariant: indices in range");
    // The orientation depends on how `bottom` winds relative to `offset`: make it outward.
    if mesh.volume() >= 0.0 {
        return mesh;
    }
    let flipped = triangles.into_iter().map(|[a, b, c]| [a, c, b]).collect();
    TriMesh::from_parts(positions, flipped).expect("invariant: indices in range")
}

/// Whether the piece fills cell `c`.
fn filled(puzzle: &Puzzle, piece: usize, c: Cell) -> bool {
    puzzle.piece_at(c) == Some(piece)
}

fn step(c: Cell, d: Direction) -> Cell {
    interlock_model::Dims::step(c, d)
}

/// Wedges that chamfer every convex edge of piece `piece` by `bevel` (a fraction of the voxel),
/// its faces having been moved in by `gap`. An edge of a voxel is convex when neither face
/// neighbour across it belongs to the piece; runs of such edges along a row of voxels become one
/// wedge, so a piece of n voxels needs a few dozen cutters, not 12·n.
pub(crate) fn bevel_wedges(puzzle: &Puzzle, piece: usize, gap: f64, bevel: f64) -> Vec<TriMesh> {
    let frame = Frame::of(puzzle);
    let cells = puzzle.piece_cells(piece);
    let mut wedges = Vec::new();
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for su in [false, true] {
            for sv in [false, true] {
                let du = Direction::from_index(u * 2 + usize::from(su));
                let dv = Direction::from_index(v * 2 + usize::from(sv));
                let convex = |c: Cell| {
                    filled(puzzle, piece, c)
                        && !filled(puzzle, piece, step(c, du))
                        && !filled(puzzle, piece, step(c, dv))
                };
                let back = Direction::from_index(axis * 2);
                let fwd = Direction::from_index(axis * 2 + 1);
                for &c in &cells {
                    // Start of a run: the cell behind along `axis` does not continue the edge.
                    if !convex(c) || convex(step(c, back)) {
                        continue;
                    }
                    let mut end = c;
                    while convex(step(end, fwd)) {
                        end = step(end, fwd);
                    }
                    wedges.push(wedge(&frame, puzzle, piece, (c, end), axis, (du, dv), gap, bevel));
                }
            }
        }
    }
    wedges
}

/// The wedge of one run of convex edges from cell `run.0` to `run.1` along `axis`, the edge
/// between the faces towards `du` and `dv`.
#[allow(clippy::too_many_arguments)]
fn wedge(
    frame: &Frame,
    puzzle: &Puzzle,
    piece: usize,
    run: (Cell, Cell),
    axis: usize,
    (du, dv): (Direction, Direction),
    gap: f64,
    bevel: f64,
) -> TriMesh {
    let (u, v) = (du.axis().index(), dv.axis().index());
    let (hu, hv) = ((du.sign() > 0), (dv.sign() > 0));
    let sign = |high: bool| if high { 1.0 } else { -1.0 };
    let (s, over) = (frame.size, OVERSHOOT);
    // The edge line, faces moved in by the gap.
    let eu = frame.bound(run.0, u, hu) - sign(hu) * gap * s[u];
    let ev = frame.bound(run.0, v, hv) - sign(hv) * gap * s[v];
    // Along the axis: a run that ends in open space ends at the shrunk face there (and the
    // wedge reaches past it); one that ends against more of the piece stops at the cell wall.
    let back = Direction::from_index(axis * 2);
    let fwd = Direction::from_index(axis * 2 + 1);
    let lo = if filled(puzzle, piece, step(run.0, back)) {
        frame.bound(run.0, axis, false)
    } else {
        frame.bound(run.0, axis, false) + (gap - over) * s[axis]
    };
    let hi = if filled(puzzle, piece, step(run.1, fwd)) {
        frame.bound(run.1, axis, true)
    } else {
        frame.bound(run.1, axis, true) - (gap - over) * s[axis]
    };
    // The cross-section: the triangle cut off by the chamfer plane through the points `bevel`
    // in from the edge on both faces, reaching `over` past both faces.
    let (bu, bv) = (bevel * s[u], bevel * s[v]);
    let (ou, ov) = (over * s[u], over * s[v]);
    let section = [
        (eu - sign(hu) * (bu + ou * bu / bv.max(f64::MIN_POSITIVE)), ev + sign(hv) * ov),
        (eu + sign(hu) * ou, ev - sign(hv) * (bv + ov * bv / bu.max(f64::MIN_POSITIVE))),
        (eu + sign(hu) * ou, ev + sign(hv) * ov),
    ];
    let point = |(pu, pv): (f64, f64), along: f64| {
        let mut p = [0.0; 3];
        p[u] = pu;
        p[v] = pv;
        p[axis] = along;
        p
    };
    let bottom: Vec<[f64; 3]> = section.iter().map(|&q| point(q, lo)).collect();
    let mut offset = [0.0; 3];
    offset[axis] = hi - lo;
    prism(&bottom, offset)
}

/// Seven-segment strokes of a digit: (x0, y0, x1, y1) in a 1 × 2 cell, y up.
fn strokes(digit: u32) -> Vec<[f64; 4]> {
    const SEGMENTS: [[f64; 4]; 7] = [
        [0.0, 1.8, 1.0, 2.0], // a: top
        [0.8, 1.0, 1.0, 2.0], // b: upper right
        [0.8, 0.0, 1.0, 1.0], // c: lower right
        [0.0, 0.0, 1.0, 0.2], // d: bottom
        [0.0, 0.0, 0.2, 1.0], // e: lower left
        [0.0, 1.0, 0.2, 2.0], // f: upper left
        [0.0, 0.9, 1.0, 1.1], // g: middle
    ];
    const DIGITS: [&str; 10] =
        ["abcdef", "bc", "abged", "abgcd", "fgbc", "afgcd", "afgedc", "abc", "abcdefg", "abcdfg"];
    DIGITS[digit as usize % 10].bytes().map(|b| SEGMENTS[usize::from(b - b'a')]).collect()
}

/// The face a piece's number goes on: an exterior face on the puzzle's outside (seen on the
/// assembled puzzle) when there is one, else any face not touching the piece; the one lowest
/// in (direction, cell) order, so the choice is deterministic.
fn number_face(puzzle: &Puzzle, piece: usize) -> Option<(Cell, Direction)> {
    let cells = puzzle.piece_cells(piece);
    let faces: Vec<(Cell, Direction)> =
        Direction::ALL.into_iter().flat_map(|d| cells.iter().map(move |&c| (c, d))).collect();
    let dims = puzzle.dims();
    faces
        .iter()
        .find(|&&(c, d)| dims.index(step(c, d)).is_none())
        .or_else(|| faces.iter().find(|&&(c, d)| !filled(puzzle, piece, step(c, d))))
        .copied()
}

/// Boxes that engrave `number` (from 1) into an outer face of piece `piece`, `depth` deep (a
/// fraction of the voxel), the digits 0.55 of the voxel tall, centred on the face.
pub(crate) fn number_cutters(puzzle: &Puzzle, piece: usize, number: usize, gap: f64, depth: f64) -> Vec<TriMesh> {
    let Some((cell, d)) = number_face(puzzle, piece) else { return Vec::new() };
    let frame = Frame::of(puzzle);
    let n = d.axis().index();
    // The face's own axes: u across, w up (a right-handed u, w, outward normal).
    let (u, w) = match n {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let flip_u = matches!((n, d.sign() > 0), (0, false) | (1, true) | (2, false));
    let s = frame.size;
    let positive = d.sign() > 0;
    let face = frame.bound(cell, n, positive) - if positive { gap } else { -gap } * s[n];
    let centre = |a: usize| (frame.bound(cell, a, false) + frame.bound(cell, a, true)) / 2.0;
    let text: Vec<u32> = number.to_string().chars().filter_map(|c| c.to_digit(10)).collect();
    let height = 0.55 * s[u].min(s[w]);
    let cell_w = height / 2.0;
    let spacing = cell_w * 0.45;
    let total = text.len() as f64 * cell_w + (text.len() as f64 - 1.0) * spacing;
    let inward = if positive { -1.0 } else { 1.0 };
    let mut boxes = Vec::new();
    for (i, &digit) in text.iter().enumerate() {
        let x0 = -total / 2.0 + i as f64 * (cell_w + spacing);
        for [a, b, c, e] in strokes(digit) {
            let (mut ua, mut ub) = (x0 + a * cell_w, x0 + c * cell_w);
            if flip_u {
                (ua, ub) = (-ub, -ua);
            }
            let (wa, wb) = (-height / 2.0 + b * cell_w, -height / 2.0 + e * cell_w);
            let mut lo = [0.0; 3];
            let mut hi = [0.0; 3];
            lo[u] = centre(u) + ua;
            hi[u] = centre(u) + ub;
            lo[w] = centre(w) + wa;
            hi[w] = centre(w) + wb;
            let (f0, f1) = (face + inward * depth * s[n], face - inward * OVERSHOOT * s[n]);
            lo[n] = f0.min(f1);
            hi[n] = f0.max(f1);
            boxes.push(cuboid(lo, hi));
        }
    }
    boxes
}

/// The box `lo..hi`, outward facing.
fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> TriMesh {
    let bottom = [[lo[0], lo[1], lo[2]], [hi[0], lo[1], lo[2]], [hi[0], hi[1], lo[2]], [lo[0], hi[1], lo[2]]];
    prism(&bottom, [0.0, 0.0, hi[2] - lo[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prisms_are_closed_and_outward() {
        let b = cuboid([0.0; 3], [1.0, 2.0, 3.0]);
        assert!(b.topology().is_closed_manifold());
        assert!((b.volume() - 6.0).abs() < 1e-12);
        let reversed = prism(&[[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]], [0.0, 0.0, 2.0]);
        assert!((reversed.volume() - 1.0).abs() < 1e-12, "{}", reversed.volume());
    }

    #[test]
    fn every_digit_has_strokes_and_eight_has_all() {
        assert!((0..10).all(|d| strokes(d).len() >= 2));
        assert_eq!(strokes(8).len(), 7);
    }
}
