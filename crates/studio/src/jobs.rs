//! Long work in the background: design, modify and mesh optimisation, one job at a time.
//!
//! A job runs on its own thread and appends events (`progress`, `improved`, `stage`, then one
//! `done` or `failed`) to a log; `GET /api/job/events` streams the log as Server-Sent Events
//! from the start, so a page that connects late still sees everything. Starting a job cancels
//! the one before (one job per page), `POST /api/job/cancel` raises the job's cancel flag,
//! which the design search checks between candidate evaluations, and so does the event stream
//! going away: a closed page stops its job.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use interlock_design::{Progress, ProgressReport};
use interlock_model::Puzzle;
use serde_json::Value;
use tokio::sync::watch;

use crate::lock;

/// Least time between two `progress` events.
const PROGRESS_EVERY: Duration = Duration::from_millis(150);

/// One job's log and flags.
pub(crate) struct Job {
    pub(crate) id: u64,
    pub(crate) cancel: Arc<AtomicBool>,
    events: Mutex<Vec<(&'static str, Value)>>,
    done: AtomicBool,
    /// Wakes the event streams: the number of events so far.
    tx: watch::Sender<usize>,
    /// Event streams open on this job.
    pub(crate) watchers: std::sync::atomic::AtomicUsize,
}

impl Job {
    /// Appends an event and wakes the streams.
    pub(crate) fn push(&self, kind: &'static str, data: Value) {
        let n = {
            let mut events = lock(&self.events);
            events.push((kind, data));
            events.len()
        };
        self.tx.send_replace(n);
    }

    /// The last event, then the job marked finished (in this order, so that a reader who sees
    /// it finished also sees the event), then the streams woken once more.
    fn finish(&self, kind: &'static str, data: Value) {
        self.push(kind, data);
        self.done.store(true, Ordering::SeqCst);
        self.tx.send_modify(|_| {});
    }

    /// Event number `i`, if it has happened.
    pub(crate) fn event(&self, i: usize) -> Option<(&'static str, Value)> {
        lock(&self.events).get(i).cloned()
    }

    /// A receiver that changes with every new event.
    pub(crate) fn subscribe(&self) -> watch::Receiver<usize> {
        self.tx.subscribe()
    }

    pub(crate) fn is_done(&self) -> bool {
        self.done.load(Ordering::SeqCst)
    }
}

/// The studio's job, if one was started.
#[derive(Default)]
pub(crate) struct JobSlot {
    current: Mutex<Option<Arc<Job>>>,
    next_id: AtomicU64,
}

impl JobSlot {
    /// Cancels the running job and starts `work` on a new thread; `work` returns the `done`
    /// event's data or the `failed` message.
    pub(crate) fn start(&self, work: impl FnOnce(&Arc<Job>) -> Result<Value, String> + Send + 'static) -> Arc<Job> {
        let id = self.next_id.fetch_add(1, Ordering::SeqCst) + 1;
        let (tx, _) = watch::channel(0);
        let job = Arc::new(Job {
            id,
            cancel: Arc::new(AtomicBool::new(false)),
            events: Mutex::new(Vec::new()),
            done: AtomicBool::new(false),
            tx,
            watchers: std::sync::atomic::AtomicUsize::new(0),
        });
        if let Some(old) = lock(&self.current).replace(job.clone()) {
            old.cancel.store(true, Ordering::SeqCst);
        }
        let running = job.clone();
        std::thread::spawn(move || {
            // A panic in the work must still end the job with a message, not hang the page.
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&running)))
                .unwrap_or_else(|_| Err("the job stopped on an internal error".to_string()));
            match outcome {
                Ok(data) => running.finish("done", data),
                Err(error) => running.finish("failed", crate::api::value(&crate::api::FailedEvent { error })),
            }
        });
        job
    }

    /// The job with this id (the last one when `id` is `None`).
    pub(crate) fn get(&self, id: Option<u64>) -> Option<Arc<Job>> {
        lock(&self.current).clone().filter(|j| id.is_none_or(|id| j.id == id))
    }

    /// Raises the cancel flag of the running job; whether there was one.
    pub(crate) fn cancel(&self) -> bool {
        match lock(&self.current).as_ref() {
            Some(job) if !job.is_done() => {
                job.cancel.store(true, Ordering::SeqCst);
                true
            }
            _ => false,
        }
    }
}

