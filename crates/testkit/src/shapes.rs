//! Varied voxel shapes to design puzzles on, so the designer is measured away from the paper's
//! cubes: boxes, L/T/U and cross shapes, plates, thin frames, staircases, tunnels, shapes with
//! holes and random blobs, 5–9 cells per axis, seeded.
//!
//! Every shape is one 6-connected part. Some have a concavity a key can start from, some only an
//! enclosed voxel (the designer empties one, like the paper's E1 models), which is what a user's
//! shapes look like too. Nothing here is tuned to the designer: families and sizes are drawn
//! uniformly.

use interlock_model::{Dims, Puzzle};

/// The families [`generated_shape`] draws from, in the order the index cycles through them.
pub const SHAPE_FAMILIES: [&str; 10] =
    ["box_hole", "l_shape", "t_shape", "u_shape", "plate", "frame", "steps", "tunnel", "cross", "blob"];

/// A small deterministic generator (SplitMix64), so the shapes do not depend on a crate's
/// random-number algorithm staying the same across versions.
pub(crate) struct Draw(pub(crate) u64);

impl Draw {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `lo..=hi`.
    pub(crate) fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() % (hi - lo + 1) as u64) as usize
    }
}

/// Cells of a grid being drawn.
pub(crate) struct Canvas {
    pub(crate) dims: Dims,
    pub(crate) filled: Vec<bool>,
}

impl Canvas {
    pub(crate) fn new(w: usize, h: usize, d: usize) -> Canvas {
        let dims = Dims::new(w, h, d);
        Canvas { dims, filled: vec![false; dims.cells()] }
    }

    /// Sets every cell of the box `lo..hi` (clipped to the grid) to `value`.
    pub(crate) fn fill(&mut self, lo: [usize; 3], hi: [usize; 3], value: bool) {
        for z in lo[2]..hi[2].min(self.dims.d) {
            for y in lo[1]..hi[1].min(self.dims.h) {
                for x in lo[0]..hi[0].min(self.dims.w) {
                    self.filled[(z * self.dims.h + y) * self.dims.w + x] = value;
                }
            }
        }
    }

    pub(crate) fn into_puzzle(self) -> Puzzle {
        let labels = self.filled.iter().map(|&f| u8::from(f)).collect();
        Puzzle::new(self.dims, [1.0; 3], labels).expect("invariant: a 0/1 grid within the limits")
    }
}

