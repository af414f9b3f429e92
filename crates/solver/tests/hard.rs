//! The hard cases built in `interlock_testkit`: the level and plan without the whole kernel
//! graph, where that graph is huge or the level high.

use interlock_solver::{Completion, SolveError, Solver, SolverOptions};
use interlock_testkit::{
    ChainedLock, PlateMaze, open_box_with_cubes, replay_solver_plan, serpentine_lock, slider_lock,
};

fn quick() -> SolverOptions {
    SolverOptions { kernel_budget: Some(0), ..SolverOptions::with_budget(1_000_000) }
}

#[test]
fn serpentine_locks_have_the_level_of_their_length_every_way() {
    for (rows, width) in [(1, 3), (2, 3), (8, 4), (15, 5), (16, 4), (50, 6)] {
        let p = serpentine_lock(rows, width);
        let want = Some(2 * rows - 1);
        let full = Solver::new(&p, SolverOptions::default()).expect("ok").analyze().expect("small");
        assert_eq!(full.level, want, "{rows} rows");
        let fast = Solver::new(&p, quick()).expect("ok").analyze().expect("small");
        assert_eq!(fast.level, want, "{rows} rows");
        let alone = Solver::new(&p, SolverOptions::default()).expect("ok").level().expect("small");
        assert_eq!(alone.level, want, "{rows} rows");
        // The key only: one place per front, plus the rest of a corridor it may stop in.
        assert!(alone.peak <= 3 * width, "{rows} rows: {alone:?}");
        let plan = &fast.disassembly.as_ref().expect("comes apart").plan;
        assert_eq!(plan.steps.len(), 2 * rows - 1);
        replay_solver_plan(&p, plan).expect("the plan replays");
    }
}

/// The kernel graph of loose cubes in an open box is every placement of the cubes; the first
/// cube is out in three moves. The whole-graph analysis runs out of its budget, the search to
/// the first removal needs a few thousand configurations, and both agree where both finish.
#[test]
fn a_huge_kernel_graph_does_not_stand_between_a_puzzle_and_its_level() {
    let small = open_box_with_cubes(4, 2);
    let full = Solver::new(&small, SolverOptions::default()).expect("ok").analyze().expect("small");
    let fast = Solver::new(&small, quick()).expect("ok").analyze().expect("fits");
    assert_eq!((full.level, fast.level), (Some(3), Some(3)));
    assert!(full.kernel.is_complete() && !fast.kernel.is_complete());
    assert_eq!(fast.kernel_stats(), None);
    let big = open_box_with_cubes(8, 3);
    let budget = SolverOptions::with_budget(1_000_000);
    assert!(matches!(
        Solver::new(&big, budget.clone()).expect("ok").analyze(),
        Err(SolveError::GraphTooLarge { budget: 1_000_000, .. })
    ));
    let fast = Solver::new(&big, quick()).expect("ok").analyze().expect("fits");
    assert_eq!(fast.level, Some(3));
    assert!(fast.kernel.graph().len() < 100_000, "{}", fast.kernel.graph().len());
    replay_solver_plan(&big, &fast.disassembly.as_ref().expect("comes apart").plan).expect("the plan replays");
    let alone = Solver::new(&big, budget).expect("ok").level().expect("fits");
    assert_eq!(alone.level, Some(3));
    assert!(alone.peak < alone.explored, "{alone:?}");
    // A budget too small for even the level is still a clear error, never a wrong answer.
    assert!(matches!(
        Solver::new(&big, SolverOptions::with_budget(100)).expect("ok").level(),
        Err(SolveError::GraphTooLarge { budget: 100, .. })
    ));
}

/// Loose cubes in a closed box reach every placement of the cubes: 64·63·62 configurations for
/// three in a 4³ cavity, a graph whose table is far past the caches (the search then looks its
/// links up in batches, in the table's order). The links are those the search one lookup at a
/// time made before batching (and `--bench growth` prints); the node numbering is breadth-first:
/// no node is deeper than a later one.
#[test]
fn a_large_closed_box_has_every_placement_and_the_same_links() {
    let puzzle = interlock_testkit::loose_cubes_in_box(4, 3);
    let kernel = Solver::new(&puzzle, SolverOptions::with_budget(1_000_000)).expect("ok").kernel_graph().expect("fits");
    let g = kernel.graph();
    assert_eq!((g.len(), g.num_edges()), (64 * 63 * 62, 3_413_232));
    let depths: Vec<u32> = (0..g.len() as u32).map(|v| g.depth(v)).collect();
    assert!(depths.windows(2).all(|w| w[0] <= w[1]), "breadth-first numbering");
    for v in (1..g.len() as u32).step_by(997) {
        let p = g.parent(v).expect("a parent");
        assert_eq!(g.depth(p) + 1, g.depth(v));
    }
}

