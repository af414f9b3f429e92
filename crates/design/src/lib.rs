//! Designing high-level interlocking puzzles (Chen et al. 2022; docs/notes/design.md): from a
//! voxel shape, K pieces whose level of difficulty is at
//! least L; and raising the level of an existing puzzle.
//!
//! [`design`] runs the paper's two steps as one pipeline:
//! 1. **Construct** ([`construct`](self)): cut the key, then each next piece from the
//!    configurations furthest from the assembled state (docs/notes/design.md §3), as a beam search over stages
//!    instead of the authors' pure random restarts (docs/notes/design.md §1).
//! 2. **Modify** ([`modify`](self), docs/notes/design.md §4): parallel local-search chains that hand voxels across
//!    piece boundaries and keep every change that leaves the puzzle valid and its level no lower.
//!
//! Both steps only accept puzzles the exact solver ([`interlock_solver`]) has checked, and the
//! final puzzle is verified again from scratch by [`verify_design`].
//!
//! [`Job`] is a whole run as every front end (the CLI, the cluster, Python, the studio) does it:
//! the request checked, the E1 policy ([`HiddenHole`]), the search, the verification of the text
//! that is written, the uniqueness, and one [`DesignReport`].
//!
//! Determinism: all randomness comes from streams derived from `seed` and the coordinates of
//! each unit of work (trial, stage, candidate; round, chain), and ties go to the lowest index,
//! so the same input and seed give the same puzzle on any number of threads, unless a time limit
//! cuts the search at a different point.
//!
//! ```no_run
//! use interlock_design::{DesignOptions, NoProgress, design};
//! let shape = interlock_model::read_volume("Cube_5x5x5_E1.vol".as_ref()).unwrap().0;
//! let outcome = design(&shape, &DesignOptions::new(4, 8), &NoProgress).unwrap();
//! println!("level {}", outcome.level);
//! ```

mod carve;
mod construct;
mod error;
mod evaluate;
mod impossible;
mod job;
mod lines;
mod mix;
mod modify;
mod report;
mod stop;
mod streams;
mod turns;
mod verify;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use interlock_model::Puzzle;

pub use error::DesignError;
pub use impossible::{Impossible, no_puzzle_possible};
pub use job::{Command, Designed, Emptied, HiddenHole, Job, JobError, Request, UNIQUENESS_GRACE, VerifiedPuzzle};
pub use lines::{LineBest, LineContext, SearchLine, UNIT_ROUNDS};
pub use report::{DesignReport, Improvement, PuzzleRecord, RotationRecord, SearchRecord, TargetLevel};
pub use turns::RotationSafety;
pub use verify::{Verified, VerifyError, verify_design};

use construct::{ConstructSettings, construct};
use evaluate::Score;
use modify::ModifySettings;
use stop::Stop;

/// Settings of a design or modify run.
#[derive(Clone, Debug)]
pub struct DesignOptions {
    /// K.
    pub pieces: usize,
    /// L: stop as soon as a puzzle of at least this level is found. [`HUNT`] (`usize::MAX`)
    /// never stops before the time limit or the cancel flag: a hunt for the highest level.
    pub target_level: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Stop after this long with the best puzzle so far.
    pub time_limit: Option<Duration>,
    /// Stop, like the time limit, as soon as this flag is set (from another thread: Ctrl-C, a
    /// Cancel button).
    pub cancel: Option<Arc<AtomicBool>>,
    /// Most configurations one candidate's solver run may create.
    pub budget: usize,
    /// Partial puzzles kept per construction stage.
    pub beam_width: usize,
    /// Cuts tried per partial puzzle and stage.
    pub candidates: usize,
    /// Parallel local-search chains.
    pub chains: usize,
    /// Proposals per chain and round.
    pub steps_per_round: usize,
    /// Modify rounds without improvement before a new construction trial.
    pub patience: usize,
    /// Accept only puzzles whose pieces go together in exactly one way (checked with the
    /// assembler whenever a puzzle would become the best so far).
    pub unique: bool,
    /// What to make of the kernel graph once the level is reached (the paper's user study: a
    /// larger kernel graph took longer to solve at the same level).
    pub graph: GraphGoal,
    /// With a graph goal: stop as soon as the kernel graph has at least (`Big`) or at most
    /// (`Small`) this many nodes; without, the search runs to its time limit.
    pub graph_nodes: Option<usize>,
    /// Count a puzzle's level with quarter turns of its printed pieces (at this gap and bevel)
    /// whenever it would become the best so far: only puzzles whose level with turns is at least
    /// L reach the target.
    pub rotation_safe: Option<RotationSafety>,
}

