//! The disassembly solver of *Computational Design of High-level Interlocking Puzzles*
//! (Chen, Wang, Song, Bickel, SIGGRAPH 2022), computed exactly.
//!
//! A configuration places every piece of a (sub)assembly at an integer offset from its
//! assembled position; the highest-numbered piece is pinned. A move slides one face-connected
//! group of the other pieces `k ≥ 1` cells along ±x/±y/±z, and each `k` is its own move. From
//! the assembled state, a breadth-first search builds the [`KernelGraph`]: every configuration
//! with all pieces present, where configurations from which some group can leave to infinity are
//! *targets* and are not expanded. The **level** is the distance to the nearest target plus one
//! for the removal. After that first removal both parts are taken apart the same way
//! ([`Disassembly`], docs/notes/solver.md §4), which gives the complete graph and a
//! [`Plan`] down to single pieces. [`LockState`] is the authors' interlocking test (docs/notes/solver.md §5).
//!
//! ```
//! use interlock_model::parse_puzzle;
//! use interlock_solver::{Solver, SolverOptions};
//! // Two bars side by side along y; the pinned second one blocks nothing along ±z.
//! let puzzle = parse_puzzle(b"2 2 1 1 1 1  1 1 2 2").unwrap();
//! let analysis = Solver::new(&puzzle, SolverOptions::default()).unwrap().analyze().unwrap();
//! assert_eq!(analysis.level, Some(1));
//! ```
//!
//! # Design
//! * Slide limits between two pieces depend only on their relative offset; they are computed
//!   from 64-bit line masks and memoised ([`movement_cache`](self), BurrTools' movement cache).
//! * Configurations are flat `i16` offsets in one arena, deduplicated by an Fx-hashed table.
//! * Removal is exact ("the group never meets a non-member along the ray"), not the authors'
//!   sweep through a finite box, which declares false removals at box scaler 1 (docs/notes/solver.md §2). The
//!   results equal theirs at scaler 2 on every published puzzle.
//! * The authors' 2000-configuration cap is a [`SolverOptions::max_configs`] budget whose breach
//!   is a [`SolveError::GraphTooLarge`], never an out-of-memory crash.
//!
//! # Limits
//! At most [`MAX_SOLVER_PIECES`] pieces (groups are bit masks; past the first `2^10` they are
//! enumerated by closure, so a configuration costs its movable groups rather than all
//! `2^(K−1)` subsets) and [`MAX_SOLVER_DIM`] cells per axis.

mod closure;
mod disassembly;
mod error;
mod expand;
mod expander;
mod interlocking;
mod kernel_budget;
mod kernel_graph;
mod level;
mod movement_cache;
mod node_table;
mod plan;
mod play;
mod search;
mod shapes;

use interlock_model::Puzzle;

pub use disassembly::{Completion, Disassembly, GraphRef, GraphStats, SeparatedPart, Separation};
pub use error::SolveError;
pub use expand::Removal;
pub use expander::Expander;
pub use interlocking::LockState;
pub use kernel_budget::{AUTO_KERNEL_BUDGET, KernelBudget, KernelGrowth};
pub use kernel_graph::{KernelGraph, KernelStats, MazeStats};
pub use level::LevelSearch;
pub use plan::{Plan, PlanStep};
pub use play::{IllegalMove, MAX_DISTANCE, MoveOutcome};
pub use search::{NodeId, SearchGraph};

pub use shapes::MAX_SOLVER_DIM;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use expand::Workspace;
use movement_cache::MovementCache;
use search::{SearchMode, search};
use shapes::PieceShapes;

/// Largest number of pieces the solver accepts.
pub const MAX_SOLVER_PIECES: usize = 20;

