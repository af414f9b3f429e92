//! One design or modify run as every front end does it (the CLI on one machine or a cluster,
//! Python, the studio): the request checked, the shape prepared by the E1 policy, the search,
//! the best puzzle verified from its `.puz` text, its uniqueness decided within the run's time,
//! and one typed [`DesignReport`].
//!
//! The front ends only translate: their arguments into a [`Request`], the [`Progress`] events
//! into a bar, a callback or a stream, a [`JobError`] into their words. Files are theirs to
//! write, and the text they write is [`VerifiedPuzzle::text`], the very text checked here, so
//! what is on disk is what was verified. A search run elsewhere (the cluster's lines) comes back
//! through [`Job::finish`], the same verification and report.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use interlock_model::{Cell, Puzzle};

/// Configurations the written puzzle's search with turns may create.
const ROTATION_CHECK_BUDGET: usize = 1_000_000;

use crate::{
    DesignError, DesignOptions, DesignOutcome, DesignReport, LineContext, Progress, PuzzleRecord, SearchRecord,
    Verified, VerifyError, assembly_is_unique, has_room_for_key, with_hidden_hole, without_voxel,
};

/// What a run does with its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    /// Cut K pieces from a shape.
    Design,
    /// Raise the level of a puzzle, keeping its shape and pieces.
    Modify,
}

impl Command {
    /// Its name in reports (`design`, `modify`).
    pub fn name(self) -> &'static str {
        match self {
            Command::Design => "design",
            Command::Modify => "modify",
        }
    }
}

/// When a design empties an enclosed voxel so that a key piece can slide (an "E1" shape, as
/// the paper's solid cubes are designed; docs/notes/design.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HiddenHole {
    /// Only when the shape has no hole or concavity for a key at all ([`crate::design`]'s rule).
    #[default]
    IfNoRoom,
    /// Always: a shape with no voxel enclosed on all six sides is refused (`--e1`).
    Always,
    /// Whenever one fits; a shape without one but with room for a key is designed as it is.
    /// Voxelised meshes: a bulky body often has no concavity a key can start from.
    WhenItFits,
}

/// A run as asked for, in no front end's terms.
#[derive(Clone, Debug)]
pub struct Request {
    /// Design or modify.
    pub command: Command,
    /// The input's name for the report (a path, a file name, `python`).
    pub input: String,
    /// The shape to design from (its filled cells), or the puzzle to modify.
    pub start: Puzzle,
    /// For a design: when to empty a voxel for the key.
    pub hidden_hole: HiddenHole,
    /// The search's settings; for a modify, `pieces` is the puzzle's. Its `time_limit` is set
    /// from [`Request::time_limit`] and [`Request::started`].
    pub options: DesignOptions,
    /// Seconds the whole run may take, counted from [`Request::started`].
    pub time_limit: f64,
    /// When the clock of the time limit started (before a mesh was voxelised, say).
    pub started: Instant,
    /// Worker threads (`None`: rayon's global pool, every core).
    pub threads: Option<usize>,
}

impl Request {
    /// A design of `pieces` pieces of at least `target_level` ([`crate::HUNT`]: as high as the
    /// time allows) from `shape`, with the defaults of every front end.
    pub fn design(input: &str, shape: Puzzle, pieces: usize, target_level: usize) -> Request {
        Request::new(Command::Design, input, shape, DesignOptions::new(pieces, target_level))
    }

    /// A modify run on `puzzle` to at least `target_level`.
    pub fn modify(input: &str, puzzle: Puzzle, target_level: usize) -> Request {
        let options = DesignOptions::new(puzzle.num_pieces(), target_level);
        Request::new(Command::Modify, input, puzzle, options)
    }

    fn new(command: Command, input: &str, start: Puzzle, options: DesignOptions) -> Request {
        Request {
            command,
            input: input.to_string(),
            start,
            hidden_hole: HiddenHole::default(),
            options,
            time_limit: crate::DEFAULT_TIME_LIMIT,
            started: Instant::now(),
            threads: None,
        }
    }

    /// The same request with `seed`, `unique` and a cancel flag (the settings every front end
    /// passes on).
    pub fn with(mut self, seed: u64, unique: bool, cancel: Option<Arc<AtomicBool>>) -> Request {
        self.options.seed = seed;
        self.options.unique = unique;
        self.options.cancel = cancel;
        self
    }
}

