//! Properties on random small puzzles: symmetries keep the level, plans replay.

use std::sync::OnceLock;

use interlock_model::{Axis, Dims, Puzzle, Symmetry, read_puzzle};
use interlock_solver::{Analysis, Solver, SolverOptions};
use interlock_testkit::{ReplayStep, expected_rows, perturb_puzzle, random_puzzle, replay_plan, replay_solver_plan};
use proptest::prelude::*;

fn analyze(p: &Puzzle) -> Analysis {
    Solver::new(p, SolverOptions::with_budget(200_000)).expect("small puzzle").analyze().expect("fits the budget")
}

/// The published puzzles of at most 6 pieces and 150 voxels: small and mostly of high level.
fn seeds() -> &'static [Puzzle] {
    static SEEDS: OnceLock<Vec<Puzzle>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        expected_rows()
            .iter()
            .filter(|r| r.pieces <= 6 && r.filled_voxels <= 150)
            .map(|r| read_puzzle(&r.path()).expect("reference puzzle reads"))
            .collect()
    })
}

/// Random box splits (mostly level 1) and perturbed published puzzles (higher levels).
fn small_puzzle() -> impl Strategy<Value = Puzzle> {
    let split = (2usize..=4, 2usize..=4, 2usize..=3, 3usize..=5, proptest::collection::vec(any::<u32>(), 8..64))
        .prop_filter_map("a valid split", |(w, h, d, k, choices)| random_puzzle(Dims::new(w, h, d), k, &choices));
    let perturbed = (any::<prop::sample::Index>(), proptest::collection::vec(any::<u32>(), 0..40))
        .prop_map(|(i, choices)| perturb_puzzle(i.get(seeds()), &choices));
    prop_oneof![1 => split, 3 => perturbed]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn mirrors_and_quarter_turns_keep_the_kernel_graph(p in small_puzzle(), axis in 0usize..3, turn in any::<bool>()) {
        let axis = Axis::ALL[axis];
        let sym = if turn { Symmetry::QuarterTurn(axis) } else { Symmetry::Mirror(axis) };
        let q = sym.apply(&p).expect("a symmetry of a valid puzzle is valid");
        let (a, b) = (analyze(&p), analyze(&q));
        prop_assert_eq!(a.level, b.level);
        prop_assert_eq!(a.kernel.stats(), b.kernel.stats());
        prop_assert_eq!(a.lock_state, b.lock_state);
    }

    #[test]
    fn relabelling_the_free_pieces_keeps_level_and_targets(p in small_puzzle(), seed in any::<u64>()) {
        let k = p.num_pieces();
        // A permutation of 0..k−1 (the last, pinned piece stays last).
        let mut perm: Vec<usize> = (0..k).collect();
        let mut s = seed;
        for i in (1..k - 1).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            perm.swap(i, (s >> 33) as usize % (i + 1));
        }
        let q = Symmetry::Relabel(perm).apply(&p).expect("a permutation");
        let (a, b) = (analyze(&p), analyze(&q));
        prop_assert_eq!(a.level, b.level);
        prop_assert_eq!(a.kernel.stats().targets, b.kernel.stats().targets);
    }

    #[test]
    fn every_plan_replays_without_collision(p in small_puzzle()) {
        let a = analyze(&p);
        if let Some(d) = &a.disassembly {
            if d.completion == interlock_solver::Completion::Complete {
                prop_assert_eq!(replay_solver_plan(&p, &d.plan), Ok(()));
            } else {
                // A stuck disassembly replays as far as it went, and leaves pieces together.
                let r = replay_solver_plan(&p, &d.plan);
                prop_assert!(matches!(r, Err(interlock_testkit::ReplayError::NotApart { .. })), "{:?}", r);
            }
            prop_assert_eq!(d.plan.steps.iter().position(|s| s.removed), a.level.map(|l| l - 1));
        }
    }
}

#[test]
fn the_replay_checker_rejects_a_colliding_move() {
    // P1 | P2 side by side along x: P1 cannot move +x through P2.
    let p = Puzzle::new(Dims::new(2, 1, 1), [1.0; 3], vec![1, 2]).expect("valid");
    let bad = [ReplayStep { pieces: vec![0], direction: [1, 0, 0], distance: Some(1) }];
    assert!(replay_plan(&p, &bad).is_err());
    let good = [ReplayStep { pieces: vec![0], direction: [-1, 0, 0], distance: None }];
    assert_eq!(replay_plan(&p, &good), Ok(()));
}

#[test]
fn a_tiny_budget_is_reported_not_exceeded() {
    let p = random_puzzle(Dims::new(4, 4, 3), 5, &[7, 1, 9, 4, 2, 8, 3, 5]).expect("valid");
    let err = Solver::new(&p, SolverOptions::with_budget(1)).expect("ok").analyze();
    match err {
        Err(interlock_solver::SolveError::GraphTooLarge { budget, .. }) => assert_eq!(budget, 1),
        Ok(a) => assert_eq!(a.kernel.graph().len(), 1, "only a 1-node kernel fits a budget of 1"),
        Err(e) => panic!("unexpected {e}"),
    }
}

#[test]
fn every_published_puzzle_keeps_its_level_under_the_cube_symmetries() {
    for row in expected_rows() {
        let p = read_puzzle(&row.path()).expect("reads");
        for axis in Axis::ALL {
            for sym in [Symmetry::Mirror(axis), Symmetry::QuarterTurn(axis)] {
                let a = analyze(&sym.apply(&p).expect("valid"));
                assert_eq!(a.level, Some(row.level), "{} under {sym:?}", row.name());
                assert_eq!(a.kernel.stats(), analyze(&p).kernel.stats(), "{} under {sym:?}", row.name());
            }
        }
    }
}
