//! Designed puzzles checked by routines of this test, not by the designer's own bookkeeping:
//! same filled cells, K connected pieces, interlocking, a plan that replays voxel by voxel, the
//! level; and determinism across thread counts.

use interlock_design::{DesignError, DesignOptions, NoProgress, design, modify};
use interlock_model::{Dims, Puzzle, read_puzzle, read_volume};
use interlock_solver::{Completion, Solver, SolverOptions};
use interlock_testkit::{expected_rows, reference_dir, replay_solver_plan};

fn volume(name: &str) -> Puzzle {
    read_volume(&reference_dir().join("volumes").join(name)).expect("volume").0
}

/// Independent check of a designed puzzle; returns its level.
fn check(shape: &Puzzle, p: &Puzzle, pieces: usize, at_least: usize) -> usize {
    assert_eq!(p.dims(), shape.dims());
    for (a, b) in shape.labels().iter().zip(p.labels()) {
        assert_eq!(*a == 0, *b == 0, "same filled cells");
    }
    assert_eq!(p.num_pieces(), pieces);
    // Connectivity by our own flood fill.
    let dims = p.dims();
    for piece in 1..=pieces as u8 {
        let cells: Vec<usize> = (0..dims.cells()).filter(|&i| p.labels()[i] == piece).collect();
        let mut seen = vec![cells[0]];
        let mut k = 0;
        while k < seen.len() {
            let c = dims.cell(seen[k]);
            for d in [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]] {
                if let Some(j) = dims.index([c[0] + d[0], c[1] + d[1], c[2] + d[2]])
                    && p.labels()[j] == piece
                    && !seen.contains(&j)
                {
                    seen.push(j);
                }
            }
            k += 1;
        }
        assert_eq!(seen.len(), cells.len(), "piece {piece} is 6-connected");
    }
    let mut solver = Solver::new(p, SolverOptions::default()).expect("solvable");
    assert!(solver.lock_state().is_interlocking(), "interlocking");
    let a = solver.analyze().expect("fits");
    let d = a.disassembly.expect("a removal exists");
    assert_eq!(d.completion, Completion::Complete);
    assert_eq!(replay_solver_plan(p, &d.plan), Ok(()), "the plan replays and takes every piece apart");
    let first_removal = d.plan.steps.iter().position(|s| s.removed).expect("a removal") + 1;
    assert_eq!(Some(first_removal), a.level);
    assert!(first_removal >= at_least, "level {first_removal} ≥ {at_least}");
    first_removal
}

fn options(k: usize, l: usize, seed: u64) -> DesignOptions {
    let mut o = DesignOptions::new(k, l);
    o.seed = seed;
    o.time_limit = Some(std::time::Duration::from_secs(120));
    o
}

#[test]
fn designs_small_cubes_to_their_level() {
    for (name, k, l, seed) in
        [("tbl_2_cubes_compare/Cube_4x4x4_E1.vol", 3, 3, 1), ("tbl_3_cubes_performance/Cube_5x5x5_E1.vol", 4, 5, 2)]
    {
        let shape = volume(name);
        let out = design(&shape, &options(k, l, seed), &NoProgress).expect("valid request");
        assert!(out.reached, "{name} K{k} L{l}");
        check(&shape, out.puzzle.as_ref().expect("a puzzle"), k, l);
        assert!(out.history.windows(2).all(|w| w[0].1 < w[1].1), "history only goes up");
        assert_eq!(out.history.last().map(|h| h.1), Some(out.level));
    }
}

#[test]
fn designs_on_varied_generated_shapes() {
    // Away from the paper's cubes: L/T/U shapes, plates, frames, steps, tunnels, blobs.
    for i in 0..10 {
        let (family, shape) = interlock_testkit::generated_shape(1, i);
        let out = design(&shape, &options(4, 6, 1), &NoProgress).expect("valid request");
        assert!(out.reached, "shape {i} ({family}) K4 L6");
        let shape = out.emptied.map_or(shape.clone(), |c| interlock_design::without_voxel(&shape, c));
        check(&shape, out.puzzle.as_ref().expect("puzzle"), 4, 6);
    }
}

