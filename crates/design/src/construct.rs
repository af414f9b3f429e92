//! "Construct" (docs/notes/design.md §1–§3) as a beam search.
//!
//! The authors restart from scratch until one random trial reaches the target level. Here every
//! stage (one more piece) generates many candidate cuts from each of the best partial puzzles
//! of the previous stage, scores them with the exact solver, and keeps the best few: an
//! intermediate puzzle scores by how far its furthest configuration is from the assembled state
//! (the next piece will start moving there), then by its graph size; the final stage by level.
//! All candidates of a stage are independent and run in parallel; each has its own random
//! stream, and ties are broken by candidate index, so the result does not depend on `--jobs`.

use std::collections::HashSet;
use std::sync::atomic::{AtomicU64, Ordering};

use interlock_model::Puzzle;
use rayon::prelude::*;

use crate::carve::CarvePlan;
use crate::evaluate::{self, Score, SolverSlot};
use crate::stop::Stop;
use crate::streams::stream;

/// Tunables of one construction.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ConstructSettings {
    pub seed: u64,
    pub beam_width: usize,
    pub candidates_per_state: usize,
    pub budget: usize,
    pub goal: evaluate::Goal,
}

impl ConstructSettings {
    /// The settings of `options`' constructions.
    pub(crate) fn of(options: &crate::DesignOptions) -> ConstructSettings {
        ConstructSettings {
            seed: options.seed,
            beam_width: options.beam_width,
            candidates_per_state: options.candidates,
            budget: options.budget,
            goal: evaluate::Goal::of(options),
        }
    }
}

struct Partial {
    puzzle: Puzzle,
    plan: CarvePlan,
}

/// Target piece sizes: as equal as possible, the larger ones last (the authors' split for
/// variance 0, docs/notes/design.md §2).
pub(crate) fn piece_sizes(voxels: usize, pieces: usize) -> Vec<usize> {
    let base = voxels / pieces;
    let extra = voxels % pieces;
    (0..pieces).map(|i| base + usize::from(i >= pieces - extra)).collect()
}

/// Candidate batches a stage may generate before it gives up: a stage that finds fewer
/// survivors than the beam is wide tries again with fresh random streams (small or thin shapes,
/// where most cuts fail, need many more tries than a cube).
const MAX_BATCHES: u64 = 4;

/// The size of the piece a candidate cuts from a rest of `rest` voxels that must still give
/// `left` pieces (this one included): the equal share for even candidates; for odd ones a size
/// drawn from ±50 % of it, so thin shapes, where equal pieces cannot hold each other, get
/// uneven splits too (the authors' size variance, docs/notes/design.md §2). Every later piece keeps at least half
/// the equal share.
fn candidate_size(rest: usize, left: usize, candidate: usize, rng: &mut impl rand::Rng) -> usize {
    let equal = piece_sizes(rest, left)[0];
    if candidate.is_multiple_of(2) || left < 2 {
        return equal;
    }
    let lo = (equal / 2).max(2);
    let hi = (equal + equal / 2).min(rest.saturating_sub((left - 1) * lo)).max(lo);
    rng.random_range(lo..=hi)
}

/// One construction trial from the single-piece `shape`: the complete puzzles found at the
/// last stage, best first, or nothing when a stage found no valid cut.
pub(crate) fn construct(
    shape: &Puzzle,
    pieces: usize,
    trial: u64,
    settings: ConstructSettings,
    stop: &Stop,
    evaluations: &AtomicU64,
) -> Vec<(Puzzle, Score)> {
    let mut beam = vec![Partial { puzzle: shape.clone(), plan: CarvePlan::new(shape, None, stop) }];
    for stage in 0..pieces - 1 {
        let final_stage = stage + 2 == pieces;
        let mut seen = HashSet::new();
        let mut done: Vec<(Puzzle, Score)> = Vec::new();
        let mut scored: Vec<(Puzzle, evaluate::Intermediate)> = Vec::new();
        for batch in 0..MAX_BATCHES {
            if stop.now() || (batch > 0 && scored.len() + done.len() >= settings.beam_width) {
                break;
            }
            let unique = carve_batch(&beam, pieces, [trial, stage as u64, batch], settings, stop, &mut seen);
            evaluations.fetch_add(unique.len() as u64, Ordering::Relaxed);
            if final_stage {
                done.extend(score_all(unique, stop, |slot, p| {
                    evaluate::complete(slot, p, settings.budget, Score::floor(1), stop, settings.goal)
                }));
            } else {
                scored
                    .extend(score_all(unique, stop, |slot, p| evaluate::intermediate(slot, p, settings.budget, stop)));
            }
        }
        if final_stage {
            // Stable sort: ties keep candidate order, so the result does not depend on threads.
            done.sort_by_key(|(_, score)| std::cmp::Reverse(*score));
            return done;
        }
        scored.sort_by_key(|(_, i)| std::cmp::Reverse((i.max_depth, i.kernel.graph().len())));
        scored.truncate(settings.beam_width);
        beam = scored
            .into_par_iter()
            .map(|(puzzle, i)| {
                let plan = CarvePlan::new(&puzzle, Some(i.kernel.graph()), stop);
                Partial { puzzle, plan }
            })
            .filter(|p| !p.plan.is_empty())
            .collect();
        if beam.is_empty() {
            return Vec::new();
        }
    }
    Vec::new()
}

