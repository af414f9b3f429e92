//! Writing Interlock's outputs, so that a crash, a full disk or a kill never leaves half a file
//! or a folder of mixed runs, and never destroys what was there before.
//!
//! * [`write_atomic`]: a single output file (exclusive temporary file, then rename).
//! * [`OutputSet`]: a run's output folder, replaced as a whole.
//! * [`report_json`]: how every report.json is written (sorted keys); [`json_line`], the same
//!   on one line.
//!
//! Its own crate so that whatever writes files (the print pipeline, the CLI, Python) needs
//! nothing of the solver or the formats to do it.

mod atomic;
mod output_set;

pub use atomic::{OutputError, shown, write_atomic};
pub use output_set::{MARKER, OutputSet};

/// `record` as one line of JSON with the keys of every object sorted: a `--json` line, an API
/// answer.
pub fn json_line<T: serde::Serialize>(record: &T) -> String {
    serde_json::to_value(record).map(|v| v.to_string()).unwrap_or_else(|_| "null".into())
}

/// `report` as pretty JSON with the keys of every object sorted: how every report.json of
/// Interlock is written, so that the files do not depend on the order of a struct's fields.
pub fn report_json<T: serde::Serialize>(report: &T) -> String {
    let value = serde_json::to_value(report).expect("invariant: reports serialise");
    serde_json::to_string_pretty(&value).expect("invariant: JSON values serialise")
}
