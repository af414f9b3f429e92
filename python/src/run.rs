//! Analysis, design, modify and assembly from Python, with progress and Ctrl-C.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use interlock_design::{
    DesignOptions, DesignOutcome, DesignReport, HUNT, Progress, ProgressReport, PuzzleRecord, SearchRecord,
};
use interlock_formats::{FileReport, report_json};
use interlock_solver::{Solver, SolverOptions};

use crate::puzzle::Puzzle;
use crate::{input_error, task_error};

/// How often the calling thread looks for Ctrl-C and relays progress while a run works.
const POLL: Duration = Duration::from_millis(50);

/// Progress of a run on the worker thread, sent to the calling thread.
struct Relay(Mutex<Sender<ProgressReport>>);

impl Progress for Relay {
    fn report(&self, report: &ProgressReport) {
        let _ = self.0.lock().unwrap_or_else(|e| e.into_inner()).send(report.clone());
    }
}

/// Calls `callback(dict)` with a progress report.
fn relay(py: Python<'_>, callback: &Bound<'_, PyAny>, r: &ProgressReport) -> PyResult<()> {
    let d = PyDict::new(py);
    d.set_item("seconds", r.seconds)?;
    d.set_item("trials", r.trials)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("best_level", r.best_level)?;
    d.set_item("best_found_at", r.best_found_at)?;
    callback.call1((d,)).map(|_| ())
}

/// Runs `work` on a worker thread with the GIL released, while this (the calling) thread relays
/// its progress to `callback` and watches for Ctrl-C: a `KeyboardInterrupt` (or an exception in
/// the callback) raises `cancel`, the run stops within one evaluation, and the exception is
/// raised once it has.
fn supervised<T: Send>(
    py: Python<'_>,
    callback: Option<&Bound<'_, PyAny>>,
    cancel: &Arc<AtomicBool>,
    work: impl FnOnce(&dyn Progress) -> T + Send,
) -> PyResult<T> {
    let (tx, rx): (Sender<ProgressReport>, Receiver<ProgressReport>) = channel();
    let rx = Mutex::new(rx);
    let progress = Relay(Mutex::new(tx));
    let mut raised: Option<PyErr> = None;
    let result = std::thread::scope(|scope| {
        let worker = scope.spawn(move || work(&progress));
        loop {
            let next = py.detach(|| rx.lock().unwrap_or_else(|e| e.into_inner()).recv_timeout(POLL));
            if raised.is_none() {
                let relayed = match (&next, callback) {
                    (Ok(report), Some(cb)) => relay(py, cb, report),
                    _ => Ok(()),
                };
                if let Err(e) = relayed.and_then(|()| py.check_signals()) {
                    cancel.store(true, Ordering::SeqCst);
                    raised = Some(e);
                }
            }
            if worker.is_finished() && next.is_err() {
                break;
            }
        }
        worker.join()
    });
    match (raised, result) {
        (Some(e), _) => Err(e),
        (None, Ok(t)) => Ok(t),
        (None, Err(_)) => Err(task_error("the run failed inside (a bug): please report it")),
    }
}

/// The analysis of `puzzle` (JSON: the record `interlock analyze --json` prints, plan included),
/// within `max_configs` configurations and `time_limit` seconds.
#[pyfunction]
#[pyo3(signature = (puzzle, max_configs = interlock_solver::DEFAULT_MAX_CONFIGS, time_limit = None, name = "puzzle"))]
pub(crate) fn analyze(
    py: Python<'_>,
    puzzle: &Puzzle,
    max_configs: usize,
    time_limit: Option<f64>,
    name: &str,
) -> PyResult<String> {
    if max_configs == 0 {
        return Err(input_error("max_configs 0: give a configuration budget of at least 1"));
    }
    let deadline = crate::deadline_in(time_limit)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let options = SolverOptions { deadline, cancel: Some(cancel.clone()), ..SolverOptions::with_budget(max_configs) };
    let p = &puzzle.inner;
    let analysis = supervised(py, None, &cancel, |_| Solver::new(p, options).and_then(|mut s| s.analyze()))?;
    match analysis {
        Ok(a) => Ok(FileReport::analysed(name, p, &a).to_json_line()),
        Err(
            e @ (interlock_solver::SolveError::GraphTooLarge { .. } | interlock_solver::SolveError::TimeLimit { .. }),
        ) => Err(task_error(format!("{e} (raise max_configs or time_limit)"))),
        Err(e) => Err(input_error(e)),
    }
}

/// The search settings shared by design and modify.
#[derive(FromPyObject)]
pub(crate) struct Search {
    level: Option<usize>,
    seed: u64,
    time_limit: f64,
    unique: bool,
    jobs: Option<usize>,
}

fn options(search: &Search, pieces: usize) -> PyResult<DesignOptions> {
    let limit = crate::seconds(search.time_limit)?;
    if search.jobs == Some(0) {
        return Err(input_error("jobs 0: give at least one worker thread"));
    }
    let mut o = DesignOptions::new(pieces, search.level.unwrap_or(HUNT));
    o.seed = search.seed;
    o.unique = search.unique;
    o.time_limit = Some(limit);
    Ok(o)
}

/// Runs `f` on `jobs` threads (all cores without).
fn in_pool<T: Send>(jobs: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    match jobs {
        Some(n) => {
            rayon::ThreadPoolBuilder::new().num_threads(n).build().map(|p| p.install(f)).map_err(|e| e.to_string())
        }
        None => Ok(f()),
    }
}

