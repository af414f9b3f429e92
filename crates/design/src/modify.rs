//! "Modify" (docs/notes/design.md §4, Section 4 of the paper): a local search that
//! hands single voxels from one piece to a neighbouring one and keeps the change when the puzzle
//! stays valid (pieces connected, interlocking, fully disassemblable) and its level does not drop.
//!
//! Departures from the authors: a proposal only moves a voxel across a piece boundary (theirs
//! relabels a random voxel to a random label, which is almost always rejected); several chains
//! run in parallel from the best puzzle so far, each with its own random stream, and after every
//! round the best chain wins (ties to the lowest chain number), so results do not depend on the
//! number of threads.

use std::sync::atomic::{AtomicU64, Ordering};

use interlock_model::{Dims, Direction, Puzzle};
use rand::Rng;
use rayon::prelude::*;

use crate::evaluate::{self, Score, SolverSlot};
use crate::stop::Stop;
use crate::streams::stream;

/// Tunables of the local search.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ModifySettings {
    pub seed: u64,
    pub steps_per_round: usize,
    pub budget: usize,
    pub goal: crate::evaluate::Goal,
}

/// Pieces stay within this factor of the average size, so Modify does not starve one piece to
/// feed another (the authors' Modify has no such bound).
const SIZE_SLACK: f64 = 0.5;

/// A neighbouring puzzle: one voxel handed to an adjacent piece, every piece still connected
/// and within [`SIZE_SLACK`] of the average size. `None` when the draw is not such a move.
fn propose(puzzle: &Puzzle, rng: &mut impl Rng) -> Option<Puzzle> {
    let dims = puzzle.dims();
    let labels = puzzle.labels();
    let i = rng.random_range(0..labels.len());
    let from = labels[i];
    let n = dims.index(Dims::step(dims.cell(i), Direction::from_index(rng.random_range(0..6))))?;
    let to = labels[n];
    if from == 0 || to == 0 || to == from {
        return None;
    }
    let sizes = puzzle.piece_sizes();
    let average = puzzle.filled_voxels() as f64 / sizes.len() as f64;
    let (from_size, to_size) = (sizes[from as usize - 1] as f64, sizes[to as usize - 1] as f64);
    if from_size - 1.0 < (average * (1.0 - SIZE_SLACK)).max(2.0) || to_size + 1.0 > average * (1.0 + SIZE_SLACK) {
        return None;
    }
    if !puzzle.stays_connected_without(i) {
        return None;
    }
    let mut next = labels.to_vec();
    next[i] = to;
    Puzzle::new(dims, puzzle.voxel_size(), next).ok()
}

/// One [`propose`]d hand-over in this many tries a second one on top, and the pair is evaluated
/// once (most draws are not moves, so on the 5×5×5 K4 puzzle about one neighbour in 19 hands
/// over two voxels). Between two good puzzles every single hand-over may be invalid (a piece no
/// longer interlocks, a group slides out) or lower, and a chain that takes one voxel at a time
/// cannot cross them. On the 4×4×4 cube with K5, aiming at level 12 for 300 s on one core,
/// seeds 1–8 reach it 2 times with single hand-overs only and 7 times with one in four double
/// (docs/notes/design.md §4).
const DOUBLE_MOVE_ONE_IN: u32 = 4;

/// A neighbouring puzzle for Modify: one [`propose`]d hand-over or, one time in
/// [`DOUBLE_MOVE_ONE_IN`], two in a row (the puzzle between them need not be valid, only made of
/// connected pieces of fair sizes). `None` when a draw is not such a move.
fn neighbour(puzzle: &Puzzle, rng: &mut impl Rng) -> Option<Puzzle> {
    let first = propose(puzzle, rng)?;
    if rng.random_range(0..DOUBLE_MOVE_ONE_IN) != 0 {
        return Some(first);
    }
    propose(&first, rng)
}

