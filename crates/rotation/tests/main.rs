//! Rotation moves on cases built to know the answer (docs/notes/rotation.md §4), and against the
//! solver on the published puzzles.

use interlock_model::{Axis, Dims, Direction, Puzzle, read_puzzle};
use interlock_rotation::{RotationOptions, Step, Turn, level_with_rotations};
use interlock_solver::{Solver, SolverOptions};

/// A 7×7×3 lock of two pieces: a key (piece 1) lying in a room of the middle layer, the frame
/// (piece 2, pinned) everywhere else, with a slot through the top layer. The key leaves only
/// upward, through the slot, so only in the slot's shape.
fn keyhole(key: &[(i32, i32)], room: &[(i32, i32)], slot: &[(i32, i32)]) -> Puzzle {
    lock(7, key, room, slot)
}

/// [`keyhole`] in an `n × n × 3` frame.
fn lock(n: usize, key: &[(i32, i32)], room: &[(i32, i32)], slot: &[(i32, i32)]) -> Puzzle {
    let (w, h) = (n, n);
    let mut labels = vec![2u8; w * h * 3];
    let at = |x: i32, y: i32, z: usize| x as usize + w * (y as usize + h * z);
    for &(x, y) in room {
        labels[at(x, y, 1)] = 0;
    }
    for &(x, y) in key {
        labels[at(x, y, 1)] = 1;
    }
    for &(x, y) in slot {
        labels[at(x, y, 2)] = 0;
    }
    Puzzle::new(Dims::new(w, h, 3), [1.0; 3], labels).expect("a valid lock")
}

/// The cells a quarter turn about the centre line of (3, 3) can reach, but for the cell beside
/// the axis voxel on the +x side: the 3×3 block around it and the cells two away along ±y and
/// −x (a cell's far corner is 1.58 from the axis, past the block).
fn swing_room(beside: bool) -> Vec<(i32, i32)> {
    let mut room: Vec<(i32, i32)> = (2..5).flat_map(|x| (2..5).map(move |y| (x, y))).collect();
    room.retain(|&c| beside || c != (4, 3));
    room.extend([(3, 1), (3, 5), (1, 3)]);
    room
}

/// The L key of three cells around (3, 3); its slot is the L turned +90° about the line through
/// the centre of (3, 3). `beside`: whether the room also holds (4, 3), the cell beside the axis
/// voxel that no cell of the key passes through.
fn l_lock(beside: bool) -> Puzzle {
    keyhole(&[(2, 3), (3, 3), (3, 4)], &swing_room(beside), &[(3, 2), (3, 3), (2, 3)])
}

fn with(gap: f64, bevel: f64) -> RotationOptions {
    RotationOptions { gap, bevel, ..RotationOptions::default() }
}

fn slides_only() -> RotationOptions {
    RotationOptions { turns: false, ..RotationOptions::default() }
}

fn level(p: &Puzzle, o: &RotationOptions) -> Option<usize> {
    level_with_rotations(p, o).expect("fits the budget").level
}

#[test]
fn a_key_turned_in_its_room_leaves_through_the_slot() {
    let lock = l_lock(true);
    // No slide takes the key out: in no position of its room does it match the slot.
    assert_eq!(level(&lock, &slides_only()), None);
    let solver = Solver::new(&lock, SolverOptions::default()).expect("solvable").analyze().expect("small");
    assert_eq!(solver.level, None, "the solver agrees");
    // One turn, then out upwards.
    let r = level_with_rotations(&lock, &RotationOptions::default()).expect("small");
    assert_eq!(r.level, Some(2));
    let turn = Turn::new(Axis::Z, true, [7, 7]).expect("through the centre of (3, 3)");
    assert_eq!(
        r.plan,
        vec![Step::Turn { group: vec![0], turn }, Step::Remove { group: vec![0], direction: Direction::from_index(5) }]
    );
    assert_eq!(turn.describe(), "+90° about z through (3.5, 3.5)");
}

#[test]
fn a_key_hinged_about_its_own_edge_lands_in_the_slot() {
    // The L key (3, 4), (4, 4), (4, 5) in a 9×9×3 frame, its room every cell within 2.3 of the
    // corner line (5, 4) (its farthest corner is √5 = 2.24 away); the slot is where +90° about
    // that line puts it: (4, 2), (4, 3), (3, 3), another orientation of the L than any slide
    // gives. So no slide takes it out, and the hinge then the removal do.
    let key = [(3, 4), (4, 4), (4, 5)];
    let hinge = Turn::new(Axis::Z, true, [10, 8]).expect("a corner line");
    let slot: Vec<(i32, i32)> = key
        .iter()
        .map(|&(x, y)| {
            let c = hinge.cell([x, y, 1]);
            (c[0], c[1])
        })
        .collect();
    assert_eq!(slot, vec![(4, 2), (4, 3), (3, 3)]);
    let near = |x: i32, y: i32| {
        let d = |lo: i32, p: f64| (f64::from(lo) - p).max(0.0).max(p - f64::from(lo + 1));
        d(x, 5.0).hypot(d(y, 4.0)) < 2.3
    };
    let room: Vec<(i32, i32)> = (1..8).flat_map(|x| (1..8).map(move |y| (x, y))).filter(|&(x, y)| near(x, y)).collect();
    let puzzle = lock(9, &key, &room, &slot);
    assert_eq!(level(&puzzle, &slides_only()), None);
    let r = level_with_rotations(&puzzle, &RotationOptions::default()).expect("small");
    assert_eq!(r.level, Some(2));
    assert_eq!(r.plan[0], Step::Turn { group: vec![0], turn: hinge }, "about the edge line, not a spin");
    assert_eq!(hinge.describe(), "+90° about z through (5, 4)");
}

