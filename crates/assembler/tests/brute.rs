//! A brute-force count of assemblies, written apart from the assembler to check it (the tests and
//! the corpus bench, which includes this file): every placement of every piece kind, a plain
//! fill of the required cells, then every set of placements that sit wholly in variable cells,
//! each assembly reduced to the smallest of its images under the target's rotations (and
//! mirrorings, per assembly, where every kind it uses has a partner). No dancing links, no
//! symmetry breaking, no pruning: slow, and only for small problems.

use std::collections::BTreeSet;

use interlock_assembler::AssemblyProblem;
use interlock_model::rotate;

type Cell = [i32; 3];

/// A problem for the brute force.
pub struct Brute {
    /// The target's box.
    pub dims: [usize; 3],
    /// Cells every assembly fills.
    pub required: Vec<Cell>,
    /// Cells an assembly may fill.
    pub optional: Vec<Cell>,
    /// Piece kinds: cells, fewest and most copies.
    pub kinds: Vec<(Vec<Cell>, usize, usize)>,
}

/// An assembly: its pieces as (kind, cells), sorted.
type Form = BTreeSet<(usize, Vec<Cell>)>;

fn normalised(mut cells: Vec<Cell>) -> Vec<Cell> {
    let lo = [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().unwrap_or(0));
    for c in &mut cells {
        *c = [0, 1, 2].map(|a| c[a] - lo[a]);
    }
    cells.sort_unstable();
    cells
}

/// Whether `a` turns into `b` (both moved to the origin).
pub fn same_solid(a: &[Cell], b: &[Cell]) -> bool {
    let b = normalised(b.to_vec());
    (0..24).any(|t| normalised(a.iter().map(|&c| rotate(t, c)).collect()) == b)
}

impl Brute {
    /// The assembler's problem: each kind's copies in a row, those beyond its fewest skippable.
    pub fn problem(&self) -> AssemblyProblem {
        let mut pieces = Vec::new();
        let mut skippable = Vec::new();
        for (cells, min, max) in &self.kinds {
            for copy in 0..*max {
                pieces.push(cells.clone());
                skippable.push(copy >= *min);
            }
        }
        let ranged = skippable.iter().any(|&s| s);
        AssemblyProblem {
            dims: self.dims,
            required: self.required.clone(),
            optional: self.optional.clone(),
            shape_entries: (0..self.kinds.len() as u32)
                .flat_map(|k| std::iter::repeat_n(k, self.kinds[k as usize].2))
                .collect(),
            pieces,
            skippable: if ranged { skippable } else { Vec::new() },
            ..AssemblyProblem::default()
        }
    }

    /// Per kind, the kind of its mirror image (with the same range of copies), where mirror
    /// images merge, as BurrTools has it: without ranges only when every kind has a partner
    /// (every assembly uses every kind), with ranges per assembly (`None` in the list: no
    /// partner, so an assembly using it keeps its mirror image apart).
    fn mirror_of(&self) -> Option<Vec<Option<usize>>> {
        // The k-th kind of a solid pairs with the k-th kind of its image (an achiral kind with
        // itself), among kinds of the same range.
        let partners: Vec<Option<usize>> = (0..self.kinds.len())
            .map(|i| {
                let (cells, min, max) = &self.kinds[i];
                let alike = |shape: &[Cell]| -> Vec<usize> {
                    (0..self.kinds.len())
                        .filter(|&j| {
                            (self.kinds[j].1, self.kinds[j].2) == (*min, *max) && same_solid(shape, &self.kinds[j].0)
                        })
                        .collect()
                };
                let image: Vec<Cell> = cells.iter().map(|c| [-c[0], c[1], c[2]]).collect();
                let rank = alike(cells).iter().position(|&j| j == i)?;
                alike(&image).get(rank).copied()
            })
            .collect();
        let ranged = self.kinds.iter().any(|(_, min, max)| min != max);
        (ranged || partners.iter().all(Option::is_some)).then_some(partners)
    }

