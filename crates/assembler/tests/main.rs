//! Assembly counting: every published puzzle goes together exactly one way and comes apart,
//! and small cases with known counts.

use interlock_assembler::{AssembleOptions, AssemblyProblem, Disassembly, assemble, check_disassembly};
use interlock_model::read_puzzle;
use interlock_testkit::expected_rows;

mod brute;
mod mirrors;

#[test]
fn every_published_puzzle_has_exactly_one_assembly_and_it_comes_apart() {
    for row in expected_rows() {
        let puzzle = read_puzzle(&row.path()).expect("reads");
        let problem = AssemblyProblem::from_puzzle(&puzzle);
        let found = assemble(&problem, &AssembleOptions::default()).expect("assembles");
        assert!(found.is_unique(), "{}: {} assemblies ({} covers)", row.name(), found.assemblies.len(), found.covers);
        let every = AssembleOptions { break_symmetry: false, ..AssembleOptions::default() };
        let all = assemble(&problem, &every).expect("assembles");
        assert_eq!(all.assemblies.len(), 1, "{}", row.name());
        assert_eq!(all.covers % all.symmetries as u64, 0, "{}: covers come in symmetric copies", row.name());
        // Breaking the symmetry at the root visits one cover per rotation class (the anchor piece
        // has no symmetry of its own in these puzzles, or a few).
        assert!(
            found.covers * all.symmetries as u64 <= all.covers * 4,
            "{}: {} of {}",
            row.name(),
            found.covers,
            all.covers
        );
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
        skippable: Vec::new(),
        groups: Vec::new(),
        colours: None,
        shape_entries: Vec::new(),
        max_holes: None,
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
        skippable: Vec::new(),
        groups: Vec::new(),
        colours: None,
        shape_entries: Vec::new(),
        max_holes: None,
    };
    assert_eq!(
        assemble(&p, &AssembleOptions::default()).expect("ok").assemblies.len(),
        1,
        "the two are mirror images by a turn"
    );
    // maxHoles: a cube and a domino in 1×4 with two optional end cells leave one hole; at
    // most none, nothing fits.
    let holed = AssemblyProblem {
        dims: [4, 1, 1],
        required: vec![[1, 0, 0], [2, 0, 0]],
        optional: vec![[0, 0, 0], [3, 0, 0]],
        pieces: vec![vec![[0, 0, 0]], vec![[0, 0, 0], [1, 0, 0]]],
        ..AssemblyProblem::default()
    };
    assert_eq!(assemble(&holed, &AssembleOptions::default()).expect("ok").assemblies.len(), 2);
    let none = AssemblyProblem { max_holes: Some(0), ..holed.clone() };
    assert_eq!(assemble(&none, &AssembleOptions::default()).expect("ok").assemblies.len(), 0);
    let one = AssemblyProblem { max_holes: Some(1), ..holed };
    assert_eq!(assemble(&one, &AssembleOptions::default()).expect("ok").assemblies.len(), 2);
    // Budgets and bad pieces are errors, not panics.
    let e = assemble(&problem, &AssembleOptions { max: None, max_placements: 2, ..AssembleOptions::default() })
        .expect_err("budget");
    assert!(e.to_string().contains("placements"));
    assert!(assemble(&line(vec![vec![], single], 1), &AssembleOptions::default()).is_err());
}