#[test]
fn a_neighbour_beside_the_axis_voxel_blocks_the_turn() {
    // The frame at (4, 3): no voxel of the key passes through it, but the corner of the square
    // axis voxel swings out to 0.48·√2 = 0.68 from the axis, past the neighbour's face at 0.52.
    let lock = l_lock(false);
    assert_eq!(level(&lock, &with(0.02, 0.0)), None);
    // (0.5 − g)·√2 < 0.5 + g once g > 0.0858: a gap of 0.1 lets the turn through ...
    assert_eq!(level(&lock, &with(0.1, 0.0)), Some(2));
    assert_eq!(level(&lock, &with(0.08, 0.0)), None, "... 0.08 does not");
    // ... and so does a bevel of the corner's edge: at gap 0.04 its farthest point is at
    // √(0.46² + 0.21²) = 0.506 < 0.54 with 0.25, at 0.46·√2 = 0.65 without.
    assert_eq!(level(&lock, &with(0.04, 0.0)), None);
    assert_eq!(level(&lock, &with(0.04, 0.25)), Some(2));
}

#[test]
fn a_turn_blocked_only_midway_is_blocked() {
    // A bar of three turned about its middle: free at 0° and at 90° (the cross of cells up to
    // two away holds both), but at 45° its ends reach 1.58 from the axis, into the diagonal cells.
    let bar = [(2, 3), (3, 3), (4, 3)];
    let slot = [(3, 2), (3, 3), (3, 4)];
    let cross: Vec<(i32, i32)> = (1..6).flat_map(|i| [(i, 3), (3, i)]).collect();
    let mut swing = swing_room(true);
    swing.push((5, 3));
    assert_eq!(level(&keyhole(&bar, &cross, &slot), &RotationOptions::default()), None);
    assert_eq!(level(&keyhole(&bar, &swing, &slot), &RotationOptions::default()), Some(2));
    assert_eq!(level(&keyhole(&bar, &swing, &slot), &slides_only()), None);
}

/// `puzzle` with its grid mapped by `f` (cells to cells, into a box of `dims`).
fn mapped(puzzle: &Puzzle, dims: [usize; 3], f: &dyn Fn([i32; 3]) -> [i32; 3]) -> Puzzle {
    let d = puzzle.dims();
    let mut labels = vec![0u8; dims[0] * dims[1] * dims[2]];
    for i in 0..d.cells() {
        let c = f(d.cell(i));
        labels[c[0] as usize + dims[0] * (c[1] as usize + dims[1] * c[2] as usize)] = puzzle.labels()[i];
    }
    Puzzle::new(Dims::new(dims[0], dims[1], dims[2]), puzzle.voxel_size(), labels).expect("same puzzle")
}

/// The 24 rotations and their mirror images of `puzzle`, each moved back into a box.
fn symmetric_copies(puzzle: &Puzzle) -> Vec<Puzzle> {
    let d = puzzle.dims().as_array().map(|x| x as i32);
    let mut out = Vec::new();
    for t in 0..24 {
        for mirror in [false, true] {
            let f = |c: [i32; 3]| {
                let c = if mirror { [-c[0], c[1], c[2]] } else { c };
                interlock_model::rotate(t, c)
            };
            let corners: Vec<[i32; 3]> = (0..8)
                .map(|k| f([(k & 1) * (d[0] - 1), ((k >> 1) & 1) * (d[1] - 1), ((k >> 2) & 1) * (d[2] - 1)]))
                .collect();
            let lo = [0, 1, 2].map(|a| corners.iter().map(|c| c[a]).min().expect("corners"));
            let hi = [0, 1, 2].map(|a| corners.iter().map(|c| c[a]).max().expect("corners"));
            let dims = [0, 1, 2].map(|a| (hi[a] - lo[a] + 1) as usize);
            out.push(mapped(puzzle, dims, &|c| {
                let m = f(c);
                [0, 1, 2].map(|a| m[a] - lo[a])
            }));
        }
    }
    out
}

#[test]
fn rotated_and_mirrored_locks_give_the_same_answers() {
    for (lock, o, want) in [
        (l_lock(true), with(0.02, 0.0), Some(2)),
        (l_lock(false), with(0.02, 0.0), None),
        (l_lock(false), with(0.04, 0.25), Some(2)),
    ] {
        for (i, copy) in symmetric_copies(&lock).iter().enumerate() {
            assert_eq!(level(copy, &o), want, "copy {i} (rotation {}, mirrored {})", i / 2, i % 2 == 1);
        }
    }
}

