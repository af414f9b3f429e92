//! Carving the next piece out of the last ("rest") piece, after the paper's sequential
//! construction (docs/notes/design.md §3).
//!
//! The idea: in the current puzzle nothing can be removed, and the configurations furthest from
//! the assembled state are the hardest to reach. Cut a new piece `N` from the rest piece `R` so
//! that `N` can start sliding (along a chosen direction `a`) only there: its leading cells head
//! into a *contact set*, one or two cells that are empty in the far configuration `C_t` but
//! filled in every configuration before it in BFS order (docs/notes/design.md §3). For the key piece,
//! where there is no graph yet, they head into a concavity or hole of the shape (docs/notes/design.md §3).
//! `N` then grows cell by cell, only by cells whose neighbour along `a` is in `N` or free in
//! `C_t`, so it can always take that first step (docs/notes/design.md §3).
//!
//! Departures from the authors: no "block path" is carved to stop `N` leaving along other
//! axes (docs/notes/design.md §3); instead many candidates are generated and the exact solver rejects
//! the ones that misbehave. Growth prefers cells near the surface of `R` with weight
//! `(7 − same-piece neighbours)²`, a stand-in for the authors' reachability weights (docs/notes/design.md §3).

use std::collections::{HashSet, VecDeque};

use crate::stop::Stop;
use interlock_model::{Cell, Dims, Direction, Puzzle};
use interlock_solver::SearchGraph;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

/// Where a new piece may start: a far configuration, a direction, and the rest-piece cells
/// (one or two) whose neighbours along the direction form a contact set.
#[derive(Clone, Debug)]
pub(crate) struct SeedOption {
    /// Offsets of every piece in the far configuration (the rest piece last, at 0).
    offsets: Vec<[i16; 3]>,
    direction: Direction,
    seeds: Vec<Cell>,
}

/// The seed options of one partial puzzle, computed once and sampled by many candidates.
pub(crate) struct CarvePlan {
    options: Vec<SeedOption>,
}

/// Most far configurations examined per partial puzzle.
const MAX_FAR_CONFIGS: usize = 8;
/// Most contact pairs kept per far configuration and direction.
const MAX_PAIRS: usize = 12;

fn add(c: Cell, d: Direction) -> Cell {
    Dims::step(c, d)
}

/// Which piece occupies `cell` in the configuration `offsets` (rest piece excluded).
fn occupied_by_other(puzzle: &Puzzle, offsets: &[[i16; 3]], cell: Cell) -> bool {
    let rest = puzzle.num_pieces() - 1;
    offsets[..rest].iter().enumerate().any(|(p, o)| {
        let q = [cell[0] - o[0] as i32, cell[1] - o[1] as i32, cell[2] - o[2] as i32];
        puzzle.piece_at(q) == Some(p)
    })
}

