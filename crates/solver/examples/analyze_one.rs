//! Prints the level and graph sizes of the `.puz` files given on the command line.

use interlock_model::read_puzzle;
use interlock_solver::{Solver, SolverOptions};

fn main() {
    for path in std::env::args().skip(1) {
        let puzzle = match read_puzzle(path.as_ref()) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        match Solver::new(&puzzle, SolverOptions::default()).and_then(|mut s| s.analyze()) {
            Ok(a) => println!(
                "{path}: level {:?} kernel {:?} complete {:?} lock {:?}",
                a.level,
                a.kernel.stats(),
                a.complete_stats(),
                a.lock_state
            ),
            Err(e) => eprintln!("{path}: {e}"),
        }
    }
}
