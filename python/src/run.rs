//! Analysis, design, modify and assembly from Python, with progress and Ctrl-C.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use interlock_design::{HUNT, HiddenHole, Job, JobError, Progress, ProgressReport, Request};
use interlock_formats::FileReport;
use interlock_output::report_json;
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
/// within `max_configs` configurations and `time_limit` seconds, building the kernel graph as
/// `kernel_budget` says (`--kernel-budget`'s words: `max`, `auto` or a number); with
/// `rotations`, also the level when its printed pieces (gap `tolerance`, bevel `bevel`) may
/// turn, as `--rotations`.
#[pyfunction]
#[pyo3(signature = (puzzle, max_configs = interlock_solver::DEFAULT_MAX_CONFIGS, time_limit = None, name = "puzzle", rotations = false, tolerance = 0.02, bevel = 0.0, kernel_budget = "max"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn analyze(
    py: Python<'_>,
    puzzle: &Puzzle,
    max_configs: usize,
    time_limit: Option<f64>,
    name: &str,
    rotations: bool,
    tolerance: f64,
    bevel: f64,
    kernel_budget: &str,
) -> PyResult<String> {
    if max_configs == 0 {
        return Err(input_error("max_configs 0: give a configuration budget of at least 1"));
    }
    let budget: interlock_solver::KernelBudget =
        kernel_budget.parse().map_err(|e: String| input_error(format!("kernel_budget {e}")))?;
    let (kernel_budget, kernel_growth) = budget.solver(false);
    let deadline = crate::deadline_in(time_limit)?;
    let turns = interlock_rotation::RotationOptions { gap: tolerance, bevel, turns: true, max_configs, deadline };
    if rotations {
        turns.check().map_err(input_error)?;
    }
    let cancel = Arc::new(AtomicBool::new(false));
    let options = SolverOptions {
        deadline,
        cancel: Some(cancel.clone()),
        kernel_budget,
        kernel_growth,
        ..SolverOptions::with_budget(max_configs)
    };
    let p = &puzzle.inner;
    let analysis = supervised(py, None, &cancel, |_| Solver::new(p, options).and_then(|mut s| s.analyze()))?;
    let mut report = match analysis {
        Ok(a) => FileReport::analysed(name, p, &a),
        Err(
            e @ (interlock_solver::SolveError::GraphTooLarge { .. } | interlock_solver::SolveError::TimeLimit { .. }),
        ) => return Err(task_error(format!("{e} (raise max_configs or time_limit)"))),
        Err(e) => return Err(input_error(e)),
    };
    if rotations {
        let added = supervised(py, None, &cancel, |_| report.add_rotations(p, &turns))?;
        added.map_err(input_error)?;
    }
    Ok(report.to_json_line())
}

/// The search settings shared by design and modify.
#[derive(FromPyObject)]
pub(crate) struct Search {
    level: Option<usize>,
    seed: u64,
    time_limit: f64,
    unique: bool,
    jobs: Option<usize>,
    graph: Option<String>,
    graph_nodes: Option<usize>,
    /// `(gap, bevel)` for a rotation-safe search, or `None`.
    rotation_safe: Option<(f64, f64)>,
}

/// The library's job of `request` with the search settings, checked with Python's names for
/// them; the run verifies its puzzle from its `.puz` text as the CLI does.
fn job(mut request: Request, search: &Search, cancel: &Arc<AtomicBool>) -> PyResult<Job> {
    crate::seconds(search.time_limit)?;
    if search.jobs == Some(0) {
        return Err(input_error("jobs 0: give at least one worker thread"));
    }
    request.options.target_level = search.level.unwrap_or(HUNT);
    request.options.graph = match &search.graph {
        Some(g) => g.parse().map_err(input_error)?,
        None => interlock_design::GraphGoal::Any,
    };
    request.options.graph_nodes = search.graph_nodes;
    request.options.rotation_safe =
        search.rotation_safe.map(|(gap, bevel)| interlock_design::RotationSafety { gap, bevel });
    request = request.with(search.seed, search.unique, Some(cancel.clone()));
    request.time_limit = search.time_limit;
    request.threads = search.jobs;
    Job::new(request).map_err(|e| match e {
        JobError::NoEnclosedVoxel => input_error(format!("e1: {e}")),
        e => input_error(e),
    })
}

/// Runs `job` with progress and Ctrl-C: its puzzle and report (JSON).
fn run_job(
    py: Python<'_>,
    job: &Job,
    cancel: &Arc<AtomicBool>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Option<Puzzle>, String)> {
    let designed = supervised(py, progress, cancel, |p| job.run(p))?.map_err(|e| match e {
        e @ (JobError::Verification(_) | JobError::Text(_)) => task_error(e),
        e => input_error(e),
    })?;
    Ok((designed.puzzle.map(|v| Puzzle::of(v.puzzle)), report_json(&designed.report)))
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
    let mut request = Request::design("python", shape.inner.clone(), pieces, HUNT);
    request.hidden_hole = if e1 { HiddenHole::Always } else { HiddenHole::IfNoRoom };
    let cancel = Arc::new(AtomicBool::new(false));
    run_job(py, &job(request, &search, &cancel)?, &cancel, progress)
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
    let request = Request::modify("python", puzzle.inner.clone(), HUNT);
    let cancel = Arc::new(AtomicBool::new(false));
    run_job(py, &job(request, &search, &cancel)?, &cancel, progress)
}

/// The assemblies of `puzzle`'s pieces into its shape (24 rotations, up to the shape's
/// symmetries; identical pieces interchangeable) and the level of each that comes apart: the
/// record `interlock assemble --json` prints (JSON).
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
    use interlock_assembler::{AssembleOptions, AssemblyProblem, RotationRule, count_assemblies};
    let rotations: RotationRule = rotations.parse().map_err(input_error)?;
    let deadline = Instant::now() + crate::seconds(time_limit)?;
    let problem = AssemblyProblem::from_puzzle(&puzzle.inner);
    let options =
        AssembleOptions { max, deadline: Some(deadline), keep_mirrors, rotations, ..AssembleOptions::default() };
    let solver = SolverOptions { deadline: Some(deadline), ..SolverOptions::with_budget(max_configs) };
    let cancel = Arc::new(AtomicBool::new(false));
    let report = supervised(py, None, &cancel, |_| count_assemblies("puzzle", &problem, &options, &solver))?
        .map_err(input_error)?;
    Ok(report_json(&report))
}
