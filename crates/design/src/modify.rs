//! "Modify" (official-implementation.md §3.7, Section 4 of the paper): a local search that
//! hands voxels from one piece to a neighbouring one and keeps the change when the puzzle
//! stays valid (pieces connected, interlocking, fully disassemblable) and its level does not drop.
//!
//! Departures from the authors: a proposal only moves a voxel (or a bump of two) across a piece
//! boundary (theirs relabels a random voxel to a random label, which is almost always rejected);
//! now and then a step accepts a puzzle of the same level that scores lower, to cross plateaus;
//! several chains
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
}

/// Pieces stay within this factor of the average size, so Modify does not starve one piece to
/// feed another (the authors' Modify has no such bound).
const SIZE_SLACK: f64 = 0.5;

/// Share of proposals that hand over a bump of two voxels (a voxel and a neighbour of the same
/// piece) instead of one: a single voxel often cannot move alone without splitting its piece or
/// changing nothing that matters, where a bump reshapes a boundary in one step.
const BUMP_SHARE: f64 = 0.3;

/// Share of steps that also accept a valid puzzle of the same level with more nearest targets, so
/// a chain can cross a plateau instead of waiting on it (each chain still ends a round at the
/// best puzzle it saw).
const EXPLORE_SHARE: f64 = 0.05;

/// A neighbouring puzzle: one voxel (or a bump of two, see [`BUMP_SHARE`]) handed to an adjacent
/// piece, every piece still connected and within [`SIZE_SLACK`] of the average size. `None`
/// when the draw is not such a move.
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
    let mut moved = vec![i];
    if rng.random_bool(BUMP_SHARE) {
        let j = dims.index(Dims::step(dims.cell(i), Direction::from_index(rng.random_range(0..6))))?;
        if labels[j] != from {
            return None;
        }
        moved.push(j);
    }
    let sizes = puzzle.piece_sizes();
    let average = puzzle.filled_voxels() as f64 / sizes.len() as f64;
    let (from_size, to_size) = (sizes[from as usize - 1] as f64, sizes[to as usize - 1] as f64);
    let k = moved.len() as f64;
    if from_size - k < (average * (1.0 - SIZE_SLACK)).max(2.0) || to_size + k > average * (1.0 + SIZE_SLACK) {
        return None;
    }
    let mut next = labels.to_vec();
    for &m in &moved {
        next[m] = to;
    }
    let p = Puzzle::new(dims, puzzle.voxel_size(), next).ok()?;
    (p.num_pieces() == puzzle.num_pieces() && !p.disconnected_pieces().contains(&(from as usize - 1))).then_some(p)
}

/// One round: chain `i` walks `steps_per_round` proposals from `chains[i]`, keeping each one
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
            let mut best = (cur.clone(), cur_score);
            for _ in 0..settings.steps_per_round {
                if stop.now() {
                    break;
                }
                let Some(cand) = propose(&cur, &mut rng) else { continue };
                let at_least = if rng.random_bool(EXPLORE_SHARE) { Score::floor(cur_score.level) } else { cur_score };
                evaluations.fetch_add(1, Ordering::Relaxed);
                if let Some(s) = evaluate::complete(&mut slot, &cand, settings.budget, at_least) {
                    cur = cand;
                    cur_score = s;
                    if cur_score >= best.1 {
                        best = (cur.clone(), cur_score);
                    }
                }
            }
            best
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
