//! A voxel puzzle: a grid whose cells are empty (label 0) or belong to one of K pieces
//! (labels 1..K; label `v` is piece `v − 1`, shown to users as `P{v}`).

use crate::{Cell, Dims, Direction, LabelLayout, ParseError};

/// Largest number of pieces a puzzle can have (labels are stored as bytes).
pub const MAX_PIECES: usize = 255;

/// The range a voxel size must lie in. Every consumer turns sizes into `f32` (motion files,
/// meshes, pictures) and multiplies them by a grid of up to [`crate::MAX_DIM`] cells or by a
/// millimetre scale; within these bounds all of that stays finite and distinct from zero.
pub const VOXEL_SIZE_RANGE: std::ops::RangeInclusive<f64> = 1e-9..=1e9;

/// A labelled voxel grid: the shape, and which piece every filled cell belongs to.
///
/// Constructed only through [`Puzzle::new`], which checks that the labels are 1..K with every
/// piece non-empty, so the rest of Interlock can trust it. A `.vol` volume is a puzzle with one
/// piece.
#[derive(Clone, Debug, PartialEq)]
pub struct Puzzle {
    dims: Dims,
    voxel_size: [f64; 3],
    labels: Vec<u8>,
    num_pieces: usize,
    generation_minutes: Option<f64>,
    layout: LabelLayout,
}

impl Puzzle {
    /// A puzzle from its grid, voxel size and labels (x fastest, then y, then z).
    ///
    /// # Errors
    /// [`ParseError::MissingLabels`]/[`ParseError::ExtraData`] when `labels` does not have
    /// `dims.cells()` entries, [`ParseError::TooManyPieces`], [`ParseError::EmptyPiece`] when a
    /// label between 1 and the largest is unused, [`ParseError::NoVoxels`] when all are 0.
    pub fn new(dims: Dims, voxel_size: [f64; 3], labels: Vec<u8>) -> Result<Puzzle, ParseError> {
        if labels.len() < dims.cells() {
            return Err(ParseError::MissingLabels {
                found: labels.len(),
                wanted: dims.cells(),
                dims: format!("{}x{}x{}", dims.w, dims.h, dims.d),
            });
        }
        if labels.len() > dims.cells() {
            return Err(ParseError::ExtraData {
                line: 0,
                found: labels[dims.cells()].to_string(),
                cells: dims.cells(),
                dims: format!("{}x{}x{}", dims.w, dims.h, dims.d),
            });
        }
        for s in voxel_size {
            if !VOXEL_SIZE_RANGE.contains(&s) {
                return Err(ParseError::BadVoxelSize { found: s });
            }
        }
        let mut used = [false; MAX_PIECES + 1];
        for &l in &labels {
            used[l as usize] = true;
        }
        let num_pieces = (1..=MAX_PIECES).rev().find(|&l| used[l]).unwrap_or(0);
        if num_pieces == 0 {
            return Err(ParseError::NoVoxels);
        }
        if let Some(label) = (1..num_pieces).find(|&l| !used[l]) {
            return Err(ParseError::EmptyPiece { label, max: num_pieces });
        }
        Ok(Puzzle { dims, voxel_size, labels, num_pieces, generation_minutes: None, layout: LabelLayout::Flat })
    }

    /// The same puzzle with the "generation time" header of the authors' files (CPU minutes).
    pub fn with_generation_minutes(mut self, minutes: Option<f64>) -> Puzzle {
        self.generation_minutes = minutes;
        self
    }

    /// The same puzzle, written with labels laid out as `layout`.
    pub fn with_layout(mut self, layout: LabelLayout) -> Puzzle {
        self.layout = layout;
        self
    }

    /// How the file it came from laid out its labels (kept so files round-trip byte for byte).
    pub fn layout(&self) -> LabelLayout {
        self.layout
    }

    /// The grid size.
    pub fn dims(&self) -> Dims {
        self.dims
    }

    /// Edge lengths of one voxel along x, y, z (used only for meshes and animations).
    pub fn voxel_size(&self) -> [f64; 3] {
        self.voxel_size
    }

    /// The generation time stored in the file header, in CPU minutes, if any.
    pub fn generation_minutes(&self) -> Option<f64> {
        self.generation_minutes
    }

    /// The labels, x fastest: 0 empty, `v` piece `v − 1`.
    pub fn labels(&self) -> &[u8] {
        &self.labels
    }

    /// K, the number of pieces.
    pub fn num_pieces(&self) -> usize {
        self.num_pieces
    }

