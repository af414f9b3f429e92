//! The printed shape of a piece as convex parts, exactly as `interlock export` makes it: every
//! face not touching the same piece moved in by the gap, and, with a bevel, every convex edge
//! chamfered at 45° (docs/notes/rotation.md §1).
//!
//! The gap is an L∞ erosion: a point is printed when the cube of half-side `gap` around it lies
//! in the piece's cells (the mesh's fine grid, `interlock_mesh::piece_mesh`). Each cell is split
//! at `gap` and `1 − gap` along every axis into up to 27 boxes, a box kept when every cell its
//! neighbourhood reaches belongs to the piece; the kept boxes of a cell are merged into a few
//! larger ones. A chamfer cuts only the cell its edge belongs to (an edge is convex when neither
//! face neighbour across it is the piece, as `interlock_print` bevels), so each part is a box
//! of one cell clipped by that cell's chamfer planes: convex.

use interlock_model::Cell;
use rustc_hash::FxHashSet;

/// Unit directions the parts' faces and edges may have: the 3 axes, the 6 face diagonals, the
/// 4 body diagonals (not normalised here; [`DIRECTIONS`] is).
const RAW: [[f64; 3]; 13] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [0.0, 1.0, -1.0],
    [1.0, 0.0, 1.0],
    [1.0, 0.0, -1.0],
    [1.0, 1.0, 0.0],
    [1.0, -1.0, 0.0],
    [1.0, 1.0, 1.0],
    [1.0, 1.0, -1.0],
    [1.0, -1.0, 1.0],
    [1.0, -1.0, -1.0],
];

/// [`RAW`] normalised: index `k` of a part's `normals` and `edges` masks.
pub(crate) fn directions() -> [[f64; 3]; 13] {
    RAW.map(|d| {
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        d.map(|x| x / n)
    })
}

/// One convex part, in voxel units.
#[derive(Clone, Debug)]
pub struct Part {
    /// Its vertices.
    pub vertices: Vec<[f64; 3]>,
    /// Its bounding box.
    pub lo: [f64; 3],
    /// Its bounding box.
    pub hi: [f64; 3],
    /// Face normals, as a mask over the 13 directions (up to sign).
    pub(crate) normals: u16,
    /// Edge directions, as a mask over the 13 directions (up to sign).
    pub(crate) edges: u16,
}

impl Part {
    /// The part moved by `shift` cells.
    pub fn shifted(&self, shift: [i32; 3]) -> Part {
        let s = shift.map(f64::from);
        let add = |p: [f64; 3]| [0, 1, 2].map(|a| p[a] + s[a]);
        Part {
            vertices: self.vertices.iter().map(|&p| add(p)).collect(),
            lo: add(self.lo),
            hi: add(self.hi),
            normals: self.normals,
            edges: self.edges,
        }
    }
}

/// The printed parts of the piece made of `cells` with faces moved in by `gap` and convex edges
/// chamfered by `bevel` (both fractions of the voxel; `0 ≤ gap < 0.5`, `0 ≤ bevel`,
/// `gap + bevel < 0.5` when bevelled, as `export` checks).
pub fn printed_parts(cells: &[Cell], gap: f64, bevel: f64) -> Vec<Part> {
    let set: FxHashSet<Cell> = cells.iter().copied().collect();
    let filled = |c: Cell| set.contains(&c);
    let mut parts = Vec::new();
    for &c in cells {
        // The three slabs along each axis: [0, g], [g, 1 − g], [1 − g, 1]; without a gap only
        // the middle one (the whole cell).
        let slabs: &[usize] = if gap > 0.0 { &[0, 1, 2] } else { &[1] };
        let bounds = |a: usize, s: usize| -> (f64, f64) {
            let x = f64::from(c[a]);
            match (s, gap > 0.0) {
                (_, false) => (x, x + 1.0),
                (0, true) => (x, x + gap),
                (1, true) => (x + gap, x + 1.0 - gap),
                _ => (x + 1.0 - gap, x + 1.0),
            }
        };
        let reach = |s: usize| -> &'static [i32] {
            match s {
                0 => &[0, -1],
                1 => &[0],
                _ => &[0, 1],
            }
        };
        let mut kept = [[[false; 3]; 3]; 3];
        for &i in slabs {
            for &j in slabs {
                for &k in slabs {
                    kept[i][j][k] = reach(i).iter().all(|&dx| {
                        reach(j).iter().all(|&dy| reach(k).iter().all(|&dz| filled([c[0] + dx, c[1] + dy, c[2] + dz])))
                    });
                }
            }
        }
        let planes = chamfer_planes(c, &filled, gap, bevel);
        for (lo_s, hi_s) in merge_boxes(&mut kept, slabs) {
            let lo = [0, 1, 2].map(|a| bounds(a, lo_s[a]).0);
            let hi = [0, 1, 2].map(|a| bounds(a, hi_s[a]).1);
            if let Some(part) = clipped_box(lo, hi, &planes) {
                parts.push(part);
            }
        }
    }
    parts
}

