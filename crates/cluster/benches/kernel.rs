//! The distributed kernel count on one machine against the single solver: configurations per
//! second of the kernel graph of an open box of loose cubes, on 1, 2 and 4 timely workers (the
//! exchange by hash is paid in full even between threads of one process). The README's "On a
//! cluster" section reports these and the multi-process runs.

use interlock_cluster::kernel_counts_local;
use interlock_solver::{Solver, SolverOptions};
use interlock_testkit::open_box_with_cubes;

fn main() {
    divan::main();
}

fn puzzle() -> interlock_model::Puzzle {
    // 6³ hollow, 2 cubes: about 4·10^4 configurations.
    open_box_with_cubes(6, 2)
}

#[divan::bench(sample_count = 5)]
fn single_solver(bencher: divan::Bencher) {
    let p = puzzle();
    bencher.bench(|| Solver::new(&p, SolverOptions::default()).and_then(|mut s| s.kernel_graph()).map(|k| k.stats()));
}

#[divan::bench(args = [1, 2, 4], sample_count = 5)]
fn timely_workers(bencher: divan::Bencher, workers: usize) {
    let p = puzzle();
    bencher.bench(|| kernel_counts_local(&p, workers, 100_000_000).map(|c| c.outcome));
}