/// Identical pieces are counted, not ordered: ten unit cubes fill a 2×5 box one way, found as
/// one cover instead of 10! orderings of it; and a range of copies is searched as a range.
#[test]
fn identical_copies_and_ranges_are_counted_during_the_search() {
    let cube = vec![[0, 0, 0]];
    let domino = vec![[0, 0, 0], [1, 0, 0]];
    let box_of = interlock_testkit::box_cells;
    let ten = AssemblyProblem {
        dims: [2, 5, 1],
        required: box_of([2, 5, 1]),
        pieces: vec![cube.clone(); 10],
        ..AssemblyProblem::default()
    };
    let a = assemble(&ten, &AssembleOptions::default()).expect("ok");
    assert_eq!((a.assemblies.len(), a.covers), (1, 1));
    let solved = check_disassembly(&ten, &a.assemblies[0], &interlock_solver::SolverOptions::default());
    assert_eq!(solved, Disassembly::Yes { level: Some(1) });
    // 27 unit cubes in a 3×3×3 box: still one cover.
    let cubes = AssemblyProblem {
        dims: [3, 3, 3],
        required: box_of([3, 3, 3]),
        pieces: vec![cube.clone(); 27],
        ..AssemblyProblem::default()
    };
    assert_eq!(assemble(&cubes, &AssembleOptions::default()).expect("ok").covers, 1);
    // Identical dominoes laid out differently are different assemblies: the nine tilings of a
    // 2×2×2 box are two up to rotation (all parallel, or two crossed slabs); the three of a
    // 2×3 rectangle are two (three across, or one across and two along).
    let dominoes = |dims: [usize; 3], n: usize| AssemblyProblem {
        dims,
        required: box_of(dims),
        pieces: vec![domino.clone(); n],
        ..AssemblyProblem::default()
    };
    let every = AssembleOptions { break_symmetry: false, ..AssembleOptions::default() };
    let cube_tilings = assemble(&dominoes([2, 2, 2], 4), &every).expect("ok");
    assert_eq!((cube_tilings.assemblies.len(), cube_tilings.covers), (2, 9));
    // With the symmetry broken at a corner (three rotations fix it), a third of the covers.
    let broken = assemble(&dominoes([2, 2, 2], 4), &AssembleOptions::default()).expect("ok");
    assert_eq!((broken.assemblies.len(), broken.covers), (2, 3));
    assert_eq!(assemble(&dominoes([2, 3, 1], 3), &AssembleOptions::default()).expect("ok").assemblies.len(), 2);
    // Up to four cubes and two dominoes in a 1×4 line: dd·dd, c·c·dd (domino at an end),
    // c·dd·c, c·c·c·c; a range's spare copies stay out.
    let mut ranged = line(vec![cube.clone(), cube.clone(), cube.clone(), cube.clone(), domino.clone(), domino], 4);
    ranged.skippable = vec![true; 6];
    let a = assemble(&ranged, &AssembleOptions::default()).expect("ok");
    assert_eq!(a.assemblies.len(), 4);
    for assembly in &a.assemblies {
        let solved = check_disassembly(&ranged, assembly, &interlock_solver::SolverOptions::default());
        assert!(matches!(solved, Disassembly::Yes { .. }), "{assembly:?}: {solved:?}");
    }
    // At least three cubes: only c·c·c·c is left.
    ranged.skippable = vec![false, false, false, true, true, true];
    assert_eq!(assemble(&ranged, &AssembleOptions::default()).expect("ok").assemblies.len(), 1);
}

