//! Rotation-safe designs (`design --rotation-safe`): a printed puzzle whose pieces could be
//! turned out of their notches is only as hard as its level with turns
//! ([`interlock_rotation`], docs/notes/rotation.md). The check runs when a puzzle at the target
//! level would become the best so far (in a hunt, every new best): its score then counts the
//! level with turns. Below the target the search goes as without the check, so a design whose
//! puzzles keep their level with turns (nearly all: docs/notes/rotation.md §5) takes the same
//! path and only pays for one check at the end.

use std::time::Instant;

use interlock_model::Puzzle;

use crate::evaluate::Score;

/// The printed pieces turns are tested with: the export's gap and bevel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationSafety {
    /// The gap (a fraction of the voxel, as `export --tolerance`).
    pub gap: f64,
    /// The bevel (a fraction of the voxel, as `export --bevel`; 0 for none).
    pub bevel: f64,
}

impl RotationSafety {
    /// The search with turns at this print, within `budget` configurations and `deadline`.
    pub fn options(&self, budget: usize, deadline: Option<Instant>) -> interlock_rotation::RotationOptions {
        interlock_rotation::RotationOptions {
            gap: self.gap,
            bevel: self.bevel,
            turns: true,
            max_configs: budget,
            deadline,
        }
    }

    /// The level of `puzzle` when its printed pieces may also turn; `None` when the search did
    /// not end (budget, deadline) or nothing comes out.
    pub fn level(&self, puzzle: &Puzzle, budget: usize, deadline: Option<Instant>) -> Option<usize> {
        interlock_rotation::level_with_rotations(puzzle, &self.options(budget, deadline)).ok().and_then(|r| r.level)
    }
}

/// `score` of `puzzle` as a rotation-safe design aiming at `target` counts it: unchanged below
/// the target or when turns do not shorten the level, else the lowest score at the level with
/// turns (0 when that is unknown).
pub(crate) fn safe_score(
    safety: Option<RotationSafety>,
    target: usize,
    puzzle: &Puzzle,
    score: Score,
    budget: usize,
    deadline: Option<Instant>,
) -> Score {
    let Some(safety) = safety else { return score };
    if score.level < target && target != crate::HUNT {
        return score;
    }
    match safety.level(puzzle, budget, deadline) {
        Some(level) if level >= score.level => score,
        Some(level) => Score::floor(level),
        None => Score::floor(0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_puzzle_that_turns_apart_scores_its_level_with_turns() {
        let row =
            interlock_testkit::expected_rows().into_iter().find(|r| r.name().starts_with("Shelf")).expect("Shelf");
        let shelf = interlock_model::read_puzzle(&row.path()).expect("reads");
        let score = Score::floor(15);
        let safety = RotationSafety { gap: 0.02, bevel: 0.0 };
        assert_eq!(
            safe_score(Some(safety), 15, &shelf, score, 100_000, None),
            Score::floor(11),
            "a turn takes 4 moves off"
        );
        assert_eq!(safe_score(Some(safety), 16, &shelf, score, 100_000, None), score, "below the target: not checked");
        assert_eq!(safe_score(None, 15, &shelf, score, 100_000, None), score, "not asked: unchanged");
        assert_eq!(safe_score(Some(safety), 15, &shelf, score, 5, None), Score::floor(0), "unknown counts as nothing");
        // A puzzle whose turns change nothing keeps its score.
        let cube = interlock_testkit::expected_rows()
            .into_iter()
            .find(|r| r.name() == "Cube_4x4x4_E1_K3_L8.puz")
            .expect("cube");
        let cube = interlock_model::read_puzzle(&cube.path()).expect("reads");
        assert_eq!(safe_score(Some(safety), 8, &cube, Score::floor(8), 100_000, None), Score::floor(8));
    }
}
