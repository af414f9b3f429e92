//! Between `.xmpuzzle` and the authors' `.puz`.

use interlock_model::{Dims, Puzzle, rotate};

use crate::{CellState, Part, Placement, Problem, Shape, XmError, XmPuzzle};

/// The comment line that carries the voxel size.
const VOXEL_SIZE_TAG: &str = "interlock: voxel_size";

/// The comment line that carries the `.puz` label of each placement of problem 1.
const LABELS_TAG: &str = "interlock: piece labels";

/// One distinct solid of a puzzle: its cells (from the origin of its box) and its copies as
/// (`.puz` label, placement), in the order of their labels.
struct Solid {
    cells: Vec<[i32; 3]>,
    copies: Vec<(usize, Placement)>,
}

/// The smallest coordinate along each axis.
fn low_corner(cells: &[[i32; 3]]) -> [i32; 3] {
    [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().unwrap_or(0))
}

/// `cells` sorted, to compare solids.
fn normalised(mut cells: Vec<[i32; 3]>) -> Vec<[i32; 3]> {
    cells.sort_unstable();
    cells
}

impl XmPuzzle {
    /// One shape per distinct solid (cropped to its box, named "Piece k" after its first
    /// piece), with a count when several pieces are that solid (in any rotation), as BurrTools
    /// lists identical pieces, so that its count treats them as interchangeable (the count of
    /// the `.puz`); the whole as the result shape ("Result", the full grid so the dims survive),
    /// one problem, and the assembly that puts every piece where it is. The placements are in
    /// part order (copies of one shape together); the `.puz` label of each rides in the
    /// comment, with the voxel size, so that a round trip gives the identical file.
    pub fn from_puzzle(puzzle: &Puzzle, name: &str) -> XmPuzzle {
        let dims = puzzle.dims().as_array();
        let labels = puzzle.labels();
        let mut shapes = vec![Shape {
            name: Some("Result".into()),
            dims,
            hotspot: [0; 3],
            cells: labels.iter().map(|&l| if l > 0 { CellState::Filled } else { CellState::Empty }).collect(),
            colours: Vec::new(),
        }];
        let mut solids: Vec<Solid> = Vec::new();
        for p in 0..puzzle.num_pieces() {
            let cells = puzzle.piece_cells(p);
            let lo = low_corner(&cells);
            let here = normalised(cells.iter().map(|c| [0, 1, 2].map(|a| c[a] - lo[a])).collect());
            let copy = solids.iter().enumerate().find_map(|(s, solid)| {
                (0..24).find_map(|t| {
                    let turned: Vec<[i32; 3]> = solid.cells.iter().map(|&c| rotate(t, c)).collect();
                    let shift = low_corner(&turned);
                    let moved = normalised(turned.iter().map(|c| [0, 1, 2].map(|a| c[a] - shift[a])).collect());
                    (moved == here)
                        .then(|| (s, Placement { position: [0, 1, 2].map(|a| lo[a] - shift[a]), transform: t as u8 }))
                })
            });
            match copy {
                Some((s, at)) => solids[s].copies.push((p + 1, at)),
                None => {
                    solids.push(Solid { cells: here, copies: vec![(p + 1, Placement { position: lo, transform: 0 })] })
                }
            }
        }
        let mut placements = Vec::new();
        let mut order = Vec::new();
        for Solid { cells: solid, copies } in &solids {
            let hi = [0, 1, 2].map(|a| solid.iter().map(|c| c[a]).max().unwrap_or(0));
            let box_dims = [0, 1, 2].map(|a| (hi[a] + 1) as usize);
            let mut box_cells = vec![CellState::Empty; box_dims.iter().product()];
            for c in solid {
                box_cells[c[0] as usize + box_dims[0] * (c[1] as usize + box_dims[1] * c[2] as usize)] =
                    CellState::Filled;
            }
            shapes.push(Shape {
                name: Some(format!("Piece {}", copies[0].0)),
                dims: box_dims,
                hotspot: [0; 3],
                cells: box_cells,
                colours: Vec::new(),
            });
            for &(label, at) in copies {
                order.push(label.to_string());
                placements.push(Some(at));
            }
        }
        let [a, b, c] = puzzle.voxel_size();
        let parts = solids
            .iter()
            .enumerate()
            .map(|(s, solid)| Part {
                shape: s + 1,
                min: solid.copies.len(),
                max: solid.copies.len(),
                groups: Vec::new(),
            })
            .collect();
        XmPuzzle {
            problems: vec![Problem {
                name: Some(name.to_string()),
                parts,
                result: 0,
                assemblies: vec![placements],
                colour_pairs: Vec::new(),
                max_holes: None,
            }],
            shapes,
            comment: Some(format!(
                "{VOXEL_SIZE_TAG} {a} {b} {c}\n{LABELS_TAG} {}\nwritten by interlock",
                order.join(" ")
            )),
        }
    }

    /// The `.puz` labels the comment gives the placements of problem 1 (see
    /// [`XmPuzzle::from_puzzle`]), when it gives each of 1..=`placed` once.
    fn labels_in_comment(&self, placed: usize) -> Option<Vec<u8>> {
        let line = self.tagged_line(LABELS_TAG)?;
        let labels: Vec<u8> = line.split_whitespace().map(str::parse).collect::<Result<_, _>>().ok()?;
        let mut seen = vec![false; placed + 1];
        let permutation = labels.len() == placed
            && labels.iter().all(|&l| {
                (1..=placed).contains(&usize::from(l)) && !std::mem::replace(&mut seen[usize::from(l)], true)
            });
        permutation.then_some(labels)
    }