/// Why a run could not be done, or its result could not be trusted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JobError {
    /// The time limit is not a number of seconds above 0 and at most [`crate::MAX_TIME_LIMIT`].
    #[error("time limit {0}: give a number of seconds above 0 and at most {max:e}", max = crate::MAX_TIME_LIMIT)]
    TimeLimit(f64),
    /// No worker threads.
    #[error("0 worker threads: give at least one")]
    NoThreads,
    /// The worker threads could not be started.
    #[error("starting worker threads: {0}")]
    Threads(String),
    /// [`HiddenHole::Always`] or [`HiddenHole::WhenItFits`] on a shape with no voxel enclosed on
    /// all six sides (and, for the latter, no room for a key either).
    #[error("no voxel is enclosed on all six sides, so none can be emptied for a key")]
    NoEnclosedVoxel,
    /// The request cannot work (see [`DesignError`]).
    #[error(transparent)]
    Design(#[from] DesignError),
    /// The best puzzle failed its verification: a bug, never a user's doing.
    #[error("the designed puzzle failed verification: {0}")]
    Verification(VerifyError),
    /// The best puzzle's `.puz` text did not read back: a bug.
    #[error("the designed puzzle did not read back from its text: {0}")]
    Text(String),
    /// A rotation-safe design's gap or bevel the printed pieces cannot have.
    #[error("--rotation-safe: {0}")]
    Print(String),
}

/// Time the report's uniqueness check may take past the run's time limit.
pub const UNIQUENESS_GRACE: Duration = Duration::from_secs(2);

/// A checked request, ready to search.
#[derive(Clone, Debug)]
pub struct Job {
    request: Request,
    /// What the search starts from: the shape (holed by the E1 policy) or the puzzle.
    start: Puzzle,
    /// The voxel the E1 policy emptied before the search.
    emptied_first: Option<Cell>,
}

/// Why a voxel of the shape is empty in the result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Emptied {
    /// The E1 policy of the request emptied it before the search.
    Asked(Cell),
    /// The shape had no room for a key, so the designer emptied it ([`HiddenHole::IfNoRoom`]).
    NoRoomForKey(Cell),
}

impl Emptied {
    /// The voxel.
    pub fn cell(self) -> Cell {
        match self {
            Emptied::Asked(c) | Emptied::NoRoomForKey(c) => c,
        }
    }
}

/// A puzzle checked from scratch from the text a front end writes.
#[derive(Clone, Debug)]
pub struct VerifiedPuzzle {
    /// The puzzle as read back from [`VerifiedPuzzle::text`].
    pub puzzle: Puzzle,
    /// Its `.puz` text: what to write.
    pub text: String,
    /// Its level and the analysis it was checked with (graphs and plan, for the outputs).
    pub verified: Verified,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct Designed {
    /// The report, the same from every front end.
    pub report: DesignReport,
    /// The search's own account (its history, counters, whether the target was reached).
    pub outcome: DesignOutcome,
    /// The best puzzle, verified; `None` when none was found in time.
    pub puzzle: Option<VerifiedPuzzle>,
    /// The shape it was verified against: the input's cells less any emptied voxel.
    pub shape: Puzzle,
    /// The voxel emptied for the key, if any, and why.
    pub emptied: Option<Emptied>,
}

impl Designed {
    /// Whether the target was reached (always, for a hunt that found a puzzle).
    pub fn reached(&self) -> bool {
        self.report.search.as_ref().is_some_and(|s| s.reached)
    }
}

impl Job {
    /// Checks `request` and prepares its start: the time limit, the threads, the E1 policy.
    ///
    /// # Errors
    /// [`JobError`]: a bad time limit or thread count, no voxel to empty when one must be.
    pub fn new(request: Request) -> Result<Job, JobError> {
        let t = request.time_limit;
        if !(t.is_finite() && t > 0.0 && t <= crate::MAX_TIME_LIMIT) {
            return Err(JobError::TimeLimit(t));
        }
        if request.threads == Some(0) {
            return Err(JobError::NoThreads);
        }
        if let Some(safety) = request.options.rotation_safe {
            safety.options(1, None).check().map_err(|e| JobError::Print(e.to_string()))?;
        }
        let (start, emptied_first) = match (request.command, request.hidden_hole) {
            (Command::Modify, _) | (Command::Design, HiddenHole::IfNoRoom) => (request.start.clone(), None),
            (Command::Design, policy) => {
                let shape = request.start.shape();
                match with_hidden_hole(&shape) {
                    Some((holed, cell)) => (holed, Some(cell)),
                    None if policy == HiddenHole::WhenItFits && has_room_for_key(&shape) => {
                        (request.start.clone(), None)
                    }
                    None => return Err(JobError::NoEnclosedVoxel),
                }
            }
        };
        Ok(Job { request, start, emptied_first })
    }

    /// The request.
    pub fn request(&self) -> &Request {
        &self.request
    }

    /// The voxel the E1 policy emptied before the search, for a front end to say so.
    pub fn emptied_first(&self) -> Option<Cell> {
        self.emptied_first
    }

    /// The search's settings, with the time left of the run's limit.
    pub fn options(&self) -> DesignOptions {
        let limit = Duration::from_secs_f64(self.request.time_limit);
        let left = (self.request.started + limit).saturating_duration_since(Instant::now());
        DesignOptions { time_limit: Some(left), ..self.request.options.clone() }
    }

