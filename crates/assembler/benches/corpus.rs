//! Assembly on a corpus built here (`interlock_testkit`, no other project's files): the small
//! problems of every BurrTools category (`tests/brute.rs`: variable cells, ranges, identical
//! pieces, separate shapes of one solid, mirror pairs and the mirror rule with ranges), each
//! with the count of a brute force written apart from the assembler; the twelve pentominoes in
//! boxes with their classic counts; boxes of
//! identical unit cubes and dominoes (where ordering the copies used to cost n!), random
//! six-piece burrs with and without holes (every assembly checked for its level with the
//! search to the first removal), a caged cube, slider locks of level 97 to 187, a chained lock of level 107, and the 52
//! published puzzles.
//!
//! `cargo bench -p interlock-assembler --bench corpus` prints the README's table: per case the
//! placements and how many of them pruning dropped before the search, the seconds to count
//! (best of three, one run when over a second; and without pruning), the covers visited, the
//! distinct assemblies, the count they must be (brute force or classic; a mismatch panics), and
//! the seconds to check them all.

#[path = "../tests/brute.rs"]
#[allow(dead_code)]
mod brute;

use std::time::Instant;

use interlock_assembler::{AssembleOptions, AssemblyProblem, Disassembly, assemble, check_disassembly};
use interlock_model::read_puzzle;
use interlock_solver::SolverOptions;
use interlock_testkit::{ChainedLock, PlateMaze, box_cells, expected_rows, six_piece_burr, slider_lock, soma_pieces};

fn filled_with(dims: [usize; 3], piece: &[[i32; 3]]) -> AssemblyProblem {
    let cells = box_cells(dims);
    let n = cells.len() / piece.len();
    AssemblyProblem { dims, required: cells, pieces: vec![piece.to_vec(); n], ..AssemblyProblem::default() }
}

/// A 4³ cage with a 2³ hollow holding four dominoes, and a 4×4 lid on top; with `grouped` the
/// cage and its dominoes form one BurrTools group (they may stay together), so the lid lifts
/// off; without it nothing comes apart.
fn caged_dominoes(grouped: bool) -> AssemblyProblem {
    let inner = |c: &[i32; 3]| c.iter().all(|&v| (1..=2).contains(&v));
    let cage: Vec<[i32; 3]> = box_cells([4, 4, 4]).into_iter().filter(|c| !inner(c)).collect();
    let lid: Vec<[i32; 3]> = box_cells([4, 4, 1]).into_iter().map(|[x, y, _]| [x, y, 4]).collect();
    let domino = vec![[0, 0, 0], [1, 0, 0]];
    let mut pieces = vec![cage, lid];
    pieces.extend(std::iter::repeat_n(domino, 4));
    let groups = if grouped { vec![1, 0, 1, 1, 1, 1] } else { Vec::new() };
    AssemblyProblem { dims: [4, 4, 5], required: box_cells([4, 4, 5]), pieces, groups, ..AssemblyProblem::default() }
}

fn best<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..3 {
        let start = Instant::now();
        out = Some(f());
        best = best.min(start.elapsed().as_secs_f64());
        if best > 1.0 {
            break;
        }
    }
    (best, out.expect("a run"))
}

