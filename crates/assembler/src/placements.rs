//! The exact-cover rows (every placement of every piece, in all 24 rotations), the
//! target's own symmetries and the canonical form of an assembly under them.

use interlock_model::rotate;
use rustc_hash::{FxHashMap, FxHashSet};

use crate::{AssembleError, AssemblyProblem, Cell};

/// `cells` moved so their minimum corner is the origin, sorted.
fn normalised(mut cells: Vec<Cell>) -> Vec<Cell> {
    let lo = [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().unwrap_or(0));
    for c in &mut cells {
        *c = [0, 1, 2].map(|a| c[a] - lo[a]);
    }
    cells.sort_unstable();
    cells
}

/// The distinct orientations of a piece, normalised.
fn orientations(cells: &[Cell]) -> Vec<Vec<Cell>> {
    let mut seen = FxHashSet::default();
    (0..24)
        .map(|t| normalised(cells.iter().map(|&c| rotate(t, c)).collect()))
        .filter(|o| seen.insert(o.clone()))
        .collect()
}

/// One shape class per piece: pieces equal up to rotation and translation share a class.
pub(crate) fn shape_classes(pieces: &[Vec<Cell>]) -> Vec<u8> {
    let mut ids: FxHashMap<Vec<Cell>, u8> = FxHashMap::default();
    pieces
        .iter()
        .map(|p| {
            let key = orientations(p).into_iter().min().unwrap_or_default();
            let next = ids.len() as u8 + 1;
            *ids.entry(key).or_insert(next)
        })
        .collect()
}

/// The exact-cover options: item 1..=K the pieces, then the required cells, then the optional.
pub(crate) struct Table {
    pub options: Vec<Vec<usize>>,
    pub required: usize,
    pub optional: usize,
    /// Item → cell index in the target's box (x fastest).
    item_cell: Vec<usize>,
}

impl Table {
    pub(crate) fn new(problem: &AssemblyProblem, budget: usize, cell_budget: usize) -> Result<Table, AssembleError> {
        let k = problem.pieces.len();
        let [w, h, d] = problem.dims.map(|v| v as i32);
        let index = |c: Cell| (c[0] + w * (c[1] + h * c[2])) as usize;
        let inside = |c: Cell| (0..3).all(|a| c[a] >= 0 && c[a] < [w, h, d][a]);
        // Item number of every cell of the box (0: not part of the target).
        let mut item = vec![0usize; problem.dims.iter().product()];
        let mut item_cell = vec![usize::MAX; k + 1];
        for (n, &c) in problem.required.iter().chain(&problem.optional).filter(|&&c| inside(c)).enumerate() {
            item[index(c)] = k + 1 + n;
            item_cell.push(index(c));
        }
        let required = problem.required.iter().filter(|&&c| inside(c)).count();
        let optional = item_cell.len() - 1 - k - required;
        let mut options = Vec::new();
        let mut cells_held = 0usize;
        for (p, cells) in problem.pieces.iter().enumerate() {
            for o in orientations(cells) {
                let size = [0, 1, 2].map(|a| o.iter().map(|c| c[a]).max().unwrap_or(0) + 1);
                for z in 0..=(d - size[2]) {
                    for y in 0..=(h - size[1]) {
                        for x in 0..=(w - size[0]) {
                            let mut row = Vec::with_capacity(o.len() + 1);
                            row.push(p + 1);
                            let fits = o.iter().all(|c| {
                                let i = item[index([c[0] + x, c[1] + y, c[2] + z])];
                                row.push(i);
                                i != 0
                            });
                            if fits {
                                row[1..].sort_unstable();
                                cells_held += row.len();
                                if cells_held > cell_budget {
                                    return Err(AssembleError::over_cell_budget(cell_budget));
                                }
                                options.push(row);
                                if options.len() > budget {
                                    return Err(AssembleError::TooManyPlacements(budget));
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(Table { options, required, optional, item_cell })
    }

    pub(crate) fn cell_of_item(&self, item: usize) -> usize {
        self.item_cell[item]
    }
}

/// The rotations that map the target (required and optional cells) onto itself, each with
/// the shift that brings the rotated target back onto its own cells.
pub(crate) struct Symmetry {
    rotations: Vec<(usize, Cell)>,
}

impl Symmetry {
    pub(crate) fn of(problem: &AssemblyProblem) -> Symmetry {
        let all: Vec<Cell> = problem.required.iter().chain(&problem.optional).copied().collect();
        let lo_of = |cells: &[Cell]| [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().unwrap_or(0));
        let image = |t: usize, cells: &[Cell], shift: Cell| {
            let mut v: Vec<Cell> =
                cells.iter().map(|&c| rotate(t, c)).map(|c| [0, 1, 2].map(|a| c[a] + shift[a])).collect();
            v.sort_unstable();
            v
        };
        let base = lo_of(&all);
        let (req0, opt0) = (image(0, &problem.required, [0; 3]), image(0, &problem.optional, [0; 3]));
        let rotations = (0..24)
            .filter_map(|t| {
                let rotated: Vec<Cell> = all.iter().map(|&c| rotate(t, c)).collect();
                let lo = lo_of(&rotated);
                let shift = [0, 1, 2].map(|a| base[a] - lo[a]);
                (image(t, &problem.required, shift) == req0 && image(t, &problem.optional, shift) == opt0)
                    .then_some((t, shift))
            })
            .collect();
        Symmetry { rotations }
    }

    pub(crate) fn len(&self) -> usize {
        self.rotations.len()
    }

    /// The smallest image of the assembly `labels` (pieces replaced by their class) under the
    /// target's rotations: equal for assemblies that differ by a rotation of the whole or by
    /// swapping identical pieces.
    pub(crate) fn canonical(&self, labels: &[u8], classes: &[u8], dims: [usize; 3]) -> Vec<(Cell, u8)> {
        let [w, h, _] = dims;
        let filled: Vec<(Cell, u8)> = (0..labels.len())
            .filter(|&i| labels[i] != 0)
            .map(|i| ([(i % w) as i32, ((i / w) % h) as i32, (i / (w * h)) as i32], classes[labels[i] as usize - 1]))
            .collect();
        self.rotations
            .iter()
            .map(|&(t, shift)| {
                let mut image: Vec<(Cell, u8)> = filled
                    .iter()
                    .map(|&(c, k)| {
                        let r = rotate(t, c);
                        ([0, 1, 2].map(|a| r[a] + shift[a]), k)
                    })
                    .collect();
                image.sort_unstable();
                image
            })
            .min()
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientations_count_a_shapes_own_symmetry() {
        assert_eq!(orientations(&[[0, 0, 0]]).len(), 1);
        assert_eq!(orientations(&[[0, 0, 0], [1, 0, 0]]).len(), 3);
        assert_eq!(orientations(&[[0, 0, 0], [1, 0, 0], [0, 1, 0]]).len(), 12);
        assert_eq!(orientations(&[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]).len(), 24);
    }
}