/// Slider locks: three pieces, two moving in turn, the level set by a maze and counted in the
/// plane (`PlateMaze::level`, no solver). The solver gives that level every way, the plan
/// replays, and the whole puzzle comes apart (the slider follows the plate out).
#[test]
fn slider_locks_have_the_level_of_their_maze_every_way() {
    let mazes = [
        PlateMaze::square_wave(1, 3),
        PlateMaze::square_wave(3, 9),
        PlateMaze::square_wave(6, 9),
        PlateMaze::random(1, 5, 6),
        PlateMaze::random(2, 12, 12),
        PlateMaze::random(3, 20, 25),
    ];
    for maze in &mazes {
        let p = slider_lock(maze);
        let want = Some(maze.level());
        let full = Solver::new(&p, SolverOptions::default()).expect("ok").analyze().expect("small");
        assert_eq!(full.level, want, "{:?}", maze.size());
        let d = full.disassembly.as_ref().expect("comes apart");
        assert!(matches!(d.completion, Completion::Complete), "comes apart whole: {:?}", d.completion);
        assert_eq!(d.separations.len(), 2, "the plate, then the slider");
        let fast = Solver::new(&p, quick()).expect("ok").analyze().expect("small");
        assert_eq!(fast.level, want, "{:?}", maze.size());
        let alone = Solver::new(&p, SolverOptions::default()).expect("ok").level().expect("small");
        assert_eq!(alone.level, want, "{:?}", maze.size());
        let plan = &fast.disassembly.as_ref().expect("comes apart").plan;
        replay_solver_plan(&p, plan).expect("the plan replays");
        // The pin's places in the maze, no more: nothing but the two sliders ever moves.
        assert!(full.kernel.graph().len() <= maze.open_cells(), "{} configurations", full.kernel.graph().len());
    }
    assert!(mazes.iter().any(|m| m.level() >= 98), "a level-98 class case");
}

/// Chained slider locks: four pieces, three moving (the slider in B's maze, B's pin in C's
/// maze), the level found by a search of the (slider, B, C) offsets alone
/// (`ChainedLock::level_by_model`, no solver). Random maze pairs (some never come apart:
/// `None` both ways) and square waves beside staircases, whose level is the square wave's plus
/// two moves a band (C one step, B's long slide cut in two): 107 for six bands of nine columns.
#[test]
fn chained_locks_have_the_level_of_their_coupled_mazes() {
    let mut locks: Vec<ChainedLock> = (0..6)
        .flat_map(|seed| {
            [(4, 2, 3, 4), (8, 4, 4, 6), (12, 5, 5, 8)].map(|(br, bc, cr, cc)| {
                ChainedLock::new(PlateMaze::random(seed, br, bc), PlateMaze::random(seed + 100, cr, cc))
            })
        })
        .flatten()
        .collect();
    for (bands, columns) in [(2, 3), (3, 5), (6, 9)] {
        let lock = ChainedLock::new(PlateMaze::square_wave(bands, columns), PlateMaze::staircase(bands, columns + 1));
        let lock = lock.expect("fits");
        let want = PlateMaze::square_wave(bands, columns).level() + 2 * (bands - 1);
        assert_eq!(lock.level_by_model(), Some(want), "{bands} × {columns}");
        locks.push(lock);
    }
    assert!(locks.len() >= 15);
    let mut stuck = 0;
    for lock in &locks {
        let p = lock.puzzle();
        assert_eq!(p.num_pieces(), 4);
        let a = Solver::new(&p, SolverOptions::default()).expect("ok").analyze().expect("small");
        assert_eq!(a.level, lock.level_by_model(), "{:?}", p.dims());
        let alone = Solver::new(&p, SolverOptions::default()).expect("ok").level().expect("small");
        assert_eq!(alone.level, a.level);
        match &a.disassembly {
            Some(d) => {
                assert!(matches!(d.completion, Completion::Complete), "{:?}", d.completion);
                replay_solver_plan(&p, &d.plan).expect("the plan replays");
            }
            None => stuck += 1,
        }
    }
    assert!(stuck < locks.len() / 2, "{stuck} of {} never come apart", locks.len());
    assert_eq!(locks.last().map(ChainedLock::level_by_model), Some(Some(107)));
}