/// Limits of one analysis.
#[derive(Clone, Debug)]
pub struct SolverOptions {
    /// Most configurations all searches of one puzzle may create together.
    pub max_configs: usize,
    /// When the analysis must stop ([`SolveError::TimeLimit`]).
    pub deadline: Option<Instant>,
    /// A flag another thread raises to stop the analysis ([`SolveError::Cancelled`]): Ctrl-C,
    /// a Cancel button. Read with the deadline.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Configurations created so far, for a progress display on another thread.
    pub progress: Option<Arc<AtomicUsize>>,
    /// `None`: [`Solver::analyze`] builds the whole kernel graph (within `max_configs`).
    /// `Some(n)`: it builds the kernel graph only while it has at most `n` configurations;
    /// beyond that the level and the plan come from a breadth-first search only to the first
    /// removal, which is all they need ([`Solver::analyze_path`]: three fronts and 8 bytes per
    /// configuration seen, not the graph), and the kernel graph is reported as not computed
    /// ([`KernelGraph::is_complete`]). A puzzle whose kernel graph is huge beyond its level
    /// (BurrTools' high-level burrs) is then analysed in the time its level takes, and one whose
    /// level itself lies deep in memory a graph could not fit.
    pub kernel_budget: Option<usize>,
    /// With a kernel budget, whether the kernel graph is worth building is decided as it is
    /// built: once the first removal is met (the level is then known), [`Solver::analyze`]
    /// goes on only within [`KernelGrowth::limit`], and reports the graph as not computed
    /// otherwise ([`KernelGraph::is_truncated_beyond_level`]). A puzzle whose kernel graph is
    /// huge beyond what its level needs (BurrTools' high-level burrs: loose pieces that wander
    /// after the lock opens) costs then about what its level costs, not the whole budget.
    /// `None`: the kernel budget alone decides.
    pub kernel_growth: Option<KernelGrowth>,
    /// BurrTools' piece groups: per piece (0-based), its group, 0 for none (empty: no groups).
    /// A part that cannot be taken apart is accepted when all its pieces share a group (a cage
    /// that may stay together); it is listed in [`Disassembly::kept_together`].
    pub groups: Vec<u32>,
}

impl SolverOptions {
    /// The default budget ([`DEFAULT_MAX_CONFIGS`]), no deadline, no progress counter.
    pub fn new() -> SolverOptions {
        SolverOptions::with_budget(DEFAULT_MAX_CONFIGS)
    }

    /// At most `max_configs` configurations, no deadline.
    pub fn with_budget(max_configs: usize) -> SolverOptions {
        SolverOptions {
            max_configs,
            deadline: None,
            cancel: None,
            progress: None,
            kernel_budget: None,
            kernel_growth: None,
            groups: Vec::new(),
        }
    }
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions::new()
    }
}

/// The configuration budget of [`SolverOptions::new`]: about 1 GB for six pieces.
pub const DEFAULT_MAX_CONFIGS: usize = 10_000_000;

/// How many configurations are created between two looks at the clock and the progress counter.
const CHECK_EVERY: usize = 4096;

/// How much expansion work (configurations expanded plus the moves out of them) is done
/// between two looks at the clock: a few milliseconds. A configuration of many loose pieces
/// has hundreds of moves, most to configurations already seen, so counting only the new ones
/// once let a search run on for seconds past its deadline.
const WORK_BETWEEN_CHECKS: usize = 1 << 14;

/// A configuration budget shared by the searches of one analysis, with its deadline.
#[derive(Clone, Debug)]
pub(crate) struct Budget {
    used: usize,
    limit: usize,
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
    progress: Option<Arc<AtomicUsize>>,
    started: Instant,
    /// Expansion work since the clock was last read.
    work: usize,
}

impl Budget {
    fn new(options: &SolverOptions) -> Budget {
        Budget {
            used: 0,
            limit: options.max_configs,
            deadline: options.deadline,
            cancel: options.cancel.clone(),
            progress: options.progress.clone(),
            started: Instant::now(),
            work: 0,
        }
    }

