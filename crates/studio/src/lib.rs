//! `interlock studio`: a page on 127.0.0.1 where a person makes a shape (drawn layer by layer,
//! or opened from a `.vol`/`.puz`/`.xmpuzzle` or a mesh), designs an interlocking puzzle from
//! it with live progress, edits the pieces by hand with the solver's verdict after every edit,
//! inspects and plays the result in the viewer, and downloads it ready to print.
//!
//! The studio is a small local service over one [`Studio`]: the current puzzle (whatever the
//! page last drew, opened, designed or edited), at most one design job, and a private
//! temporary folder for uploads. Every input goes through the same readers and checks as the
//! command line ([`interlock_model::read_puzzle`], [`interlock_xmpuzzle::load_puzzle`],
//! [`interlock_mesh::read_mesh`], the solver's limits), so a bad file gets the CLI's message and
//! never takes the server down. The viewer's page, 3D, plan, graph and play mode are reused
//! as they are: the studio serves the viewer's API over its current puzzle ([`interlock_viewer::view_api`])
//! and the viewer's page in a frame.
//!
//! Module map: `grid` (the page's labelled grids ↔ puzzles, with the limits), `verdict` (what
//! the page shows after an edit), `jobs` (design, modify and mesh optimisation in a background
//! thread, progress as Server-Sent Events, cancel), `files` (uploads and downloads), `server`
//! (routes and the loopback gate).

pub mod api;
mod files;
mod grid;
mod jobs;
mod server;
mod verdict;
mod workdir;

use std::sync::{Arc, Mutex};

use interlock_mesh::TriMesh;
use interlock_model::Puzzle;
use interlock_viewer::PuzzleView;

pub use grid::GridInput;
pub use server::{router, serve, serve_on};

/// Limits of a studio session: what the page may send and ask for.
#[derive(Clone, Copy, Debug)]
pub struct StudioOptions {
    /// Largest upload or request body, in bytes.
    pub max_upload: usize,
    /// Largest grid the page may draw or open, in cells.
    pub max_cells: usize,
    /// Configuration budget of the analysis behind every verdict.
    pub max_configs: usize,
    /// Longest design job, in seconds.
    pub max_seconds: f64,
    /// Most requests doing blocking work at once (uploads, voxelisations, exports, verdicts);
    /// one more is refused with 503 before its body is read.
    pub max_work: usize,
}

impl Default for StudioOptions {
    fn default() -> Self {
        StudioOptions {
            max_upload: 32 << 20,
            max_cells: 32 * 32 * 32,
            max_configs: 200_000,
            max_seconds: 600.0,
            max_work: DEFAULT_MAX_WORK,
        }
    }
}

/// Requests doing blocking work at once by default: with uploads of at most 32 MiB, what keeps
/// the studio under its memory ceiling (README, "Limits") whatever the number of clients.
pub const DEFAULT_MAX_WORK: usize = 4;

/// Why the studio cannot start.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudioError {
    /// The file given on the command line cannot be opened (its message names the file).
    #[error("{0}")]
    Open(String),
    /// The server or its work folder could not be set up (port taken, …).
    #[error("cannot serve the studio: {0}")]
    Io(#[from] std::io::Error),
}

/// The puzzle the page works on.
pub(crate) struct Current {
    pub(crate) puzzle: Puzzle,
    pub(crate) name: String,
    pub(crate) view: Arc<PuzzleView>,
    /// What `/api/state` and every edit answer.
    pub(crate) verdict: api::Verdict,
    /// The mesh the shape came from, placed over the grid (for the preview and smooth pieces).
    pub(crate) mesh: Option<TriMesh>,
}

/// One studio session: the current puzzle, the design job, the work folder.
pub struct Studio {
    pub(crate) options: StudioOptions,
    pub(crate) current: Mutex<Option<Current>>,
    pub(crate) jobs: jobs::JobSlot,
    pub(crate) work: workdir::WorkDir,
    /// The bound on blocking work at once.
    pub(crate) work_limit: interlock_viewer::WorkLimit,
    /// Uploads so far, for their file names in the work folder.
    pub(crate) uploads: std::sync::atomic::AtomicU64,
    /// The last mesh opened and its name, to voxelise again at another size.
    pub(crate) mesh: Mutex<Option<(TriMesh, String)>>,
}

impl Studio {
    /// A session with nothing open yet. Its private work folder (0700) is made in the system's
    /// temporary folder, where the folders of studios that died are removed first; it goes
    /// when the session ends.
    ///
    /// # Errors
    /// [`StudioError::Io`] when the private work folder cannot be made.
    pub fn new(options: StudioOptions) -> Result<Studio, StudioError> {
        Ok(Studio {
            options,
            current: Mutex::new(None),
            jobs: jobs::JobSlot::default(),
            work: workdir::WorkDir::new()?,
            work_limit: interlock_viewer::WorkLimit::new(options.max_work),
            uploads: std::sync::atomic::AtomicU64::new(0),
            mesh: Mutex::new(None),
        })
    }

    /// A session that starts with the puzzle, volume or mesh at `path` (a folder: its
    /// `puzzle.puz`), read as the CLI reads it.
    ///
    /// # Errors
    /// [`StudioError::Open`] with the reader's message.
    pub fn open(options: StudioOptions, path: &std::path::Path) -> Result<Studio, StudioError> {
        let studio = Studio::new(options)?;
        files::open_path(&studio, path).map_err(|e| StudioError::Open(e.message))?;
        Ok(studio)
    }

    /// The mesh under the current puzzle, for a new grid of the same size (an edit, or a
    /// design from that shape); another size no longer matches the mesh.
    pub(crate) fn mesh_for(&self, dims: interlock_model::Dims) -> Option<TriMesh> {
        lock(&self.current).as_ref().filter(|c| c.puzzle.dims() == dims).and_then(|c| c.mesh.clone())
    }

    /// The current puzzle's verdict, as `/api/state` answers (`None` before anything is open).
    pub fn verdict(&self) -> Option<api::Verdict> {
        lock(&self.current).as_ref().map(|c| c.verdict.clone())
    }
}

/// A lock that survives a panicked holder: every holder leaves the data whole (it only ever
/// replaces it in one assignment).
pub(crate) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A refusal to show the page: its HTTP status and a message for a person.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Refusal {
    pub(crate) status: u16,
    pub(crate) message: String,
}

impl Refusal {
    /// 400: the request itself is malformed.
    pub(crate) fn bad(message: impl Into<String>) -> Refusal {
        Refusal { status: 400, message: message.into() }
    }

    /// 422: well-formed, but the studio cannot do it (a file that does not parse, an edit that
    /// would split a piece, a grid over the limits).
    pub(crate) fn unprocessable(message: impl Into<String>) -> Refusal {
        Refusal { status: 422, message: message.into() }
    }
}
