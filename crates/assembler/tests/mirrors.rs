//! Mirror images: by default an assembly and its mirror image are one (BurrTools' default),
//! where the mirror image is an assembly of the problem; `keep_mirrors` counts both. The counts
//! are checked against orbits computed here by brute force over the 24 rotations of the box
//! and the 24 rotations after a mirroring, from the assemblies kept apart.

use std::collections::BTreeSet;

use interlock_assembler::{AssembleOptions, Assembly, AssemblyProblem, assemble};
use interlock_model::rotate;

use crate::brute::same_solid;

type Cell = [i32; 3];

/// The two chiral tetracubes (the screws) and a chiral pentacube with no partner among the
/// pieces below: the right screw grown by one cube along its last step.
fn right() -> Vec<Cell> {
    vec![[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]]
}

fn mirrored(cells: &[Cell]) -> Vec<Cell> {
    cells.iter().map(|c| [-c[0], c[1], c[2]]).collect()
}

fn long_screw() -> Vec<Cell> {
    let mut cells = right();
    cells.push([1, 1, 2]);
    cells
}

/// The number of orbits of `kept` (every assembly once per orbit under the box's rotations)
/// under the box's rotations and, where `mirror_of[kind]` gives a partner for every kind an
/// assembly uses, mirrorings (which turn each piece into its partner). `kind_of[p]` is the kind
/// of piece `p`.
fn orbits(kept: &[Assembly], dims: [usize; 3], kind_of: &[u8], mirror_of: &[Option<u8>]) -> usize {
    let cells: Vec<Cell> = (0..dims.iter().product::<usize>())
        .map(|i| [(i % dims[0]) as i32, ((i / dims[0]) % dims[1]) as i32, (i / (dims[0] * dims[1])) as i32])
        .collect();
    let kind = |labels: &[u8], i: usize| (labels[i] != 0).then(|| kind_of[usize::from(labels[i]) - 1]);
    let image = |labels: &[u8], t: usize, flip: bool| -> Option<BTreeSet<(Cell, u8)>> {
        let moved: Vec<(Cell, u8)> = (0..cells.len())
            .filter_map(|i| {
                let k = kind(labels, i)?;
                let c = cells[i];
                let c = if flip { [-c[0], c[1], c[2]] } else { c };
                Some((rotate(t, c), if flip { mirror_of[usize::from(k)].expect("partnered") } else { k }))
            })
            .collect();
        let all: Vec<Cell> = cells.iter().map(|&c| rotate(t, if flip { [-c[0], c[1], c[2]] } else { c })).collect();
        let lo = [0, 1, 2].map(|a| all.iter().map(|c| c[a]).min().unwrap_or(0));
        let shifted: BTreeSet<(Cell, u8)> = moved.iter().map(|&(c, k)| ([0, 1, 2].map(|a| c[a] - lo[a]), k)).collect();
        shifted.iter().all(|(c, _)| (0..3).all(|a| (c[a] as usize) < dims[a])).then_some(shifted)
    };
    let forms: BTreeSet<BTreeSet<(Cell, u8)>> = kept
        .iter()
        .map(|a| {
            let partnered =
                (0..cells.len()).all(|i| kind(&a.labels, i).is_none_or(|k| mirror_of[usize::from(k)].is_some()));
            let flips: &[bool] = if partnered { &[false, true] } else { &[false] };
            flips.iter().flat_map(|&f| (0..24).filter_map(move |t| image(&a.labels, t, f))).min().expect("identity")
        })
        .collect();
    forms.len()
}

fn kept_apart() -> AssembleOptions {
    AssembleOptions { keep_mirrors: true, ..AssembleOptions::default() }
}