/// Shape number `index` of the set drawn with `seed`: family `SHAPE_FAMILIES[index % 10]`, sizes
/// drawn from `seed` and `index`. Returns the family name and the shape (labels 0/1, one part).
pub fn generated_shape(seed: u64, index: usize) -> (&'static str, Puzzle) {
    let family = SHAPE_FAMILIES[index % SHAPE_FAMILIES.len()];
    let mut r = Draw(seed ^ (index as u64).wrapping_mul(0xd1b5_4a32_d192_ed03));
    r.next();
    let mut c;
    match family {
        "box_hole" => {
            let [w, h, d] = [r.range(5, 7), r.range(5, 7), r.range(4, 6)];
            c = Canvas::new(w, h, d);
            c.fill([0; 3], [w, h, d], true);
            let at = [r.range(1, w - 2), r.range(1, h - 2), r.range(1, d - 2)];
            c.fill(at, at.map(|v| v + 1), false);
        }
        "l_shape" | "t_shape" | "u_shape" | "cross" => {
            // A 2D letter in x/y, extruded along z.
            let [w, h, d] = [r.range(6, 9), r.range(6, 9), r.range(3, 5)];
            let (bw, bh) = (r.range(2, w / 2), r.range(2, h / 2));
            c = Canvas::new(w, h, d);
            match family {
                "l_shape" => {
                    c.fill([0, 0, 0], [bw, h, d], true);
                    c.fill([0, 0, 0], [w, bh, d], true);
                }
                "t_shape" => {
                    c.fill([0, h - bh, 0], [w, h, d], true);
                    let x0 = (w - bw) / 2;
                    c.fill([x0, 0, 0], [x0 + bw, h, d], true);
                }
                "u_shape" => {
                    c.fill([0, 0, 0], [bw, h, d], true);
                    c.fill([w - bw, 0, 0], [w, h, d], true);
                    c.fill([0, 0, 0], [w, bh, d], true);
                }
                _ => {
                    let (x0, y0) = ((w - bw) / 2, (h - bh) / 2);
                    c.fill([x0, 0, 0], [x0 + bw, h, d], true);
                    c.fill([0, y0, 0], [w, y0 + bh, d], true);
                }
            }
        }
        "plate" => {
            // Thin and wide, like Mario or Shelf.
            let [w, h, d] = [r.range(7, 9), r.range(7, 9), 3];
            c = Canvas::new(w, h, d);
            c.fill([0; 3], [w, h, d], true);
            // A notch in one edge.
            let x0 = r.range(1, w - 3);
            c.fill([x0, 0, 0], [x0 + 2, r.range(1, 3), d], false);
        }
        "frame" => {
            // A rectangular ring of width 2 or 3.
            let [w, h, d] = [r.range(7, 9), r.range(7, 9), r.range(3, 4)];
            let t = r.range(2, 3);
            c = Canvas::new(w, h, d);
            c.fill([0; 3], [w, h, d], true);
            c.fill([t, t, 0], [w - t, h - t, d], false);
        }
        "steps" => {
            let [w, h, d] = [r.range(6, 8), r.range(5, 7), r.range(5, 7)];
            let steps = r.range(2, 4);
            c = Canvas::new(w, h, d);
            for s in 0..steps {
                let height = d - s * (d - 1) / steps;
                c.fill([s * w / steps, 0, 0], [(s + 1) * w / steps, h, height], true);
            }
        }
        "tunnel" => {
            let [w, h, d] = [r.range(5, 7), r.range(5, 7), r.range(5, 7)];
            c = Canvas::new(w, h, d);
            c.fill([0; 3], [w, h, d], true);
            let (x0, y0) = (r.range(1, w - 3), r.range(1, h - 3));
            c.fill([x0, y0, 0], [x0 + 2, y0 + 1, d], false);
        }
        _ => {
            // A random blob: overlapping boxes, each touching the first.
            let [w, h, d] = [r.range(6, 9), r.range(6, 9), r.range(5, 8)];
            c = Canvas::new(w, h, d);
            let core_lo = [w / 4, h / 4, d / 4];
            let core_hi = [w - w / 4, h - h / 4, d - d / 4];
            c.fill(core_lo, core_hi, true);
            for _ in 0..r.range(3, 5) {
                let lo = [r.range(0, w - 2), r.range(0, h - 2), r.range(0, d - 2)];
                // Stretch the box until it overlaps the core, so the union stays one part.
                let hi = [0, 1, 2].map(|a| {
                    let size = [w, h, d][a];
                    (lo[a] + r.range(2, size / 2 + 1)).max(core_lo[a] + 1).min(size)
                });
                let lo = [0, 1, 2].map(|a| lo[a].min(core_hi[a] - 1));
                c.fill(lo, hi, true);
            }
        }
    }
    (family, c.into_puzzle())
}

/// `loose` unit cubes in a closed box with a `cavity`³ hollow (the box is the last piece):
/// nothing can ever come out, so the kernel graph is every placement of the distinct cubes in
/// the hollow, `c³!/(c³−m)!` configurations (46 k for 6 and 2, 10^6 for 10 and 2, 10^7 for 6
/// and 3). Cubes start in the hollow's first cells. The solver's worst case: many loose pieces,
/// every subset movable.
pub fn loose_cubes_in_box(cavity: usize, loose: usize) -> Puzzle {
    let n = cavity + 2;
    let dims = Dims::new(n, n, n);
    let frame = (loose + 1) as u8;
    let mut labels = vec![frame; dims.cells()];
    let mut placed = 0;
    for z in 1..=cavity {
        for y in 1..=cavity {
            for x in 1..=cavity {
                let i = x + n * (y + n * z);
                labels[i] = if placed < loose { placed as u8 + 1 } else { 0 };
                placed += 1;
            }
        }
    }
    Puzzle::new(dims, [1.0; 3], labels).expect("invariant: a valid box")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_gives_one_part_of_a_useful_size_and_is_reproducible() {
        for seed in [1, 2, 3] {
            for i in 0..30 {
                let (family, p) = generated_shape(seed, i);
                assert_eq!(p.shape_components(), 1, "{family} {seed}/{i} is one part");
                let n = p.filled_voxels();
                assert!((40..=600).contains(&n), "{family} {seed}/{i}: {n} voxels");
                assert!(p.dims().as_array().iter().all(|&a| (3..=9).contains(&a)));
                assert_eq!(generated_shape(seed, i).1, p);
            }
        }
        assert_ne!(generated_shape(1, 0).1, generated_shape(2, 0).1, "another seed, another shape");
    }
}
