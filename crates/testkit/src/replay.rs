//! An independent check of a disassembly plan: replays it voxel by voxel from the assembled
//! puzzle, with none of the solver's machinery (no line masks, no movement cache).

use std::collections::HashSet;

use interlock_model::{Cell, Puzzle};

/// One step to replay.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReplayStep {
    /// Pieces (0-based) that move.
    pub pieces: Vec<usize>,
    /// Unit vector of the motion.
    pub direction: [i32; 3],
    /// Cells moved, `None` for a removal to infinity.
    pub distance: Option<u32>,
}

/// Why a plan is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReplayError {
    /// Step `step` moves pieces from different subassemblies, or all of one.
    BadGroup {
        /// Index of the step.
        step: usize,
    },
    /// Step `step` makes pieces overlap.
    Collision {
        /// Index of the step.
        step: usize,
    },
    /// After the last step, these pieces are still together.
    NotApart {
        /// The subassembly left.
        pieces: Vec<usize>,
    },
}

/// Replays the solver's `plan` on `puzzle` with [`replay_plan`].
pub fn replay_solver_plan(puzzle: &Puzzle, plan: &interlock_solver::Plan) -> Result<(), ReplayError> {
    let steps: Vec<ReplayStep> = plan
        .steps
        .iter()
        .map(|s| ReplayStep { pieces: s.pieces.clone(), direction: s.direction.unit(), distance: s.distance })
        .collect();
    replay_plan(puzzle, &steps)
}

/// Replays `steps` on `puzzle` and checks that every motion is collision-free and that all
/// pieces end up apart.
pub fn replay_plan(puzzle: &Puzzle, steps: &[ReplayStep]) -> Result<(), ReplayError> {
    let k = puzzle.num_pieces();
    let shapes: Vec<Vec<Cell>> = (0..k).map(|p| puzzle.piece_cells(p)).collect();
    let mut offset = vec![[0i32; 3]; k];
    let mut assembly = vec![0usize; k];
    let mut next_assembly = 1;
    let reach = 4 * puzzle.dims().as_array().into_iter().max().unwrap_or(1) as i32;
    for (step, s) in steps.iter().enumerate() {
        let Some(&first) = s.pieces.first() else { return Err(ReplayError::BadGroup { step }) };
        let a = assembly[first];
        let members: Vec<usize> = (0..k).filter(|&p| assembly[p] == a).collect();
        let others: Vec<usize> = members.iter().copied().filter(|p| !s.pieces.contains(p)).collect();
        if s.pieces.iter().any(|&p| assembly[p] != a) || others.is_empty() {
            return Err(ReplayError::BadGroup { step });
        }
        let occupied: HashSet<Cell> = others
            .iter()
            .flat_map(|&p| {
                let o = offset[p];
                shapes[p].iter().map(move |c| [0, 1, 2].map(|i| c[i] + o[i]))
            })
            .collect();
        let max_offset = members.iter().flat_map(|&p| offset[p]).map(i32::abs).max().unwrap_or(0);
        let steps_to_check = s.distance.map_or(reach + 2 * max_offset, |d| d as i32);
        for t in 1..=steps_to_check {
            let hit = s.pieces.iter().any(|&p| {
                shapes[p]
                    .iter()
                    .any(|c| occupied.contains(&[0, 1, 2].map(|i| c[i] + offset[p][i] + t * s.direction[i])))
            });
            if hit {
                return Err(ReplayError::Collision { step });
            }
        }
        match s.distance {
            Some(d) => {
                for &p in &s.pieces {
                    for (o, u) in offset[p].iter_mut().zip(s.direction) {
                        *o += d as i32 * u;
                    }
                }
            }
            None => {
                for &p in &s.pieces {
                    assembly[p] = next_assembly;
                }
                next_assembly += 1;
            }
        }
    }
    for a in 0..next_assembly {
        let pieces: Vec<usize> = (0..k).filter(|&p| assembly[p] == a).collect();
        if pieces.len() > 1 {
            return Err(ReplayError::NotApart { pieces });
        }
    }
    Ok(())
}