    /// The number of distinct assemblies.
    pub fn count(&self) -> usize {
        let cells: BTreeSet<Cell> = self.required.iter().chain(&self.optional).copied().collect();
        let placements: Vec<Vec<Vec<Cell>>> = self
            .kinds
            .iter()
            .map(|(piece, _, _)| {
                let orientations: BTreeSet<Vec<Cell>> =
                    (0..24).map(|t| normalised(piece.iter().map(|&c| rotate(t, c)).collect())).collect();
                let mut out = Vec::new();
                for o in &orientations {
                    for &anchor in &cells {
                        let placed: Vec<Cell> = o.iter().map(|c| [0, 1, 2].map(|a| c[a] + anchor[a])).collect();
                        if placed.iter().all(|c| cells.contains(c)) {
                            out.push(placed);
                        }
                    }
                }
                out.sort_unstable();
                out.dedup();
                out
            })
            .collect();
        let mut forms: BTreeSet<Form> = BTreeSet::new();
        let mut used = vec![0usize; self.kinds.len()];
        let mut filled: BTreeSet<Cell> = BTreeSet::new();
        let mut chosen: Vec<(usize, Vec<Cell>)> = Vec::new();
        self.fill(&placements, &mut used, &mut filled, &mut chosen, &mut forms);
        forms.len()
    }

    fn fill(
        &self,
        placements: &[Vec<Vec<Cell>>],
        used: &mut [usize],
        filled: &mut BTreeSet<Cell>,
        chosen: &mut Vec<(usize, Vec<Cell>)>,
        forms: &mut BTreeSet<Form>,
    ) {
        let Some(&first) = self.required.iter().filter(|c| !filled.contains(*c)).min() else {
            // Every required cell filled: now any set of placements in variable cells alone.
            let optional: Vec<(usize, &Vec<Cell>)> = (0..self.kinds.len())
                .flat_map(|k| placements[k].iter().map(move |p| (k, p)))
                .filter(|(_, p)| p.iter().all(|c| self.optional.contains(c)))
                .collect();
            self.extras(&optional, 0, used, filled, chosen, forms);
            return;
        };
        for k in 0..self.kinds.len() {
            if used[k] == self.kinds[k].2 {
                continue;
            }
            for p in &placements[k] {
                if p.contains(&first) && p.iter().all(|c| !filled.contains(c)) {
                    used[k] += 1;
                    filled.extend(p.iter().copied());
                    chosen.push((k, p.clone()));
                    self.fill(placements, used, filled, chosen, forms);
                    chosen.pop();
                    p.iter().for_each(|c| {
                        filled.remove(c);
                    });
                    used[k] -= 1;
                }
            }
        }
    }

    fn extras(
        &self,
        optional: &[(usize, &Vec<Cell>)],
        from: usize,
        used: &mut [usize],
        filled: &mut BTreeSet<Cell>,
        chosen: &mut Vec<(usize, Vec<Cell>)>,
        forms: &mut BTreeSet<Form>,
    ) {
        if (0..self.kinds.len()).all(|k| used[k] >= self.kinds[k].1) {
            forms.insert(self.canonical(chosen));
        }
        for i in from..optional.len() {
            let (k, p) = optional[i];
            if used[k] < self.kinds[k].2 && p.iter().all(|c| !filled.contains(c)) {
                used[k] += 1;
                filled.extend(p.iter().copied());
                chosen.push((k, p.clone()));
                self.extras(optional, i + 1, used, filled, chosen, forms);
                chosen.pop();
                p.iter().for_each(|c| {
                    filled.remove(c);
                });
                used[k] -= 1;
            }
        }
    }

    /// The smallest image of an assembly under the isometries of the target that map it onto
    /// itself (every image is compared moved to the box's origin).
    fn canonical(&self, chosen: &[(usize, Vec<Cell>)]) -> Form {
        let target: BTreeSet<Cell> = self.required.iter().copied().collect();
        let variable: BTreeSet<Cell> = self.optional.iter().copied().collect();
        let mirror_of = self.mirror_of();
        let partnered = mirror_of.as_ref().filter(|m| chosen.iter().all(|(k, _)| m[*k].is_some()));
        let dims = self.dims.map(|d| d as i32);
        let mut best: Option<Form> = None;
        for flip in [false, true] {
            if flip && partnered.is_none() {
                continue;
            }
            for t in 0..24 {
                // The box's cells moved by this isometry, back into the box's corner.
                let turn = |c: Cell| rotate(t, if flip { [-c[0], c[1], c[2]] } else { c });
                let corner = turn([0, 0, 0]);
                let far = turn([dims[0] - 1, dims[1] - 1, dims[2] - 1]);
                let lo = [0, 1, 2].map(|a| corner[a].min(far[a]));
                let moved = |c: Cell| {
                    let r = turn(c);
                    [0, 1, 2].map(|a| r[a] - lo[a])
                };
                let maps_onto_itself = target.iter().all(|&c| target.contains(&moved(c)))
                    && variable.iter().all(|&c| variable.contains(&moved(c)));
                if !maps_onto_itself {
                    continue;
                }
                let image: Form = chosen
                    .iter()
                    .map(|(k, p)| {
                        let kind = if flip { partnered.and_then(|m| m[*k]).unwrap_or(*k) } else { *k };
                        let mut cells: Vec<Cell> = p.iter().map(|&c| moved(c)).collect();
                        cells.sort_unstable();
                        (kind, cells)
                    })
                    .collect();
                if best.as_ref().is_none_or(|b| image < *b) {
                    best = Some(image);
                }
            }
        }
        best.unwrap_or_default()
    }
}