/// How long a job may run with no page watching (a reload reconnects within it).
const UNWATCHED_GRACE: Duration = Duration::from_secs(3);

/// Held by an event stream: when the last stream of a running job goes away and no other
/// connects within [`UNWATCHED_GRACE`], the page is gone and the job is cancelled.
pub(crate) struct Watching(pub(crate) Arc<Job>);

impl Watching {
    pub(crate) fn new(job: Arc<Job>) -> Watching {
        job.watchers.fetch_add(1, Ordering::SeqCst);
        Watching(job)
    }
}

impl Drop for Watching {
    fn drop(&mut self) {
        if self.0.watchers.fetch_sub(1, Ordering::SeqCst) == 1 && !self.0.is_done() {
            let job = self.0.clone();
            std::thread::spawn(move || {
                std::thread::sleep(UNWATCHED_GRACE);
                if job.watchers.load(Ordering::SeqCst) == 0 {
                    job.cancel.store(true, Ordering::SeqCst);
                }
            });
        }
    }
}

/// The design search's progress as job events, `progress` at most every [`PROGRESS_EVERY`].
pub(crate) struct JobProgress {
    pub(crate) job: Arc<Job>,
    last: Mutex<Option<Instant>>,
}

impl JobProgress {
    pub(crate) fn new(job: Arc<Job>) -> JobProgress {
        JobProgress { job, last: Mutex::new(None) }
    }
}

impl Progress for JobProgress {
    fn report(&self, r: &ProgressReport) {
        {
            let mut last = lock(&self.last);
            if last.is_some_and(|t| t.elapsed() < PROGRESS_EVERY) {
                return;
            }
            *last = Some(Instant::now());
        }
        let per_second = if r.seconds > 0.0 { r.evaluations as f64 / r.seconds } else { 0.0 };
        self.job.push(
            "progress",
            crate::api::value(&crate::api::ProgressEvent {
                seconds: r.seconds,
                trials: r.trials,
                evaluations: r.evaluations,
                per_second,
                best_level: r.best_level,
            }),
        );
    }

    fn improved(&self, best: &Puzzle, level: usize) {
        let improved = crate::api::ImprovedEvent { level, pieces: best.num_pieces() };
        self.job.push("improved", crate::api::value(&improved));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn kinds(job: &Job) -> Vec<&'static str> {
        (0..).map_while(|i| job.event(i)).map(|e| e.0).collect()
    }

    fn wait(job: &Job) {
        let start = Instant::now();
        while !job.is_done() && start.elapsed() < Duration::from_secs(10) {
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    #[test]
    fn a_job_logs_its_events_and_a_new_one_cancels_the_old() {
        let slot = JobSlot::default();
        let first = slot.start(|job| {
            while !job.cancel.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(2));
            }
            Err("cancelled".into())
        });
        let second = slot.start(|job| {
            job.push("stage", json!({ "n": 1 }));
            Ok(json!({ "ok": true }))
        });
        wait(&first);
        wait(&second);
        assert!(first.is_done());
        assert_eq!(kinds(&first).last().copied(), Some("failed"));
        assert_eq!(kinds(&second), ["stage", "done"]);
        assert_eq!(slot.get(None).map(|j| j.id), Some(second.id));
        assert!(slot.get(Some(first.id)).is_none());
        assert!(!slot.cancel(), "nothing left running");
    }

    #[test]
    fn a_panicking_job_fails_with_a_message() {
        let slot = JobSlot::default();
        #[allow(clippy::panic)]
        let job = slot.start(|_| panic!("boom"));
        wait(&job);
        assert_eq!(kinds(&job).last().copied(), Some("failed"));
    }
}
