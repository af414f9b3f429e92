//! The distributed kernel count against the single solver: the same nodes, links and targets on
//! every reference puzzle with 1, 2 and 3 workers, and over two "processes" on loopback.

mod hunt;

use std::time::Duration;

use interlock_cluster::{
    ClusterError, ClusterSpec, KernelOutcome, hostfile::loopback_hostfile, kernel_counts, kernel_counts_local,
};
use interlock_model::read_puzzle;
use interlock_solver::{Solver, SolverOptions};
use interlock_testkit::expected_rows;

fn single(puzzle: &interlock_model::Puzzle) -> (u64, u64, u64) {
    let k = Solver::new(puzzle, SolverOptions::default()).expect("solver").kernel_graph().expect("kernel").stats();
    (k.nodes as u64, k.edges as u64, k.targets as u64)
}

fn counted(outcome: &KernelOutcome) -> (u64, u64, u64) {
    match outcome {
        KernelOutcome::Counted(c) => (c.nodes, c.edges, c.targets),
        other => panic!("not counted: {other:?}"),
    }
}

#[test]
fn every_reference_kernel_graph_has_the_same_counts_on_any_number_of_workers() {
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reference puzzle");
        let want = single(&puzzle);
        assert_eq!(want, (row.kernel[0] as u64, row.kernel[1] as u64, row.kernel[2] as u64), "{}", row.name());
        for workers in [1, 2, 3] {
            let got = kernel_counts_local(&puzzle, workers, 10_000_000).expect("counts");
            assert_eq!(counted(&got.outcome), want, "{} on {workers} workers", row.name());
            assert_eq!(got.held.len(), workers);
        }
    }
}

#[test]
fn a_larger_graph_with_removal_nodes_and_unexpanded_leaves_matches_too() {
    // Loose cubes in an open box: many targets, partial move lists, leaves only targets reach.
    for (cavity, loose) in [(2, 3), (3, 3)] {
        let puzzle = interlock_testkit::open_box_with_cubes(cavity, loose);
        let want = single(&puzzle);
        for workers in [1, 4] {
            let got = kernel_counts_local(&puzzle, workers, 50_000_000).expect("counts");
            assert_eq!(counted(&got.outcome), want, "open box {cavity}³ with {loose} cubes on {workers} workers");
            let held: u64 = got.held.iter().sum();
            if workers > 1 {
                // Every worker holds a share, none all of it.
                assert!(got.held.iter().all(|&h| h < held), "{:?}", got.held);
            }
        }
    }
}

#[test]
fn a_share_over_its_budget_stops_every_worker() {
    let puzzle = interlock_testkit::open_box_with_cubes(3, 3);
    let got = kernel_counts_local(&puzzle, 2, 100).expect("runs");
    assert!(matches!(got.outcome, KernelOutcome::OverBudget { .. }), "{:?}", got.outcome);
}

#[test]
fn two_processes_on_loopback_count_the_same_and_mismatched_settings_are_refused() {
    let row = &expected_rows()[5];
    let puzzle = read_puzzle(&row.path()).expect("puzzle");
    let want = single(&puzzle);
    let run = |settings: [u64; 2]| {
        let addresses = loopback_hostfile(2).expect("ports");
        let handles: Vec<_> = (0..2)
            .map(|process| {
                let spec =
                    ClusterSpec { addresses: addresses.clone(), process, workers: 1, timeout: Duration::from_secs(30) };
                let p = puzzle.clone();
                std::thread::spawn(move || kernel_counts(&spec, &p, 10_000_000, settings[process]))
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("thread")).collect::<Vec<_>>()
    };
    for r in run([7, 7]) {
        assert_eq!(counted(&r.expect("counts").outcome), want);
    }
    for r in run([7, 8]) {
        assert_eq!(r.err(), Some(ClusterError::Mismatch));
    }
}

#[test]
fn a_missing_process_is_reported_within_the_timeout() {
    // Process 0 at 127.0.0.2, where nothing listens: the connecting thread that outlives the
    // timeout can then never meet another test's process 0 on 127.0.0.1.
    let mut addresses = loopback_hostfile(2).expect("ports");
    addresses[0] = addresses[0].replace("127.0.0.1", "127.0.0.2");
    let spec = ClusterSpec { addresses, process: 1, workers: 1, timeout: Duration::from_millis(1500) };
    let puzzle = read_puzzle(&expected_rows()[0].path()).expect("puzzle");
    let start = std::time::Instant::now();
    let err = kernel_counts(&spec, &puzzle, 1000, 0).expect_err("process 0 never starts");
    assert!(matches!(err, ClusterError::Unreachable { process: 1, processes: 2, .. }), "{err}");
    assert!(start.elapsed() < Duration::from_secs(20));
    let bad = ClusterSpec { process: 5, ..spec };
    assert!(matches!(kernel_counts(&bad, &puzzle, 1000, 0), Err(ClusterError::BadSpec { .. })));
}
