//! A wider set of shapes than [`crate::generated_shape`], of the kinds users bring and the
//! designer was not developed on: thin walls, 2-voxel-thick arms, several holes and tunnels,
//! rings and frames with openings, stairs with overhangs, caves carved out of boxes. Up to 12
//! cells per axis and 300–900 filled voxels, seeded, one 6-connected part each.
//!
//! Nothing here is tuned to the designer: the families cycle with the index and every size,
//! position and count is drawn uniformly. A draw outside 300–900 voxels is drawn again (the
//! next numbers of the same stream), so a shape depends only on the seed and its index.

use interlock_model::{Dims, Puzzle};

use crate::shapes::{Canvas, Draw};

/// The families [`wide_shape`] draws from, in the order the index cycles through them.
pub const WIDE_FAMILIES: [&str; 6] =
    ["thin_walls", "arms", "holes_and_tunnels", "open_ring", "stairs_overhang", "cave"];

/// Fewest and most filled voxels of a wide shape.
pub const WIDE_VOXELS: (usize, usize) = (300, 900);

impl Canvas {
    fn count(&self) -> usize {
        self.filled.iter().filter(|&&f| f).count()
    }

    /// Keeps the largest 6-connected part (ties: the one holding the lowest cell).
    fn largest_part(&mut self) {
        let n = self.filled.len();
        let mut part = vec![usize::MAX; n];
        let mut sizes = Vec::new();
        for start in 0..n {
            if !self.filled[start] || part[start] != usize::MAX {
                continue;
            }
            let id = sizes.len();
            let mut stack = vec![start];
            part[start] = id;
            let mut size = 0;
            while let Some(i) = stack.pop() {
                size += 1;
                let c = self.dims.cell(i);
                for dir in interlock_model::Direction::ALL {
                    if let Some(j) = self.dims.index(Dims::step(c, dir))
                        && self.filled[j]
                        && part[j] == usize::MAX
                    {
                        part[j] = id;
                        stack.push(j);
                    }
                }
            }
            sizes.push(size);
        }
        let Some(best) = (0..sizes.len()).max_by_key(|&i| (sizes[i], std::cmp::Reverse(i))) else { return };
        for (f, p) in self.filled.iter_mut().zip(&part) {
            *f = *f && *p == best;
        }
    }
}

