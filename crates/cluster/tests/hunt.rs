//! The distributed design and Modify runs: the same puzzle on any number of workers (threads of
//! one process here; separate processes in the CLI's tests), a valid puzzle at the target, and
//! the per-process record.

use interlock_cluster::{Hunt, design_local};
use interlock_design::{DesignOptions, LineContext, NoProgress, verify_design};
use interlock_model::{Puzzle, read_puzzle, read_volume};
use interlock_testkit::reference_dir;

fn cube(n: usize) -> Puzzle {
    read_volume(&reference_dir().join(format!("volumes/tbl_2_cubes_compare/Cube_{n}x{n}x{n}_E1.vol"))).expect("cube").0
}

fn options(k: usize, level: usize, seed: u64) -> DesignOptions {
    let mut o = DesignOptions::new(k, level);
    o.seed = seed;
    o.time_limit = Some(std::time::Duration::from_secs(300));
    o
}

fn hunt(cx: impl Fn() -> LineContext, lines: u64, workers: usize) -> Hunt {
    design_local(cx(), lines, workers, &NoProgress).expect("runs")
}

#[test]
fn a_design_gives_the_same_puzzle_on_one_two_and_three_workers() {
    let shape = cube(4);
    let opts = options(3, 7, 7);
    let cx = || LineContext::design(&shape, &opts).expect("a valid request");
    let one = hunt(cx, 4, 1);
    let puzzle = one.outcome.puzzle.clone().expect("a puzzle");
    assert!(one.outcome.reached && one.outcome.level >= 7, "level {}", one.outcome.level);
    assert!(one.record.rounds >= 2, "several rounds, so the exchange between them matters");
    let verified = verify_design(&shape, &puzzle, 3, 1).expect("valid");
    assert_eq!(verified.level, one.outcome.level);
    for workers in [2, 3] {
        let other = hunt(cx, 4, workers);
        assert_eq!(other.outcome.puzzle.as_ref(), Some(&puzzle), "{workers} workers");
        assert_eq!(other.outcome.level, one.outcome.level);
        assert_eq!(other.record.rounds, one.record.rounds);
        assert_eq!(other.outcome.trials, one.outcome.trials, "the same units of work");
        assert_eq!(other.record.per_process.len(), 1);
        assert_eq!(other.record.per_process[0].lines, vec![0, 1, 2, 3]);
    }
}

#[test]
fn a_different_seed_or_line_count_searches_differently_but_validly() {
    let shape = cube(4);
    let a = hunt(|| LineContext::design(&shape, &options(3, 5, 7)).expect("valid"), 4, 2);
    let b = hunt(|| LineContext::design(&shape, &options(3, 5, 8)).expect("valid"), 2, 2);
    for h in [&a, &b] {
        let p = h.outcome.puzzle.as_ref().expect("a puzzle");
        assert!(verify_design(&shape, p, 3, 5).is_ok());
    }
    assert_ne!(a.outcome.puzzle, b.outcome.puzzle);
}

#[test]
fn modify_lines_raise_a_published_puzzle_the_same_way_on_any_workers() {
    let path = reference_dir()
        .join("puzzles/tbl_2_cubes_compare/Cube_4x4x4_E1_GA/Cube_4x4x4_E1_K4_L5/Cube_4x4x4_E1_K4_L5.puz");
    let start = read_puzzle(&path).expect("reference puzzle");
    let level = verify_design(&start, &start, 4, 1).expect("valid").level;
    let opts = options(4, level + 1, 3);
    let cx = || LineContext::modify(&start, &opts).expect("valid start");
    let one = hunt(cx, 3, 1);
    let two = hunt(cx, 3, 2);
    assert!(one.outcome.level > level, "raised from {level} to {}", one.outcome.level);
    assert_eq!(one.outcome.puzzle, two.outcome.puzzle);
    assert_eq!(one.outcome.history.first().map(|h| h.1), Some(level), "the start is the first best");
    let p = one.outcome.puzzle.expect("a puzzle");
    assert_eq!(verify_design(&start, &p, 4, level + 1).map(|v| v.level).ok(), Some(one.outcome.level));
}

#[test]
fn a_time_limit_ends_a_hunt_with_a_valid_best_and_bad_line_counts_are_refused() {
    let shape = cube(5);
    let mut opts = options(4, interlock_design::HUNT, 1);
    opts.time_limit = Some(std::time::Duration::from_secs(3));
    let start = std::time::Instant::now();
    let h = hunt(|| LineContext::design(&shape, &opts).expect("valid"), 4, 2);
    assert!(start.elapsed().as_secs_f64() < 30.0, "ended after its time limit, within a unit");
    assert!(!h.outcome.reached);
    if let Some(p) = &h.outcome.puzzle {
        assert_eq!(verify_design(&shape, p, 4, 1).map(|v| v.level).ok(), Some(h.outcome.level));
    }
    let e = design_local(LineContext::design(&shape, &opts).expect("valid"), 0, 1, &NoProgress);
    assert!(matches!(e, Err(interlock_cluster::ClusterError::BadSpec { .. })), "{e:?}");
}