impl CarvePlan {
    /// The options for carving a new piece out of the last piece of `puzzle`, whose kernel
    /// graph (no targets) is `graph`; `None` graph for the single-piece shape (the key). Over a
    /// large graph this is the longest step of a construction stage, so it ends early (with
    /// the options found so far) when `stop` says the run is over.
    pub(crate) fn new(puzzle: &Puzzle, graph: Option<&SearchGraph>, stop: &Stop) -> CarvePlan {
        let rest = puzzle.num_pieces() - 1;
        let rest_cells = puzzle.piece_cells(rest);
        let mut options = Vec::new();
        let Some(g) = graph else {
            // Key piece: seeds next to a concavity or hole, i.e. an empty cell such that the line
            // beyond it along the direction meets the shape again inside the grid.
            for d in Direction::ALL {
                for &s in &rest_cells {
                    let e = add(s, d);
                    let dims = puzzle.dims();
                    if dims.index(e).is_none() || puzzle.piece_at(e).is_some() {
                        continue;
                    }
                    let mut c = e;
                    let blocked = loop {
                        c = add(c, d);
                        match dims.index(c) {
                            None => break false,
                            Some(_) if puzzle.piece_at(c).is_some() => break true,
                            Some(_) => {}
                        }
                    };
                    if blocked {
                        options.push(SeedOption { offsets: vec![[0; 3]], direction: d, seeds: vec![s] });
                    }
                }
            }
            return CarvePlan { options };
        };
        let max_depth = g.max_depth();
        let far: Vec<u32> = (0..g.len() as u32).filter(|&v| g.depth(v) == max_depth).take(MAX_FAR_CONFIGS).collect();
        let rest_set: HashSet<Cell> = rest_cells.iter().copied().collect();
        for t in far {
            let offsets = g.offsets(t).to_vec();
            for d in Direction::ALL {
                if stop.now() {
                    return CarvePlan { options };
                }
                // Candidate cells: empty in C_t, next to a rest cell along d; with the earlier
                // configurations (BFS index < t) that fill them.
                let mut cells: Vec<(Cell, Vec<u32>)> = Vec::new();
                for (k, &s) in rest_cells.iter().enumerate() {
                    if k % 256 == 255 && stop.now() {
                        return CarvePlan { options };
                    }
                    let e = add(s, d);
                    if rest_set.contains(&e) || occupied_by_other(puzzle, &offsets, e) {
                        continue;
                    }
                    let filled_in: Vec<u32> = (0..t).filter(|&i| occupied_by_other(puzzle, g.offsets(i), e)).collect();
                    if !filled_in.is_empty() || t == 0 {
                        cells.push((s, filled_in));
                    }
                }
                let need = t as usize;
                let mut pairs = 0;
                for (i, (s, f)) in cells.iter().enumerate() {
                    if f.len() == need {
                        options.push(SeedOption { offsets: offsets.clone(), direction: d, seeds: vec![*s] });
                        continue;
                    }
                    for (s2, f2) in &cells[i + 1..] {
                        if pairs >= MAX_PAIRS {
                            break;
                        }
                        let covered: HashSet<u32> = f.iter().chain(f2.iter()).copied().collect();
                        if covered.len() == need {
                            options.push(SeedOption { offsets: offsets.clone(), direction: d, seeds: vec![*s, *s2] });
                            pairs += 1;
                        }
                    }
                }
            }
        }
        CarvePlan { options }
    }

    /// Whether there is any way to start a new piece.
    pub(crate) fn is_empty(&self) -> bool {
        self.options.is_empty()
    }

