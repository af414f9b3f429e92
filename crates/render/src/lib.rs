//! Pictures of voxel puzzles without a GPU: every exposed voxel face is projected isometrically
//! and painted back to front (the painter's algorithm over unit faces, exact for voxels seen
//! along the (1, 1, 1) diagonal), shaded by its orientation so the faces read as 3D, with a thin
//! outline. Pieces get colours of the Okabe–Ito palette, which stays distinct for colour-blind
//! viewers. The same input gives the same bytes.
//!
//! [`Scene`] holds piece positions; [`plan_frames`] turns a disassembly plan into one scene per
//! step (moved pieces highlighted, an arrow for the move) with one framing for the whole
//! sequence, so stepping through the pictures does not jump. [`instruction_sheet`] puts them on
//! printable pages (PDF) with the pieces numbered and every step captioned.

mod animation;
mod graph;
mod scene;
mod sheet;

pub use animation::disassembly_gif;
pub use graph::{GRAPH_PALETTE, GraphLayout, GraphPalette, Rgb, hex};
pub use scene::{Frame, Scene, piece_rgb, plan_frames, render, render_png};
pub use sheet::{SheetText, instruction_sheet};