    /// Counts the expansion of one configuration with `moves` moves out of it; past the
    /// deadline (read every [`WORK_BETWEEN_CHECKS`] of work), [`SolveError::TimeLimit`].
    #[inline]
    pub(crate) fn expanded(&mut self, moves: usize) -> Result<(), SolveError> {
        self.work += moves + 1;
        if self.work < WORK_BETWEEN_CHECKS {
            return Ok(());
        }
        self.work = 0;
        self.check_deadline()
    }

    fn check_deadline(&self) -> Result<(), SolveError> {
        if self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(SolveError::Cancelled { explored: self.used });
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(SolveError::TimeLimit {
                explored: self.used,
                millis: u64::try_from(self.started.elapsed().as_millis()).unwrap_or(u64::MAX),
            });
        }
        Ok(())
    }

    pub(crate) fn spend(&mut self, n: usize) -> Result<(), SolveError> {
        if self.used + n > self.limit {
            return Err(SolveError::GraphTooLarge { explored: self.used, budget: self.limit });
        }
        let before = self.used / CHECK_EVERY;
        self.used += n;
        if self.used / CHECK_EVERY != before {
            if let Some(p) = &self.progress {
                p.fetch_add(CHECK_EVERY, Ordering::Relaxed);
            }
            self.check_deadline()?;
        }
        Ok(())
    }
}

/// Everything the solver says about one puzzle.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The interlocking test of the assembled state.
    pub lock_state: LockState,
    /// The kernel graph.
    pub kernel: KernelGraph,
    /// Fewest moves to take out the first subassembly (removal included), if possible at all.
    pub level: Option<usize>,
    /// The complete disassembly, when there is a first removal.
    pub disassembly: Option<Disassembly>,
}

impl Analysis {
    /// Kernel graph counts, when the whole kernel graph was built.
    pub fn kernel_stats(&self) -> Option<KernelStats> {
        self.kernel.is_complete().then(|| self.kernel.stats())
    }

    /// Complete-graph counts, when the disassembly finished (and the kernel graph, which the
    /// complete graph contains, was built whole).
    pub fn complete_stats(&self) -> Option<GraphStats> {
        if !self.kernel.is_complete() {
            return None;
        }
        let d = self.disassembly.as_ref()?;
        (d.completion == Completion::Complete).then(|| d.stats(self.kernel.graph()))
    }
}

pub(crate) fn check_limits(puzzle: &Puzzle) -> Result<(), SolveError> {
    let dims = puzzle.dims().as_array();
    if dims.iter().any(|&d| d > MAX_SOLVER_DIM) {
        return Err(SolveError::GridTooLarge { dims, max: MAX_SOLVER_DIM });
    }
    if puzzle.num_pieces() > MAX_SOLVER_PIECES {
        return Err(SolveError::TooManyPieces { count: puzzle.num_pieces(), max: MAX_SOLVER_PIECES });
    }
    Ok(())
}

/// The solver for one puzzle; keeps its movement cache between calls.
pub struct Solver {
    num_pieces: usize,
    cache: MovementCache,
    ws: Workspace,
    options: SolverOptions,
}

impl Solver {
    /// A solver for `puzzle`.
    ///
    /// # Errors
    /// [`SolveError::TooManyPieces`] or [`SolveError::GridTooLarge`] beyond the solver's limits.
    pub fn new(puzzle: &Puzzle, options: SolverOptions) -> Result<Solver, SolveError> {
        check_limits(puzzle)?;
        Ok(Solver {
            num_pieces: puzzle.num_pieces(),
            cache: MovementCache::new(PieceShapes::new(puzzle)),
            ws: Workspace::default(),
            options,
        })
    }

    /// Makes this solver work on `puzzle` instead, keeping every buffer it has allocated (the
    /// designer evaluates thousands of candidates per second with one solver per thread).
    ///
    /// # Errors
    /// As [`Solver::new`].
    pub fn reset(&mut self, puzzle: &Puzzle) -> Result<(), SolveError> {
        check_limits(puzzle)?;
        self.num_pieces = puzzle.num_pieces();
        self.cache.reset(puzzle);
        Ok(())
    }

