//! Search lines: the design search cut into units of work that do not depend on how many
//! machines or threads run them, so that a search spread over a cluster (`interlock-cluster`)
//! gives the same puzzle on any layout.
//!
//! A line is a numbered stream of the work one iteration of [`design`](crate::design)'s loop
//! does: a trial, then Modify chains from it until `patience` rounds pass without gain, then the
//! next trial. A trial is a construction (trial numbers `line, line + lines, line + 2·lines, …`)
//! or a kick of the agreed best, each kind by the share it has earned on this line (`mix.rs`).
//! All its randomness comes from the seed and its number. Its work is cut into units: one unit
//! is a new trial when the line needs one, then [`UNIT_ROUNDS`] Modify rounds (fewer when the
//! target is reached or the run must stop). Between units, whoever runs the lines exchanges
//! their bests and agrees on one (level, then fewer nearest targets, then the lowest line
//! number, earlier units first; under a graph goal a puzzle at the target level ranks by its
//! kernel graph first, as in [`design`](crate::design)); a line of [`LineContext::modify`]
//! restarts from that agreed best when its chains have gone stale, so the lines of a Modify run
//! feed each other, and a design line's kicks start from it.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use interlock_model::{Cell, Puzzle};

use crate::construct::{ConstructSettings, construct};
use crate::evaluate::{Goal, Score};
use crate::mix::{Trial, TrialMix};
use crate::modify::{self, ModifySettings};
use crate::stop::Stop;
use crate::streams::derive_seed;
use crate::{DesignError, DesignOptions, KICK_MOVES, assembly_is_unique, modify_start, prepare};

/// Modify rounds per unit of work. Long enough that a unit costs seconds, not milliseconds,
/// on the paper's shapes (so the exchange between units is cheap), short enough that lines
/// learn of a better puzzle soon.
pub const UNIT_ROUNDS: usize = 10;

/// The best puzzle of a line: its level and how many nearest targets hold it there (fewer is
/// better: the local search's guide across plateaus).
#[derive(Clone, Debug, PartialEq)]
pub struct LineBest {
    /// The puzzle.
    pub puzzle: Puzzle,
    /// Its level.
    pub level: usize,
    /// Configurations at distance level − 1 from which a group comes out.
    pub nearest_targets: usize,
    /// Its kernel graph's nodes (Table 1's count) when the run ranks by them: under a graph
    /// goal, at the target level or above; `None` otherwise.
    pub graph_nodes: Option<usize>,
}

impl LineBest {
    fn of(puzzle: Puzzle, score: Score) -> LineBest {
        let (level, nearest_targets, graph_nodes) = (score.level, score.fewer_nearest_targets.0, score.graph_nodes());
        LineBest { puzzle, level, nearest_targets, graph_nodes }
    }

    /// Its score under `goal` (the goal it was found under: `graph_nodes` is set exactly when
    /// that goal ranks by the graph).
    fn score(&self, goal: Goal) -> Score {
        Score::new(self.level, self.nearest_targets, self.graph_nodes.unwrap_or(0), goal)
    }
}

/// What every line of one run shares: the shape, the settings, the end condition.
pub struct LineContext {
    shape: Puzzle,
    options: DesignOptions,
    /// A Modify run's starting puzzle; `None` for a design.
    start: Option<LineBest>,
    emptied: Option<Cell>,
    stop: Stop,
    started: Instant,
}

impl LineContext {
    /// The lines of a design of `shape` (checked and prepared as [`design`](crate::design) does:
    /// a voxel may be emptied for the key, see [`LineContext::emptied`]).
    ///
    /// # Errors
    /// As [`design`](crate::design).
    pub fn design(shape: &Puzzle, options: &DesignOptions) -> Result<LineContext, DesignError> {
        let (shape, emptied) = prepare(shape, options)?;
        Ok(LineContext::new(shape, options, None, emptied))
    }

    /// The lines of a Modify run from `puzzle`, as [`modify`](crate::modify) checks it.
    ///
    /// # Errors
    /// As [`modify`](crate::modify).
    pub fn modify(puzzle: &Puzzle, options: &DesignOptions) -> Result<LineContext, DesignError> {
        let score = modify_start(puzzle, options)?;
        let start = LineBest::of(puzzle.clone(), score);
        let options = DesignOptions { pieces: puzzle.num_pieces(), ..options.clone() };
        Ok(LineContext::new(puzzle.clone(), &options, Some(start), None))
    }

