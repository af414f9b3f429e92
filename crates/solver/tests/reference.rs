//! Every row of `expected.tsv`: level, kernel and complete graph sizes, holes.

use interlock_model::read_puzzle;
use interlock_solver::{Completion, Solver, SolverOptions};
use interlock_testkit::{ReplayStep, expected_rows, replay_plan};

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
        let steps: Vec<ReplayStep> = d
            .plan
            .steps
            .iter()
            .map(|s| ReplayStep { pieces: s.pieces.clone(), direction: s.direction.unit(), distance: s.distance })
            .collect();
        if let Err(e) = replay_plan(&puzzle, &steps) {
            mismatches.push(format!("{}: plan does not replay: {e:?}", row.name()));
        }
    }
    assert!(mismatches.is_empty(), "{} of {} puzzles differ:\n{}", mismatches.len(), rows.len(), mismatches.join("\n"));
}