    /// Sets the budget of later calls.
    pub fn set_options(&mut self, options: SolverOptions) {
        self.options = options;
    }

    fn assembled(&self) -> (Vec<u8>, Vec<[i16; 3]>) {
        ((0..self.num_pieces as u8).collect(), vec![[0; 3]; self.num_pieces])
    }

    /// The interlocking test of the assembled state (docs/notes/solver.md §5).
    pub fn lock_state(&mut self) -> LockState {
        let (pieces, offsets) = self.assembled();
        self.ws.prepare(&mut self.cache, &pieces, &offsets);
        interlocking::lock_state(&self.ws, self.num_pieces)
    }

    /// The kernel graph, spending at most the budget.
    ///
    /// # Errors
    /// [`SolveError::GraphTooLarge`].
    pub fn kernel_graph(&mut self) -> Result<KernelGraph, SolveError> {
        let mut budget = Budget::new(&self.options);
        let mode = self.options.kernel_budget.map_or(SearchMode::Exhaustive, SearchMode::ExhaustiveWithin);
        self.kernel_with(&mut budget, mode)
    }

    /// The kernel graph if the level is at least `level` (or nothing can be removed), spending
    /// at most the budget; `Ok(None)` as soon as the breadth-first search meets a target nearer
    /// than that, before the rest of the graph is built (the designer's test of a candidate
    /// that must not lower the level: most fail early).
    ///
    /// # Errors
    /// [`SolveError::GraphTooLarge`].
    pub fn kernel_graph_at_level(&mut self, level: usize) -> Result<Option<KernelGraph>, SolveError> {
        let mut budget = Budget::new(&self.options);
        let kernel = self.kernel_with(&mut budget, SearchMode::ExhaustiveAtLevel(level))?;
        Ok((!kernel.graph().is_truncated()).then_some(kernel))
    }

    fn kernel_with(&mut self, budget: &mut Budget, mode: SearchMode) -> Result<KernelGraph, SolveError> {
        let (pieces, offsets) = self.assembled();
        let g = search(&mut self.cache, &mut self.ws, pieces, offsets, mode, budget)?;
        Ok(KernelGraph::new(g))
    }

    /// The analysis whose kernel part is `kernel` (`level` its level): the complete
    /// disassembly from its nearest target, within what is left of `budget`.
    fn complete(
        &mut self,
        lock_state: LockState,
        kernel: KernelGraph,
        level: Option<usize>,
        budget: &mut Budget,
    ) -> Analysis {
        let disassembly = self.disassemble_within(&kernel, budget);
        Analysis { lock_state, kernel, level, disassembly }
    }

    /// The complete disassembly from `kernel`'s nearest target (computed by this solver), with
    /// a fresh budget; `None` when nothing can be removed.
    pub fn disassemble(&mut self, kernel: &KernelGraph) -> Option<Disassembly> {
        let mut budget = Budget::new(&self.options);
        self.disassemble_within(kernel, &mut budget)
    }

    /// [`Solver::disassemble`] within what is left of `budget`.
    fn disassemble_within(&mut self, kernel: &KernelGraph, budget: &mut Budget) -> Option<Disassembly> {
        let t = kernel.nearest_target()?;
        let groups = &self.options.groups;
        Some(disassembly::disassemble(&mut self.cache, &mut self.ws, budget, kernel.graph(), t, groups))
    }

    /// The level alone, from a breadth-first search that stops at the first removal and holds
    /// three fronts at most (`level` module): for when neither the graph nor the plan is wanted,
    /// as in checking every assembly a piece set has. The budget counts every configuration seen.
    ///
    /// # Errors
    /// [`SolveError::GraphTooLarge`] or [`SolveError::TimeLimit`].
    pub fn level(&mut self) -> Result<LevelSearch, SolveError> {
        let mut budget = Budget::new(&self.options);
        let (pieces, offsets) = self.assembled();
        level::level_search(&mut self.cache, &mut self.ws, &pieces, &offsets, &mut budget)
    }

