//! The play-mode move check agrees with the searches: every kernel-graph edge is a legal move
//! that lands on the edge's other end, every legal move from an expanded configuration lands in
//! the graph, and the first removal is reported as one.

use std::collections::HashSet;

use interlock_model::{Direction, read_puzzle};
use interlock_solver::{IllegalMove, MoveOutcome, Solver, SolverOptions};
use interlock_testkit::expected_rows;

/// The pieces whose offsets differ between `a` and `b`, and the move between them.
fn move_between(a: &[[i16; 3]], b: &[[i16; 3]]) -> (Vec<usize>, Direction, u32) {
    let group: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
    let p = group[0];
    let axis = (0..3).find(|&k| a[p][k] != b[p][k]).expect("a move changes an offset");
    let delta = b[p][axis] - a[p][axis];
    (group, Direction::from_index(axis * 2 + usize::from(delta > 0)), delta.unsigned_abs() as u32)
}

#[test]
fn every_kernel_edge_is_a_legal_move_and_legal_moves_stay_in_the_graph() {
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let n = puzzle.num_pieces();
        let mut solver = Solver::new(&puzzle, SolverOptions::default()).expect("solver");
        let kernel = solver.kernel_graph().expect("kernel");
        let g = kernel.graph();
        let nodes: HashSet<Vec<[i16; 3]>> = (0..g.len() as u32).map(|v| g.offsets(v).to_vec()).collect();
        for &[a, b] in g.edges() {
            let (from, to) = (g.offsets(a), g.offsets(b));
            let (group, direction, k) = move_between(from, to);
            let got = solver.try_move(from, &group, direction, k);
            assert_eq!(got, Ok(MoveOutcome::Moved(to.to_vec())), "{}: edge {a}-{b}", row.name());
            // The same move seen from the other side: the complement slides the other way.
            let rest: Vec<usize> = (0..n).filter(|p| !group.contains(p)).collect();
            let other = solver.try_move(from, &rest, direction.opposite(), k);
            assert_eq!(other, got, "{}: complement of edge {a}-{b}", row.name());
        }
        let t = kernel.nearest_target().expect("a target");
        let removal = g.removal(t).expect("removal");
        let group: Vec<usize> = (0..n).filter(|&p| removal.group & 1 << p != 0).collect();
        match solver.try_move(g.offsets(t), &group, removal.direction(), 1) {
            Ok(MoveOutcome::Removed { pieces, directions }) => {
                assert_eq!(pieces, group);
                assert_eq!(directions, removal.directions, "{}", row.name());
            }
            other => panic!("{}: the first removal is not one: {other:?}", row.name()),
        }
        // Single pieces from the first expanded nodes: legal moves land in the graph, one step
        // further is blocked.
        for v in (0..g.len() as u32).filter(|&v| g.is_expanded(v) && g.removal(v).is_none()).take(20) {
            let from = g.offsets(v);
            for p in 0..n - 1 {
                for d in Direction::ALL {
                    let mut k = 1;
                    while let Ok(MoveOutcome::Moved(to)) = solver.try_move(from, &[p], d, k) {
                        assert!(nodes.contains(&to), "{}: a legal move left the kernel graph", row.name());
                        k += 1;
                    }
                    if k > 1 {
                        let e = solver.try_move(from, &[p], d, k);
                        assert_eq!(e, Err(IllegalMove::Blocked { free: (k - 1) as u16, direction: d }));
                    }
                }
            }
        }
    }
}

#[test]
fn bad_move_requests_get_reasons() {
    let row = &expected_rows()[0];
    let puzzle = read_puzzle(&row.path()).expect("reads");
    let n = puzzle.num_pieces();
    let mut solver = Solver::new(&puzzle, SolverOptions::default()).expect("solver");
    let home = vec![[0i16; 3]; n];
    assert!(matches!(solver.try_move(&home[1..], &[0], Direction::ALL[0], 1), Err(IllegalMove::WrongLength { .. })));
    assert_eq!(solver.try_move(&home, &[], Direction::ALL[0], 1), Err(IllegalMove::BadGroup));
    let all: Vec<usize> = (0..n).collect();
    assert_eq!(solver.try_move(&home, &all, Direction::ALL[0], 1), Err(IllegalMove::BadGroup));
    assert_eq!(solver.try_move(&home, &[n], Direction::ALL[0], 1), Err(IllegalMove::NoSuchPiece(n, n)));
    // The largest index is named as it is, not wrapped around to piece 0.
    let far = solver.try_move(&home, &[usize::MAX], Direction::ALL[0], 1).expect_err("no such piece");
    assert_eq!(far.to_string(), format!("there is no piece 18446744073709551616 (pieces are numbered from 1 to {n})"));
    assert_eq!(solver.try_move(&home, &[0], Direction::ALL[0], 0), Err(IllegalMove::BadDistance));
    assert_eq!(solver.try_move(&home, &[0], Direction::ALL[0], 5000), Err(IllegalMove::BadDistance));
    let mut moved = home.clone();
    moved[n - 1] = [1, 0, 0];
    assert_eq!(solver.try_move(&moved, &[0], Direction::ALL[0], 1), Err(IllegalMove::MovedReference));
    // Piece 1 pushed one cell into its neighbours overlaps someone in a solid puzzle.
    let mut overlapping = home.clone();
    overlapping[0] = [1, 1, 1];
    assert!(matches!(solver.try_move(&overlapping, &[0], Direction::ALL[0], 1), Err(IllegalMove::Overlap(..))));
    // Offsets near the 16-bit limit could overflow.
    let mut far = home.clone();
    far[0] = [32000, 0, 0];
    assert_eq!(solver.try_move(&far, &[0], Direction::ALL[0], 1), Err(IllegalMove::BadDistance));
}
