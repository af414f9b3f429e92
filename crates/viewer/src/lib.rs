//! `interlock view`: a page on 127.0.0.1 that shows a puzzle in 3D, steps through its
//! disassembly plan, draws its kernel graph, and lets a person try to take it apart (play
//! mode, every move checked by the solver: a digital version of the paper's user study).
//!
//! Everything the page needs is compiled into the binary ([`rust_embed`] over `assets/`,
//! three.js bundled from npm as `assets/vendor/README.md` says), so it works without a network.
//! The server (module `server`) is a small JSON API over one [`PuzzleView`], prepared once at start.

pub mod api;
#[cfg(feature = "server")]
mod server;
#[cfg(feature = "server")]
mod service;
mod session;

#[cfg(feature = "server")]
pub use server::{
    Gate, IDLE_TIMEOUT, ViewSource, asset, embedded, error, json_text, not_found, router, serve, view_api,
};
#[cfg(feature = "server")]
pub use service::{
    ApiQuery, CONTENT_SECURITY_POLICY, HEADER_DEADLINE, MAX_CONNECTIONS, WorkLimit, WorkSlot, discard_body, read_body,
    serve_on,
};
pub use session::{MoveError, MoveRequest, PuzzleView, ViewOptions};

/// Why a puzzle cannot be viewed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewError {
    /// The path names no puzzle (nothing there, a folder without one or with several).
    #[error(transparent)]
    Folder(#[from] interlock_model::FolderError),
    /// The puzzle file is malformed (its message names the file).
    #[error(transparent)]
    Puzzle(#[from] interlock_model::FileError),
    /// The solver cannot analyse it (too many pieces, grid too large, over the budget).
    #[error("cannot analyse the puzzle: {0}")]
    Solver(#[from] interlock_solver::SolveError),
    /// The search with turns failed (a bad gap or bevel, over its budget).
    #[error("--rotations: {0}")]
    Rotations(#[from] interlock_rotation::RotationError),
    /// The server could not start (port taken, …).
    #[error("cannot serve the page: {0}")]
    Io(#[from] std::io::Error),
}