/// What a design makes of the kernel graph beside the level. With `Big` or `Small`, the level
/// is a bound (at least the target) and the kernel graph's size (Table 1's node count) the aim:
/// a maze to get lost in, or a clean sequential puzzle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GraphGoal {
    /// The level alone.
    #[default]
    Any,
    /// As large a kernel graph as the time allows.
    Big,
    /// As small a kernel graph as the time allows.
    Small,
}

impl GraphGoal {
    /// Its name: `any`, `big`, `small`.
    pub fn name(self) -> &'static str {
        match self {
            GraphGoal::Any => "any",
            GraphGoal::Big => "big",
            GraphGoal::Small => "small",
        }
    }

    /// Whether a kernel graph of `nodes` nodes meets the stop bound `bound`.
    fn meets(self, nodes: usize, bound: usize) -> bool {
        match self {
            GraphGoal::Any => true,
            GraphGoal::Big => nodes >= bound,
            GraphGoal::Small => nodes <= bound,
        }
    }
}

impl std::str::FromStr for GraphGoal {
    type Err = String;

    fn from_str(s: &str) -> Result<GraphGoal, String> {
        match s {
            "any" => Ok(GraphGoal::Any),
            "big" => Ok(GraphGoal::Big),
            "small" => Ok(GraphGoal::Small),
            other => Err(format!("graph {other:?}: give big, small or any")),
        }
    }
}

impl DesignOptions {
    /// Defaults for `pieces` pieces and level `target_level`.
    pub fn new(pieces: usize, target_level: usize) -> DesignOptions {
        DesignOptions {
            pieces,
            target_level,
            seed: 1,
            time_limit: None,
            cancel: None,
            budget: 50_000,
            beam_width: 8,
            candidates: 48,
            chains: 8,
            steps_per_round: 150,
            patience: 300,
            unique: false,
            graph: GraphGoal::Any,
            graph_nodes: None,
            rotation_safe: None,
        }
    }
}

/// Voxels a kick hands over before Modify climbs again.
pub(crate) const KICK_MOVES: usize = 8;

/// The target level of a hunt: keep raising the level until the time limit or cancellation.
pub const HUNT: usize = usize::MAX;

/// The time limit of a design or modify run when none is given, in seconds (every front end's).
pub const DEFAULT_TIME_LIMIT: f64 = 120.0;

/// The longest time limit any front end takes, in seconds (about 30 years): every deadline then
/// fits the clock. The studio's jobs have their own, shorter bound (`StudioOptions::max_seconds`).
pub const MAX_TIME_LIMIT: f64 = 1e9;

/// What a run reports while it works.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressReport {
    /// Seconds since the start.
    pub seconds: f64,
    /// Construction trials started.
    pub trials: u64,
    /// Candidate puzzles evaluated by the solver.
    pub evaluations: u64,
    /// Best level so far (0 before the first valid puzzle).
    pub best_level: usize,
    /// Seconds since the start when the best so far was found.
    pub best_found_at: Option<f64>,
}

/// Receives progress; the CLI shows it as a progress bar.
pub trait Progress: Sync {
    /// Called after every construction trial and modify round.
    fn report(&self, report: &ProgressReport);

    /// Called on the thread that called [`design`] or [`modify`] each time a valid puzzle
    /// becomes the best so far (a hunt writes it out here, so a kill keeps the best).
    fn improved(&self, _best: &Puzzle, _level: usize) {}
}