/// Greedy merge of the kept boxes of one cell's 3×3×3 split into larger boxes (slab index
/// ranges, inclusive): along x, then y, then z.
fn merge_boxes(kept: &mut [[[bool; 3]; 3]; 3], slabs: &[usize]) -> Vec<([usize; 3], [usize; 3])> {
    let (first, last) = (slabs[0], slabs[slabs.len() - 1]);
    let mut out = Vec::new();
    for k in first..=last {
        for j in first..=last {
            for i in first..=last {
                if !kept[i][j][k] {
                    continue;
                }
                let mut i1 = i;
                while i1 < last && kept[i1 + 1][j][k] {
                    i1 += 1;
                }
                let row = |j: usize, k: usize, kept: &[[[bool; 3]; 3]; 3]| (i..=i1).all(|x| kept[x][j][k]);
                let mut j1 = j;
                while j1 < last && row(j1 + 1, k, kept) {
                    j1 += 1;
                }
                let mut k1 = k;
                while k1 < last && (j..=j1).all(|y| row(y, k1 + 1, kept)) {
                    k1 += 1;
                }
                for plane in &mut kept[i..=i1] {
                    for row in &mut plane[j..=j1] {
                        row[k..=k1].fill(false);
                    }
                }
                out.push(([i, j, k], [i1, j1, k1]));
            }
        }
    }
    out
}

/// A half-space `n · x ≤ d`, with the index of `n` among the 13 directions.
#[derive(Clone, Copy, Debug)]
struct Plane {
    n: [f64; 3],
    d: f64,
    direction: usize,
}

/// The chamfer planes of cell `c`: one per convex edge (both face neighbours across it outside
/// the piece), through the points `bevel` in from the edge on both faces moved in by `gap`.
fn chamfer_planes(c: Cell, filled: &dyn Fn(Cell) -> bool, gap: f64, bevel: f64) -> Vec<Plane> {
    if bevel <= 0.0 {
        return Vec::new();
    }
    let mut planes = Vec::new();
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for su in [-1i32, 1] {
            for sv in [-1i32, 1] {
                let step = |a: usize, s: i32| {
                    let mut n = c;
                    n[a] += s;
                    n
                };
                if filled(step(u, su)) || filled(step(v, sv)) {
                    continue;
                }
                // The shrunk faces: x_u = e_u, x_v = e_v; keep su (x_u − e_u) + sv (x_v − e_v) ≤ −bevel.
                let face = |a: usize, s: i32| if s > 0 { f64::from(c[a]) + 1.0 - gap } else { f64::from(c[a]) + gap };
                let (eu, ev) = (face(u, su), face(v, sv));
                let mut n = [0.0; 3];
                n[u] = f64::from(su);
                n[v] = f64::from(sv);
                let d = f64::from(su) * eu + f64::from(sv) * ev - bevel;
                planes.push(Plane { n, d, direction: direction_of(n) });
            }
        }
    }
    planes
}

/// Which of the 13 directions `n` is parallel to.
fn direction_of(n: [f64; 3]) -> usize {
    let unit = directions();
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    (0..13)
        .find(|&k| (unit[k].iter().zip(&n).map(|(a, b)| a * b).sum::<f64>().abs() - len).abs() < 1e-9 * len.max(1.0))
        .expect("invariant: chamfer normals are face diagonals")
}