/// One draw of `family`.
fn draw(family: &str, r: &mut Draw) -> Canvas {
    match family {
        "thin_walls" => {
            // A box of 1-voxel walls on a 2-voxel floor, with inner walls and a doorway in each.
            let [w, h, d] = [r.range(8, 12), r.range(8, 12), r.range(5, 9)];
            let mut g = Canvas::new(w, h, d);
            g.fill([0, 0, 0], [w, h, 2], true);
            g.fill([0, 0, 0], [1, h, d], true);
            g.fill([w - 1, 0, 0], [w, h, d], true);
            g.fill([0, 0, 0], [w, 1, d], true);
            g.fill([0, h - 1, 0], [w, h, d], true);
            for _ in 0..r.range(1, 2) {
                let x = r.range(2, w - 3);
                g.fill([x, 0, 0], [x + 1, h, d], true);
                let y = r.range(1, h - 3);
                g.fill([x, y, 2], [x + 1, y + 2, d - 1], false);
            }
            g
        }
        "arms" => {
            // A core with arms 2 voxels thick, some bent.
            let n = r.range(9, 12);
            let mut g = Canvas::new(n, n, n);
            let c = n / 2 - 1;
            g.fill([c - 1, c - 1, c - 1], [c + 3, c + 3, c + 3], true);
            for _ in 0..r.range(4, 7) {
                let axis = r.range(0, 2);
                let up = r.range(0, 1) == 1;
                let mut lo = [c, c, c];
                let mut hi = [c + 2, c + 2, c + 2];
                if up {
                    hi[axis] = n;
                } else {
                    lo[axis] = 0;
                }
                // An arm off the centre line, bent at its end.
                let side = (axis + 1 + r.range(0, 1)) % 3;
                let shift = r.range(0, 3);
                lo[side] = (lo[side] + shift).min(n - 2);
                hi[side] = lo[side] + 2;
                g.fill(lo, hi, true);
                let end = if up { n - 2 } else { 0 };
                let mut blo = lo;
                let mut bhi = hi;
                blo[axis] = end;
                bhi[axis] = end + 2;
                let bend = (side + 1) % 3;
                if bend != axis {
                    blo[bend] = blo[bend].saturating_sub(r.range(0, 3));
                    bhi[bend] = (bhi[bend] + r.range(0, 3)).min(n);
                }
                g.fill(blo, bhi, true);
            }
            g
        }
        "holes_and_tunnels" => {
            let [w, h, d] = [r.range(7, 11), r.range(7, 11), r.range(6, 9)];
            let mut g = Canvas::new(w, h, d);
            g.fill([0; 3], [w, h, d], true);
            for _ in 0..r.range(2, 4) {
                // A tunnel through the whole shape along one axis, 1×1 or 1×2.
                let axis = r.range(0, 2);
                let size = [w, h, d];
                let mut lo = [0; 3];
                let mut hi = size;
                for a in (0..3).filter(|&a| a != axis) {
                    lo[a] = r.range(1, size[a] - 3);
                    hi[a] = lo[a] + r.range(1, 2);
                }
                g.fill(lo, hi, false);
            }
            for _ in 0..r.range(1, 3) {
                // An enclosed hole.
                let at = [r.range(1, w - 3), r.range(1, h - 3), r.range(1, d - 3)];
                g.fill(at, [at[0] + r.range(1, 2), at[1] + 1, at[2] + r.range(1, 2)], false);
            }
            g
        }
        "open_ring" => {
            // A ring or frame, 2–3 voxels thick, cut open on one side.
            let [w, h, d] = [r.range(9, 12), r.range(9, 12), r.range(3, 6)];
            let t = r.range(2, 3);
            let mut g = Canvas::new(w, h, d);
            g.fill([0; 3], [w, h, d], true);
            g.fill([t, t, 0], [w - t, h - t, d], false);
            let gap = r.range(1, 3);
            let at = r.range(t, w - t - gap);
            g.fill([at, 0, 0], [at + gap, t, d], false);
            g
        }
        "stairs_overhang" => {
            // Stairs whose steps reach out over the one below.
            let [w, h, d] = [r.range(8, 12), r.range(5, 9), r.range(6, 10)];
            let steps = r.range(3, 5);
            let mut g = Canvas::new(w, h, d);
            let run = w / steps;
            for s in 0..steps {
                let top = d - s * (d - 2) / steps;
                g.fill([s * run, 0, 0], [(s + 1) * run, h, top.min(2 + s)], true);
                // The riser, and a lip hanging over the lower step.
                g.fill([s * run, 0, 0], [s * run + 2, h, top], true);
                let lip = s * run;
                g.fill([lip.saturating_sub(r.range(1, 2)), 0, top - 2], [lip + 2, h, top], true);
            }
            g
        }
        _ => {
            // A box with caves: random walks of 1-voxel-wide tunnels carved from its faces.
            let [w, h, d] = [r.range(7, 11), r.range(7, 11), r.range(6, 9)];
            let mut g = Canvas::new(w, h, d);
            g.fill([0; 3], [w, h, d], true);
            for _ in 0..r.range(2, 4) {
                let mut at = [r.range(0, w - 1), r.range(0, h - 1), 0];
                for _ in 0..r.range(8, 20) {
                    g.fill(at, at.map(|v| v + 1), false);
                    let axis = r.range(0, 2);
                    let size = [w, h, d][axis];
                    at[axis] =
                        if r.range(0, 1) == 1 { (at[axis] + 1).min(size - 1) } else { at[axis].saturating_sub(1) };
                }
            }
            g
        }
    }
}

/// Shape number `index` of the wide set drawn with `seed`: family `WIDE_FAMILIES[index % 6]`.
/// Returns the family and the shape (labels 0/1, one 6-connected part of 300–900 voxels).
pub fn wide_shape(seed: u64, index: usize) -> (&'static str, Puzzle) {
    let family = WIDE_FAMILIES[index % WIDE_FAMILIES.len()];
    let mut r = Draw(seed ^ (index as u64).wrapping_mul(0x9fb2_1c65_1e98_df25) ^ 0x5769_6465);
    loop {
        let mut g = draw(family, &mut r);
        g.largest_part();
        if (WIDE_VOXELS.0..=WIDE_VOXELS.1).contains(&g.count()) {
            return (family, g.into_puzzle());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixty_wide_shapes_are_seeded_single_parts_of_the_promised_sizes() {
        let mut families = std::collections::BTreeMap::new();
        for i in 0..60 {
            let (family, shape) = wide_shape(1, i);
            let d = shape.dims();
            assert!(d.w <= 12 && d.h <= 12 && d.d <= 12, "{family} {i}: {d:?}");
            let n = shape.filled_voxels();
            assert!((WIDE_VOXELS.0..=WIDE_VOXELS.1).contains(&n), "{family} {i}: {n} voxels");
            assert_eq!(shape.shape_components(), 1, "{family} {i}: one part");
            assert_eq!(wide_shape(1, i).1, shape, "{family} {i}: the same seed, the same shape");
            *families.entry(family).or_insert(0) += 1;
        }
        assert_eq!(families.len(), WIDE_FAMILIES.len());
        assert!(families.values().all(|&n| n == 10), "{families:?}");
        assert_ne!(wide_shape(2, 0).1, wide_shape(1, 0).1, "another seed, another shape");
    }
}