#[test]
fn mirror_images_are_one_assembly_unless_kept() {
    let cube = vec![[0, 0, 0]];
    let dims = [2, 2, 3];
    let problem = AssemblyProblem {
        dims,
        required: (0..12).map(|i| [i % 2, (i / 2) % 2, i / 4]).collect(),
        pieces: vec![right(), mirrored(&right()), cube.clone(), cube.clone(), cube.clone(), cube.clone()],
        ..AssemblyProblem::default()
    };
    let keep = assemble(&problem, &kept_apart()).expect("ok");
    let merged = assemble(&problem, &AssembleOptions::default()).expect("ok");
    assert!(!keep.mirrors_merged && merged.mirrors_merged && !merged.mirrors_per_assembly);
    // Kinds: 0 right, 1 left, 2 cube; a mirroring swaps right and left.
    let kinds = [0, 1, 2, 2, 2, 2];
    assert_eq!(keep.assemblies.len(), orbits(&keep.assemblies, dims, &kinds, &[None, None, None]), "rotations only");
    let partners = [Some(1), Some(0), Some(2)];
    assert_eq!(merged.assemblies.len(), orbits(&keep.assemblies, dims, &kinds, &partners), "with mirror images");
    assert!(merged.assemblies.len() < keep.assemblies.len(), "{} / {}", merged.assemblies.len(), keep.assemblies.len());
    // Two right-handed pieces: their mirror images (left-handed) are not in the problem, so
    // nothing is merged.
    let chiral =
        AssemblyProblem { pieces: vec![right(), right(), cube.clone(), cube.clone(), cube.clone(), cube], ..problem };
    let a = assemble(&chiral, &AssembleOptions::default()).expect("ok");
    let b = assemble(&chiral, &kept_apart()).expect("ok");
    assert!(!a.mirrors_merged);
    assert_eq!(a.assemblies.len(), b.assemblies.len());
}

/// With ranges of copies BurrTools decides per assembly: an assembly merges with its mirror
/// image when every piece it uses has its mirror partner among the pieces (with the same range,
/// so the image is an assembly of the problem). A 2×2×3 box from at most one right screw, one
/// left screw, one long screw (chiral, no partner) and up to twelve cubes: the assemblies
/// without the long screw merge with their images, those with it do not. Before, the one
/// partnerless shape stopped the merging for the whole problem.
#[test]
fn with_ranges_mirror_images_merge_per_assembly() {
    assert!(!same_solid(&long_screw(), &mirrored(&long_screw())), "the long screw is chiral");
    assert!(same_solid(&right(), &right()) && !same_solid(&right(), &mirrored(&right())));
    let dims = [2, 2, 3];
    let mut pieces = vec![right(), mirrored(&right()), long_screw()];
    pieces.extend(std::iter::repeat_n(vec![[0, 0, 0]], 12));
    let problem = AssemblyProblem {
        dims,
        required: (0..12).map(|i| [i % 2, (i / 2) % 2, i / 4]).collect(),
        skippable: vec![true; pieces.len()],
        pieces,
        ..AssemblyProblem::default()
    };
    let keep = assemble(&problem, &kept_apart()).expect("ok");
    let merged = assemble(&problem, &AssembleOptions::default()).expect("ok");
    assert!(keep.is_complete() && merged.is_complete());
    assert!(merged.mirrors_merged && merged.mirrors_per_assembly);
    let mut kinds = vec![0u8, 1, 2];
    kinds.extend([3; 12]);
    let per_assembly = orbits(&keep.assemblies, dims, &kinds, &[Some(1), Some(0), None, Some(3)]);
    assert_eq!(merged.assemblies.len(), per_assembly);
    // Both kinds of assembly occur, so the rule is seen at work both ways.
    let uses = |a: &Assembly, piece: u8| a.labels.contains(&piece);
    assert!(keep.assemblies.iter().any(|a| uses(a, 3)) && keep.assemblies.iter().any(|a| !uses(a, 3)));
    assert!(merged.assemblies.len() < keep.assemblies.len(), "{} / {}", merged.assemblies.len(), keep.assemblies.len());
    // The same pieces each exactly once (no ranges): the long screw stops all merging.
    let exact = AssemblyProblem {
        dims,
        required: (0..12).map(|i| [i % 2, (i / 2) % 2, i / 4]).collect(),
        pieces: vec![right(), long_screw(), vec![[0, 0, 0]], vec![[0, 0, 0]], vec![[0, 0, 0]]],
        ..AssemblyProblem::default()
    };
    let found = assemble(&exact, &AssembleOptions::default()).expect("ok");
    assert!(!found.mirrors_merged && !found.mirrors_per_assembly);
    assert_eq!(found.assemblies.len(), assemble(&exact, &kept_apart()).expect("ok").assemblies.len());
}