    /// Lock state, level, complete disassembly and plan as [`Solver::analyze`] gives them, from
    /// a breadth-first search to the first removal that holds three fronts and 8 bytes per
    /// configuration seen instead of the kernel graph (`level` module): the same target, path
    /// and plan. The returned kernel graph is that path alone (truncated); for when the kernel
    /// graph is counted elsewhere (over a cluster) or too large to hold. The budget counts every
    /// configuration seen.
    ///
    /// # Errors
    /// [`SolveError::GraphTooLarge`] or [`SolveError::TimeLimit`] before the first removal.
    pub fn analyze_path(&mut self) -> Result<Analysis, SolveError> {
        let lock_state = self.lock_state();
        self.path_analysis(lock_state)
    }

    /// The level and the complete disassembly of [`Solver::analyze_path`], without the lock
    /// state (a test of every group of the assembled state, a fifth of the time on twelve
    /// dominoes): for checking every assembly of a piece set, which needs only whether and how
    /// it comes apart.
    ///
    /// # Errors
    /// As [`Solver::analyze_path`].
    pub fn level_and_disassembly(&mut self) -> Result<(Option<usize>, Option<Disassembly>), SolveError> {
        let mut budget = Budget::new(&self.options);
        let (kernel, level) = self.path_kernel(&mut budget)?;
        Ok((level, self.disassemble_within(&kernel, &mut budget)))
    }

    /// [`Solver::analyze_path`] with the lock state already known.
    fn path_analysis(&mut self, lock_state: LockState) -> Result<Analysis, SolveError> {
        let mut budget = Budget::new(&self.options);
        let (kernel, level) = self.path_kernel(&mut budget)?;
        Ok(self.complete(lock_state, kernel, level, &mut budget))
    }

    /// The path of the search to the first removal as a (truncated) kernel graph, and the level.
    fn path_kernel(&mut self, budget: &mut Budget) -> Result<(KernelGraph, Option<usize>), SolveError> {
        let (pieces, offsets) = self.assembled();
        let (found, path) = level::first_removal_path(&mut self.cache, &mut self.ws, &pieces, &offsets, budget)?;
        let (path, removal) = path.map_or_else(|| (vec![offsets.clone()], None), |(p, r)| (p, Some(r)));
        Ok((KernelGraph::new(search::SearchGraph::from_path(pieces, &path, removal)), found.level))
    }

    /// Lock state, kernel graph, level, complete disassembly and plan.
    ///
    /// # Errors
    /// [`SolveError::GraphTooLarge`] when the kernel graph alone exceeds the budget; a complete
    /// disassembly that does is reported as [`Completion::TooLarge`] with the level kept.
    pub fn analyze(&mut self) -> Result<Analysis, SolveError> {
        let lock_state = self.lock_state();
        if self.options.kernel_budget == Some(0) {
            return self.path_analysis(lock_state);
        }
        let mut budget = Budget::new(&self.options);
        // Past the kernel budget the graph is dropped and the level and plan come from the
        // lean search to the first removal (the same target and path), unless the graph
        // already holds them.
        let growth = self.options.kernel_growth;
        let mode = self
            .options
            .kernel_budget
            .map_or(SearchMode::Exhaustive, |limit| SearchMode::ExhaustiveUpTo { limit, growth });
        let kernel = self.kernel_with(&mut budget, mode)?;
        if kernel.graph().is_truncated() && kernel.nearest_target().is_none() {
            return self.path_analysis(lock_state);
        }
        let level = kernel.level();
        Ok(self.complete(lock_state, kernel, level, &mut budget))
    }
}
