//! The box of cells a puzzle lives in, and its x-fastest cell numbering
//! (docs/notes/formats.md §1: `index = z·H·W + y·W + x`).

use crate::Direction;

/// Largest grid size per axis the analysis takes: the solver keeps the cells of a piece on one
/// grid line as one 64-bit mask (`interlock_solver`'s shapes). Here so that what makes grids
/// (the voxeliser, the studio) can refuse larger ones without depending on the solver.
pub const MAX_SOLVER_DIM: usize = 64;

/// Width, height and depth of the grid (X, Y and Z sizes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dims {
    /// X size.
    pub w: usize,
    /// Y size.
    pub h: usize,
    /// Z size.
    pub d: usize,
}

/// Integer cell coordinates.
pub type Cell = [i32; 3];

impl Dims {
    /// The grid `w × h × d`.
    pub fn new(w: usize, h: usize, d: usize) -> Dims {
        Dims { w, h, d }
    }

    /// The sizes as an array `[W, H, D]`.
    pub fn as_array(self) -> [usize; 3] {
        [self.w, self.h, self.d]
    }

    /// Number of cells.
    #[inline]
    pub fn cells(self) -> usize {
        self.w * self.h * self.d
    }

    /// The cell at label index `i` (`i < cells()`).
    #[inline]
    pub fn cell(self, i: usize) -> Cell {
        let x = i % self.w;
        let y = (i / self.w) % self.h;
        let z = i / (self.w * self.h);
        [x as i32, y as i32, z as i32]
    }

    /// The label index of `c`, or `None` when it lies outside the grid.
    #[inline]
    pub fn index(self, c: Cell) -> Option<usize> {
        let [x, y, z] = c;
        if x < 0 || y < 0 || z < 0 {
            return None;
        }
        let (x, y, z) = (x as usize, y as usize, z as usize);
        (x < self.w && y < self.h && z < self.d).then(|| (z * self.h + y) * self.w + x)
    }

    /// The face neighbour of `c` in direction `dir` (may lie outside the grid).
    #[inline]
    pub fn step(c: Cell, dir: Direction) -> Cell {
        let u = dir.unit();
        [c[0] + u[0], c[1] + u[1], c[2] + u[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_cell_are_inverse() {
        let dims = Dims::new(3, 4, 5);
        for i in 0..dims.cells() {
            assert_eq!(dims.index(dims.cell(i)), Some(i));
        }
        assert_eq!(dims.index([3, 0, 0]), None);
        assert_eq!(dims.index([0, -1, 0]), None);
        assert_eq!(dims.index([1, 0, 0]), Some(1));
        assert_eq!(dims.index([0, 1, 0]), Some(3));
        assert_eq!(dims.index([0, 0, 1]), Some(12));
    }
}
