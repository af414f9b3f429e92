//! When a search must end: its deadline, or a flag another thread raises (Ctrl-C in the CLI, a
//! Cancel button in a page). Checked between candidate evaluations everywhere (construction
//! stages, carving, Modify steps), so a stop takes effect within one evaluation.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The end condition of one run, cheap to copy into every worker.
#[derive(Clone, Debug, Default)]
pub(crate) struct Stop {
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
}

impl Stop {
    pub(crate) fn new(deadline: Option<Instant>, cancel: Option<Arc<AtomicBool>>) -> Stop {
        Stop { deadline, cancel }
    }

    /// The deadline, if there is one.
    pub(crate) fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// The cancel flag, if there is one.
    pub(crate) fn cancel(&self) -> Option<Arc<AtomicBool>> {
        self.cancel.clone()
    }

    /// Whether the run must end now.
    pub(crate) fn now(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
            || self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed))
    }
}
