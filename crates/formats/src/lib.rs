//! Result and exchange files of Interlock.
//!
//! * [`kernel_graph_dot`] / [`complete_graph_dot`]: disassembly graphs for Graphviz in the
//!   authors' style (docs/notes/formats.md §2), with the same node and edge counts as
//!   their files.
//! * [`motion_xml`]: the authors' `animation.motion.xml` (docs/notes/formats.md §3) from a plan.
//! * [`FileReport`]: the JSON object `interlock analyze --json` prints per file.
//!
//! Writing them (atomically, as one set) is `interlock_output`'s.

mod dot;
mod motion;
mod report;
mod rotation_report;

pub use dot::{complete_graph_dot, kernel_graph_dot};
pub use motion::{format_g9, motion_xml};
pub use report::{CompleteSizes, FileReport, KernelGraphStatus, KernelMaze, KernelSizes, State, StepReport};
pub use rotation_report::{RotationReport, RotationStatus, RotationStepReport};
