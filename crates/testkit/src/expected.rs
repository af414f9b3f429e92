//! `expected.tsv`: per published puzzle, the numbers Interlock must reproduce.

use std::path::PathBuf;

use crate::reference_dir;

/// One row of `expected.tsv`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExpectedRow {
    /// Path below `reference/puzzles/`.
    pub puzzle: String,
    /// `WxHxD`.
    pub dims: String,
    /// K.
    pub pieces: usize,
    /// Filled cells.
    pub filled_voxels: usize,
    /// Enclosed empty cells.
    pub holes: usize,
    /// Level of difficulty.
    pub level: usize,
    /// Kernel nodes, edges and targets in the paper's counting.
    pub kernel: [usize; 3],
    /// Complete-graph nodes and edges.
    pub complete: [usize; 2],
}

impl ExpectedRow {
    /// The `.puz` file.
    pub fn path(&self) -> PathBuf {
        reference_dir().join("puzzles").join(&self.puzzle)
    }

    /// A short name for messages.
    pub fn name(&self) -> &str {
        self.puzzle.rsplit('/').next().unwrap_or(&self.puzzle)
    }
}

/// Every row of `expected.tsv`.
///
/// # Panics
/// When the file is missing or malformed: the reference data is part of the test setup.
pub fn expected_rows() -> Vec<ExpectedRow> {
    let path = reference_dir().join("expected.tsv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("expected.tsv has a header").split('\t').collect();
    let col = |name: &str| {
        header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("expected.tsv lacks column {name}"))
    };
    let cols = [
        "puzzle",
        "dims",
        "pieces",
        "filled_voxels",
        "holes",
        "level",
        "kernel_nodes",
        "kernel_edges",
        "kernel_targets",
        "complete_nodes",
        "complete_edges",
    ]
    .map(col);
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let f: Vec<&str> = line.split('\t').collect();
            let num = |i: usize| -> usize {
                f[cols[i]].parse().unwrap_or_else(|_| panic!("expected.tsv: bad number in {line}"))
            };
            ExpectedRow {
                puzzle: f[cols[0]].to_string(),
                dims: f[cols[1]].to_string(),
                pieces: num(2),
                filled_voxels: num(3),
                holes: num(4),
                level: num(5),
                kernel: [num(6), num(7), num(8)],
                complete: [num(9), num(10)],
            }
        })
        .collect()
}
