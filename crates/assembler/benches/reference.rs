//! Assembly counting on the 52 published puzzles: `cargo bench -p interlock-assembler`.
//!
//! `count_all_52` is what `interlock assemble` does for all of them (every assembly, to the end
//! of the search), on one thread; BurrTools' assembler finds the same single assembly for each.

use interlock_assembler::{AssembleOptions, AssemblyProblem, assemble};
use interlock_model::read_puzzle;
use interlock_testkit::expected_rows;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 10)]
fn count_all_52(bencher: divan::Bencher) {
    let problems: Vec<AssemblyProblem> =
        expected_rows().iter().map(|r| AssemblyProblem::from_puzzle(&read_puzzle(&r.path()).expect("reads"))).collect();
    bencher.bench(|| {
        problems.iter().map(|p| assemble(p, &AssembleOptions::default()).expect("ok").assemblies.len()).sum::<usize>()
    });
}