/// On small random problems (a few shapes, some repeated, some with spare copies, in small
/// boxes) the counted search finds exactly the assemblies a plain recursive fill finds.
#[test]
fn the_counted_search_agrees_with_a_plain_fill_on_random_problems() {
    use interlock_model::rotate;
    use std::collections::BTreeSet;
    let shapes: Vec<Vec<[i32; 3]>> = vec![
        vec![[0, 0, 0]],
        vec![[0, 0, 0], [1, 0, 0]],
        vec![[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        vec![[0, 0, 0], [1, 0, 0], [2, 0, 0]],
        vec![[0, 0, 0], [1, 0, 0], [1, 1, 0], [2, 1, 0]],
    ];
    // Every placement of `cells` inside a box, as cell indices.
    let placements = |cells: &[[i32; 3]], dims: [i32; 3]| -> BTreeSet<Vec<usize>> {
        let mut out = BTreeSet::new();
        for t in 0..24 {
            let r: Vec<[i32; 3]> = cells.iter().map(|&c| rotate(t, c)).collect();
            let lo = [0, 1, 2].map(|a| r.iter().map(|c| c[a]).min().unwrap_or(0));
            for z in 0..dims[2] {
                for y in 0..dims[1] {
                    for x in 0..dims[0] {
                        let moved: Option<Vec<usize>> = r
                            .iter()
                            .map(|c| {
                                let q = [c[0] - lo[0] + x, c[1] - lo[1] + y, c[2] - lo[2] + z];
                                (0..3)
                                    .all(|a| q[a] < dims[a])
                                    .then(|| (q[0] + dims[0] * (q[1] + dims[1] * q[2])) as usize)
                            })
                            .collect();
                        if let Some(mut m) = moved {
                            m.sort_unstable();
                            out.insert(m);
                        }
                    }
                }
            }
        }
        out
    };
    let mut state = 12345u64;
    let mut next = |n: u64| {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) % n) as usize
    };
    let (mut total, mut solvable, mut pruned) = (0, 0, 0);
    for case in 0..80 {
        let dims = [2 + next(2) as i32, 2 + next(2) as i32, 1 + next(2) as i32];
        let cells = (dims[0] * dims[1] * dims[2]) as usize;
        // Pieces: (shape, fewest, most).
        let kinds: Vec<(usize, usize, usize)> = (0..1 + next(3))
            .map(|_| {
                let most = 1 + next(3);
                (next(shapes.len() as u64), next(most as u64 + 1), most)
            })
            .collect();
        let mut pieces = Vec::new();
        let mut skippable = Vec::new();
        for &(s, fewest, most) in &kinds {
            for i in 0..most {
                pieces.push(shapes[s].clone());
                skippable.push(i >= fewest);
            }
        }
        let problem = AssemblyProblem {
            dims: dims.map(|d| d as usize),
            required: (0..cells as i32)
                .map(|i| [i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1])])
                .collect(),
            pieces: pieces.clone(),
            skippable: skippable.clone(),
            ..AssemblyProblem::default()
        };
        let every = AssembleOptions { break_symmetry: false, ..AssembleOptions::default() };
        let found = assemble(&problem, &every).expect("ok");
        let broken = assemble(&problem, &AssembleOptions::default()).expect("ok");
        assert_eq!(broken.assemblies.len(), found.assemblies.len(), "case {case}: symmetry breaking finds the same");
        // Pruning drops only placements in no cover: the same covers, the same assemblies.
        let unpruned = assemble(&problem, &AssembleOptions { prune: false, ..every }).expect("ok");
        assert_eq!((unpruned.covers, unpruned.pruned), (found.covers, 0), "case {case}: pruning keeps every cover");
        let sorted = |a: &interlock_assembler::Assemblies| {
            let mut v: Vec<Vec<u8>> = a.assemblies.iter().map(|x| x.labels.clone()).collect();
            v.sort();
            v
        };
        assert_eq!(sorted(&unpruned), sorted(&found), "case {case}");
        pruned += found.pruned;
        // The plain fill: the first empty cell gets every placement of every unused piece;
        // covers are compared as sets of (shape, cells), so copies are interchangeable.
        let shape_of: Vec<usize> = kinds.iter().flat_map(|&(s, _, most)| std::iter::repeat_n(s, most)).collect();
        let options: Vec<BTreeSet<Vec<usize>>> = pieces.iter().map(|p| placements(p, dims)).collect();
        let mut covers: BTreeSet<BTreeSet<(usize, Vec<usize>)>> = BTreeSet::new();
        /// Placements per piece, shape per piece, whether each may stay out.
        type Context<'a> = (&'a [BTreeSet<Vec<usize>>], &'a [usize], &'a [bool]);
        fn fill(
            filled: &mut Vec<bool>,
            used: &mut Vec<bool>,
            chosen: &mut Vec<(usize, Vec<usize>)>,
            ctx: Context<'_>,
            covers: &mut BTreeSet<BTreeSet<(usize, Vec<usize>)>>,
        ) {
            let (options, shape_of, skippable) = ctx;
            let Some(first) = filled.iter().position(|&f| !f) else {
                if (0..used.len()).all(|p| used[p] || skippable[p]) {
                    covers.insert(chosen.iter().cloned().collect());
                }
                return;
            };
            for p in 0..used.len() {
                if used[p] {
                    continue;
                }
                let fitting: Vec<&Vec<usize>> =
                    options[p].iter().filter(|m| m.contains(&first) && m.iter().all(|&c| !filled[c])).collect();
                for m in fitting {
                    used[p] = true;
                    m.iter().for_each(|&c| filled[c] = true);
                    chosen.push((shape_of[p], m.clone()));
                    fill(filled, used, chosen, ctx, covers);
                    chosen.pop();
                    m.iter().for_each(|&c| filled[c] = false);
                    used[p] = false;
                }
            }
        }
        fill(
            &mut vec![false; cells],
            &mut vec![false; pieces.len()],
            &mut Vec::new(),
            (&options, &shape_of, &skippable),
            &mut covers,
        );
        assert_eq!(found.covers as usize, covers.len(), "case {case}: {dims:?} {kinds:?}");
        // Distinct assemblies: the covers' orbits under the box's rotations (and mirrorings,
        // when the search merged mirror images).
        let cell_of = |i: usize| [i as i32 % dims[0], (i as i32 / dims[0]) % dims[1], i as i32 / (dims[0] * dims[1])];
        let moved = |cover: &BTreeSet<(usize, Vec<usize>)>, t: usize, flip: bool| -> Option<Vec<(usize, Vec<usize>)>> {
            let turn = |i: usize| {
                let c = cell_of(i);
                rotate(t, if flip { [-c[0], c[1], c[2]] } else { c })
            };
            let all: Vec<[i32; 3]> = (0..cells).map(turn).collect();
            let lo = [0, 1, 2].map(|a| all.iter().map(|c| c[a]).min().unwrap_or(0));
            let index = |c: [i32; 3]| {
                let q = [0, 1, 2].map(|a| c[a] - lo[a]);
                (0..3).all(|a| q[a] < dims[a]).then(|| (q[0] + dims[0] * (q[1] + dims[1] * q[2])) as usize)
            };
            let mut image: Vec<(usize, Vec<usize>)> = Vec::new();
            for (shape, piece) in cover {
                let mut m: Vec<usize> = piece.iter().map(|&i| index(turn(i))).collect::<Option<_>>()?;
                m.sort_unstable();
                image.push((*shape, m));
            }
            image.sort_unstable();
            Some(image)
        };
        let flips: &[bool] = if found.mirrors_merged { &[false, true] } else { &[false] };
        let orbits: BTreeSet<Vec<(usize, Vec<usize>)>> = covers
            .iter()
            .map(|c| flips.iter().flat_map(|&f| (0..24).filter_map(move |t| moved(c, t, f))).min().expect("identity"))
            .collect();
        assert_eq!(found.assemblies.len(), orbits.len(), "case {case}: {dims:?} {kinds:?}");
        total += covers.len();
        solvable += usize::from(!covers.is_empty());
    }
    // Not a test of empty sets: many of the problems have covers, some many; and pruning
    // dropped placements in some.
    assert!(solvable >= 12 && total >= 200, "{solvable} solvable, {total} covers");
    assert!(pruned > 0, "nothing pruned");
}

