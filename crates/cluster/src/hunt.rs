//! A design or Modify run over many workers: the search lines of `interlock_design::lines`
//! dealt out to the workers (line l to worker l mod peers), one unit of work per line and round,
//! then every line's best better than the agreed one sent to every worker, and all take the
//! same new best: the highest level, then fewer nearest targets, then the lowest line number
//! (under a graph goal, a puzzle at the target level first, by its kernel graph: `LineContext::rank`);
//! the agreed best of an earlier round keeps its place on a tie. A line's units depend only on
//! the seed, its number and the agreed bests, never on which worker runs it, so the puzzle is
//! the same on any number of processes and workers (unless a time limit or Ctrl-C cuts the
//! search at a different point). The run ends after the round in which the target is reached
//! (and a graph goal's node bound met),
//! or in which any worker found its time limit passed or its cancel flag set.

use std::cmp::Reverse;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender};
use std::time::{Duration, Instant};

use interlock_design::{DesignOutcome, LineBest, LineContext, Progress, ProgressReport, SearchLine};
use interlock_model::Puzzle;
use timely::worker::Worker;

use crate::gather::Gather;
use crate::network::{Communication, connect};
use crate::{ClusterError, ClusterSpec};

/// A line's best, sent to every worker when it beats the agreed one.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
struct Offer {
    line: u64,
    level: u64,
    nearest: u64,
    /// The kernel graph's nodes, when the run ranks by them (a graph goal).
    nodes: Option<u64>,
    labels: Vec<u8>,
}

/// Per-worker numbers after each round.
type Tally = [u64; TALLY];
const TALLY: usize = 7;
const SETTINGS: usize = 0;
const STOPPED: usize = 1;
const TRIALS: usize = 2;
const EVALUATIONS: usize = 3;
const WORKER: usize = 4;
/// Microseconds spent on the lines' units, and waiting in the exchanges (for the slowest
/// worker of each round, and for the data).
const WORKING: usize = 5;
const WAITING: usize = 6;

/// What process 0's first worker tells the calling thread.
enum Event {
    Progress(ProgressReport),
    Improved(Puzzle, usize),
}

/// What one process did in a distributed run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct ProcessWork {
    /// The process.
    pub process: usize,
    /// The search lines its workers ran.
    pub lines: Vec<u64>,
    /// Construction trials.
    pub trials: u64,
    /// Candidate puzzles evaluated.
    pub evaluations: u64,
    /// Seconds its workers spent on units of work (summed over its workers).
    pub working_seconds: f64,
    /// Seconds its workers spent in the exchanges after each round: waiting for the slowest
    /// worker of the round, then for the data (summed over its workers).
    pub waiting_seconds: f64,
}

/// How a distributed run went, for the report.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct HuntRecord {
    /// Processes.
    pub processes: usize,
    /// Worker threads per process.
    pub workers_per_process: usize,
    /// Search lines (the result depends on this, not on the processes or workers).
    pub lines: u64,
    /// Rounds (one unit of work per line each).
    pub rounds: u64,
    /// Each process's share.
    pub per_process: Vec<ProcessWork>,
}

/// The result of a distributed run: the same outcome on every process.
#[derive(Clone, Debug)]
pub struct Hunt {
    /// As [`interlock_design::design`] or [`interlock_design::modify`] would report it.
    pub outcome: DesignOutcome,
    /// The work per process.
    pub record: HuntRecord,
}

/// What every worker returns.
struct WorkerEnd {
    agreed: Option<LineBest>,
    history: Vec<(f64, usize)>,
    rounds: u64,
    last: Vec<Tally>,
}

/// Runs the search lines of `cx` (`lines` of them) over the cluster `spec`; `settings` is a
/// hash of the input and settings that every process must share ([`crate::settings_hash`]).
/// `progress` hears of every round and every new agreed best on process 0 only (on the calling
/// thread), so only process 0 writes outputs.
///
/// # Errors
/// [`ClusterError`]: a bad spec, processes that cannot connect, mismatched settings.
pub fn design_on_cluster(
    spec: &ClusterSpec,
    cx: LineContext,
    lines: u64,
    settings: u64,
    progress: &dyn Progress,
) -> Result<Hunt, ClusterError> {
    check_lines(lines)?;
    let processes = spec.addresses.len();
    run(connect(spec)?, cx, lines, settings, (processes, spec.workers), progress)
}