    /// The rest of the comment's line that starts with `tag` (what Interlock writes there).
    fn tagged_line(&self, tag: &str) -> Option<&str> {
        self.comment.as_deref()?.lines().find_map(|l| l.trim().strip_prefix(tag))
    }

    /// The voxel size the comment carries, if it does.
    pub fn voxel_size(&self) -> Option<[f64; 3]> {
        let line = self.tagged_line(VOXEL_SIZE_TAG)?;
        let v: Vec<f64> = line.split_whitespace().filter_map(|w| w.parse().ok()).collect();
        (v.len() == 3 && v.iter().all(|x| x.is_finite() && *x > 0.0)).then(|| [v[0], v[1], v[2]])
    }

    /// Problem `index` (0-based), checked.
    ///
    /// # Errors
    /// [`XmError::NoSuchProblem`].
    pub fn problem(&self, index: usize) -> Result<&Problem, XmError> {
        self.problems.get(index).ok_or(XmError::NoSuchProblem { asked: index + 1, count: self.problems.len() })
    }

    /// The piece shapes of a problem, one per copy (a part with `max` copies gives `max`
    /// pieces), as their filled cells relative to the hotspot.
    ///
    /// # Errors
    /// [`XmError::Unsupported`] for pieces with variable cells.
    pub fn pieces(&self, problem: &Problem) -> Result<Vec<Vec<[i32; 3]>>, XmError> {
        let mut out = Vec::new();
        for part in &problem.parts {
            let shape = &self.shapes[part.shape];
            if shape.cells.contains(&CellState::Variable) {
                return Err(XmError::Unsupported(format!("piece shape {} has variable cells", part.shape)));
            }
            let h = shape.hotspot;
            let cells: Vec<[i32; 3]> =
                shape.cells_in(CellState::Filled).into_iter().map(|c| [0, 1, 2].map(|a| c[a] - h[a])).collect();
            for _ in 0..part.max {
                out.push(cells.clone());
            }
        }
        Ok(out)
    }

    /// Problem `index` (0-based) as a `.puz`: its result shape's box as the grid, piece k (in
    /// part order, unplaced copies left out) labelled k, placed by `assembly` (default: the
    /// first saved one). The voxel size comes from the comment (1 otherwise).
    ///
    /// # Errors
    /// [`XmError`] when the problem does not exist, has no assembly to use, or the assembly
    /// does not fit the result shape.
    pub fn to_puzzle(&self, index: usize, assembly: Option<&[Option<Placement>]>) -> Result<Puzzle, XmError> {
        let problem = self.problem(index)?;
        let result = &self.shapes[problem.result];
        let pieces = self.pieces(problem)?;
        let assembly = match assembly {
            Some(a) => a,
            None => problem.assemblies.first().map(Vec::as_slice).ok_or_else(|| {
                XmError::Unsupported(format!("problem {} has no saved assembly (run `interlock assemble`)", index + 1))
            })?,
        };
        if assembly.len() != pieces.len() {
            return Err(XmError::malformed(format!(
                "the assembly places {} pieces, the problem has {}",
                assembly.len(),
                pieces.len()
            )));
        }
        let placed = assembly.iter().filter(|a| a.is_some()).count();
        if placed > usize::from(u8::MAX) {
            return Err(XmError::Unsupported(format!("{placed} pieces (a .puz holds at most 255)")));
        }
        // The labels a file written by `from_puzzle` keeps for its own assembly; otherwise the
        // pieces in part order.
        let kept = (index == 0 && problem.assemblies.first().is_some_and(|a| a.as_slice() == assembly))
            .then(|| self.labels_in_comment(placed))
            .flatten();
        let dims = result.dims;
        let mut labels = vec![0u8; result.cells.len()];
        let mut placed_so_far = 0usize;
        for (cells, at) in pieces.iter().zip(assembly) {
            let Some(at) = at else { continue };
            placed_so_far += 1;
            let label = kept.as_ref().map_or(placed_so_far as u8, |k| k[placed_so_far - 1]);
            for c in cells {
                let r = rotate(at.transform as usize, *c);
                let p = [0, 1, 2].map(|a| i64::from(r[a]) + i64::from(at.position[a]));
                if (0..3).any(|a| p[a] < 0 || p[a] >= dims[a] as i64) {
                    return Err(XmError::malformed(format!("piece {label} is placed outside the result shape")));
                }
                let i = p[0] as usize + dims[0] * (p[1] as usize + dims[1] * p[2] as usize);
                if result.cells[i] == CellState::Empty {
                    return Err(XmError::malformed(format!("piece {label} covers an empty cell of the result")));
                }
                if labels[i] != 0 {
                    return Err(XmError::malformed(format!("pieces {} and {label} overlap", labels[i])));
                }
                labels[i] = label;
            }
        }
        let grid = Dims::new(dims[0], dims[1], dims[2]);
        Puzzle::new(grid, self.voxel_size().unwrap_or([1.0; 3]), labels)
            .map_err(|e| XmError::Unsupported(format!("as a .puz: {e}")))
    }
}
