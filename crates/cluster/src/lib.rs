//! Interlock on many machines, on timely-dataflow (the engine under Materialize): processes
//! listed in a hostfile, each with some worker threads, exchanging data over TCP. No protocol
//! of our own: the connections, the exchange by hash and the progress tracking that ends each
//! round are timely's.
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
//! [`ClusterError::Unreachable`].

mod gather;
pub mod hostfile;
pub mod hunt;
pub mod kernel;

use std::hash::Hasher;
use std::sync::Arc;
use std::time::Duration;

pub use hunt::{Hunt, HuntRecord, MAX_LINES, ProcessWork, design_local, design_on_cluster};
use interlock_model::Puzzle;
use interlock_solver::{Expander, SolveError};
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
    /// The process index or worker count does not fit the hostfile: the front end's name for the
    /// setting (`--process`, `--workers` on the command line) and what is wrong.
    #[error("{message}")]
    BadSpec {
        /// How the front end names the setting, for its hint.
        option: &'static str,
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
    /// The processes were started on different inputs or settings.
    #[error(
        "the processes were started with different inputs or settings (each must get the same command but for --process)"
    )]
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

impl ClusterSpec {
    /// Checks the index and the worker count against the hostfile.
    ///
    /// # Errors
    /// [`ClusterError::BadSpec`].
    pub fn check(&self) -> Result<(), ClusterError> {
        if self.process >= self.addresses.len() {
            return Err(ClusterError::BadSpec {
                option: "change --process",
                message: format!(
                    "process {}: the hostfile lists processes 0 to {}",
                    self.process,
                    self.addresses.len().saturating_sub(1)
                ),
            });
        }
        if !(1..=256).contains(&self.workers) {
            return Err(ClusterError::BadSpec {
                option: "change --workers",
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

pub(crate) type Communication =
    (Vec<timely::communication::allocator::AllocatorBuilder>, Box<dyn std::any::Any + Send>);

/// Connects this process to the others, within the timeout. Timely reports its connection
/// attempts on standard output; they go to standard error meanwhile, so that what a command
/// prints on standard output stays its own.
pub(crate) fn connect(spec: &ClusterSpec) -> Result<Communication, ClusterError> {
    spec.check()?;
    let config = timely::CommunicationConfig::Cluster {
        threads: spec.workers,
        process: spec.process,
        addresses: spec.addresses.clone(),
        report: false,
        zerocopy: false,
    };
    let saved = rustix::io::dup(std::io::stdout()).ok();
    if saved.is_some() {
        let _ = rustix::stdio::dup2_stdout(std::io::stderr());
    }
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(config.try_build());
    });
    let result = rx.recv_timeout(spec.timeout);
    if let Some(fd) = saved {
        let _ = rustix::stdio::dup2_stdout(&fd);
    }
    match result {
        Ok(Ok(built)) => Ok(built),
        Ok(Err(e)) => Err(ClusterError::Timely(e)),
        Err(_) => Err(ClusterError::Unreachable {
            process: spec.process,
            processes: spec.addresses.len(),
            seconds: spec.timeout.as_secs(),
            address: spec.addresses[spec.process].clone(),
        }),
    }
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
    run_workers(local(workers)?, puzzle, workers.max(1), max_configs, 0)
}

/// Timely's communication among `workers` threads of this process alone.
pub(crate) fn local(workers: usize) -> Result<Communication, ClusterError> {
    let config = if workers <= 1 { timely::Config::thread() } else { timely::Config::process(workers) };
    config.communication.try_build().map_err(ClusterError::Timely)
}

/// Runs [`count_kernel`] on the workers of `communication`, `max_configs` shared among them.
fn run_workers(
    (builders, others): Communication,
    puzzle: &Puzzle,
    workers: usize,
    max_configs: u64,
    settings: u64,
) -> Result<ProcessCounts, ClusterError> {
    let puzzle = Arc::new(puzzle.clone());
    let per_worker = (max_configs / workers as u64).max(1);
    let guards = timely::execute::execute_from(builders, others, timely::WorkerConfig::default(), move |w| {
        count_kernel(w, &puzzle, per_worker, settings)
    })
    .map_err(ClusterError::Timely)?;
    let results: Vec<KernelOutcome> =
        guards.join().into_iter().collect::<Result<_, _>>().map_err(ClusterError::Timely)?;
    let held = results.iter().map(|r| if let KernelOutcome::Counted(c) = r { c.held } else { 0 }).collect();
    let outcome = results.into_iter().next().ok_or_else(|| ClusterError::Timely("no worker ran".into()))?;
    Ok(ProcessCounts { outcome, held })
}
