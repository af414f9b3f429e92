//! Assembly counting: every published puzzle goes together exactly one way and comes apart,
//! and small cases with known counts.

use interlock_assembler::{AssembleOptions, AssemblyProblem, Disassembly, assemble, check_disassembly};
use interlock_model::read_puzzle;
use interlock_testkit::expected_rows;

#[test]
fn every_published_puzzle_has_exactly_one_assembly_and_it_comes_apart() {
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let problem = AssemblyProblem::from_puzzle(&puzzle);
        let found = assemble(&problem, &AssembleOptions::default()).expect("assembles");
        assert!(found.is_unique(), "{}: {} assemblies ({} covers)", row.name(), found.assemblies.len(), found.covers);
        assert_eq!(found.covers % found.symmetries as u64, 0, "{}: covers come in symmetric copies", row.name());
        assert_eq!(
            check_disassembly(
                &problem,
                &found.assemblies[0],
                &interlock_solver::SolverOptions::with_budget(10_000_000)
            ),
            Disassembly::Yes { level: Some(row.level) },
            "{}",
            row.name()
        );
    }
}

fn line(pieces: Vec<Vec<[i32; 3]>>, length: i32) -> AssemblyProblem {
    AssemblyProblem {
        dims: [length as usize, 1, 1],
        required: (0..length).map(|x| [x, 0, 0]).collect(),
        optional: Vec::new(),
        pieces,
    }
}

#[test]
fn small_cases_have_the_counts_worked_out_by_hand() {
    let single = vec![[0, 0, 0]];
    let domino = vec![[0, 0, 0], [1, 0, 0]];
    // Two identical cubes in a 1×2 box: one assembly (they are interchangeable).
    let a = assemble(&line(vec![single.clone(), single.clone()], 2), &AssembleOptions::default()).expect("ok");
    assert_eq!((a.assemblies.len(), a.symmetries), (1, 8));
    // A cube and a domino in 1×3: [c][dd] and [dd][c] are one turn apart.
    let a = assemble(&line(vec![single.clone(), domino.clone()], 3), &AssembleOptions::default()).expect("ok");
    assert_eq!(a.assemblies.len(), 1);
    // Two cubes and a domino in 1×4: the domino at an end or in the middle.
    let problem = line(vec![single.clone(), single.clone(), domino.clone()], 4);
    let a = assemble(&problem, &AssembleOptions::default()).expect("ok");
    assert_eq!(a.assemblies.len(), 2);
    assert!(!a.is_unique());
    // --max stops early and says so.
    let a = assemble(&problem, &AssembleOptions { max: Some(1), ..AssembleOptions::default() }).expect("ok");
    assert_eq!((a.assemblies.len(), a.is_complete()), (1, false));
    // Pieces that do not fill the shape: none.
    let a = assemble(&line(vec![single.clone()], 2), &AssembleOptions::default()).expect("ok");
    assert!(a.assemblies.is_empty() && a.is_complete());
    // An optional cell may stay empty: a domino in 1×3 with the last cell optional fits twice,
    // which the shape's symmetry no longer identifies.
    let p = AssemblyProblem {
        dims: [3, 1, 1],
        required: vec![[1, 0, 0]],
        optional: vec![[0, 0, 0], [2, 0, 0]],
        pieces: vec![domino],
    };
    assert_eq!(
        assemble(&p, &AssembleOptions::default()).expect("ok").assemblies.len(),
        1,
        "the two are mirror images by a turn"
    );
    // Budgets and bad pieces are errors, not panics.
    let e = assemble(&problem, &AssembleOptions { max: None, max_placements: 2, ..AssembleOptions::default() })
        .expect_err("budget");
    assert!(e.to_string().contains("placements"));
    assert!(assemble(&line(vec![vec![], single], 1), &AssembleOptions::default()).is_err());
}
