//! One print plate: every piece turned onto its largest flat face and placed on a bed of a
//! given size, none overlapping, as a slicer's "arrange" would, but deterministic.
//!
//! The largest flat face is the largest area of the piece's surface lying on one of its six
//! bounding planes (a voxel piece rests on a whole layer of faces); the piece is rotated so that
//! face points down and sits on z = 0. Footprints are then packed in shelves (tallest first,
//! left to right, a new shelf when the row is full), each footprint turned 90° when only that
//! way fits. Pieces that still do not fit are named in the error.

use interlock_mesh::TriMesh;

/// Space left between two pieces on the plate, and between a piece and the bed's edge, in the
/// plate's units (mm when the pieces are in mm).
pub const PLATE_SPACING: f64 = 3.0;

/// Why a layout failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LayoutError {
    /// The bed is too small for these pieces (numbered from 1).
    #[error(
        "pieces {} do not fit on a {bed_x}×{bed_y} bed with {PLATE_SPACING} mm between pieces (they need about {needed_x:.0}×{needed_y:.0}); give a larger bed or a smaller voxel size",
        .pieces.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ")
    )]
    DoesNotFit {
        /// The pieces left over.
        pieces: Vec<usize>,
        /// The bed.
        bed_x: f64,
        /// The bed.
        bed_y: f64,
        /// The smallest bed holding every piece in one row of shelves, roughly.
        needed_x: f64,
        /// See `needed_x`.
        needed_y: f64,
    },
}

/// The rotation taking direction `d` (index as [`interlock_model::Direction`]: −x, +x, −y, +y,
/// −z, +z) to −z.
fn rest_on(d: usize, p: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = p;
    match d {
        0 => [-z, y, x],
        1 => [z, y, -x],
        2 => [x, -z, y],
        3 => [x, z, -y],
        5 => [x, -y, -z],
        _ => p,
    }
}

/// The direction (0..6) of the largest flat face of `mesh`: the most triangle area with that
/// outward normal lying on the bounding plane on that side; the lowest direction on a tie.
pub fn largest_flat_face(mesh: &TriMesh) -> usize {
    let (lo, hi) = mesh.bounds();
    let extent = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let eps = 1e-6 * extent.max(1e-12);
    let mut area = [0.0f64; 6];
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|i| mesh.positions()[i as usize]);
        let e1 = [0, 1, 2].map(|k| b[k] - a[k]);
        let e2 = [0, 1, 2].map(|k| c[k] - a[k]);
        let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len == 0.0 {
            continue;
        }
        for axis in 0..3 {
            if n[axis].abs() < 0.999 * len {
                continue;
            }
            let positive = n[axis] > 0.0;
            let plane = if positive { hi[axis] } else { lo[axis] };
            if [a, b, c].iter().all(|p| (p[axis] - plane).abs() <= eps) {
                area[axis * 2 + usize::from(positive)] += len / 2.0;
            }
        }
    }
    (0..6).fold(0, |best, d| if area[d] > area[best] * (1.0 + 1e-9) { d } else { best })
}

/// `meshes` on one plate of `bed` (x, y): each rotated onto its largest flat face and moved to
/// its place, in the order given.
///
/// # Errors
/// [`LayoutError::DoesNotFit`] naming the pieces that find no room.
pub fn lay_out(meshes: &[TriMesh], bed: [f64; 2]) -> Result<Vec<TriMesh>, LayoutError> {
    let rested: Vec<TriMesh> = meshes
        .iter()
        .map(|m| {
            let d = largest_flat_face(m);
            m.clone().map_positions(|p| rest_on(d, p))
        })
        .collect();
    let footprint = |m: &TriMesh| {
        let (lo, hi) = m.bounds();
        [hi[0] - lo[0], hi[1] - lo[1]]
    };
    // Tallest footprint (y) first, so shelves are tight; the index breaks ties.
    let mut order: Vec<usize> = (0..rested.len()).collect();
    let deep = |i: usize| {
        let f = footprint(&rested[i]);
        f[0].min(f[1])
    };
    order.sort_by(|&a, &b| deep(b).total_cmp(&deep(a)).then(a.cmp(&b)));
    let s = PLATE_SPACING;
    let (mut x, mut y, mut shelf) = (s, s, 0.0f64);
    let mut placed: Vec<Option<TriMesh>> = vec![None; rested.len()];
    let mut left = Vec::new();
    for &i in &order {
        let [w, h] = footprint(&rested[i]);
        // Lie the long side along x (rows), unless only the other way fits this shelf.
        let mut turns = if w >= h { vec![false, true] } else { vec![true, false] };
        turns.dedup();
        let fits = |w: f64, h: f64, x: f64, y: f64| x + w + s <= bed[0] + 1e-9 && y + h + s <= bed[1] + 1e-9;
        let mut done = false;
        for _pass in 0..2 {
            for &turn in &turns {
                let (pw, ph) = if turn { (h, w) } else { (w, h) };
                if fits(pw, ph, x, y) {
                    let m =
                        if turn { rested[i].clone().map_positions(|[a, b, c]| [-b, a, c]) } else { rested[i].clone() };
                    let (lo, _) = m.bounds();
                    let (dx, dy, dz) = (x - lo[0], y - lo[1], -lo[2]);
                    placed[i] = Some(m.map_positions(|[a, b, c]| [a + dx, b + dy, c + dz]));
                    x += pw + s;
                    shelf = shelf.max(ph);
                    done = true;
                    break;
                }
            }
            if done || x == s {
                break;
            }
            // A new shelf.
            (x, y, shelf) = (s, y + shelf + s, 0.0);
        }
        if !done {
            left.push(i + 1);
        }
    }
    if !left.is_empty() {
        left.sort_unstable();
        let area: f64 = rested.iter().map(|m| footprint(m).iter().map(|v| v + s).product::<f64>()).sum();
        let widest = rested.iter().map(|m| footprint(m)[0].max(footprint(m)[1])).fold(0.0, f64::max) + 2.0 * s;
        let side = area.sqrt().max(widest);
        return Err(LayoutError::DoesNotFit {
            pieces: left,
            bed_x: bed[0],
            bed_y: bed[1],
            needed_x: side,
            needed_y: side,
        });
    }
    Ok(placed.into_iter().map(|m| m.expect("invariant: every piece was placed")).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rest_rotations_take_each_direction_down_and_keep_handedness() {
        let unit = |d: usize| {
            let mut v = [0.0; 3];
            v[d / 2] = if d % 2 == 1 { 1.0 } else { -1.0 };
            v
        };
        for d in 0..6 {
            assert_eq!(rest_on(d, unit(d)), [0.0, 0.0, -1.0], "direction {d}");
            // Proper rotation: x × y = z is kept.
            let (ex, ey, ez) = (rest_on(d, [1.0, 0.0, 0.0]), rest_on(d, [0.0, 1.0, 0.0]), rest_on(d, [0.0, 0.0, 1.0]));
            let cross = [ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]];
            assert_eq!(cross, ez, "direction {d}");
        }
    }
}