/// A cube caught in a closed cage, and a domino on top: the domino comes off in one move, the
/// cage never lets the cube go. BurrTools counts it solved when the cage and the cube are in one
/// piece group (they may stay together), not otherwise.
#[test]
fn a_caged_piece_is_solved_only_when_its_group_may_stay_together() {
    let mut cage = Vec::new();
    for z in 0..3 {
        for y in 0..3 {
            for x in 0..3 {
                if [x, y, z] != [1, 1, 1] {
                    cage.push([x, y, z]);
                }
            }
        }
    }
    let domino = vec![[0, 1, 3], [1, 1, 3]];
    let mut required = cage.clone();
    required.push([1, 1, 1]);
    required.extend(&domino);
    let mut problem = AssemblyProblem {
        dims: [3, 3, 4],
        required,
        pieces: vec![cage, vec![[0, 0, 0]], domino],
        ..AssemblyProblem::default()
    };
    let found = assemble(&problem, &AssembleOptions::default()).expect("ok");
    assert_eq!(found.assemblies.len(), 1);
    let options = interlock_solver::SolverOptions::default();
    assert_eq!(check_disassembly(&problem, &found.assemblies[0], &options), Disassembly::No);
    problem.groups = vec![1, 1, 0];
    assert_eq!(check_disassembly(&problem, &found.assemblies[0], &options), Disassembly::Yes { level: Some(1) });
    // Groups that differ do not keep the cage and the cube together.
    problem.groups = vec![1, 2, 0];
    assert_eq!(check_disassembly(&problem, &found.assemblies[0], &options), Disassembly::No);
}