#[test]
fn designs_on_the_wide_shapes_one_of_each_kind() {
    // Thin walls, arms, holes and tunnels, open rings, overhanging stairs, caves: K4 L8.
    for i in 0..interlock_testkit::WIDE_FAMILIES.len() {
        let (family, shape) = interlock_testkit::wide_shape(1, i);
        let out = design(&shape, &options(4, 8, 1), &NoProgress).expect("valid request");
        assert!(out.reached, "wide shape {i} ({family}) K4 L8");
        let shape = out.emptied.map_or(shape.clone(), |c| interlock_design::without_voxel(&shape, c));
        check(&shape, out.puzzle.as_ref().expect("puzzle"), 4, 8);
    }
}

#[test]
fn the_same_seed_gives_the_same_puzzle_on_one_and_two_threads() {
    let shape = volume("tbl_3_cubes_performance/Cube_5x5x5_E1.vol");
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| design(&shape, &options(4, 8, 7), &NoProgress).expect("ok"))
    };
    let (a, b) = (run(1), run(2));
    assert!(a.reached && b.reached);
    assert_eq!(a.puzzle, b.puzzle);
    assert_eq!((a.trials, a.evaluations), (b.trials, b.evaluations));
    let c = design(&shape, &options(4, 8, 8), &NoProgress).expect("ok");
    assert_ne!(a.puzzle, c.puzzle, "another seed, another puzzle");
}

/// With little patience the search goes through many trials, every other one a kick of the best
/// puzzle so far: the run is still the same on one thread and two.
#[test]
fn kicked_trials_are_deterministic_too() {
    let shape = volume("tbl_3_cubes_performance/Cube_5x5x5_E1.vol");
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        let mut o = options(4, 8, 3);
        (o.patience, o.chains, o.steps_per_round) = (1, 4, 150);
        pool.install(|| design(&shape, &o, &NoProgress).expect("ok"))
    };
    let (a, b) = (run(1), run(2));
    assert!(a.reached, "level {} after {} trials", a.level, a.trials);
    assert!(a.trials >= 3, "kicks happened: {} trials", a.trials);
    assert_eq!(a.puzzle, b.puzzle);
    assert_eq!((a.trials, a.evaluations), (b.trials, b.evaluations));
    check(&shape, a.puzzle.as_ref().expect("a puzzle"), 4, 8);
}

#[test]
fn modify_raises_the_level_of_a_published_puzzle() {
    let row = expected_rows()
        .into_iter()
        .find(|r| r.name() == "Cube_5x5x5_E1_K4_L8.puz" && r.puzzle.contains("_GA"))
        .expect("row");
    let start = read_puzzle(&row.path()).expect("reads");
    let out = modify(&start, &options(4, row.level + 3, 1), &NoProgress).expect("valid start");
    assert!(out.reached);
    let level = check(&start, out.puzzle.as_ref().expect("puzzle"), 4, row.level + 3);
    assert!(level > row.level);
}

#[test]
fn impossible_requests_are_refused() {
    let shape = volume("tbl_2_cubes_compare/Cube_4x4x4_E1.vol");
    assert_eq!(design(&shape, &options(1, 3, 1), &NoProgress).err(), Some(DesignError::TooFewPieces(1)));
    assert!(matches!(design(&shape, &options(40, 3, 1), &NoProgress), Err(DesignError::TooManyPieces { .. })));
    assert_eq!(design(&shape, &options(3, 0, 1), &NoProgress).err(), Some(DesignError::BadLevel(0)));
    let two_blobs = Puzzle::new(Dims::new(5, 1, 1), [1.0; 3], vec![1, 1, 0, 1, 1]).expect("valid");
    assert_eq!(
        design(&two_blobs, &options(2, 1, 1), &NoProgress).err(),
        Some(DesignError::ShapeNotConnected { components: 2 })
    );
    let bar = Puzzle::new(Dims::new(2, 2, 6), [1.0; 3], vec![1; 24]).expect("valid");
    assert_eq!(
        design(&bar, &options(3, 2, 1), &NoProgress).err(),
        Some(DesignError::Impossible(interlock_design::Impossible::OrthogonallyConvex))
    );
    let not_interlocking = Puzzle::new(Dims::new(3, 1, 1), [1.0; 3], vec![1, 2, 3]).expect("valid");
    assert!(matches!(modify(&not_interlocking, &options(3, 2, 1), &NoProgress), Err(DesignError::InvalidStart(_))));
}