#[test]
fn slides_alone_give_the_solvers_level_and_turns_never_raise_it_on_the_published_puzzles() {
    let rows = interlock_testkit::expected_rows();
    assert_eq!(rows.len(), 52);
    let mut lines = Vec::new();
    for row in &rows {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let slides = level(&puzzle, &slides_only());
        assert_eq!(slides, Some(row.level), "{}: slides only", row.name());
        let turns = level(&puzzle, &RotationOptions::default()).expect("something comes out");
        assert!(turns <= row.level, "{}: {turns} with turns, {} without", row.name(), row.level);
        lines.push(format!("{} {} -> {turns}", row.name(), row.level));
    }
    eprintln!("{}", lines.join("\n"));
}

/// Whether some of a dense set of points of the parts of `moving` (boxes: no bevel), turned at
/// `steps` angles evenly over the quarter turn, lies inside a box of `still` by more than
/// `margin`: an independent check of the sweep by sampling (it can miss thin overlaps; it can
/// never invent one).
fn sampled_collision(
    turn: &Turn,
    moving: &[[i32; 3]],
    still: &[[i32; 3]],
    gap: f64,
    steps: usize,
    margin: f64,
) -> bool {
    use interlock_rotation::{Frame, printed_parts};
    let m = printed_parts(moving, gap, 0.0);
    let s = printed_parts(still, gap, 0.0);
    let frame = Frame::of(turn);
    let n = 7;
    for k in 0..=steps {
        let theta = frame.sense * std::f64::consts::FRAC_PI_2 * k as f64 / steps as f64;
        for part in &m {
            for i in 0..n * n * n {
                let f = [i % n, (i / n) % n, i / (n * n)].map(|x| x as f64 / (n - 1) as f64);
                let p = [0, 1, 2].map(|a| part.lo[a] + f[a] * (part.hi[a] - part.lo[a]));
                let q = frame.turn(p, theta);
                if s.iter().any(|b| (0..3).all(|a| q[a] > b.lo[a] + margin && q[a] < b.hi[a] - margin)) {
                    return true;
                }
            }
        }
    }
    false
}

#[test]
fn sampling_agrees_with_the_sweep_on_the_locks_and_on_every_turn_of_the_published_plans() {
    // The blocked turn of the L lock collides in the samples; the free one does not.
    let turn = Turn::new(Axis::Z, true, [7, 7]).expect("admissible");
    for (beside, blocked) in [(false, true), (true, false)] {
        let lock = l_lock(beside);
        let (key, frame) = (lock.piece_cells(0), lock.piece_cells(1));
        assert_eq!(sampled_collision(&turn, &key, &frame, 0.02, 720, 1e-6), blocked, "beside {beside}");
    }
    // Every turn in the plans with turns of the published puzzles, replayed.
    let mut turns = 0;
    for row in interlock_testkit::expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let r = level_with_rotations(&puzzle, &RotationOptions::default()).expect("fits");
        let mut cells: Vec<Vec<[i32; 3]>> = (0..puzzle.num_pieces()).map(|p| puzzle.piece_cells(p)).collect();
        for step in &r.plan {
            match step {
                Step::Slide { group, direction, distance } => {
                    let u = direction.unit();
                    for &i in group {
                        for c in &mut cells[i] {
                            *c = [0, 1, 2].map(|a| c[a] + u[a] * *distance as i32);
                        }
                    }
                }
                Step::Turn { group, turn } => {
                    turns += 1;
                    let moving: Vec<[i32; 3]> = group.iter().flat_map(|&i| cells[i].clone()).collect();
                    let still: Vec<[i32; 3]> =
                        (0..cells.len()).filter(|i| !group.contains(i)).flat_map(|i| cells[i].clone()).collect();
                    assert!(!sampled_collision(turn, &moving, &still, 0.02, 360, 1e-6), "{}: {turn:?}", row.name());
                    for &i in group {
                        for c in &mut cells[i] {
                            *c = turn.cell(*c);
                        }
                    }
                }
                Step::Remove { .. } => {}
            }
        }
    }
    assert!(turns > 0, "some published plan turns (the Shelf's does)");
}

#[test]
fn the_budget_and_the_deadline_stop_the_search_with_a_count() {
    let row =
        interlock_testkit::expected_rows().into_iter().find(|r| r.name().starts_with("Shelf")).expect("the Shelf");
    let shelf = read_puzzle(&row.path()).expect("reads");
    let tight = RotationOptions { max_configs: 10, ..RotationOptions::default() };
    assert!(matches!(
        level_with_rotations(&shelf, &tight),
        Err(interlock_rotation::RotationError::TooLarge { configurations: 10, budget: 10 })
    ));
    let past = RotationOptions { deadline: Some(std::time::Instant::now()), ..RotationOptions::default() };
    assert!(matches!(level_with_rotations(&shelf, &past), Err(interlock_rotation::RotationError::Stopped { .. })));
    let bad = RotationOptions { gap: 0.3, bevel: 0.2, ..RotationOptions::default() };
    assert!(matches!(level_with_rotations(&shelf, &bad), Err(interlock_rotation::RotationError::BadPrint(_))));
}