    /// The piece (0-based) at `cell`, or `None` for an empty or outside cell.
    pub fn piece_at(&self, cell: Cell) -> Option<usize> {
        let l = self.labels[self.dims.index(cell)?];
        (l > 0).then(|| l as usize - 1)
    }

    /// The cells of piece `piece` (0-based), in label-index order.
    pub fn piece_cells(&self, piece: usize) -> Vec<Cell> {
        let label = (piece + 1) as u8;
        (0..self.labels.len()).filter(|&i| self.labels[i] == label).map(|i| self.dims.cell(i)).collect()
    }

    /// The number of voxels of every piece.
    pub fn piece_sizes(&self) -> Vec<usize> {
        let mut sizes = vec![0; self.num_pieces];
        for &l in &self.labels {
            if l > 0 {
                sizes[l as usize - 1] += 1;
            }
        }
        sizes
    }

    /// The puzzle's shape: its filled cells as one piece (label 1), same grid and voxel size, as
    /// a `.vol` holds it. Design starts from it; a designed puzzle is checked against it.
    pub fn shape(&self) -> Puzzle {
        let labels = self.labels.iter().map(|&l| u8::from(l > 0)).collect();
        // A puzzle has a filled cell, so its shape is one valid piece.
        Puzzle::new(self.dims, self.voxel_size, labels)
            .expect("invariant: the filled cells of a puzzle are a valid shape")
    }

    /// Number of filled cells.
    pub fn filled_voxels(&self) -> usize {
        self.labels.iter().filter(|&&l| l > 0).count()
    }

    /// Number of empty cells of the grid.
    pub fn empty_voxels(&self) -> usize {
        self.labels.len() - self.filled_voxels()
    }

    /// Pieces (0-based) whose voxels are not one 6-connected set.
    pub fn disconnected_pieces(&self) -> Vec<usize> {
        let mut seen = vec![false; self.labels.len()];
        let mut components = vec![0usize; self.num_pieces];
        for start in 0..self.labels.len() {
            let label = self.labels[start];
            if label == 0 || seen[start] {
                continue;
            }
            components[label as usize - 1] += 1;
            self.flood(start, &mut seen, |l| l == label);
        }
        (0..self.num_pieces).filter(|&p| components[p] > 1).collect()
    }

    /// Whether the piece at cell index `i` stays one 6-connected set without that voxel: its
    /// neighbours of the same piece still reach each other. The designer asks this of every
    /// voxel it would hand to another piece; the search stops as soon as they meet, usually a
    /// few cells around `i`, where [`Puzzle::disconnected_pieces`] floods the whole grid.
    pub fn stays_connected_without(&self, i: usize) -> bool {
        let label = self.labels[i];
        let c = self.dims.cell(i);
        let same = |j: usize| self.labels[j] == label && j != i;
        let ends: Vec<usize> =
            Direction::ALL.iter().filter_map(|&d| self.dims.index(Dims::step(c, d))).filter(|&j| same(j)).collect();
        let Some(&start) = ends.first() else { return true };
        let mut seen = std::collections::HashSet::from([start]);
        let mut queue = std::collections::VecDeque::from([start]);
        let mut left = ends.len() - 1;
        while let Some(j) = queue.pop_front() {
            if left == 0 {
                return true;
            }
            let cj = self.dims.cell(j);
            for d in Direction::ALL {
                if let Some(k) = self.dims.index(Dims::step(cj, d))
                    && same(k)
                    && seen.insert(k)
                {
                    left -= usize::from(ends.contains(&k));
                    queue.push_back(k);
                }
            }
        }
        left == 0
    }

    /// Number of 6-connected parts of the filled cells, whatever their labels (1 for a shape
    /// that holds together).
    pub fn shape_components(&self) -> usize {
        let mut seen = vec![false; self.labels.len()];
        let mut count = 0;
        for start in 0..self.labels.len() {
            if self.labels[start] != 0 && !seen[start] {
                count += 1;
                self.flood(start, &mut seen, |l| l != 0);
            }
        }
        count
    }

    /// Empty cells not 6-connected to the outside of the grid (the paper's E in Table 1).
    pub fn holes(&self) -> usize {
        let mut seen = vec![false; self.labels.len()];
        for i in 0..self.labels.len() {
            let c = self.dims.cell(i);
            let on_border = Direction::ALL.iter().any(|&d| self.dims.index(Dims::step(c, d)).is_none());
            if on_border && self.labels[i] == 0 && !seen[i] {
                self.flood(i, &mut seen, |l| l == 0);
            }
        }
        (0..self.labels.len()).filter(|&i| self.labels[i] == 0 && !seen[i]).count()
    }

