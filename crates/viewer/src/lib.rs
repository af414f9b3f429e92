//! `interlock view`: a page on 127.0.0.1 that shows a puzzle in 3D, steps through its
//! disassembly plan, draws its kernel graph, and lets a person try to take it apart (play
//! mode, every move checked by the solver: a digital version of the paper's user study).
//!
//! Everything the page needs is compiled into the binary ([`rust_embed`] over `assets/`,
//! three.js bundled from npm as `assets/vendor/README.md` says), so it works without a network.
//! The server (module `server`) is a small JSON API over one [`PuzzleView`], prepared once at start.

mod server;
mod session;

pub use server::{IDLE_TIMEOUT, router, serve, serve_on};
pub use session::{MoveError, MoveRequest, PuzzleView, ViewOptions};

/// Why a puzzle cannot be viewed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewError {
    /// The puzzle file or folder is missing or malformed.
    #[error("{0}")]
    Puzzle(String),
    /// The solver cannot analyse it (too many pieces, grid too large, over the budget).
    #[error("cannot analyse the puzzle: {0}")]
    Solver(String),
    /// The server could not start (port taken, …).
    #[error("cannot serve the page: {0}")]
    Io(#[from] std::io::Error),
}