    /// Labels of a candidate puzzle: the last piece of `puzzle` split into a new piece of
    /// `size` voxels (taking the last piece's label) and the new rest (label + 1). `None` when
    /// this attempt fails, or when `stop` says the run is over (a piece of tens of thousands of
    /// voxels grows for seconds).
    pub(crate) fn carve(&self, puzzle: &Puzzle, size: usize, rng: &mut Pcg64Mcg, stop: &Stop) -> Option<Vec<u8>> {
        if self.options.is_empty() {
            return None;
        }
        let option = &self.options[rng.random_range(0..self.options.len())];
        let rest = puzzle.num_pieces() - 1;
        let rest_label = (rest + 1) as u8;
        let dims = puzzle.dims();
        let in_rest = |c: Cell| dims.index(c).is_some_and(|i| puzzle.labels()[i] == rest_label);
        let free = |c: Cell| !in_rest(c) && !occupied_by_other(puzzle, &option.offsets, c);
        let a = option.direction;
        // The piece as a dense mask over the grid's cells (it only ever holds rest cells): the
        // growth below tests membership millions of times per stage.
        let mut piece = vec![false; dims.cells()];
        let in_piece = |piece: &[bool], c: Cell| dims.index(c).is_some_and(|i| piece[i]);
        let mut order: Vec<Cell> = Vec::new();
        let take = |piece: &mut Vec<bool>, order: &mut Vec<Cell>, c: Cell| {
            if let Some(i) = dims.index(c)
                && !piece[i]
            {
                piece[i] = true;
                order.push(c);
            }
        };
        for &c in &option.seeds {
            take(&mut piece, &mut order, c);
        }
        if option.seeds.len() == 2 {
            for c in shortest_path(option.seeds[0], option.seeds[1], &in_rest, rng)? {
                take(&mut piece, &mut order, c);
            }
        }
        // Make it slidable: every cell's neighbour along `a` must be in the piece or free.
        let mut i = 0;
        while i < order.len() {
            let mut c = order[i];
            loop {
                let next = add(c, a);
                if in_piece(&piece, next) || free(next) {
                    break;
                }
                if !in_rest(next) {
                    return None;
                }
                take(&mut piece, &mut order, next);
                c = next;
            }
            i += 1;
        }
        if order.len() > size {
            return None;
        }
        // Grow by frontier cells together with the run of rest cells ahead of them along `a`
        // (so the piece stays slidable), preferring short runs near the surface of the rest.
        // The frontier (rest cells next to the piece, in the order they were met) is kept up to
        // date as cells join instead of being collected again from every piece cell.
        let mut in_frontier = vec![false; dims.cells()];
        let mut frontier: Vec<Cell> = Vec::new();
        let mut grow_frontier = |piece: &[bool], frontier: &mut Vec<Cell>, from: &[Cell]| {
            for &c in from {
                for d in Direction::ALL {
                    let n = add(c, d);
                    if let Some(j) = dims.index(n)
                        && !piece[j]
                        && !in_frontier[j]
                        && in_rest(n)
                    {
                        in_frontier[j] = true;
                        frontier.push(n);
                    }
                }
            }
        };
        grow_frontier(&piece, &mut frontier, &order);
        // (first cell, run length, weight) of every frontier cell that can join.
        let mut options: Vec<(Cell, usize, f64)> = Vec::new();
        let mut grown = 0u32;
        while order.len() < size {
            // Every step scans the frontier: look at the clock every few of them.
            grown = grown.wrapping_add(1);
            if grown.is_multiple_of(16) && stop.now() {
                return None;
            }
            frontier.retain(|&n| !in_piece(&piece, n));
            options.clear();
            for &n in &frontier {
                let mut len = 1;
                let mut ahead = add(n, a);
                while !in_piece(&piece, ahead) && in_rest(ahead) {
                    len += 1;
                    ahead = add(ahead, a);
                }
                if !(in_piece(&piece, ahead) || free(ahead)) || order.len() + len > size {
                    continue;
                }
                let same = Direction::ALL.iter().filter(|&&e| in_rest(add(n, e))).count() as f64;
                options.push((n, len, (7.0 - same).powi(2) / len as f64));
            }
            if options.is_empty() {
                return None;
            }
            let total: f64 = options.iter().map(|f| f.2).sum();
            let mut r = rng.random::<f64>() * total;
            let pick = options.iter().position(|f| {
                r -= f.2;
                r <= 0.0
            });
            let (mut c, len, _) = options[pick.unwrap_or(options.len() - 1)];
            let before = order.len();
            for _ in 0..len {
                take(&mut piece, &mut order, c);
                c = add(c, a);
            }
            let added = order[before..].to_vec();
            grow_frontier(&piece, &mut frontier, &added);
        }
        let mut labels = puzzle.labels().to_vec();
        // The cells of the rest that are not in the piece become the new rest.
        for (l, &p) in labels.iter_mut().zip(&piece) {
            if *l == rest_label && !p {
                *l = rest_label + 1;
            }
        }
        Some(labels)
    }
}

/// A shortest 6-connected path from `from` to `to` through cells passing `inside` (both ends
/// included), ties broken at random.
fn shortest_path(from: Cell, to: Cell, inside: &impl Fn(Cell) -> bool, rng: &mut Pcg64Mcg) -> Option<Vec<Cell>> {
    let mut prev: std::collections::HashMap<Cell, Cell> = std::collections::HashMap::new();
    let mut queue = VecDeque::from([from]);
    prev.insert(from, from);
    while let Some(c) = queue.pop_front() {
        if c == to {
            let mut path = vec![c];
            let mut v = c;
            while v != from {
                v = prev[&v];
                path.push(v);
            }
            return Some(path);
        }
        let start = rng.random_range(0..6);
        for k in 0..6 {
            let n = add(c, Direction::from_index((start + k) % 6));
            if inside(n) && !prev.contains_key(&n) {
                prev.insert(n, c);
                queue.push_back(n);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::streams::stream;

    #[test]
    fn a_key_can_be_cut_from_a_cube_with_a_hole() {
        let mut labels = vec![1u8; 125];
        labels[62] = 0;
        let cube = Puzzle::new(Dims::new(5, 5, 5), [1.0; 3], labels).expect("valid");
        let plan = CarvePlan::new(&cube, None, &Stop::default());
        assert!(!plan.is_empty());
        let cuts = (0..50).filter_map(|i| plan.carve(&cube, 31, &mut stream(1, &[i]), &Stop::default())).count();
        assert!(cuts > 10, "{cuts} of 50 attempts cut a key");
    }
}