    fn new(shape: Puzzle, options: &DesignOptions, start: Option<LineBest>, emptied: Option<Cell>) -> LineContext {
        let started = Instant::now();
        let stop = Stop::new(options.time_limit.and_then(|t| started.checked_add(t)), options.cancel.clone());
        LineContext { shape, options: options.clone(), start, emptied, stop, started }
    }

    /// The shape the pieces are cut from (for a design: with the emptied voxel, if any).
    pub fn shape(&self) -> &Puzzle {
        &self.shape
    }

    /// The voxel emptied so that a key can slide (see [`crate::DesignOutcome::emptied`]).
    pub fn emptied(&self) -> Option<Cell> {
        self.emptied
    }

    /// A Modify run's starting puzzle.
    pub fn start(&self) -> Option<&LineBest> {
        self.start.as_ref()
    }

    /// What the lines rank puzzles by: the level, or under a graph goal the kernel graph first.
    fn goal(&self) -> Goal {
        Goal::of(&self.options)
    }

    /// The order the lines agree on (ties go to the lower line number, which the caller
    /// compares): under a graph goal, a puzzle at the target level first, by its kernel graph;
    /// then the level, then fewer nearest targets.
    pub fn rank(&self, best: &LineBest) -> impl Ord + Copy + use<> {
        best.score(self.goal())
    }

    /// The settings.
    pub fn options(&self) -> &DesignOptions {
        &self.options
    }

    /// Whether the time limit has passed or the cancel flag is set.
    pub fn stopped(&self) -> bool {
        self.stop.now()
    }

    /// Seconds since the context was made.
    pub fn seconds(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Whether the run can stop at `best`: the target level reached and, under a graph goal,
    /// its node bound met (without a bound, a graph goal runs to the time limit), as
    /// [`design`](crate::design) decides.
    pub fn done(&self, best: Option<&LineBest>) -> bool {
        best.is_some_and(|b| crate::finished(&self.options, b.level, b.graph_nodes))
    }
}

/// One line of the search and its state between units.
pub struct SearchLine {
    number: u64,
    lines: u64,
    chains: Vec<(Puzzle, Score)>,
    score: Option<Score>,
    stale: usize,
    trials: u64,
    rounds: u64,
    evaluations: AtomicU64,
    best: Option<LineBest>,
    /// The share of kicks and constructions among a design line's restarts (as in
    /// [`design`](crate::design), `mix.rs`), the restart running now (its kind, the evaluations
    /// and the best level known when it began) and the kicks made.
    mix: TrialMix,
    running: Option<(Trial, u64, usize)>,
    kicks: u64,
}

impl SearchLine {
    /// Line `number` of `lines`.
    pub fn new(number: u64, lines: u64) -> SearchLine {
        SearchLine {
            number,
            lines: lines.max(1),
            chains: Vec::new(),
            score: None,
            stale: 0,
            trials: 0,
            rounds: 0,
            evaluations: AtomicU64::new(0),
            best: None,
            mix: TrialMix::default(),
            running: None,
            kicks: 0,
        }
    }

    /// Its number.
    pub fn number(&self) -> u64 {
        self.number
    }

    /// Construction trials it has run.
    pub fn trials(&self) -> u64 {
        self.trials
    }

    /// Candidate puzzles it has evaluated.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// Its best valid puzzle so far (unique, when the options ask for it).
    pub fn best(&self) -> Option<&LineBest> {
        self.best.as_ref()
    }

    /// One unit of work, as the module says; `agreed` is the best all lines agreed on after
    /// the last unit (a Modify line restarts from it when stale). Returns the line's best.
    pub fn work(&mut self, cx: &LineContext, agreed: Option<&LineBest>) -> Option<&LineBest> {
        let options = &cx.options;
        let patience = options.patience.max(1);
        if self.chains.is_empty() || self.stale >= patience {
            self.restart(cx, agreed);
        }
        let settings = self.modify_settings(cx);
        for _ in 0..UNIT_ROUNDS {
            if self.chains.is_empty() || cx.done(self.best.as_ref()) || cx.stopped() || self.stale >= patience {
                break;
            }
            modify::round(&mut self.chains, self.rounds, settings, &cx.stop, &self.evaluations);
            self.rounds += 1;
            let (p, s) = modify::best(&self.chains).clone();
            self.stale = if self.score.is_none_or(|old| s > old) { 0 } else { self.stale + 1 };
            self.score = self.score.max(Some(s));
            self.offer(cx, p, s);
        }
        self.best.as_ref()
    }