/// Ignores progress.
pub struct NoProgress;

impl Progress for NoProgress {
    fn report(&self, _: &ProgressReport) {}
}

/// The result of [`design`] or [`modify`].
#[derive(Clone, Debug)]
pub struct DesignOutcome {
    /// The best valid puzzle found (none if no valid puzzle was found in time).
    pub puzzle: Option<Puzzle>,
    /// Its level (0 without a puzzle).
    pub level: usize,
    /// Whether the level reached the target.
    pub reached: bool,
    /// Construction trials run.
    pub trials: u64,
    /// Candidate puzzles evaluated.
    pub evaluations: u64,
    /// Seconds spent.
    pub seconds: f64,
    /// (seconds, level) each time the best level went up.
    pub history: Vec<(f64, usize)>,
    /// The voxel [`design`] emptied because the shape had no hole or concavity for a key but an
    /// enclosed voxel (see [`with_hidden_hole`]); the puzzle's filled cells are the shape's less
    /// this one.
    pub emptied: Option<interlock_model::Cell>,
}

/// Whether a run of `options` can stop at a puzzle of `level` whose kernel graph has
/// `graph_nodes` nodes (when ranked by them): the level is reached and, under a graph goal, its
/// bound met (without a bound, a graph goal runs to the time limit).
fn finished(options: &DesignOptions, level: usize, graph_nodes: Option<usize>) -> bool {
    let (goal, bound) = (options.graph, options.graph_nodes);
    level >= options.target_level
        && (goal == GraphGoal::Any || bound.zip(graph_nodes).is_some_and(|(bound, n)| goal.meets(n, bound)))
}

struct Run<'a> {
    options: &'a DesignOptions,
    progress: &'a dyn Progress,
    start: Instant,
    stop: Stop,
    evaluations: AtomicU64,
    trials: u64,
    best: Option<(Puzzle, Score)>,
    history: Vec<(f64, usize)>,
}

impl Run<'_> {
    fn new<'a>(options: &'a DesignOptions, progress: &'a dyn Progress) -> Run<'a> {
        let start = Instant::now();
        Run {
            options,
            progress,
            start,
            stop: Stop::new(options.time_limit.and_then(|t| start.checked_add(t)), options.cancel.clone()),
            evaluations: AtomicU64::new(0),
            trials: 0,
            best: None,
            history: Vec::new(),
        }
    }

    /// The level of the best puzzle so far (0 before the first).
    fn best_level(&self) -> usize {
        self.best.as_ref().map_or(0, |b| b.1.level)
    }

    fn timed_out(&self) -> bool {
        self.stop.now()
    }

    /// Whether the best puzzle has the target level.
    fn reached(&self) -> bool {
        self.best.as_ref().is_some_and(|b| b.1.level >= self.options.target_level)
    }

    /// Whether the run can stop: the level is reached and, under a graph goal, its bound met
    /// (without a bound, a graph goal runs to the time limit).
    fn done(&self) -> bool {
        self.best.as_ref().is_some_and(|b| finished(self.options, b.1.level, b.1.graph_nodes()))
    }

    /// Keeps `puzzle` when it is better: a higher level or, under a graph goal, a higher score.
    fn offer(&mut self, puzzle: Puzzle, score: Score) {
        let deadline = self.stop.deadline();
        if self.best.as_ref().is_some_and(|b| b.1 >= score) {
            return;
        }
        let o = self.options;
        let score = turns::safe_score(o.rotation_safe, o.target_level, &puzzle, score, o.budget, deadline);
        let better = self
            .best
            .as_ref()
            .is_none_or(|b| if self.options.graph == GraphGoal::Any { score.level > b.1.level } else { score > b.1 });
        if better && (!self.options.unique || assembly_is_unique(&puzzle, deadline) == Some(true)) {
            if self.best.as_ref().is_none_or(|b| score.level > b.1.level) {
                self.history.push((self.start.elapsed().as_secs_f64(), score.level));
            }
            self.progress.improved(&puzzle, score.level);
            self.best = Some((puzzle, score));
        }
    }

    fn report(&self) {
        self.progress.report(&ProgressReport {
            seconds: self.start.elapsed().as_secs_f64(),
            trials: self.trials,
            evaluations: self.evaluations.load(Ordering::Relaxed),
            best_level: self.best.as_ref().map_or(0, |b| b.1.level),
            best_found_at: self.history.last().map(|h| h.0),
        });
    }

    fn modify_settings(&self) -> ModifySettings {
        ModifySettings {
            seed: self.options.seed,
            steps_per_round: self.options.steps_per_round,
            budget: self.options.budget,
            goal: evaluate::Goal::of(self.options),
        }
    }

    /// Modify rounds from `start` until the target, the deadline, or `patience` rounds without
    /// improvement (unlimited when `patience` is `None`).
    fn improve(&mut self, start: (Puzzle, Score), first_round: &mut u64, patience: Option<usize>) {
        let mut chains = vec![start; self.options.chains.max(1)];
        let mut score = chains[0].1;
        let mut stale = 0;
        while !self.done() && !self.timed_out() && patience.is_none_or(|p| stale < p) {
            modify::round(&mut chains, *first_round, self.modify_settings(), &self.stop, &self.evaluations);
            *first_round += 1;
            let (best, s) = modify::best(&chains);
            stale = if *s > score { 0 } else { stale + 1 };
            score = score.max(*s);
            self.offer(best.clone(), *s);
            self.report();
        }
    }

    fn outcome(self) -> DesignOutcome {
        let reached = self.reached();
        let (puzzle, level) = match self.best {
            Some((p, score)) => (Some(p), score.level),
            None => (None, 0),
        };
        DesignOutcome {
            puzzle,
            level,
            reached,
            trials: self.trials,
            evaluations: self.evaluations.into_inner(),
            seconds: self.start.elapsed().as_secs_f64(),
            history: self.history,
            emptied: None,
        }
    }
}