/// BurrTools' colour constraints, counted by hand on a 1×4 line of two dominoes, one with a red
/// end: the default colour matches anything, two custom colours only as the problem lists.
#[test]
fn colours_constrain_placements_as_burrtools_says() {
    use interlock_assembler::Colours;
    let domino = vec![[0, 0, 0], [1, 0, 0]];
    let colours = |result: Vec<u8>, allowed: Vec<(u8, u8)>| Colours {
        pieces: vec![vec![1, 0], vec![0, 0]],
        required: result,
        optional: Vec::new(),
        allowed,
    };
    let count = |c: Option<Colours>| {
        let mut p = line(vec![domino.clone(), domino.clone()], 4);
        p.colours = c;
        assemble(&p, &AssembleOptions::default()).expect("ok").assemblies.len()
    };
    // No colours: the dominoes are alike, one assembly.
    assert_eq!(count(None), 1);
    // A red end and a plain result: the red end at the line's end or inside (the line turns).
    assert_eq!(count(Some(colours(vec![0; 4], Vec::new()))), 2);
    // A black first cell that red may not fill: red at cell 1, 2 or 3 (the line no longer
    // turns onto itself).
    assert_eq!(count(Some(colours(vec![2, 0, 0, 0], Vec::new()))), 3);
    // Red allowed into black: cell 0 as well.
    assert_eq!(count(Some(colours(vec![2, 0, 0, 0], vec![(1, 2)]))), 4);
    // Red only into red, and the whole line red: the red end is never placed.
    assert_eq!(count(Some(colours(vec![3; 4], vec![(1, 1)]))), 0);
}

/// Piet Hein's Soma cube: seven pieces, 240 assemblies up to rotation and reflection (the
/// classic count; 11,520 covers of the fixed box); the two screw pieces are each other's mirror
/// image, so by default an assembly and its mirror image are one.
#[test]
fn the_soma_cube_has_its_240_assemblies() {
    let soma = AssemblyProblem {
        dims: [3, 3, 3],
        required: interlock_testkit::box_cells([3, 3, 3]),
        pieces: interlock_testkit::soma_pieces(),
        ..AssemblyProblem::default()
    };
    let found = assemble(&soma, &AssembleOptions::default()).expect("ok");
    assert!(found.mirrors_merged);
    assert_eq!(found.assemblies.len(), 240);
    let kept = assemble(&soma, &AssembleOptions { keep_mirrors: true, ..AssembleOptions::default() }).expect("ok");
    assert_eq!(kept.assemblies.len(), 480);
    let every = AssembleOptions { break_symmetry: false, keep_mirrors: true, ..AssembleOptions::default() };
    assert_eq!(assemble(&soma, &every).expect("ok").covers, 11_520);
}

/// Slider locks (three pieces, a maze of level up to 187): the pieces go together one way, and
/// that assembly comes apart at the maze's level, as the assembler's check finds it.
#[test]
fn slider_locks_assemble_one_way_and_keep_their_level() {
    use interlock_testkit::{PlateMaze, slider_lock};
    for maze in [PlateMaze::square_wave(6, 9), PlateMaze::random(2, 12, 12), PlateMaze::random(7, 30, 30)] {
        let problem = AssemblyProblem::from_puzzle(&slider_lock(&maze));
        let found = assemble(&problem, &AssembleOptions::default()).expect("ok");
        assert_eq!(found.assemblies.len(), 1, "{:?}", maze.size());
        let solved = check_disassembly(&problem, &found.assemblies[0], &interlock_solver::SolverOptions::default());
        assert_eq!(solved, Disassembly::Yes { level: Some(maze.level()) }, "{:?}", maze.size());
    }
}

