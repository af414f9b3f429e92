//! Interlock on many machines, on timely-dataflow (the engine under Materialize): processes
//! listed in a hostfile, each with some worker threads, exchanging data over TCP. The exchange
//! by hash and the progress tracking that ends each round are timely's; the connections are
//! made here ([`network`](self), quiet and bounded in time) and watched, so that a process lost
//! mid-run is an error ([`ClusterError::LostPeer`]) on every other process, not a panic.
//!
//! * [`hostfile`]: the hostfile, checked line by line before anything connects; free loopback
//!   ports for a launcher on one machine.
//! * [`kernel`]: the kernel disassembly graph counted with configurations partitioned by hash,
//!   one breadth-first wave per round ([`count_kernel`]); [`kernel_counts`] runs it on a cluster.
//! * [`hunt`]: a design or Modify run whose search lines are dealt out to the workers, the
//!   bests exchanged and agreed after every unit of work ([`design_on_cluster`]): the same
//!   puzzle on any number of processes and workers.
//!
//! Every process checks that all were started on the same input and settings (a hash exchanged
//! in the first round) and stops with [`ClusterError::Mismatch`] otherwise; a process that
//! cannot reach the others within [`ClusterSpec::timeout`] stops with
//! [`ClusterError::Unreachable`]. Nothing here prints, touches the process's standard streams
//! or installs a panic hook.

mod gather;
pub mod hostfile;
pub mod hunt;
pub mod kernel;
mod network;

use std::hash::Hasher;
use std::sync::Arc;
use std::time::Duration;

pub use hunt::{Hunt, HuntRecord, MAX_LINES, ProcessWork, design_local, design_on_cluster};
use interlock_model::Puzzle;
use interlock_solver::{Expander, SolveError};
use network::{Communication, connect};

pub use kernel::{KernelCounts, KernelOutcome, count_kernel};

/// Where this process is in a cluster.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClusterSpec {
    /// Every process's `host:port`, process 0 first.
    pub addresses: Vec<String>,
    /// This process's index in `addresses`.
    pub process: usize,
    /// Worker threads of this process.
    pub workers: usize,
    /// How long to wait for the other processes.
    pub timeout: Duration,
}

/// How long processes wait for each other unless told otherwise.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(60);

/// Why a cluster run failed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ClusterError {
    /// A line of the hostfile is wrong.
    #[error("{file}{}: {why}", if *line > 0 { format!(" line {line}") } else { String::new() })]
    Hostfile {
        /// The hostfile as given.
        file: String,
        /// The line (from 1; 0 for the whole file).
        line: usize,
        /// What is wrong.
        why: String,
    },
    /// The process index, worker count or number of lines does not fit: which setting (a front
    /// end names it in its own words) and what is wrong.
    #[error("{message}")]
    BadSpec {
        /// The setting to change.
        option: ClusterSetting,
        /// What is wrong, in no front end's words.
        message: String,
    },
    /// The other processes did not all connect in time.
    #[error(
        "process {process} could not reach all {processes} processes within {seconds} s (are they all started, with the same hostfile, and can they reach {address}?)"
    )]
    Unreachable {
        /// This process.
        process: usize,
        /// How many there are.
        processes: usize,
        /// The wait.
        seconds: u64,
        /// This process's address.
        address: String,
    },
    /// The connection to another process broke during the run (a process killed, a machine
    /// gone); what a design wrote before (its best so far) stays as it was.
    #[error("process {process}: lost the connection to process {peer} of the cluster ({reason}); the run stopped")]
    LostPeer {
        /// This process.
        process: usize,
        /// The process it lost.
        peer: usize,
        /// What the connection said.
        reason: String,
    },
    /// The processes were started on different inputs or settings.
    #[error("the processes were started with different inputs or settings")]
    Mismatch,
    /// The puzzle is beyond the solver.
    #[error(transparent)]
    Solver(#[from] SolveError),
    /// Timely failed.
    #[error("timely: {0}")]
    Timely(String),
    /// A file could not be read.
    #[error("{0}")]
    Io(String),
}

/// A setting of a cluster run, as [`ClusterError::BadSpec`] names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClusterSetting {
    /// [`ClusterSpec::process`].
    Process,
    /// [`ClusterSpec::workers`].
    Workers,
    /// The number of search lines of a design ([`design_on_cluster`]).
    Lines,
}

