//! Every row of `expected.tsv`: level, kernel and complete graph sizes, holes.

use interlock_model::read_puzzle;
use interlock_solver::{Completion, Solver, SolverOptions};
use interlock_testkit::{expected_rows, replay_solver_plan, serpentine_lock};

#[test]
fn all_published_puzzles_match_expected_tsv() {
    let rows = expected_rows();
    assert_eq!(rows.len(), 52, "expected.tsv should list the 52 published puzzles");
    let mut mismatches = Vec::new();
    for row in &rows {
        let puzzle = read_puzzle(&row.path()).expect("reference puzzle reads");
        let analysis =
            Solver::new(&puzzle, SolverOptions::default()).expect("solvable").analyze().expect("fits the budget");
        let k = analysis.kernel.stats();
        let complete = analysis.complete_stats();
        let got = (
            puzzle.num_pieces(),
            puzzle.filled_voxels(),
            puzzle.holes(),
            analysis.level,
            [k.nodes, k.edges, k.targets],
            complete.map(|c| [c.nodes, c.edges]),
        );
        let want = (row.pieces, row.filled_voxels, row.holes, Some(row.level), row.kernel, Some(row.complete));
        if got != want {
            mismatches.push(format!("{}: got {got:?}, want {want:?}", row.name()));
        }
        let d = analysis.disassembly.as_ref().expect("has a disassembly");
        assert_eq!(d.completion, Completion::Complete, "{}", row.name());
        if let Err(e) = replay_solver_plan(&puzzle, &d.plan) {
            mismatches.push(format!("{}: plan does not replay: {e:?}", row.name()));
        }
    }
    assert!(mismatches.is_empty(), "{} of {} puzzles differ:\n{}", mismatches.len(), rows.len(), mismatches.join("\n"));
}

#[test]
fn the_papers_own_designs_pass_the_interlocking_test() {
    use interlock_solver::LockState;
    // The authors' designer accepts only INTER_LOCK puzzles (docs/notes/design.md §2); the GA baselines of Table 2
    // come from another method, and the "Our" 4x4x4 K3 L8 is the GA puzzle again (same graphs).
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let state = Solver::new(&puzzle, SolverOptions::default()).expect("ok").lock_state();
        let baseline = row.puzzle.contains("_GA/") || row.puzzle.contains("Cube_4x4x4_E1_Our/Cube_4x4x4_E1_K3_L8");
        if !baseline {
            assert_eq!(state, LockState::Interlocking, "{}", row.name());
        }
    }
}

#[test]
fn lock_states_of_small_hand_made_puzzles() {
    use interlock_model::parse_puzzle;
    use interlock_solver::LockState;
    let lock = |text: &str| {
        let p = parse_puzzle(text.as_bytes()).expect("valid");
        Solver::new(&p, SolverOptions::default()).expect("ok").lock_state()
    };
    // Piece 1 enclosed in piece 2: nothing moves.
    let mut enclosed = String::from("3 3 3 1 1 1 ");
    for i in 0..27 {
        enclosed.push_str(if i == 13 { "1 " } else { "2 " });
    }
    assert_eq!(lock(&enclosed), LockState::DeadLock);
    // Two pieces side by side: the free one moves, but two pieces never interlock.
    assert_eq!(lock("2 1 1 1 1 1 1 2"), LockState::PieceMove);
    // Three in a row: piece 1 moves -x (and ±y, ±z): free in too many directions.
    assert_eq!(lock("3 1 1 1 1 1 1 2 3"), LockState::PieceMove);
}

#[test]
fn a_reused_solver_gives_the_same_results_as_a_fresh_one() {
    let rows = expected_rows();
    let first = read_puzzle(&rows[0].path()).expect("reads");
    let mut reused = Solver::new(&first, SolverOptions::default()).expect("ok");
    for row in rows.iter().rev() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        reused.reset(&puzzle).expect("fits the limits");
        let a = reused.analyze().expect("fits");
        let b = Solver::new(&puzzle, SolverOptions::default()).expect("ok").analyze().expect("fits");
        assert_eq!(
            (a.level, a.kernel.stats(), a.complete_stats()),
            (b.level, b.kernel.stats(), b.complete_stats()),
            "{}",
            row.name()
        );
        assert_eq!(a.disassembly.map(|d| d.plan), b.disassembly.map(|d| d.plan), "{}", row.name());
    }
}