/// [`design_on_cluster`] on this process alone with `workers` threads (no network): the same
/// rounds and the same result, for tests and for one machine.
///
/// # Errors
/// As [`design_on_cluster`].
pub fn design_local(
    cx: LineContext,
    lines: u64,
    workers: usize,
    progress: &dyn Progress,
) -> Result<Hunt, ClusterError> {
    check_lines(lines)?;
    run(Communication::local(workers)?, cx, lines, 0, (1, workers.max(1)), progress)
}

fn run(
    mut communication: Communication,
    cx: LineContext,
    lines: u64,
    settings: u64,
    (processes, workers): (usize, usize),
    progress: &dyn Progress,
) -> Result<Hunt, ClusterError> {
    let cx = Arc::new(cx);
    let (tx, rx) = std::sync::mpsc::channel();
    let shared = cx.clone();
    let builders = std::mem::take(&mut communication.builders);
    let links = communication.links.clone();
    let guards = timely::execute::execute_from(builders, Box::new(()), timely::WorkerConfig::default(), move |w| {
        hunt_worker(w, &shared, lines, settings, &tx, &links)
    })
    .map_err(ClusterError::Timely)?;
    relay(&rx, progress);
    let ends: Vec<Option<WorkerEnd>> =
        guards.join().into_iter().collect::<Result<_, _>>().map_err(ClusterError::Timely)?;
    // A worker that stopped because a connection broke ends with `None` too: the loss first.
    communication.end()?;
    let end = ends.into_iter().next().flatten().ok_or(ClusterError::Mismatch)?;
    let per_process = (0..processes)
        .map(|p| {
            // Worker w belongs to process w / workers; line l runs on worker l mod peers.
            let sum = |k: usize| end.last.iter().filter(|t| t[WORKER] as usize / workers == p).map(|t| t[k]).sum();
            ProcessWork {
                process: p,
                lines: (0..lines).filter(|l| (l % (processes * workers) as u64) as usize / workers == p).collect(),
                trials: sum(TRIALS),
                evaluations: sum(EVALUATIONS),
                working_seconds: sum(WORKING) as f64 * 1e-6,
                waiting_seconds: sum(WAITING) as f64 * 1e-6,
            }
        })
        .collect::<Vec<_>>();
    let level = end.agreed.as_ref().map_or(0, |b| b.level);
    let outcome = DesignOutcome {
        reached: level >= cx.options().target_level,
        puzzle: end.agreed.map(|b| b.puzzle),
        level,
        trials: per_process.iter().map(|p| p.trials).sum(),
        evaluations: per_process.iter().map(|p| p.evaluations).sum(),
        seconds: cx.seconds(),
        history: end.history,
        emptied: cx.emptied(),
    };
    let record = HuntRecord { processes, workers_per_process: workers, lines, rounds: end.rounds, per_process };
    Ok(Hunt { outcome, record })
}

/// Most search lines a run takes.
pub const MAX_LINES: u64 = 4096;

fn check_lines(lines: u64) -> Result<(), ClusterError> {
    if (1..=MAX_LINES).contains(&lines) {
        Ok(())
    } else {
        Err(ClusterError::BadSpec {
            option: crate::ClusterSetting::Lines,
            message: format!("{lines} search lines: give 1 to {MAX_LINES}"),
        })
    }
}

/// Passes process 0's events to `progress` on this thread until every worker is done.
fn relay(rx: &Receiver<Event>, progress: &dyn Progress) {
    for event in rx {
        match event {
            Event::Progress(r) => progress.report(&r),
            Event::Improved(p, level) => progress.improved(&p, level),
        }
    }
}