fn main() {
    let cube = [[0, 0, 0]];
    let domino = [[0, 0, 0], [1, 0, 0]];
    // (name, problems, the total count they must give when known).
    let mut cases: Vec<(String, Vec<AssemblyProblem>, Option<usize>)> = brute::categories()
        .into_iter()
        .map(|(name, case)| (name.to_string(), vec![case.problem()], Some(case.count())))
        .collect();
    for (dims, count) in [([3, 20, 1], 2), ([2, 3, 10], 12), ([2, 5, 6], 264), ([6, 10, 1], 2339), ([3, 4, 5], 3940)] {
        let problem = AssemblyProblem {
            dims,
            required: box_cells(dims),
            pieces: interlock_testkit::pentomino_pieces(),
            ..AssemblyProblem::default()
        };
        let [x, y, z] = dims;
        cases.push((format!("12 pentominoes, {x}×{y}×{z}"), vec![problem], Some(count)));
    }
    for (name, problem, count) in [
        ("10 unit cubes, 2×5×1", filled_with([2, 5, 1], &cube), Some(1)),
        ("27 unit cubes, 3×3×3", filled_with([3, 3, 3], &cube), Some(1)),
        ("64 unit cubes, 4×4×4", filled_with([4, 4, 4], &cube), Some(1)),
        ("8 dominoes, 2×2×4", filled_with([2, 2, 4], &domino), None),
        ("12 dominoes, 2×3×4", filled_with([2, 3, 4], &domino), None),
        ("18 dominoes, 3×3×4", filled_with([3, 3, 4], &domino), None),
    ] {
        cases.push((name.into(), vec![problem], count));
    }
    let burrs = |holes: usize| -> Vec<AssemblyProblem> {
        (0..200).filter_map(|s| six_piece_burr(s, holes)).take(20).map(|p| AssemblyProblem::from_puzzle(&p)).collect()
    };
    let soma = AssemblyProblem {
        dims: [3, 3, 3],
        required: box_cells([3, 3, 3]),
        pieces: soma_pieces(),
        ..AssemblyProblem::default()
    };
    cases.push(("Soma cube (7 pieces, 3×3×3)".into(), vec![soma], Some(240)));
    cases.push(("20 six-piece burrs".into(), burrs(0), None));
    cases.push(("20 holey six-piece burrs (4 holes)".into(), burrs(4), None));
    cases.push(("cage of 4 dominoes and a lid, no groups".into(), vec![caged_dominoes(false)], None));
    cases.push(("cage of 4 dominoes and a lid, grouped".into(), vec![caged_dominoes(true)], None));
    cases.push((
        "slider locks (square wave 6 × 9, random mazes 12 × 12 and 30 × 30)".into(),
        [PlateMaze::square_wave(6, 9), PlateMaze::random(2, 12, 12), PlateMaze::random(7, 30, 30)]
            .iter()
            .map(|m| AssemblyProblem::from_puzzle(&slider_lock(m)))
            .collect(),
        Some(3),
    ));
    let chained = ChainedLock::new(PlateMaze::square_wave(6, 9), PlateMaze::staircase(6, 10)).expect("fits");
    cases.push((
        "chained lock (4 pieces, level 107)".into(),
        vec![AssemblyProblem::from_puzzle(&chained.puzzle())],
        Some(1),
    ));
    cases.push((
        "52 published puzzles".into(),
        expected_rows().iter().map(|r| AssemblyProblem::from_puzzle(&read_puzzle(&r.path()).expect("reads"))).collect(),
        Some(52),
    ));
    println!(
        "| case | problems | placements | pruned | count s | without pruning s | covers | assemblies | must be | check s | come apart | levels |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for (name, problems, must_be) in cases {
        let count = |options: &AssembleOptions| {
            problems.iter().map(|p| assemble(p, options).expect("fits")).collect::<Vec<_>>()
        };
        let (count_s, found) = best(|| count(&AssembleOptions::default()));
        let (unpruned_s, _) = best(|| count(&AssembleOptions { prune: false, ..AssembleOptions::default() }));
        let placements: usize = found.iter().map(|f| f.placements).sum();
        let pruned: usize = found.iter().map(|f| f.pruned).sum();
        let solver = SolverOptions::with_budget(1_000_000);
        let (check_s, checks) = best(|| {
            problems
                .iter()
                .zip(&found)
                .flat_map(|(p, f)| f.assemblies.iter().map(|a| check_disassembly(p, a, &solver)).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        });
        let covers: u64 = found.iter().map(|f| f.covers).sum();
        let assemblies: usize = found.iter().map(|f| f.assemblies.len()).sum();
        let levels: Vec<usize> = checks
            .iter()
            .filter_map(|c| match c {
                Disassembly::Yes { level } => *level,
                _ => None,
            })
            .collect();
        let apart = levels.len();
        if let Some(want) = must_be {
            assert_eq!(assemblies, want, "{name}: the count it must be");
        }
        let must_be = must_be.map_or("–".to_string(), |n| n.to_string());
        let shown = match (levels.iter().min(), levels.iter().max()) {
            (Some(lo), Some(hi)) => format!("{lo}–{hi}"),
            _ => "-".into(),
        };
        println!(
            "| {name} | {} | {placements} | {pruned} | {count_s:.4} | {unpruned_s:.4} | {covers} | {assemblies} | {must_be} | {check_s:.4} | {apart} | {shown} |",
            problems.len()
        );
    }
}