impl ClusterSpec {
    /// Checks the index and the worker count against the hostfile.
    ///
    /// # Errors
    /// [`ClusterError::BadSpec`].
    pub fn check(&self) -> Result<(), ClusterError> {
        if self.process >= self.addresses.len() {
            return Err(ClusterError::BadSpec {
                option: ClusterSetting::Process,
                message: format!(
                    "process {}: the hostfile lists processes 0 to {}",
                    self.process,
                    self.addresses.len().saturating_sub(1)
                ),
            });
        }
        if !(1..=256).contains(&self.workers) {
            return Err(ClusterError::BadSpec {
                option: ClusterSetting::Workers,
                message: format!("{} workers: give 1 to 256 threads", self.workers),
            });
        }
        Ok(())
    }
}

/// A hash of everything the processes must agree on (the input's bytes and the settings), the
/// same on every machine.
pub fn settings_hash(parts: &[&[u8]]) -> u64 {
    let mut h = rustc_hash::FxHasher::default();
    for p in parts {
        h.write_usize(p.len());
        h.write(p);
    }
    h.finish()
}

/// What this process learnt from a distributed count: the outcome (the same on every process)
/// and the configurations each of its workers held.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProcessCounts {
    /// The counts, or why there are none.
    pub outcome: KernelOutcome,
    /// Configurations held by each worker of this process.
    pub held: Vec<u64>,
}

/// Counts the kernel graph of `puzzle` on the cluster `spec`, this process holding at most
/// `max_configs` configurations (shared among its workers); `settings` as [`settings_hash`].
///
/// # Errors
/// [`ClusterError`]: a bad spec, processes that cannot connect, a puzzle beyond the solver,
/// mismatched settings.
pub fn kernel_counts(
    spec: &ClusterSpec,
    puzzle: &Puzzle,
    max_configs: u64,
    settings: u64,
) -> Result<ProcessCounts, ClusterError> {
    Expander::new(puzzle)?;
    let counts = run_workers(connect(spec)?, puzzle, spec.workers, max_configs, settings)?;
    if counts.outcome == KernelOutcome::Mismatch {
        return Err(ClusterError::Mismatch);
    }
    Ok(counts)
}

/// [`kernel_counts`] on this process alone with `workers` threads (no network): the same
/// partitioned search, for tests and for one machine.
///
/// # Errors
/// As [`kernel_counts`].
pub fn kernel_counts_local(puzzle: &Puzzle, workers: usize, max_configs: u64) -> Result<ProcessCounts, ClusterError> {
    Expander::new(puzzle)?;
    run_workers(Communication::local(workers)?, puzzle, workers.max(1), max_configs, 0)
}

/// Runs [`count_kernel`] on the workers of `communication`, `max_configs` shared among them.
fn run_workers(
    mut communication: Communication,
    puzzle: &Puzzle,
    workers: usize,
    max_configs: u64,
    settings: u64,
) -> Result<ProcessCounts, ClusterError> {
    let puzzle = Arc::new(puzzle.clone());
    let per_worker = (max_configs / workers as u64).max(1);
    let builders = std::mem::take(&mut communication.builders);
    let links = communication.links.clone();
    let guards = timely::execute::execute_from(builders, Box::new(()), timely::WorkerConfig::default(), move |w| {
        kernel::count_kernel_watching(w, &puzzle, per_worker, settings, &links)
    })
    .map_err(ClusterError::Timely)?;
    let results: Vec<Option<KernelOutcome>> =
        guards.join().into_iter().collect::<Result<_, _>>().map_err(ClusterError::Timely)?;
    communication.end()?;
    let results: Vec<KernelOutcome> =
        results.into_iter().collect::<Option<_>>().ok_or_else(|| ClusterError::Timely("a worker stopped".into()))?;
    let held = results.iter().map(|r| if let KernelOutcome::Counted(c) = r { c.held } else { 0 }).collect();
    let outcome = results.into_iter().next().ok_or_else(|| ClusterError::Timely("no worker ran".into()))?;
    Ok(ProcessCounts { outcome, held })
}