/// The designer's pattern: one solver reset through a walk of one-voxel hand-overs between
/// neighbouring pieces (the slide limits of the pieces left alone are kept) answers as a fresh
/// solver does at every step, split and unsolvable candidates included.
#[test]
fn a_solver_reset_through_one_voxel_changes_keeps_only_valid_limits() {
    use interlock_model::{Dims, Direction, Puzzle};
    for row in expected_rows().iter().filter(|r| r.pieces <= 5).take(12) {
        let mut puzzle = read_puzzle(&row.path()).expect("reads");
        let mut reused = Solver::new(&puzzle, SolverOptions::default()).expect("ok");
        let mut state = row.level as u64 + 7;
        let mut steps = 0;
        while steps < 40 {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            let dims = puzzle.dims();
            let labels = puzzle.labels();
            let i = (state >> 33) as usize % labels.len();
            let d = Direction::from_index((state >> 20) as usize % 6);
            let Some(j) = dims.index(Dims::step(dims.cell(i), d)) else { continue };
            if labels[i] == 0 || labels[j] == 0 || labels[i] == labels[j] {
                continue;
            }
            let mut next = labels.to_vec();
            next[i] = labels[j];
            let Ok(candidate) = Puzzle::new(dims, puzzle.voxel_size(), next) else { continue };
            if candidate.num_pieces() != puzzle.num_pieces() {
                continue;
            }
            steps += 1;
            reused.reset(&candidate).expect("fits the limits");
            let fresh =
                Solver::new(&candidate, SolverOptions::default()).expect("ok").kernel_graph().map(|k| k.stats());
            assert_eq!(reused.kernel_graph().map(|k| k.stats()), fresh, "{} step {steps}", row.name());
            // Walk on from every other candidate, so the solver also meets puzzles two changes
            // away from the one before.
            if steps % 2 == 0 {
                puzzle = candidate;
            }
        }
    }
}

/// Distances along the links, which the pictures and the viewer read from the graph: the
/// distance to the nearest target plus one is the level at the root, and no configuration is
/// further from the root in links than the depth at which the search created it.
#[test]
fn link_distances_agree_with_the_search() {
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let kernel = Solver::new(&puzzle, SolverOptions::default()).expect("solvable").kernel_graph().expect("fits");
        let g = kernel.graph();
        let from_root = g.distances_from([0]);
        for v in 0..g.len() as u32 {
            let d = from_root[v as usize].expect("every configuration is linked to the root");
            assert!(d <= g.depth(v), "{}: node {v} at {d} links, created at depth {}", row.name(), g.depth(v));
        }
        let to_target = g.distances_from(g.targets());
        assert_eq!(to_target[0].map(|d| d as usize + 1), kernel.level(), "{}", row.name());
    }
}

/// With no kernel budget the search stops at the first removal, and the level, the target and
/// the whole plan are those of the full analysis on every published puzzle; the kernel graph is
/// then said not to be complete and no graph counts are given.
#[test]
fn the_level_and_plan_need_only_the_search_to_the_first_removal() {
    let target =
        |a: &interlock_solver::Analysis| a.kernel.nearest_target().map(|t| a.kernel.graph().offsets(t).to_vec());
    let plan = |a: &interlock_solver::Analysis| a.disassembly.as_ref().map(|d| d.plan.clone());
    let mut dropped = 0;
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let full = Solver::new(&puzzle, SolverOptions::default()).expect("ok").analyze().expect("fits");
        for budget in [0, 1, 5] {
            let options = SolverOptions { kernel_budget: Some(budget), ..SolverOptions::default() };
            let quick = Solver::new(&puzzle, options).expect("ok").analyze().expect("fits");
            assert_eq!(quick.level, full.level, "{}", row.name());
            // The same target configuration (its node id differs when only the path is kept).
            assert_eq!(target(&quick), target(&full), "{}", row.name());
            assert_eq!(plan(&quick), plan(&full), "{}", row.name());
            assert!(quick.kernel.graph().len() <= full.kernel.graph().len(), "{}", row.name());
            if budget == 0 {
                assert!(!quick.kernel.is_complete(), "{}", row.name());
            }
            assert!(quick.kernel.is_complete() || (quick.kernel_stats(), quick.complete_stats()) == (None, None));
        }
        // The three-front search gives the same level, holding less.
        let alone = Solver::new(&puzzle, SolverOptions::default()).expect("ok").level().expect("fits");
        assert_eq!(alone.level, full.level, "{}", row.name());
        assert!(alone.peak <= alone.explored && alone.explored <= full.kernel.graph().len(), "{}", row.name());
        // A budget the kernel graph fits in changes nothing.
        let options = SolverOptions { kernel_budget: Some(full.kernel.graph().len()), ..SolverOptions::default() };
        let same = Solver::new(&puzzle, options).expect("ok").analyze().expect("fits");
        assert!(same.kernel.is_complete(), "{}", row.name());
        assert_eq!(same.kernel_stats(), full.kernel_stats());
        assert_eq!(same.complete_stats(), full.complete_stats());
        // Growth beyond the level: `analyze`'s default keeps every published kernel graph
        // (all are small), and the tightest rule (no more than the level needed) drops the graph
        // but keeps the level, target and plan.
        let growth =
            |g| SolverOptions { kernel_budget: Some(200_000), kernel_growth: Some(g), ..SolverOptions::default() };
        let kept = Solver::new(&puzzle, growth(interlock_solver::KernelGrowth::DEFAULT)).expect("ok").analyze();
        let kept = kept.expect("fits");
        assert!(kept.kernel.is_complete(), "{}", row.name());
        assert_eq!(kept.kernel_stats(), full.kernel_stats());
        let tightest = interlock_solver::KernelGrowth { factor: 1, floor: 0 };
        let tight = Solver::new(&puzzle, growth(tightest)).expect("ok").analyze().expect("fits");
        assert_eq!(
            (tight.level, target(&tight), plan(&tight)),
            (full.level, target(&full), plan(&full)),
            "{}",
            row.name()
        );
        assert!(tight.kernel.is_complete() || tight.kernel.is_truncated_beyond_level(), "{}", row.name());
        dropped += usize::from(tight.kernel.is_truncated_beyond_level());
    }
    assert!(dropped >= 10, "{dropped} of 52 kernel graphs grow past the first removal (23 when written)");
}