/// Whether a key piece could start to move in `shape` at all: it needs a hole or a concavity
/// to slide into (see [`DesignError::NoRoomForKey`]).
pub fn has_room_for_key(shape: &Puzzle) -> bool {
    !carve::CarvePlan::new(shape, None, &stop::Stop::default()).is_empty()
}

/// Whether the pieces of `puzzle` go together in exactly one way (up to rotations of the whole,
/// [`interlock_assembler`]); false when the count does not fit the assembler's budget.
pub fn has_unique_assembly(puzzle: &Puzzle) -> bool {
    assembly_is_unique(puzzle, None) == Some(true)
}

/// Whether the pieces of `puzzle` go together in exactly one way, decided by `deadline`; `None`
/// when the assembler ran out of time or budget first.
pub fn assembly_is_unique(puzzle: &Puzzle, deadline: Option<Instant>) -> Option<bool> {
    let problem = interlock_assembler::AssemblyProblem::from_puzzle(puzzle);
    let options = interlock_assembler::AssembleOptions { max: Some(2), deadline, ..Default::default() };
    let found = interlock_assembler::assemble(&problem, &options).ok()?;
    match (found.assemblies.len(), found.stopped) {
        (n, _) if n >= 2 => Some(false),
        (_, Some(interlock_assembler::Stopped::TimeLimit | interlock_assembler::Stopped::MemoryBudget)) => None,
        (n, _) => Some(n == 1),
    }
}