/// BurrTools' rotation settings on small problems whose counts follow from what its assembler
/// does (`rotations` module docs): a domino in a line of four variable cells, a domino in a
/// 3 × 3 square of variable cells, the Soma cube, and a target without any symmetry.
#[test]
fn burrtools_rotation_settings_give_its_counts() {
    use interlock_assembler::RotationRule;
    let domino = vec![[0, 0, 0], [1, 0, 0]];
    let free = |dims: [usize; 3], piece: &Vec<[i32; 3]>| AssemblyProblem {
        dims,
        optional: interlock_testkit::box_cells(dims),
        pieces: vec![piece.clone()],
        ..AssemblyProblem::default()
    };
    let count = |p: &AssemblyProblem, rotations: RotationRule| {
        assemble(p, &AssembleOptions { rotations, ..AssembleOptions::default() }).expect("ok").assemblies.len()
    };
    let rules = [RotationRule::Merged, RotationRule::Kept, RotationRule::Complete];
    // The line: ends {0,1} and {2,3} are one by the line's half turn, the middle {1,2} another;
    // every shift is one with the expensive check; all three covers kept.
    let line = free([4, 1, 1], &domino);
    assert_eq!(rules.map(|r| count(&line, r)), [2, 3, 1]);
    // The square: a domino at a corner (8 placements) or reaching the centre (4), one with
    // the expensive check; kept: the breaker (the domino) in one of its two lying
    // orientations (a quarter turn swaps them), all six places.
    let square = free([3, 3, 1], &domino);
    assert_eq!(rules.map(|r| count(&square, r)), [2, 6, 1]);
    // The Soma cube: the breaker is the L tetromino (the fewest symmetries shared with the
    // cube, two, tied with the screws and first of them), turned one way of its 24: the
    // 11,520 fillings of the fixed cube / 24.
    let soma = AssemblyProblem {
        dims: [3, 3, 3],
        required: interlock_testkit::box_cells([3, 3, 3]),
        pieces: interlock_testkit::soma_pieces(),
        ..AssemblyProblem::default()
    };
    assert_eq!(rules.map(|r| count(&soma, r)), [240, 480, 240]);
    // Only repeated pieces: BurrTools has no symmetry breaker, so keeping rotated copies
    // keeps every tiling: 121 of the 2 × 2 × 4 box by dominoes (OEIS A006253), 25 up to its
    // symmetries.
    let dominoes = AssemblyProblem {
        dims: [2, 2, 4],
        required: interlock_testkit::box_cells([2, 2, 4]),
        pieces: vec![domino.clone(); 8],
        ..AssemblyProblem::default()
    };
    assert_eq!(rules.map(|r| count(&dominoes, r)), [25, 121, 25]);
    // No symmetry at all (a chiral target): BurrTools checks nothing, every cover counts.
    let chiral_cells = vec![[0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 1, 0], [2, 1, 1], [0, 0, 1], [1, 0, 1]];
    let chiral = AssemblyProblem {
        dims: [3, 2, 2],
        optional: chiral_cells,
        pieces: vec![domino.clone()],
        ..AssemblyProblem::default()
    };
    let found = assemble(&chiral, &AssembleOptions::default()).expect("ok");
    assert_eq!((found.symmetries, found.mirrors_merged), (1, false));
    // Every pair of neighbouring cells: seven.
    let n = found.assemblies.len();
    assert_eq!(n, 7);
    assert_eq!(rules.map(|r| count(&chiral, r)), [n, n, n]);
}