/// The maze statistics against an independent count: every shortest path from the assembled
/// state to a nearest target enumerated (depth-first, links of the kernel graph), and the
/// configurations on one of them collected; the rest are the dead ends. On the user study's
/// puzzles (the supplementary's small and big graphs) and the cubes of Table 2.
#[test]
fn dead_ends_are_the_configurations_on_no_shortest_path() {
    fn on_paths(adj: &[Vec<u32>], v: u32, left: u32, ends: &[bool], path: &mut Vec<u32>, seen: &mut [bool]) {
        path.push(v);
        if left == 0 {
            if ends[v as usize] {
                for &p in path.iter() {
                    seen[p as usize] = true;
                }
            }
        } else {
            for &w in &adj[v as usize] {
                if !path.contains(&w) {
                    on_paths(adj, w, left - 1, ends, path, seen);
                }
            }
        }
        path.pop();
    }
    let rows: Vec<_> = interlock_testkit::expected_rows()
        .into_iter()
        .filter(|r| r.kernel[0] <= 40 && (r.puzzle.contains("user_study") || r.puzzle.contains("tbl_2")))
        .collect();
    assert!(rows.len() >= 5, "{} small reference graphs", rows.len());
    let mut some_dead = false;
    for row in rows {
        let puzzle = interlock_model::read_puzzle(&row.path()).expect("reads");
        let kernel = interlock_solver::Solver::new(&puzzle, Default::default()).and_then(|mut s| s.kernel_graph());
        let kernel = kernel.expect("the kernel graph");
        let maze = kernel.maze().expect("a whole graph with a target");
        let g = kernel.graph();
        let depth = g.depth(kernel.nearest_target().expect("a target"));
        let ends: Vec<bool> = (0..g.len() as u32).map(|v| g.removal(v).is_some() && g.depth(v) == depth).collect();
        let mut seen = vec![false; g.len()];
        on_paths(&g.adjacency(), 0, depth, &ends, &mut Vec::new(), &mut seen);
        let on = seen.iter().filter(|&&s| s).count();
        assert_eq!((maze.on_shortest_paths, maze.dead_ends), (on, g.len() - on), "{}", row.puzzle);
        assert_eq!(maze.branching.len(), row.level, "{}: the path has level configurations", row.puzzle);
        assert!(maze.branching.iter().all(|&b| b >= 1), "{}", row.puzzle);
        some_dead |= maze.dead_ends > 0;
    }
    assert!(some_dead, "some reference graph has dead ends");
}

/// Two slider locks side by side: a quick one (`a`) and a long random maze (`b`). The level is
/// `a`'s, and the part of the kernel graph it needs is small, but the whole graph pairs every
/// state of `b` with `a`'s: far beyond the level. With [`KernelGrowth`] the graph is dropped
/// once it passes its factor times what the first removal needed (and the floor), and the
/// level, target and plan are still those of the whole graph; without it, or with a factor the
/// graph fits in, the whole graph is built.
#[test]
fn a_kernel_graph_far_beyond_its_level_is_dropped_with_the_level_kept() {
    use interlock_solver::KernelGrowth;
    let (a, b) = (PlateMaze::square_wave(2, 9), PlateMaze::random(7, 30, 30));
    let p = interlock_testkit::twin_slider_locks(&a, &b);
    assert_eq!(p.num_pieces(), 5);
    assert!(p.disconnected_pieces().is_empty(), "{:?}", p.disconnected_pieces());
    let budget =
        |growth| SolverOptions { kernel_budget: Some(1_000_000), kernel_growth: growth, ..SolverOptions::default() };
    let full = Solver::new(&p, budget(None)).expect("ok").analyze().expect("fits");
    assert!(full.kernel.is_complete());
    assert_eq!(full.level, Some(a.level().min(b.level())));
    let nodes = full.kernel.graph().len();
    assert!(nodes > 50_000, "{nodes} configurations: b wanders while a opens");
    let dropped = Solver::new(&p, budget(Some(KernelGrowth::DEFAULT))).expect("ok").analyze().expect("fits");
    assert!(dropped.kernel.is_truncated_beyond_level() && !dropped.kernel.is_complete());
    assert!(dropped.kernel_stats().is_none() && dropped.complete_stats().is_none());
    assert_eq!(dropped.level, full.level);
    let target =
        |x: &interlock_solver::Analysis| x.kernel.nearest_target().map(|t| x.kernel.graph().offsets(t).to_vec());
    assert_eq!(target(&dropped), target(&full));
    let plan = |x: &interlock_solver::Analysis| x.disassembly.as_ref().map(|d| d.plan.clone());
    assert_eq!(plan(&dropped), plan(&full));
    assert!(dropped.kernel.graph().len() * 4 < nodes, "{} of {nodes}", dropped.kernel.graph().len());
    // A factor the graph fits in (or a floor above it) builds it whole, as without one.
    for growth in [KernelGrowth { factor: 1_000_000, floor: 0 }, KernelGrowth { factor: 1, floor: nodes }] {
        let whole = Solver::new(&p, budget(Some(growth))).expect("ok").analyze().expect("fits");
        assert!(whole.kernel.is_complete() && !whole.kernel.is_truncated_beyond_level(), "{growth:?}");
        assert_eq!(whole.kernel_stats(), full.kernel_stats());
    }
    // The kernel budget still comes first: under it the graph is over budget, not beyond level.
    let tight = SolverOptions { kernel_budget: Some(100), ..budget(Some(KernelGrowth::DEFAULT)) };
    let over = Solver::new(&p, tight).expect("ok").analyze().expect("fits");
    assert!(!over.kernel.is_complete() && !over.kernel.is_truncated_beyond_level());
    assert_eq!(over.level, full.level);
}