/// The box `[lo, hi]` cut by `planes`: its vertices (every point where three of the planes
/// meet inside all of them), or `None` when nothing of volume is left.
fn clipped_box(lo: [f64; 3], hi: [f64; 3], planes: &[Plane]) -> Option<Part> {
    if (0..3).any(|a| hi[a] - lo[a] <= 1e-12) {
        return None;
    }
    let mut all: Vec<Plane> = Vec::with_capacity(6 + planes.len());
    for a in 0..3 {
        let mut n = [0.0; 3];
        n[a] = 1.0;
        all.push(Plane { n, d: hi[a], direction: a });
        n[a] = -1.0;
        all.push(Plane { n, d: -lo[a], direction: a });
    }
    // Only the chamfers that cut the box.
    for p in planes {
        let corner_max: f64 = (0..3).map(|a| if p.n[a] > 0.0 { p.n[a] * hi[a] } else { p.n[a] * lo[a] }).sum();
        if corner_max > p.d + 1e-12 {
            all.push(*p);
        }
    }
    let inside = |x: [f64; 3]| all.iter().all(|p| dot(p.n, x) <= p.d + 1e-9);
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    for i in 0..all.len() {
        for j in i + 1..all.len() {
            for k in j + 1..all.len() {
                let Some(x) = solve3(&all[i], &all[j], &all[k]) else { continue };
                if inside(x) && !vertices.iter().any(|v| (0..3).all(|a| (v[a] - x[a]).abs() < 1e-9)) {
                    vertices.push(x);
                }
            }
        }
    }
    if vertices.len() < 4 {
        return None;
    }
    let mut normals = 0u16;
    let mut edges = 0u16;
    let unit = directions();
    // A plane is a face when at least three vertices lie on it; an edge where two faces share
    // two vertices.
    let on = |p: &Plane| -> Vec<usize> {
        (0..vertices.len()).filter(|&v| (dot(p.n, vertices[v]) - p.d).abs() < 1e-9).collect()
    };
    let faces: Vec<(&Plane, Vec<usize>)> = all.iter().map(|p| (p, on(p))).filter(|(_, v)| v.len() >= 3).collect();
    for (p, _) in &faces {
        normals |= 1 << p.direction;
    }
    for (i, (p, a)) in faces.iter().enumerate() {
        for (q, b) in &faces[i + 1..] {
            if a.iter().filter(|v| b.contains(v)).count() >= 2 {
                let e = cross(p.n, q.n);
                if let Some(k) = (0..13).find(|&k| {
                    let len = dot(e, e).sqrt();
                    len > 1e-12 && (dot(unit[k], e).abs() - len).abs() < 1e-9 * len
                }) {
                    edges |= 1 << k;
                }
            }
        }
    }
    let lo = [0, 1, 2].map(|a| vertices.iter().map(|v| v[a]).fold(f64::INFINITY, f64::min));
    let hi = [0, 1, 2].map(|a| vertices.iter().map(|v| v[a]).fold(f64::NEG_INFINITY, f64::max));
    Some(Part { vertices, lo, hi, normals, edges })
}

/// The point on three planes, if they meet in one (Cramer's rule).
fn solve3(a: &Plane, b: &Plane, c: &Plane) -> Option<[f64; 3]> {
    let det = dot(a.n, cross(b.n, c.n));
    if det.abs() < 1e-12 {
        return None;
    }
    let bc = cross(b.n, c.n);
    let ca = cross(c.n, a.n);
    let ab = cross(a.n, b.n);
    Some([0, 1, 2].map(|i| (a.d * bc[i] + b.d * ca[i] + c.d * ab[i]) / det))
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Volume of a convex part by the divergence theorem over its hull is overkill here; the
    /// parts of a box-merged piece are boxes, so sum their box volumes.
    fn box_volume(parts: &[Part]) -> f64 {
        parts.iter().map(|p| (0..3).map(|a| p.hi[a] - p.lo[a]).product::<f64>()).sum()
    }

    #[test]
    fn the_gap_erodes_the_piece_like_the_mesh() {
        // One cube: the cell less the gap on every side.
        let one = printed_parts(&[[0, 0, 0]], 0.1, 0.0);
        assert!((box_volume(&one) - 0.8f64.powi(3)).abs() < 1e-9);
        // Two cubes in a row: 1.8 × 0.8 × 0.8, the shared face not moved.
        let two = printed_parts(&[[0, 0, 0], [1, 0, 0]], 0.1, 0.0);
        assert!((box_volume(&two) - 1.8 * 0.64).abs() < 1e-9, "{}", box_volume(&two));
        // An L of three: the concave corner loses the g × g column the eroded mesh loses.
        let l = printed_parts(&[[0, 0, 0], [1, 0, 0], [0, 1, 0]], 0.1, 0.0);
        let expected = 0.8 * (0.9 * 0.9 - 0.1 * 0.1 + 2.0 * 0.8 * 0.9);
        assert!((box_volume(&l) - expected).abs() < 1e-9, "{} vs {expected}", box_volume(&l));
        // No gap: whole cells.
        assert!((box_volume(&printed_parts(&[[0, 0, 0], [0, 0, 1]], 0.0, 0.0)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_bevel_cuts_the_convex_edges_of_a_cube() {
        let parts = printed_parts(&[[0, 0, 0]], 0.0, 0.2);
        assert_eq!(parts.len(), 1);
        let p = &parts[0];
        // Every one of the 12 edges chamfered: 4 vertices per corner (three on the faces, and
        // the apex where its three chamfers meet, at bevel / 2 in from each face), no original
        // corner left.
        assert_eq!(p.vertices.len(), 32, "{:?}", p.vertices);
        assert!(p.vertices.iter().any(|v| v.iter().all(|x| (x - 0.1).abs() < 1e-12)));
        assert!(
            p.vertices.iter().all(|v| v.iter().filter(|&&x| x.abs() < 1e-12 || (x - 1.0).abs() < 1e-12).count() < 3)
        );
        assert_eq!(p.normals.count_ones(), 9, "3 axes and 6 chamfer normals");
        assert!(p.edges & 0b1_1110_0000_0000 != 0, "body-diagonal edges where chamfers meet");
    }
}
