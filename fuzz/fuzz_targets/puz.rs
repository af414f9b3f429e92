//! The authors' `.puz`/`.vol` parser: never a panic; what parses writes back and parses to the
//! same puzzle; small puzzles also go through the solver with a small budget.
#![no_main]

use interlock_model::{parse_puzzle, puzzle_to_string};
use interlock_solver::{Solver, SolverOptions};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(p) = parse_puzzle(data) else { return };
    let again = parse_puzzle(puzzle_to_string(&p).as_bytes()).expect("a written puzzle parses");
    assert_eq!((again.labels(), again.dims()), (p.labels(), p.dims()));
    if p.num_pieces() <= 6 && p.labels().len() <= 512 {
        if let Ok(mut s) = Solver::new(&p, SolverOptions::with_budget(2_000)) {
            let _ = s.analyze();
        }
    }
});