/// The shape with one hidden empty voxel, like the paper's "E1" models: the filled voxel with
/// all six neighbours filled that is closest to the shape's centre (lowest index on ties), so a
/// key piece has somewhere to slide. `None` when no voxel is enclosed on all six sides.
pub fn with_hidden_hole(shape: &Puzzle) -> Option<(Puzzle, [i32; 3])> {
    let dims = shape.dims();
    let labels = shape.labels();
    let filled: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] != 0).collect();
    let centre =
        [0, 1, 2].map(|a| filled.iter().map(|&i| dims.cell(i)[a] as f64).sum::<f64>() / filled.len().max(1) as f64);
    let enclosed = filled.iter().copied().filter(|&i| {
        let c = dims.cell(i);
        interlock_model::Direction::ALL
            .iter()
            .all(|&d| dims.index(interlock_model::Dims::step(c, d)).is_some_and(|j| labels[j] != 0))
    });
    let best = enclosed.min_by(|&a, &b| {
        let dist = |i: usize| (0..3).map(|k| (dims.cell(i)[k] as f64 - centre[k]).powi(2)).sum::<f64>();
        dist(a).total_cmp(&dist(b)).then(a.cmp(&b))
    })?;
    Some((without_voxel(shape, dims.cell(best)), dims.cell(best)))
}

/// `shape` with the voxel at `cell` empty (the shape itself when `cell` is outside the grid).
pub fn without_voxel(shape: &Puzzle, cell: interlock_model::Cell) -> Puzzle {
    let mut labels = shape.labels().to_vec();
    if let Some(i) = shape.dims().index(cell) {
        labels[i] = 0;
    }
    Puzzle::new(shape.dims(), shape.voxel_size(), labels).unwrap_or_else(|_| shape.clone())
}

/// The level and graph goal of `options`: a level of 1 or more; a graph goal needs a target
/// level (it ranks puzzles at that level or above) and a node bound needs a graph goal.
///
/// # Errors
/// [`DesignError::BadLevel`], [`DesignError::GraphWithoutLevel`], [`DesignError::NodesWithoutGraph`].
pub fn check_goal(options: &DesignOptions) -> Result<(), DesignError> {
    if options.target_level < 1 {
        return Err(DesignError::BadLevel(options.target_level));
    }
    if options.graph != GraphGoal::Any && options.target_level == HUNT {
        return Err(DesignError::GraphWithoutLevel);
    }
    if options.graph_nodes.is_some() && options.graph == GraphGoal::Any {
        return Err(DesignError::NodesWithoutGraph);
    }
    Ok(())
}

/// Whether [`design`] takes `options` for a shape of `filled` voxels: K from 2 to the solver's
/// limit and at most half the voxels (every piece needs room to be carved), a level of 1 or
/// more. Front ends ask before they start a run, so a bad request is refused at once with the
/// same words everywhere.
///
/// # Errors
/// The [`DesignError`] [`design`] would return.
pub fn check_request(filled: usize, options: &DesignOptions) -> Result<(), DesignError> {
    if options.pieces < 2 {
        return Err(DesignError::TooFewPieces(options.pieces));
    }
    if options.pieces * 2 > filled {
        return Err(DesignError::TooManyPieces { pieces: options.pieces, voxels: filled, max: filled / 2 });
    }
    check_goal(options)?;
    let max = interlock_solver::MAX_SOLVER_PIECES;
    if options.pieces > max {
        return Err(interlock_solver::SolveError::TooManyPieces { count: options.pieces, max }.into());
    }
    Ok(())
}

/// Designs a puzzle of `options.pieces` pieces and level at least `options.target_level` from
/// the filled cells of `shape` (its labels are ignored).
///
/// A shape with no hole or concavity for a key to slide into, but with a voxel enclosed on all
/// six sides, gets that voxel emptied first, as the paper's E1 models are (their published
/// volumes are solid); [`DesignOutcome::emptied`] says which.
///
/// Without a time limit it runs until the level is reached.
///
/// # Errors
/// [`DesignError`] for a request that cannot work (see its variants).
pub fn design(shape: &Puzzle, options: &DesignOptions, progress: &dyn Progress) -> Result<DesignOutcome, DesignError> {
    let (shape, emptied) = prepare(shape, options)?;
    let mut outcome = design_shape(&shape, options, progress);
    outcome.emptied = emptied;
    Ok(outcome)
}