/// The candidates that `score` accepts, with their scores, in candidate order (one solver per
/// worker; nothing is evaluated once `stop` says so).
fn score_all<S: Send>(
    candidates: Vec<Puzzle>,
    stop: &Stop,
    score: impl Fn(&mut SolverSlot, &Puzzle) -> Option<S> + Sync,
) -> Vec<(Puzzle, S)> {
    candidates
        .into_par_iter()
        .map_init(SolverSlot::default, |slot, p| if stop.now() { None } else { score(slot, &p).map(|s| (p, s)) })
        .flatten()
        .collect()
}

/// One batch of candidate cuts of stage `coords[1]`: `candidates_per_state` from every partial
/// puzzle of the beam, each with its own stream; the new ones (not in `seen`), in order.
fn carve_batch(
    beam: &[Partial],
    pieces: usize,
    coords: [u64; 3],
    settings: ConstructSettings,
    stop: &Stop,
    seen: &mut HashSet<Vec<u8>>,
) -> Vec<Puzzle> {
    let stage = coords[1] as usize;
    let tasks: Vec<(usize, usize)> =
        (0..beam.len()).flat_map(|b| (0..settings.candidates_per_state).map(move |c| (b, c))).collect();
    let candidates: Vec<Option<Puzzle>> = tasks
        .par_iter()
        .map(|&(b, c)| {
            if stop.now() {
                return None;
            }
            let state = &beam[b];
            let mut rng = stream(settings.seed, &[coords[0], coords[1], coords[2], b as u64, c as u64]);
            let rest = *state.puzzle.piece_sizes().last()?;
            let size = candidate_size(rest, pieces - stage, c, &mut rng);
            let labels = state.plan.carve(&state.puzzle, size, &mut rng, stop)?;
            let p = Puzzle::new(state.puzzle.dims(), state.puzzle.voxel_size(), labels).ok()?;
            (p.num_pieces() == stage + 2 && !p.disconnected_pieces().contains(&(stage + 1))).then_some(p)
        })
        .collect();
    candidates.into_iter().flatten().filter(|p| seen.insert(p.labels().to_vec())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_sizes_leave_room_for_the_pieces_still_to_cut() {
        let mut rng = stream(1, &[]);
        for (rest, left) in [(124, 4), (60, 6), (12, 6), (9, 2), (215, 5)] {
            for c in 0..50 {
                let size = candidate_size(rest, left, c, &mut rng);
                let equal = piece_sizes(rest, left)[0];
                assert!(size >= (equal / 2).max(2) && size <= equal + equal / 2, "{rest}/{left}: {size}");
                assert!(rest - size >= (left - 1) * (equal / 2).max(2), "{rest}/{left}: {size} leaves too little");
            }
        }
    }

    #[test]
    fn piece_sizes_add_up_and_differ_by_at_most_one() {
        for (n, k) in [(124, 4), (124, 3), (215, 5), (10, 3), (8, 8)] {
            let s = piece_sizes(n, k);
            assert_eq!(s.iter().sum::<usize>(), n);
            assert!(s.iter().max().expect("non-empty") - s.iter().min().expect("non-empty") <= 1);
        }
        assert_eq!(piece_sizes(124, 3), vec![41, 41, 42]);
    }
}