    /// The lines' context of this run, for a search run on many processes
    /// (`interlock_cluster`), whose outcome comes back through [`Job::finish`].
    ///
    /// # Errors
    /// As [`crate::design`] or [`crate::modify`].
    pub fn line_context(&self) -> Result<LineContext, DesignError> {
        match self.request.command {
            Command::Design => LineContext::design(&self.start, &self.options()),
            Command::Modify => LineContext::modify(&self.start, &self.options()),
        }
    }

    /// The shape or puzzle the search starts from (the shape with the E1 policy's voxel
    /// emptied).
    pub fn start(&self) -> &Puzzle {
        &self.start
    }

    /// Runs the search, then [`Job::finish`]. `progress` hears every report and every new best
    /// (a hunt's front end writes each with [`Job::check_best`]).
    ///
    /// # Errors
    /// A request the designer refuses, a failed verification (a bug), no threads.
    pub fn run(&self, progress: &dyn Progress) -> Result<Designed, JobError> {
        let options = self.options();
        let search = || match self.request.command {
            Command::Design => crate::design(&self.start, &options, progress),
            Command::Modify => crate::modify(&self.start, &options, progress),
        };
        let outcome = match self.request.threads {
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| JobError::Threads(e.to_string()))?
                .install(search),
            None => search(),
        }?;
        self.finish(outcome)
    }

    /// The report of a run with no result yet (what a hunt's report of its best starts from).
    pub fn report(&self) -> DesignReport {
        let r = &self.request;
        DesignReport::new(r.command.name(), &r.input, &r.options, r.time_limit)
    }

    /// Verifies the search's best puzzle from its text against the shape (less any voxel the
    /// search emptied), decides its uniqueness and writes the report.
    ///
    /// # Errors
    /// [`JobError::Verification`] or [`JobError::Text`]: the search returned a puzzle it
    /// should not have (a bug).
    pub fn finish(&self, outcome: DesignOutcome) -> Result<Designed, JobError> {
        let emptied = match (self.emptied_first, outcome.emptied) {
            (Some(cell), _) => Some(Emptied::Asked(cell)),
            (None, Some(cell)) => Some(Emptied::NoRoomForKey(cell)),
            (None, None) => None,
        };
        let shape = match outcome.emptied {
            Some(cell) => without_voxel(&self.start.shape(), cell),
            None => self.start.shape(),
        };
        let mut report = self.report();
        let puzzle = match &outcome.puzzle {
            Some(best) => {
                let found_at = outcome.history.last().map(|h| h.0);
                let (checked, record) = self.check(&shape, best, found_at)?;
                report.level = Some(checked.verified.level);
                report.puzzle = Some(record);
                Some(checked)
            }
            None => None,
        };
        report.search = Some(SearchRecord::of(&outcome, report.level, report.target_level, emptied.map(Emptied::cell)));
        Ok(Designed { report, outcome, puzzle, shape, emptied })
    }

    /// A hunt's new best, checked against its own filled cells (the final [`Job::finish`]
    /// checks against the shape), with a report marked as in progress; found `found_at`
    /// seconds into the run.
    ///
    /// # Errors
    /// As [`Job::finish`].
    pub fn check_best(&self, best: &Puzzle, found_at: f64) -> Result<(VerifiedPuzzle, DesignReport), JobError> {
        let (checked, record) = self.check(&best.shape(), best, Some(found_at))?;
        let mut report = self.report();
        report.in_progress = Some(true);
        report.level = Some(checked.verified.level);
        report.puzzle = Some(record);
        Ok((checked, report))
    }

    /// `best` written as text, read back and verified against `shape`; its record with the
    /// uniqueness decided by the run's deadline (at least [`UNIQUENESS_GRACE`] from now).
    fn check(
        &self,
        shape: &Puzzle,
        best: &Puzzle,
        found_at: Option<f64>,
    ) -> Result<(VerifiedPuzzle, PuzzleRecord), JobError> {
        let text = interlock_model::puzzle_to_string(best);
        let puzzle = interlock_model::parse_puzzle(text.as_bytes()).map_err(|e| JobError::Text(e.to_string()))?;
        let verified =
            crate::verify_design(shape, &puzzle, self.request.options.pieces, 1).map_err(JobError::Verification)?;
        let limit = Duration::from_secs_f64(self.request.time_limit);
        let deadline = (self.request.started + limit).max(Instant::now() + UNIQUENESS_GRACE);
        let unique = assembly_is_unique(&puzzle, Some(deadline));
        let mut record = PuzzleRecord::of(&puzzle, &verified.analysis, unique, found_at);
        if let Some(safety) = self.request.options.rotation_safe {
            let level = safety.level(&puzzle, ROTATION_CHECK_BUDGET, Some(deadline));
            let target = self.request.options.target_level;
            record.rotations = Some(crate::RotationRecord {
                gap: safety.gap,
                bevel: safety.bevel,
                level_with_rotations: level,
                safe: level.is_some_and(|l| l >= target.min(verified.level)),
            });
        }
        Ok((VerifiedPuzzle { puzzle, text, verified }, record))
    }
}