/// The cells of a `dims` box marked by `pattern` (x fastest, then y, then z): `#` required, `+`
/// variable, anything else empty.
fn cells_of(dims: [usize; 3], pattern: &str) -> (Vec<Cell>, Vec<Cell>) {
    let (mut required, mut optional) = (Vec::new(), Vec::new());
    for (i, ch) in pattern.chars().enumerate() {
        let c = [(i % dims[0]) as i32, ((i / dims[0]) % dims[1]) as i32, (i / (dims[0] * dims[1])) as i32];
        match ch {
            '#' => required.push(c),
            '+' => optional.push(c),
            _ => {}
        }
    }
    (required, optional)
}

/// Small problems of every kind the assembler must count as BurrTools does, each small enough
/// for the brute force: variable cells that counted copies may fill alone, ranges of copies,
/// identical pieces as one kind and as two kinds of the same solid, mirror pairs with and
/// without a partnerless chiral piece.
pub fn categories() -> Vec<(&'static str, Brute)> {
    let cube = vec![[0, 0, 0]];
    let domino = vec![[0, 0, 0], [1, 0, 0]];
    let l3 = vec![[0, 0, 0], [1, 0, 0], [0, 1, 0]];
    let right = vec![[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]];
    let left: Vec<Cell> = right.iter().map(|c| [-c[0], c[1], c[2]]).collect();
    let long_screw = vec![[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1], [1, 1, 2]];
    let problem = |dims: [usize; 3], pattern: &str, kinds: Vec<(Vec<Cell>, usize, usize)>| {
        let (required, optional) = cells_of(dims, pattern);
        Brute { dims, required, optional, kinds }
    };
    vec![
        ("variable cells: 3 cubes in ##++", problem([4, 1, 1], "##++", vec![(cube.clone(), 3, 3)])),
        ("variable cells: 0–5 cubes and 0–3 dominoes in a 3×3 ring of 4 variable cells", {
            problem([3, 3, 1], "#+#+#+#+#", vec![(cube.clone(), 0, 5), (domino.clone(), 0, 3)])
        }),
        ("variable cells: 2 dominoes and 0–4 cubes in a 2×2×2 box, top variable", {
            problem([2, 2, 2], "####++++", vec![(domino.clone(), 2, 2), (cube.clone(), 0, 4)])
        }),
        ("identical pieces: 4 L trominoes in 2×3×2", problem([2, 3, 2], &"#".repeat(12), vec![(l3.clone(), 4, 4)])),
        ("identical pieces: 6 dominoes in 3×2×2", problem([3, 2, 2], &"#".repeat(12), vec![(domino.clone(), 6, 6)])),
        ("separate shapes of one solid: 2 + 2 L trominoes in 2×3×2", {
            problem([2, 3, 2], &"#".repeat(12), vec![(l3.clone(), 2, 2), (l3.clone(), 2, 2)])
        }),
        ("separate shapes of one solid: a domino and 2 cubes as 2 shapes in a line of 4", {
            problem([4, 1, 1], "####", vec![(domino.clone(), 1, 1), (cube.clone(), 1, 1), (cube.clone(), 1, 1)])
        }),
        ("mirror pair: right and left screws and 4 cubes in 2×2×3", {
            problem([2, 2, 3], &"#".repeat(12), vec![(right.clone(), 1, 1), (left.clone(), 1, 1), (cube.clone(), 4, 4)])
        }),
        ("mirror rule with ranges: screws 0–1, a partnerless long screw 0–1, 0–12 cubes in 2×2×3", {
            problem([2, 2, 3], &"#".repeat(12), vec![(right, 0, 1), (left, 0, 1), (long_screw, 0, 1), (cube, 0, 12)])
        }),
        ("ranges: 0–2 L trominoes and 0–3 dominoes in a 3×3 square with a variable centre", {
            problem([3, 3, 1], "####+####", vec![(l3, 0, 2), (domino, 0, 3)])
        }),
    ]
}