    /// Marks in `seen` every cell 6-connected to `start` through cells whose label passes `keep`.
    fn flood(&self, start: usize, seen: &mut [bool], keep: impl Fn(u8) -> bool) {
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(i) = stack.pop() {
            let c = self.dims.cell(i);
            for d in Direction::ALL {
                if let Some(j) = self.dims.index(Dims::step(c, d))
                    && !seen[j]
                    && keep(self.labels[j])
                {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(labels: &[u8], n: usize) -> Puzzle {
        Puzzle::new(Dims::new(n, n, n), [1.0; 3], labels.to_vec()).expect("valid")
    }

    #[test]
    fn labels_must_be_contiguous_and_non_empty() {
        let d = Dims::new(2, 1, 1);
        assert_eq!(Puzzle::new(d, [1.0; 3], vec![1, 3]), Err(ParseError::EmptyPiece { label: 2, max: 3 }));
        assert_eq!(Puzzle::new(d, [1.0; 3], vec![0, 0]), Err(ParseError::NoVoxels));
        assert!(matches!(Puzzle::new(d, [1.0; 3], vec![1]), Err(ParseError::MissingLabels { .. })));
        assert!(matches!(Puzzle::new(d, [1.0; 3], vec![1, 1, 1]), Err(ParseError::ExtraData { .. })));
        assert!(matches!(Puzzle::new(d, [0.0, 1.0, 1.0], vec![1, 1]), Err(ParseError::BadVoxelSize { .. })));
    }

    #[test]
    fn a_hollow_cube_has_one_hole_and_a_split_piece_is_reported() {
        let mut labels = vec![1u8; 27];
        labels[13] = 0;
        let p = cube(&labels, 3);
        assert_eq!(p.holes(), 1);
        assert_eq!(p.filled_voxels(), 26);
        assert!(p.disconnected_pieces().is_empty());
        let split = Puzzle::new(Dims::new(3, 1, 1), [1.0; 3], vec![1, 2, 1]).expect("valid");
        assert_eq!(split.disconnected_pieces(), vec![0]);
        assert_eq!(split.holes(), 0);
        assert_eq!(split.shape_components(), 1);
        let apart = Puzzle::new(Dims::new(3, 1, 1), [1.0; 3], vec![1, 0, 1]).expect("valid");
        assert_eq!(apart.shape_components(), 2);
        assert_eq!(split.piece_sizes(), vec![2, 1]);
    }

    /// The local test agrees with flooding the whole grid, for every voxel of many random
    /// puzzles whose piece is whole (three labels in 4³ with a few empty cells).
    #[test]
    fn staying_connected_without_a_voxel_is_what_the_whole_flood_says() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as u32
        };
        let (mut split, mut whole) = (0, 0);
        for _ in 0..200 {
            // Three pieces grown from seeds one random neighbour at a time: whole pieces with
            // thin parts and a few cells left empty.
            let dims = Dims::new(4, 4, 4);
            let mut labels = vec![0u8; 64];
            for label in 1..=3 {
                labels[next() as usize % 64] = label;
            }
            for _ in 0..400 {
                let i = next() as usize % 64;
                let d = Direction::from_index(next() as usize % 6);
                if labels[i] != 0
                    && let Some(j) = dims.index(Dims::step(dims.cell(i), d))
                    && labels[j] == 0
                {
                    labels[j] = labels[i];
                }
            }
            let Ok(p) = Puzzle::new(Dims::new(4, 4, 4), [1.0; 3], labels.clone()) else { continue };
            let split_already = p.disconnected_pieces();
            for i in (0..64).filter(|&i| labels[i] != 0) {
                let piece = labels[i] as usize - 1;
                if split_already.contains(&piece) {
                    continue;
                }
                let mut without = labels.clone();
                without[i] = 0;
                let flood = Puzzle::new(Dims::new(4, 4, 4), [1.0; 3], without)
                    .map_or(true, |q| !q.disconnected_pieces().contains(&piece));
                assert_eq!(p.stays_connected_without(i), flood, "voxel {i} of {labels:?}");
                if flood { whole += 1 } else { split += 1 }
            }
        }
        assert!(split > 100 && whole > 100, "both answers are tested: {split} split, {whole} whole");
    }
}