/// The proof of `no_puzzle_possible` checked by brute force: on small shapes, every partition
/// into connected pieces of an orthogonally convex shape has no interlocking puzzle, and the
/// proof never claims a shape on which one exists.
#[test]
fn shapes_proved_to_hold_no_puzzle_hold_none() {
    use interlock_design::{Impossible, no_puzzle_possible};
    let shape = |dims: Dims, cells: &[[i32; 3]]| {
        let mut labels = vec![0u8; dims.cells()];
        for &c in cells {
            labels[dims.index(c).expect("inside")] = 1;
        }
        Puzzle::new(dims, [1.0; 3], labels).expect("valid")
    };
    let box_cells = |w: i32, h: i32, d: i32| {
        (0..w).flat_map(|x| (0..h).flat_map(move |y| (0..d).map(move |z| [x, y, z]))).collect::<Vec<_>>()
    };
    // Convex: a 2x2x2 box, an L of 4, a T of 4, a 3x2 plate, a 2x3x1 with a cube on top.
    let convex = [
        shape(Dims::new(2, 2, 2), &box_cells(2, 2, 2)),
        shape(Dims::new(3, 2, 1), &[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]),
        shape(Dims::new(3, 2, 1), &[[0, 0, 0], [1, 0, 0], [2, 0, 0], [1, 1, 0]]),
        shape(Dims::new(3, 2, 1), &box_cells(3, 2, 1)),
        shape(Dims::new(2, 3, 2), &[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 2, 0], [1, 2, 0], [0, 0, 1]]),
    ];
    // Not convex: a U of 5 and a 3x3 ring with its centre missing; the proof does not apply.
    let notched = [
        shape(Dims::new(3, 2, 1), &[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [2, 1, 0]]),
        shape(
            Dims::new(3, 3, 1),
            &[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [2, 1, 0], [0, 2, 0], [1, 2, 0], [2, 2, 0]],
        ),
    ];
    let mut checked = 0;
    for s in &convex {
        assert_eq!(no_puzzle_possible(s), Some(Impossible::OrthogonallyConvex));
        let cells: Vec<usize> = (0..s.labels().len()).filter(|&i| s.labels()[i] != 0).collect();
        // Every labelling of the cells with 2 or 3 labels: none is an interlocking puzzle.
        for k in 2..=3u32 {
            for code in 0..k.pow(cells.len() as u32) {
                let mut labels = vec![0u8; s.labels().len()];
                let mut c = code;
                for &i in &cells {
                    labels[i] = (c % k) as u8 + 1;
                    c /= k;
                }
                let Ok(p) = Puzzle::new(s.dims(), [1.0; 3], labels) else { continue };
                if p.num_pieces() != k as usize || !p.disconnected_pieces().is_empty() {
                    continue;
                }
                let lock = interlock_solver::Solver::new(&p, Default::default()).expect("ok").lock_state();
                assert!(!lock.is_interlocking(), "{:?} interlocks", p.labels());
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "{checked} partitions into connected pieces checked");
    for s in &notched {
        assert_eq!(no_puzzle_possible(s), None);
    }
}

#[test]
fn a_solid_shape_with_an_enclosed_voxel_is_designed_with_that_voxel_emptied() {
    // The paper's E1 volumes of its free-form models are solid: the hole is not in the file.
    let shape = volume("fig_13_results_smooth/Owl/Owl_5x5x5_E1.vol");
    assert!(!interlock_design::has_room_for_key(&shape));
    let out = design(&shape, &options(3, 5, 1), &NoProgress).expect("designed after emptying a voxel");
    let cell = out.emptied.expect("a voxel was emptied");
    let holed = interlock_design::without_voxel(&shape, cell);
    assert_eq!(holed.filled_voxels() + 1, shape.filled_voxels());
    assert!(out.reached);
    check(&holed, out.puzzle.as_ref().expect("puzzle"), 3, 5);
    let cube = volume("tbl_2_cubes_compare/Cube_4x4x4_E1.vol");
    assert_eq!(design(&cube, &options(3, 3, 1), &NoProgress).expect("ok").emptied, None, "room already");
}

#[test]
fn a_cancelled_hunt_ends_at_once_with_the_best_puzzle_it_reported() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Mutex};

    /// Remembers every puzzle the run called an improvement, and cancels the run (as Ctrl-C or
    /// a Cancel button would) at the third: when, depends on the search, not on the clock.
    struct Seen(Mutex<Vec<(interlock_model::Puzzle, usize)>>, Arc<AtomicBool>);
    impl interlock_design::Progress for Seen {
        fn report(&self, _: &interlock_design::ProgressReport) {}
        fn improved(&self, best: &interlock_model::Puzzle, level: usize) {
            let mut seen = self.0.lock().expect("lock");
            seen.push((best.clone(), level));
            if seen.len() >= 3 {
                self.1.store(true, Ordering::Relaxed);
            }
        }
    }
    let shape = volume("tbl_3_cubes_performance/Cube_5x5x5_E1.vol");
    let mut o = options(4, interlock_design::HUNT, 1);
    let cancel = Arc::new(AtomicBool::new(false));
    o.cancel = Some(cancel.clone());
    let seen = Seen(Mutex::new(Vec::new()), cancel);
    let out = design(&shape, &o, &seen).expect("valid request");
    assert!(!out.reached, "a hunt never reaches its target");
    let seen = seen.0.into_inner().expect("lock");
    assert!(seen.len() >= 2 && seen.windows(2).all(|w| w[0].1 < w[1].1), "improvements go up");
    let (last, level) = seen.last().expect("an improvement").clone();
    assert_eq!(out.puzzle.as_ref(), Some(&last));
    assert_eq!(out.level, level);
    assert_eq!(check(&shape, &last, 4, 1), level);
}