/// Unit cubes in a 1×n line whose cells are fixed (`#`, must be filled) or variable (`+`, may
/// stay empty), `fixed_copies` of them that must all be placed and `optional_copies` more that
/// may be left out (BurrTools' range): counted by the assembler and by brute force over the
/// subsets of variable cells, up to the line's turn end for end when the pattern allows it.
fn cubes_in_a_line(pattern: &str, fixed_copies: usize, optional_copies: usize) -> (usize, usize) {
    let cells: Vec<char> = pattern.chars().collect();
    let n = cells.len();
    let at = |x: usize| [x as i32, 0, 0];
    let problem = AssemblyProblem {
        dims: [n, 1, 1],
        required: (0..n).filter(|&x| cells[x] == '#').map(at).collect(),
        optional: (0..n).filter(|&x| cells[x] == '+').map(at).collect(),
        pieces: vec![vec![[0, 0, 0]]; fixed_copies + optional_copies],
        skippable: (0..fixed_copies + optional_copies).map(|i| i >= fixed_copies).collect(),
        ..AssemblyProblem::default()
    };
    let found = assemble(&problem, &AssembleOptions::default()).expect("ok").assemblies.len();
    // Brute force: the variable cells a set of cubes fills, each set once up to the turn.
    let fixed = cells.iter().filter(|&&c| c == '#').count();
    let variable: Vec<usize> = (0..n).filter(|&x| cells[x] == '+').collect();
    let symmetric = cells.iter().eq(cells.iter().rev());
    let mut orbits = std::collections::BTreeSet::new();
    for mask in 0u32..1 << variable.len() {
        let placed = fixed + mask.count_ones() as usize;
        if placed < fixed_copies || placed > fixed_copies + optional_copies {
            continue;
        }
        let filled: Vec<usize> =
            variable.iter().enumerate().filter(|(i, _)| mask & (1 << i) != 0).map(|(_, &x)| x).collect();
        let turned: Vec<usize> = filled.iter().map(|&x| n - 1 - x).rev().collect();
        orbits.insert(if symmetric { filled.clone().min(turned) } else { filled });
    }
    (found, orbits.len())
}

#[test]
fn counted_copies_that_sit_wholly_in_variable_cells_count_as_burrtools_counts_them() {
    // The smallest case: two fixed and two variable cells, three cubes: BurrTools 2.
    assert_eq!(cubes_in_a_line("##++", 3, 0), (2, 2));
    // A pattern that turns onto itself: the two choices are one assembly turned.
    assert_eq!(cubes_in_a_line("#++#", 3, 0), (1, 1));
    // Ranges: one cube for the fixed cell and up to two more anywhere in the three variable ones.
    assert_eq!(cubes_in_a_line("#+++", 1, 2), (7, 7));
    // More patterns, nothing fixed among them.
    for (pattern, fixed, optional) in [("++++", 2, 1), ("+#+#+", 2, 2), ("##+##+", 4, 2), ("+++", 1, 1), ("#+#", 2, 1)]
    {
        let (found, brute) = cubes_in_a_line(pattern, fixed, optional);
        assert_eq!(found, brute, "{pattern} with {fixed} + {optional} copies");
    }
}

/// The twelve pentominoes give the classic counts (up to the box's symmetries, mirror images
/// of the flat pieces being turns in space): 2 in 3 × 20, 12 in the box 2 × 3 × 10 (the corpus
/// bench has 264 in 2 × 5 × 6, 2,339 in 6 × 10 and 3,940 in 3 × 4 × 5).
#[test]
fn the_pentominoes_give_their_classic_counts() {
    for (dims, count) in [([3, 20, 1], 2), ([2, 3, 10], 12)] {
        let problem = AssemblyProblem {
            dims,
            required: interlock_testkit::box_cells(dims),
            pieces: interlock_testkit::pentomino_pieces(),
            ..AssemblyProblem::default()
        };
        let found = assemble(&problem, &AssembleOptions::default()).expect("fits");
        assert!(found.is_complete());
        assert_eq!(found.assemblies.len(), count, "{dims:?}");
    }
}

/// Every category of the corpus (variable cells, ranges, identical pieces, separate shapes of one
/// solid, mirror pairs and the mirror rule with ranges) counted as the brute force counts it.
#[test]
fn the_corpus_categories_agree_with_a_brute_force() {
    for (name, case) in brute::categories() {
        let found = assemble(&case.problem(), &AssembleOptions::default()).expect("fits");
        assert!(found.is_complete(), "{name}");
        let want = case.count();
        assert_eq!(found.assemblies.len(), want, "{name}");
        assert!(want > 0, "{name}: a category with nothing to count");
    }
}
