//! Scoring a candidate puzzle with the exact solver: the acceptance tests of the paper's
//! sequential construction (docs/notes/design.md §2) and of Modify (§4).

use interlock_model::Puzzle;
use interlock_solver::{Completion, KernelGraph, LockState, Solver, SolverOptions};

use crate::GraphGoal;
use crate::stop::Stop;

/// A solver kept by one worker across candidates, so an evaluation reuses its buffers.
#[derive(Default)]
pub(crate) struct SolverSlot(Option<Solver>);

impl SolverSlot {
    /// The slot's solver, now working on `puzzle` with `budget`, ending with the run (`stop`):
    /// one evaluation of a big puzzle can take seconds, so the solver watches the run's
    /// deadline and cancel flag itself, and a stopped evaluation rejects its candidate.
    fn load(&mut self, puzzle: &Puzzle, budget: usize, stop: &Stop) -> Option<&mut Solver> {
        let options =
            SolverOptions { deadline: stop.deadline(), cancel: stop.cancel(), ..SolverOptions::with_budget(budget) };
        match &mut self.0 {
            Some(s) => {
                s.reset(puzzle).ok()?;
                s.set_options(options);
            }
            None => self.0 = Some(Solver::new(puzzle, options).ok()?),
        }
        self.0.as_mut()
    }
}

/// An intermediate puzzle (fewer than K pieces) that passed: its pieces can move but nothing can
/// ever be removed.
pub(crate) struct Intermediate {
    pub kernel: KernelGraph,
    /// The largest BFS depth: how far the configurations furthest from the assembled state are.
    pub max_depth: u32,
}

/// Accepts an intermediate puzzle of `p` pieces: the key can move (p = 2) or the puzzle
/// interlocks (p ≥ 3), and no group can ever be removed. `None` when it fails, or when its
/// graph exceeds `budget` configurations (the authors' code let those through, docs/notes/design.md §2).
pub(crate) fn intermediate(slot: &mut SolverSlot, puzzle: &Puzzle, budget: usize, stop: &Stop) -> Option<Intermediate> {
    let solver = slot.load(puzzle, budget, stop)?;
    let lock = solver.lock_state();
    let ok = if puzzle.num_pieces() == 2 { lock == LockState::PieceMove } else { lock.is_interlocking() };
    if !ok {
        return None;
    }
    let kernel = solver.kernel_graph().ok()?;
    if kernel.nearest_target().is_some() {
        return None;
    }
    let g = kernel.graph();
    let max_depth = g.max_depth();
    Some(Intermediate { kernel, max_depth })
}

/// How good a complete puzzle is: its level first, then fewer nearest targets (configurations
/// at distance level − 1 from which a group comes out), which guides the local search across
/// plateaus of equal level: when the last of them is gone, the level goes up.
///
/// With a [`GraphGoal`], a puzzle at the target level or above comes first, ordered by its kernel
/// graph (larger or smaller), whatever its level: the level is then a bound, the graph the aim.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Score {
    /// `(at the target, the graph's key)` under a graph goal; `(false, 0)` without one.
    pub graph: (bool, i64),
    pub level: usize,
    pub fewer_nearest_targets: std::cmp::Reverse<usize>,
}

impl Score {
    /// The lowest score of a puzzle of `level`.
    pub(crate) fn floor(level: usize) -> Score {
        Score { graph: (false, i64::MIN), level, fewer_nearest_targets: std::cmp::Reverse(usize::MAX) }
    }

    /// The score of a puzzle of `level` with `nearest` nearest targets and a kernel graph of
    /// `nodes` nodes (Table 1's count), under `goal`.
    pub(crate) fn new(level: usize, nearest: usize, nodes: usize, goal: Goal) -> Score {
        let nodes = i64::try_from(nodes).unwrap_or(i64::MAX);
        let graph = match goal.graph {
            GraphGoal::Any => (false, 0),
            _ if level < goal.target_level => (false, 0),
            GraphGoal::Big => (true, nodes),
            GraphGoal::Small => (true, -nodes),
        };
        Score { graph, level, fewer_nearest_targets: std::cmp::Reverse(nearest) }
    }

    /// The lowest level a puzzle scoring at least this one can have under `goal`: its own
    /// level, or under a graph goal the target level when that is lower (a puzzle at the target
    /// ranks by its graph, whatever its level).
    pub(crate) fn lowest_level(&self, goal: Goal) -> usize {
        match goal.graph {
            GraphGoal::Any => self.level,
            _ if self.graph.0 => goal.target_level,
            _ => self.level.min(goal.target_level),
        }
    }

    /// The kernel graph's nodes, when the score ranks by them.
    pub(crate) fn graph_nodes(&self) -> Option<usize> {
        self.graph.0.then(|| usize::try_from(self.graph.1.unsigned_abs()).unwrap_or(usize::MAX))
    }
}

/// What a run ranks puzzles by: the graph goal and the level it applies from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Goal {
    pub graph: GraphGoal,
    pub target_level: usize,
}

impl Goal {
    /// The goal of `options`.
    pub(crate) fn of(options: &crate::DesignOptions) -> Goal {
        Goal { graph: options.graph, target_level: options.target_level }
    }
}

/// The score of a complete puzzle if it is acceptable: interlocking, fully disassemblable, and
/// scoring at least `at_least`; `None` otherwise.
pub(crate) fn complete(
    slot: &mut SolverSlot,
    puzzle: &Puzzle,
    budget: usize,
    at_least: Score,
    stop: &Stop,
    goal: Goal,
) -> Option<Score> {
    let solver = slot.load(puzzle, budget, stop)?;
    if !solver.lock_state().is_interlocking() {
        return None;
    }
    let kernel = solver.kernel_graph_at_level(at_least.lowest_level(goal)).ok()??;
    let level = kernel.level()?;
    let g = kernel.graph();
    let nearest = g.targets().filter(|&t| g.depth(t) as usize + 1 == level).count();
    let score = Score::new(level, nearest, kernel.stats().nodes, goal);
    if score < at_least {
        return None;
    }
    let d = solver.disassemble(&kernel)?;
    (d.completion == Completion::Complete).then_some(score)
}