/// The checks of [`design`] and the shape it cuts: the filled cells of `shape`, with a voxel
/// emptied when the key has no room otherwise.
fn prepare(shape: &Puzzle, options: &DesignOptions) -> Result<(Puzzle, Option<interlock_model::Cell>), DesignError> {
    let shape = shape.shape();
    check_request(shape.filled_voxels(), options)?;
    let components = shape.shape_components();
    if components > 1 {
        return Err(DesignError::ShapeNotConnected { components });
    }
    interlock_solver::Solver::new(&shape, Default::default())?;
    let proof = no_puzzle_possible(&shape);
    if proof.is_none() && has_room_for_key(&shape) {
        Ok((shape, None))
    } else {
        let no_hole = || proof.map_or(DesignError::NoRoomForKey, DesignError::Impossible);
        let (holed, cell) = with_hidden_hole(&shape).ok_or_else(no_hole)?;
        check_request(holed.filled_voxels(), options)?;
        Ok((holed, Some(cell)))
    }
}

/// [`design`] on a checked shape with room for a key.
fn design_shape(shape: &Puzzle, options: &DesignOptions, progress: &dyn Progress) -> DesignOutcome {
    let shape = shape.clone();
    let mut run = Run::new(options, progress);
    let mut modify_round = 0;
    let mut constructions = 0;
    // The rounds after kicks draw from streams of their own (numbered from 2^62), so the rounds
    // after each construction are those of a search without kicks.
    let mut kicked_round = 1 << 62;
    let mut mix = mix::TrialMix::default();
    while !run.done() && !run.timed_out() {
        let (level_before, spent_before) = (run.best_level(), run.evaluations.load(Ordering::Relaxed));
        let trial = mix.next(run.best.is_some());
        // A kick starts from the best puzzle so far instead of constructing anew. The
        // constructions are numbered apart, so they (and the Modify rounds after them) are the
        // ones a search without kicks makes, in the same order.
        if trial == mix::Trial::Kick
            && let Some(best) = run.best.as_ref().map(|b| b.0.clone())
        {
            let unit = run.trials;
            run.trials += 1;
            let kicked = modify::kick(&best, KICK_MOVES, unit, run.modify_settings(), &run.stop, &run.evaluations);
            if let Some(start) = kicked {
                run.improve(start, &mut kicked_round, Some(options.patience));
            }
        } else {
            let settings = ConstructSettings::of(options);
            let found = construct(&shape, options.pieces, constructions, settings, &run.stop, &run.evaluations);
            constructions += 1;
            run.trials += 1;
            if let Some((p, score)) = found.into_iter().next() {
                run.offer(p.clone(), score);
                run.report();
                run.improve((p, score), &mut modify_round, Some(options.patience));
            } else {
                run.report();
            }
        }
        mix.record(trial, run.evaluations.load(Ordering::Relaxed) - spent_before, level_before, run.best_level());
    }
    run.outcome()
}

/// Raises the level of `puzzle` (valid: K pieces, connected, interlocking, disassemblable) to
/// at least `options.target_level`, keeping its shape and number of pieces.
///
/// # Errors
/// [`DesignError::InvalidStart`] when `puzzle` is not valid, or a bad level.
pub fn modify(puzzle: &Puzzle, options: &DesignOptions, progress: &dyn Progress) -> Result<DesignOutcome, DesignError> {
    let score = modify_start(puzzle, options)?;
    let mut run = Run::new(options, progress);
    run.offer(puzzle.clone(), score);
    run.report();
    let mut modify_round = 0;
    run.improve((puzzle.clone(), score), &mut modify_round, None);
    Ok(run.outcome())
}

/// The checks of [`modify`] and the score of its starting puzzle.
fn modify_start(puzzle: &Puzzle, options: &DesignOptions) -> Result<Score, DesignError> {
    check_goal(options)?;
    verify_design(puzzle, puzzle, puzzle.num_pieces(), 1).map_err(DesignError::InvalidStart)?;
    let goal = evaluate::Goal::of(options);
    evaluate::complete(
        &mut evaluate::SolverSlot::default(),
        puzzle,
        options.budget,
        Score::floor(1),
        &Stop::default(),
        goal,
    )
    .ok_or(DesignError::StartTooLarge { budget: options.budget })
}