#[test]
fn a_time_limit_ends_the_search_with_the_best_puzzle() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Mutex};
    let shape = volume("tbl_2_cubes_compare/Cube_4x4x4_E1.vol");
    // A limit already over when the search starts: no puzzle, whatever the machine's speed.
    let mut o = options(3, 60, 1);
    o.time_limit = Some(std::time::Duration::ZERO);
    let out = design(&shape, &o, &NoProgress).expect("valid request");
    assert!(!out.reached && out.puzzle.is_none() && out.level == 0, "{:?} level {}", out.puzzle.is_some(), out.level);
    // The end of the run, reached right after its first improvement (by the stop flag the
    // deadline shares), gives exactly that puzzle: the best one, never a later candidate.
    struct StopAtFirst(Arc<AtomicBool>, Mutex<Option<(interlock_model::Puzzle, usize)>>);
    impl interlock_design::Progress for StopAtFirst {
        fn report(&self, _: &interlock_design::ProgressReport) {}
        fn improved(&self, best: &interlock_model::Puzzle, level: usize) {
            let mut first = self.1.lock().expect("lock");
            if first.is_none() {
                *first = Some((best.clone(), level));
                self.0.store(true, Ordering::SeqCst);
            }
        }
    }
    let flag = Arc::new(AtomicBool::new(false));
    let progress = StopAtFirst(flag.clone(), Mutex::new(None));
    let mut o = options(3, 60, 1);
    o.cancel = Some(flag);
    let out = design(&shape, &o, &progress).expect("valid request");
    let (first, level) = progress.1.into_inner().expect("lock").expect("a first improvement");
    assert!(!out.reached);
    assert_eq!((out.puzzle.as_ref(), out.level), (Some(&first), level));
    assert_eq!(check(&shape, &first, 3, 1), level);
}