/// `analyze_path` (three fronts and a trail) against `analyze` (the kernel graph): the same
/// level, plan, completion and complete-graph counts given the kernel's sizes.
fn same_as_the_kernel_graph(puzzle: &interlock_model::Puzzle, name: &str) {
    let full = Solver::new(puzzle, SolverOptions::default()).expect("ok").analyze().expect("fits");
    let lean = Solver::new(puzzle, SolverOptions::default()).expect("ok").analyze_path().expect("fits");
    assert_eq!(lean.level, full.level, "{name}");
    assert_eq!(lean.lock_state, full.lock_state, "{name}");
    assert!(!lean.kernel.is_complete() && lean.kernel_stats().is_none(), "{name}: the path is not the kernel graph");
    let (d, e) = (full.disassembly.as_ref(), lean.disassembly.as_ref());
    assert_eq!(e.map(|d| &d.plan), d.map(|d| &d.plan), "{name}");
    assert_eq!(e.map(|d| &d.completion), d.map(|d| &d.completion), "{name}");
    let g = full.kernel.graph();
    assert_eq!(
        e.map(|d| d.stats_given(g.len(), g.num_edges())),
        d.map(|d| d.stats(g)),
        "{name}: complete counts from the kernel's sizes"
    );
    if let Some(d) = e {
        assert_eq!(replay_solver_plan(puzzle, &d.plan), Ok(()), "{name}");
    }
}

#[test]
fn the_path_search_gives_the_kernel_graphs_plan_on_every_published_and_hard_puzzle() {
    for row in expected_rows() {
        same_as_the_kernel_graph(&read_puzzle(&row.path()).expect("reads"), row.name());
    }
    for (rows, width) in [(3, 3), (5, 4)] {
        same_as_the_kernel_graph(&interlock_testkit::serpentine_lock(rows, width), "serpentine");
    }
    for (cavity, loose) in [(3, 2), (3, 3), (4, 2)] {
        same_as_the_kernel_graph(&interlock_testkit::open_box_with_cubes(cavity, loose), "open box");
    }
    for seed in 0..20 {
        if let Some(p) = interlock_testkit::six_piece_burr(seed, 2) {
            same_as_the_kernel_graph(&p, &format!("burr {seed}"));
        }
    }
}

/// The designer's test of a candidate: the kernel graph at a level bound is the whole kernel
/// graph when the level is at least the bound, and nothing (found early) when it is below, on
/// every published puzzle and two serpentine locks.
#[test]
fn the_kernel_graph_at_a_level_bound_is_all_or_nothing() {
    let puzzles = expected_rows()
        .iter()
        .map(|row| (row.name().to_string(), read_puzzle(&row.path()).expect("reads")))
        .chain(
            [(8, 4), (15, 5)].map(|(rows, width)| (format!("serpentine {rows}x{width}"), serpentine_lock(rows, width))),
        )
        .collect::<Vec<_>>();
    for (name, puzzle) in puzzles {
        let mut solver = Solver::new(&puzzle, SolverOptions::default()).expect("solvable");
        let whole = solver.kernel_graph().expect("fits");
        let level = whole.level().expect("has a level");
        for bound in [1, level.saturating_sub(1).max(1), level] {
            let at = solver.kernel_graph_at_level(bound).expect("fits").expect("level at least the bound");
            assert_eq!(at.stats(), whole.stats(), "{name} at bound {bound}");
            assert_eq!(at.level(), Some(level), "{name} at bound {bound}");
        }
        assert!(
            solver.kernel_graph_at_level(level + 1).expect("fits").is_none(),
            "{name}: level {level} is below {}",
            level + 1
        );
    }
}