/// A run's puzzle and report (JSON), the best puzzle verified from its `.puz` text as the CLI
/// verifies what it writes.
fn finish(
    command: &str,
    shape: &interlock_model::Puzzle,
    opts: &DesignOptions,
    time_limit: f64,
    outcome: &DesignOutcome,
) -> PyResult<(Option<Puzzle>, String)> {
    let mut report = DesignReport::new(command, "python", opts, time_limit);
    let target = report.target_level;
    let level = match &outcome.puzzle {
        Some(puzzle) => {
            let text = interlock_model::puzzle_to_string(puzzle);
            let written = interlock_model::parse_puzzle(text.as_bytes()).map_err(task_error)?;
            let verified = interlock_design::verify_design(shape, &written, opts.pieces, 1)
                .map_err(|e| task_error(format!("the designed puzzle failed verification: {e}")))?;
            let deadline = Instant::now() + Duration::from_secs(2);
            let unique = interlock_design::assembly_is_unique(&written, Some(deadline));
            let found_at = outcome.history.last().map(|h| h.0);
            report.puzzle = Some(PuzzleRecord::of(&written, &verified.analysis, unique, found_at));
            Some(verified.level)
        }
        None => None,
    };
    report.level = level;
    report.search = Some(SearchRecord::of(outcome, level, target, outcome.emptied));
    Ok((outcome.puzzle.clone().map(Puzzle::of), report_json(&report)))
}

/// Designs `pieces` pieces of level at least `level` (None: as high as possible within the
/// time) from `shape`, as `interlock design` does; `e1` empties an enclosed voxel for the key.
#[pyfunction]
#[pyo3(signature = (shape, pieces, search, e1 = false, progress = None))]
pub(crate) fn design(
    py: Python<'_>,
    shape: &Puzzle,
    pieces: usize,
    search: Search,
    e1: bool,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Option<Puzzle>, String)> {
    let mut opts = options(&search, pieces)?;
    let shape = if e1 {
        interlock_design::with_hidden_hole(&shape.inner)
            .map(|(holed, _)| holed)
            .ok_or_else(|| input_error("e1: no voxel is enclosed on all six sides, so none can be emptied for a key"))?
    } else {
        shape.inner.clone()
    };
    let cancel = Arc::new(AtomicBool::new(false));
    opts.cancel = Some(cancel.clone());
    let run =
        supervised(py, progress, &cancel, |p| in_pool(search.jobs, || interlock_design::design(&shape, &opts, p)))?;
    let outcome = run.map_err(input_error)?.map_err(input_error)?;
    let shape = outcome.emptied.map_or(shape.clone(), |cell| interlock_design::without_voxel(&shape, cell));
    finish("design", &shape, &opts, search.time_limit, &outcome)
}

/// Raises the level of `puzzle` as `interlock modify` does.
#[pyfunction]
#[pyo3(signature = (puzzle, search, progress = None))]
pub(crate) fn modify(
    py: Python<'_>,
    puzzle: &Puzzle,
    search: Search,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Option<Puzzle>, String)> {
    let p = &puzzle.inner;
    let mut opts = options(&search, p.num_pieces())?;
    let cancel = Arc::new(AtomicBool::new(false));
    opts.cancel = Some(cancel.clone());
    let run = supervised(py, progress, &cancel, |pr| in_pool(search.jobs, || interlock_design::modify(p, &opts, pr)))?;
    let outcome = run.map_err(input_error)?.map_err(input_error)?;
    finish("modify", &p.shape(), &opts, search.time_limit, &outcome)
}

/// The assemblies of `puzzle`'s pieces into its shape (24 rotations, up to the shape's
/// symmetries; identical pieces interchangeable) and the level of each that comes apart, as
/// `interlock assemble` counts them (JSON).
#[pyfunction]
#[pyo3(signature = (puzzle, max = None, time_limit = interlock_assembler::DEFAULT_TIME_LIMIT, max_configs = interlock_solver::DEFAULT_MAX_CONFIGS, keep_mirrors = false, rotations = "merged"))]
pub(crate) fn assemble(
    py: Python<'_>,
    puzzle: &Puzzle,
    max: Option<usize>,
    time_limit: f64,
    max_configs: usize,
    keep_mirrors: bool,
    rotations: &str,
) -> PyResult<String> {
    use interlock_assembler::{AssembleOptions, AssemblyProblem, Disassembly, RotationRule, check_disassembly};
    let rotations: RotationRule = rotations.parse().map_err(input_error)?;
    let deadline = Instant::now() + crate::seconds(time_limit)?;
    let problem = AssemblyProblem::from_puzzle(&puzzle.inner);
    let options =
        AssembleOptions { max, deadline: Some(deadline), keep_mirrors, rotations, ..AssembleOptions::default() };
    let cancel = Arc::new(AtomicBool::new(false));
    let found =
        supervised(py, None, &cancel, |_| interlock_assembler::assemble(&problem, &options))?.map_err(input_error)?;
    let solver = SolverOptions { deadline: Some(deadline), ..SolverOptions::with_budget(max_configs) };
    let checks: Vec<Disassembly> = py.detach(|| {
        use rayon::prelude::*;
        found.assemblies.par_iter().map(|a| check_disassembly(&problem, a, &solver)).collect()
    });
    let levels: Vec<Option<usize>> =
        checks.iter().map(|c| if let Disassembly::Yes { level } = c { *level } else { None }).collect();
    let record = serde_json::json!({
        "assemblies": found.assemblies.len(),
        "unique": found.is_unique(),
        "complete": found.is_complete(),
        "solutions": checks.iter().filter(|c| matches!(c, Disassembly::Yes { .. })).count(),
        "levels": levels,
        "symmetries": found.symmetries,
        "rotation_rule": rotations.name(),
        "placements": found.placements,
    });
    Ok(report_json(&record))
}