/// One round: chain `i` walks `steps_per_round` [`neighbour`]s from `chains[i]`, keeping each one
/// that scores no lower. Then the better half of the chains is copied over the worse half (ties
/// to the lower chain number), which keeps several lines of search alive while feeding the best.
pub(crate) fn round(
    chains: &mut Vec<(Puzzle, Score)>,
    round: u64,
    settings: ModifySettings,
    stop: &Stop,
    evaluations: &AtomicU64,
) {
    let ends: Vec<(Puzzle, Score)> = std::mem::take(chains)
        .into_par_iter()
        .enumerate()
        .map(|(chain, (mut cur, mut cur_score))| {
            let mut rng = stream(settings.seed, &[0x6d6f_6469_6679, round, chain as u64]);
            let mut slot = SolverSlot::default();
            for _ in 0..settings.steps_per_round {
                if stop.now() {
                    break;
                }
                let Some(cand) = neighbour(&cur, &mut rng) else { continue };
                evaluations.fetch_add(1, Ordering::Relaxed);
                if let Some(s) = evaluate::complete(&mut slot, &cand, settings.budget, cur_score, stop, settings.goal) {
                    cur = cand;
                    cur_score = s;
                }
            }
            (cur, cur_score)
        })
        .collect();
    let mut order: Vec<usize> = (0..ends.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(ends[i].1));
    let half = ends.len().div_ceil(2);
    let mut next = ends.clone();
    for (k, &worse) in order[half..].iter().enumerate() {
        next[worse] = ends[order[k % half]].clone();
    }
    *chains = next;
}

/// A kick (iterated local search): `moves` random hand-overs from `start`, each kept when the
/// puzzle stays valid whatever its level, so that Modify climbs again from a nearby puzzle off
/// the plateau it was stuck on instead of from a fresh construction. `None` when no move was
/// kept (or the run stopped).
pub(crate) fn kick(
    start: &Puzzle,
    moves: usize,
    unit: u64,
    settings: ModifySettings,
    stop: &Stop,
    evaluations: &AtomicU64,
) -> Option<(Puzzle, Score)> {
    let mut rng = stream(settings.seed, &[0x6b69_636b, unit]);
    let mut slot = SolverSlot::default();
    let mut cur: Option<(Puzzle, Score)> = None;
    let mut kept = 0;
    for _ in 0..moves * KICK_TRIES {
        if kept == moves || stop.now() {
            break;
        }
        let from = cur.as_ref().map_or(start, |c| &c.0);
        let Some(cand) = propose(from, &mut rng) else { continue };
        evaluations.fetch_add(1, Ordering::Relaxed);
        if let Some(s) = evaluate::complete(&mut slot, &cand, settings.budget, Score::floor(1), stop, settings.goal) {
            cur = Some((cand, s));
            kept += 1;
        }
    }
    cur
}

/// Proposals a kick draws per move it keeps, at most.
const KICK_TRIES: usize = 50;

/// The best chain: highest score, ties to the lowest chain number.
pub(crate) fn best(chains: &[(Puzzle, Score)]) -> &(Puzzle, Score) {
    let mut b = 0;
    for (i, c) in chains.iter().enumerate() {
        if c.1 > chains[b].1 {
            b = i;
        }
    }
    &chains[b]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every neighbour hands over at most two voxels and keeps every piece whole and within the
    /// size bounds; some hand over two, fewer than one in [`DOUBLE_MOVE_ONE_IN`].
    #[test]
    fn a_neighbour_hands_over_one_voxel_or_two_and_keeps_the_pieces_whole() {
        let row = interlock_testkit::expected_rows()
            .into_iter()
            .find(|r| r.name() == "Cube_5x5x5_E1_K4_L16.puz")
            .expect("the 5×5×5 K4 puzzle");
        let puzzle = interlock_model::read_puzzle(&row.path()).expect("reads");
        let average = puzzle.filled_voxels() as f64 / puzzle.num_pieces() as f64;
        let bound = average * (1.0 + SIZE_SLACK);
        let mut rng = stream(7, &[1]);
        let mut changed_counts = [0usize; 3];
        for _ in 0..20_000 {
            let Some(n) = neighbour(&puzzle, &mut rng) else { continue };
            let changed = puzzle.labels().iter().zip(n.labels()).filter(|(a, b)| a != b).count();
            assert!(changed <= 2, "{changed} voxels changed hands");
            assert!(n.disconnected_pieces().is_empty(), "a piece fell apart");
            assert_eq!(n.filled_voxels(), puzzle.filled_voxels(), "the shape changed");
            for (size, before) in n.piece_sizes().into_iter().zip(puzzle.piece_sizes()) {
                assert!(size <= before || size as f64 <= bound, "a piece grew to {size} voxels, average {average}");
            }
            changed_counts[changed] += 1;
        }
        let [_, one, two] = changed_counts;
        let one_in = DOUBLE_MOVE_ONE_IN as usize;
        assert!(two > 0 && one > (one_in - 1) * two, "single {one}, double {two}");
    }
}