    /// The settings of this line's Modify rounds and kicks: its own random streams.
    fn modify_settings(&self, cx: &LineContext) -> ModifySettings {
        ModifySettings {
            seed: derive_seed(cx.options.seed, &[0x6c69_6e65, self.number]),
            steps_per_round: cx.options.steps_per_round,
            budget: cx.options.budget,
            goal: cx.goal(),
        }
    }

    /// New chains: a design line's next construction trial or a kick of the agreed best (by the
    /// share of [`TrialMix`]), a Modify line's agreed best.
    fn restart(&mut self, cx: &LineContext, agreed: Option<&LineBest>) {
        self.chains.clear();
        self.stale = 0;
        self.score = None;
        let level = |b: Option<&LineBest>| b.map_or(0, |b| b.level);
        if let Some((trial, spent, before)) = self.running.take() {
            self.mix.record(trial, self.evaluations() - spent, before, level(self.best.as_ref()));
        }
        let from = match &cx.start {
            Some(start) => agreed.or(Some(start)).map(|b| (b.puzzle.clone(), b.score(cx.goal()))),
            None => {
                let kick_from = agreed.or(self.best.as_ref());
                let trial = self.mix.next(kick_from.is_some());
                let known = level(kick_from).max(level(self.best.as_ref()));
                self.running = Some((trial, self.evaluations(), known));
                match kick_from.filter(|_| trial == Trial::Kick) {
                    Some(b) => {
                        self.kicks += 1;
                        let settings = self.modify_settings(cx);
                        modify::kick(&b.puzzle, KICK_MOVES, self.kicks, settings, &cx.stop, &self.evaluations)
                    }
                    None => {
                        let settings = ConstructSettings::of(&cx.options);
                        let trial = self.number + self.lines * self.trials;
                        self.trials += 1;
                        construct(&cx.shape, cx.options.pieces, trial, settings, &cx.stop, &self.evaluations)
                            .into_iter()
                            .next()
                    }
                }
            }
        };
        if let Some((p, s)) = from {
            self.score = Some(s);
            self.offer(cx, p.clone(), s);
            self.chains = vec![(p, s); cx.options.chains.max(1)];
        }
    }

    /// Keeps `puzzle` as the line's best when it scores higher (and, when asked, goes together
    /// one way only).
    fn offer(&mut self, cx: &LineContext, puzzle: Puzzle, score: Score) {
        if self.best.as_ref().is_some_and(|b| b.score(cx.goal()) >= score) {
            return;
        }
        let o = &cx.options;
        let score =
            crate::turns::safe_score(o.rotation_safe, o.target_level, &puzzle, score, o.budget, cx.stop.deadline());
        if self.best.as_ref().is_some_and(|b| b.score(cx.goal()) >= score) {
            return;
        }
        if cx.options.unique && assembly_is_unique(&puzzle, cx.stop.deadline()) != Some(true) {
            return;
        }
        self.best = Some(LineBest::of(puzzle, score));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A design line with little patience restarts often, and some of its restarts are kicks of
    /// the agreed best; every best it keeps is a valid puzzle of the shape.
    #[test]
    fn a_design_line_kicks_the_agreed_best_between_constructions() {
        let path = interlock_testkit::reference_dir().join("volumes/tbl_2_cubes_compare/Cube_4x4x4_E1.vol");
        let shape = interlock_model::read_volume(&path).expect("cube").0;
        let mut options = DesignOptions::new(3, 30);
        (options.patience, options.chains, options.steps_per_round) = (1, 2, 40);
        let cx = LineContext::design(&shape, &options).expect("a valid request");
        let mut line = SearchLine::new(0, 1);
        let mut agreed: Option<LineBest> = None;
        for _ in 0..12 {
            let best = line.work(&cx, agreed.as_ref()).cloned();
            if best.as_ref().is_some_and(|b| agreed.as_ref().is_none_or(|a| cx.rank(b) > cx.rank(a))) {
                agreed = best;
            }
        }
        assert!(line.kicks > 0 && line.trials > 0, "kicks {} constructions {}", line.kicks, line.trials);
        let best = agreed.expect("a puzzle");
        let verified = crate::verify_design(cx.shape(), &best.puzzle, 3, 1).expect("valid");
        assert_eq!(verified.level, best.level);
    }
}
