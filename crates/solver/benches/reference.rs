//! Solver speed on the 52 published puzzles: `cargo bench -p interlock-solver`.
//!
//! `kernel_and_level` is the number compared with BurrTools (level only, 0.03–1.0 ms per
//! puzzle, median 0.21 ms on this kind of machine); `full_analysis_all_52` is everything
//! `interlock analyze` computes for all of them, on one thread.

use std::sync::OnceLock;

use interlock_model::{Puzzle, read_puzzle};
use interlock_solver::{Solver, SolverOptions};
use interlock_testkit::expected_rows;

fn main() {
    divan::main();
}

fn puzzles() -> &'static [(String, Puzzle)] {
    static P: OnceLock<Vec<(String, Puzzle)>> = OnceLock::new();
    P.get_or_init(|| {
        expected_rows()
            .iter()
            .map(|r| (r.name().trim_end_matches(".puz").to_string(), read_puzzle(&r.path()).expect("reads")))
            .collect()
    })
}

fn names() -> Vec<&'static str> {
    puzzles().iter().map(|(n, _)| n.as_str()).collect()
}

fn find(name: &str) -> &'static Puzzle {
    &puzzles().iter().find(|(n, _)| n == name).expect("known puzzle").1
}

/// Kernel graph and level of one puzzle, movement cache built from scratch.
#[divan::bench(args = names())]
fn kernel_and_level(bencher: divan::Bencher, name: &str) {
    let p = find(name);
    bencher.bench(|| {
        let mut s = Solver::new(p, SolverOptions::default()).expect("ok");
        s.kernel_graph().expect("fits").level()
    });
}

/// Lock state, kernel graph, level, complete disassembly and plan of all 52 puzzles.
#[divan::bench]
fn full_analysis_all_52() -> usize {
    puzzles()
        .iter()
        .map(|(_, p)| Solver::new(p, SolverOptions::default()).expect("ok").analyze().expect("fits").level.unwrap_or(0))
        .sum()
}