/// One worker's part, as the module says; `None` when the processes disagree on the settings
/// or a connection of `network` broke.
fn hunt_worker(
    worker: &mut Worker,
    cx: &LineContext,
    lines: u64,
    settings: u64,
    events: &Sender<Event>,
    network: &Arc<crate::network::Links>,
) -> Option<WorkerEnd> {
    let index = worker.index() as u64;
    let peers = worker.peers() as u64;
    let speaker = index == 0;
    let mut offers: Gather<Offer> = Gather::new(worker, network);
    let mut tallies: Gather<Tally> = Gather::new(worker, network);
    // Agree on the input and settings before any work.
    if tallies.exchange(worker, vec![[settings, 0, 0, 0, index, 0, 0]])?.iter().any(|t| t[SETTINGS] != settings) {
        return None;
    }
    let mut mine: Vec<SearchLine> =
        (0..lines).filter(|l| l % peers == index).map(|l| SearchLine::new(l, lines)).collect();
    let mut agreed: Option<LineBest> = cx.start().cloned();
    let mut history = Vec::new();
    if let Some(b) = &agreed {
        history.push((0.0, b.level));
        if speaker {
            let _ = events.send(Event::Improved(b.puzzle.clone(), b.level));
        }
    }
    let shape = cx.shape();
    let mut rounds = 0;
    let (mut working, mut waiting) = (Duration::ZERO, Duration::ZERO);
    loop {
        let started = Instant::now();
        for line in &mut mine {
            line.work(cx, agreed.as_ref());
        }
        rounds += 1;
        let worked = Instant::now();
        working += worked - started;
        let beats = |b: &LineBest, agreed: &Option<LineBest>| agreed.as_ref().is_none_or(|a| cx.rank(b) > cx.rank(a));
        let sent = mine
            .iter()
            .filter_map(|l| l.best().filter(|b| beats(b, &agreed)).map(|b| (l.number(), b)))
            .map(|(line, b)| Offer {
                line,
                level: b.level as u64,
                nearest: b.nearest_targets as u64,
                nodes: b.graph_nodes.map(|n| n as u64),
                labels: b.puzzle.labels().to_vec(),
            })
            .collect();
        let received = offers.exchange(worker, sent)?;
        let mut bests = Vec::new();
        for offer in received {
            let puzzle = Puzzle::new(shape.dims(), shape.voxel_size(), offer.labels).ok()?;
            let graph_nodes = offer.nodes.map(|n| n as usize);
            let (level, nearest_targets) = (offer.level as usize, offer.nearest as usize);
            bests.push((offer.line, LineBest { puzzle, level, nearest_targets, graph_nodes }));
        }
        if let Some((_, best)) = bests.into_iter().max_by_key(|(line, b)| (cx.rank(b), Reverse(*line)))
            && beats(&best, &agreed)
        {
            // A higher level or, under a graph goal, a better graph is news (written out;
            // a higher level goes in the history); fewer nearest targets at the same level
            // only guide the lines.
            let level_up = agreed.as_ref().is_none_or(|a| best.level > a.level);
            let graph_up =
                best.graph_nodes.is_some() && agreed.as_ref().is_none_or(|a| a.graph_nodes != best.graph_nodes);
            if level_up {
                history.push((cx.seconds(), best.level));
            }
            if speaker && (level_up || graph_up) {
                let _ = events.send(Event::Improved(best.puzzle.clone(), best.level));
            }
            agreed = Some(best);
        }
        let trials = mine.iter().map(SearchLine::trials).sum();
        let evaluations = mine.iter().map(SearchLine::evaluations).sum();
        // The time in this round's second exchange is not counted (it is short: every worker
        // is there already).
        waiting += worked.elapsed();
        let micros = |d: Duration| u64::try_from(d.as_micros()).unwrap_or(u64::MAX);
        let tally = [settings, u64::from(cx.stopped()), trials, evaluations, index, micros(working), micros(waiting)];
        let last = tallies.exchange(worker, vec![tally])?;
        let level = agreed.as_ref().map_or(0, |b| b.level);
        if speaker {
            let _ = events.send(Event::Progress(ProgressReport {
                seconds: cx.seconds(),
                trials: last.iter().map(|t| t[TRIALS]).sum(),
                evaluations: last.iter().map(|t| t[EVALUATIONS]).sum(),
                best_level: level,
                best_found_at: history.last().map(|h| h.0),
            }));
        }
        if cx.done(agreed.as_ref()) || last.iter().any(|t| t[STOPPED] != 0) {
            return Some(WorkerEnd { agreed, history, rounds, last });
        }
    }
}
