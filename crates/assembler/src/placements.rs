//! The exact-cover rows (every placement of every piece, in all 24 rotations) and the
//! target's own symmetries (the canonical form of an assembly under them is `canonical`'s).

use interlock_model::rotate;
use rustc_hash::FxHashMap;

use crate::counted::CountedClass;
use crate::{AssembleError, AssemblyProblem, Cell};

/// The class of a tag that belongs to a single piece (not counted).
pub(crate) const NOT_COUNTED: u32 = u32::MAX;

/// A cell of a piece with its colour (0: the default colour).
pub(crate) type Voxel = (Cell, u8);

/// `voxels` moved so their minimum corner is the origin, sorted.
pub(crate) fn normalised(mut voxels: Vec<Voxel>) -> Vec<Voxel> {
    let lo = [0, 1, 2].map(|a| voxels.iter().map(|v| v.0[a]).min().unwrap_or(0));
    for v in &mut voxels {
        v.0 = [0, 1, 2].map(|a| v.0[a] - lo[a]);
    }
    voxels.sort_unstable();
    voxels
}

/// The distinct orientations of a piece, normalised, in the order of the rotations that first
/// give them.
pub(crate) fn orientations(voxels: &[Voxel]) -> Vec<Vec<Voxel>> {
    let mut out: Vec<Vec<Voxel>> = Vec::with_capacity(24);
    for t in 0..24 {
        let o = normalised(voxels.iter().map(|&(c, k)| (rotate(t, c), k)).collect());
        if !out.contains(&o) {
            out.push(o);
        }
    }
    out
}

/// Piece `p` of `problem` with the colours of its cells.
pub(crate) fn voxels(problem: &AssemblyProblem, p: usize) -> Vec<Voxel> {
    let colours = problem.colours.as_ref().and_then(|c| c.pieces.get(p));
    problem.pieces[p]
        .iter()
        .enumerate()
        .map(|(i, &c)| (c, colours.and_then(|k| k.get(i)).copied().unwrap_or(0)))
        .collect()
}

/// The pieces' shape classes, and each class's orientations: computed once, since a piece of
/// many cells takes its 24 orientations sorted (a lock's frame: most of a small problem's time
/// when the classes, the mirror classes and the placements each turned it again).
pub(crate) struct Shapes {
    /// One shape class per piece (from 1): pieces equal up to rotation and translation
    /// (colours included) share a class; the same solid from two entries of a BurrTools shape
    /// list is two classes (its rule).
    pub(crate) classes: Vec<u8>,
    /// Per class (index class − 1), the distinct orientations of its first piece.
    turned: Vec<Vec<Vec<Voxel>>>,
    /// Per class, its solid (from 0), whatever shape entry it came from: classes of one solid
    /// are separate shapes of a BurrTools file.
    solid: Vec<usize>,
}

impl Shapes {
    /// The orientations of class `c` (from 1).
    pub(crate) fn of_class(&self, c: u8) -> &[Vec<Voxel>] {
        &self.turned[usize::from(c) - 1]
    }

    /// The solid of class `c` (from 1).
    fn solid(&self, c: u8) -> usize {
        self.solid[usize::from(c) - 1]
    }

    /// The classes, from 1, in order.
    fn each_class(&self) -> impl Iterator<Item = u8> {
        (1..=self.turned.len()).map(|c| c as u8)
    }

    /// Whether pieces of different shape entries have the same solid
    /// ([`AssemblyProblem::shape_entries`]): then BurrTools' count and the count with them
    /// interchangeable differ.
    pub(crate) fn share_solids(&self) -> bool {
        self.solid.iter().max().is_some_and(|&m| m + 1 < self.solid.len())
    }
}

/// The pieces' shape classes ([`Shapes::classes`]).
#[cfg(test)]
pub(crate) fn shape_classes(problem: &AssemblyProblem) -> Vec<u8> {
    shapes_until(problem, &|| false).map(|s| s.classes).unwrap_or_default()
}

/// [`Shapes`], or `None` when `stop` says so between two pieces.
pub(crate) fn shapes_until(problem: &AssemblyProblem, stop: &dyn Fn() -> bool) -> Option<Shapes> {
    // A solid is known by its smallest orientation; a class by its shape entry and solid.
    let mut solids: FxHashMap<Vec<Voxel>, usize> = FxHashMap::default();
    let mut ids: FxHashMap<(u32, usize), u8> = FxHashMap::default();
    // Copies given as the same cells (BurrTools' counts) are not turned again.
    let mut given: FxHashMap<(u32, Vec<Voxel>), u8> = FxHashMap::default();
    let mut shapes =
        Shapes { classes: Vec::with_capacity(problem.pieces.len()), turned: Vec::new(), solid: Vec::new() };
    for p in 0..problem.pieces.len() {
        if stop() {
            return None;
        }
        let entry = problem.shape_entries.get(p).copied().unwrap_or(0);
        let cells = voxels(problem, p);
        if let Some(&c) = given.get(&(entry, cells.clone())) {
            shapes.classes.push(c);
            continue;
        }
        let turned = orientations(&cells);
        let next_solid = solids.len();
        let solid = *solids.entry(turned.iter().min().cloned().unwrap_or_default()).or_insert(next_solid);
        let next = ids.len() as u8 + 1;
        let c = *ids.entry((entry, solid)).or_insert(next);
        if c == next {
            shapes.turned.push(turned);
            shapes.solid.push(solid);
        }
        given.insert((entry, cells), c);
        shapes.classes.push(c);
    }
    Some(shapes)
}

/// The exact-cover options (see [`crate::counted`]): items `1..=S` the pieces that occur once
/// and must be used, then the required cells (primary), then the optional cells and one tag per
/// placement of a counted class (secondary), last in its option.
pub(crate) struct Table {
    pub options: Vec<Vec<usize>>,
    /// Primary items: single pieces and required cells.
    pub primary: usize,
    /// Secondary items: optional cells and tags.
    pub secondary: usize,
    /// The first tag item.
    pub first_tag: usize,
    /// Per tag, its counted class (an index into `counted`; [`NOT_COUNTED`] for a single
    /// piece's tag, which only coloured problems have).
    pub tag_class: Vec<u32>,
    /// Per tag of a coloured problem, the colours of its option's cells (in item order).
    tag_colours: Vec<Vec<u8>>,
    /// The counted classes, with their ranges.
    pub counted: Vec<CountedClass>,
    /// Per single-piece item (from 1), the piece.
    single_piece: Vec<usize>,
    /// Per counted class, its pieces (copies are labelled in this order).
    class_pieces: Vec<Vec<usize>>,
    /// Item → cell index in the target's box (x fastest).
    item_cell: Vec<usize>,
}

/// Which placements the target's symmetry takes out before the search.
#[derive(Clone, Copy)]
pub(crate) enum Breaking<'a> {
    /// None: every cover is visited.
    Off,
    /// Ours: one single piece (the anchor: the one with the most orientations) keeps only the
    /// placements that are the smallest of their images under the target's rotations, so each
    /// assembly is found about once per orbit instead of once per rotation of the whole (every
    /// assembly has an image with the anchor there); without a single piece, the option that
    /// covers the cell most rotations fix keeps only its smallest images under those. With
    /// `.1`, the mirror classes of a problem whose assemblies all merge with their mirror
    /// images: an anchor that is its own mirror image (preferred) is also kept only where it is
    /// the smallest of its images under the target's reflections (every assembly's mirror
    /// image is one of the problem, so every orbit still has a cover with the anchor there),
    /// which halves the covers of a mirror-symmetric target.
    Placements(&'a Symmetry, Option<&'a [u8]>),
    /// BurrTools' (for its "keep rotated solutions"): piece `.0` keeps one orientation of each
    /// orbit under the target's rotations, in every position ([`crate::rotations`]).
    Orientations(usize, &'a Symmetry),
}

impl Table {
    /// The options of `problem`, less those `breaking` takes out.
    /// `shapes` are the pieces' ([`shapes_until`]). `Ok(None)` when `stop` says so
    /// (between two orientations of a piece).
    pub(crate) fn new(
        problem: &AssemblyProblem,
        shapes: &Shapes,
        budget: usize,
        cell_budget: usize,
        breaking: Breaking<'_>,
        stop: &dyn Fn() -> bool,
    ) -> Result<Option<Table>, AssembleError> {
        let (symmetry, mirrored) = match breaking {
            Breaking::Placements(s, m) => (Some(s), m),
            _ => (None, None),
        };
        let classes = &shapes.classes;
        let self_mirror = |p: usize| mirrored.is_some_and(|m| m.get(usize::from(classes[p])) == Some(&classes[p]));
        let k = problem.pieces.len();
        let skippable = |p: usize| problem.skippable.get(p).copied().unwrap_or(false);
        // A class of one piece that must be used is an item; any other class is counted.
        let mut members: FxHashMap<u8, Vec<usize>> = FxHashMap::default();
        for (p, &c) in classes.iter().enumerate() {
            members.entry(c).or_default().push(p);
        }
        let is_single = |p: usize| members[&classes[p]].len() == 1 && !skippable(p);
        let single_piece: Vec<usize> = (0..k).filter(|&p| is_single(p)).collect();
        let mut class_pieces: Vec<Vec<usize>> = Vec::new();
        let mut counted = Vec::new();
        let mut counted_of: FxHashMap<u8, u32> = FxHashMap::default();
        for p in (0..k).filter(|&p| !is_single(p)) {
            let id = *counted_of.entry(classes[p]).or_insert_with(|| {
                class_pieces.push(Vec::new());
                counted.push(CountedClass { min: 0, max: 0 });
                (counted.len() - 1) as u32
            });
            class_pieces[id as usize].push(p);
            counted[id as usize].max += 1;
            if !skippable(p) {
                counted[id as usize].min += 1;
            }
        }
        let singles = single_piece.len();
        let [w, h, d] = problem.dims.map(|v| v as i32);
        let index = |c: Cell| (c[0] + w * (c[1] + h * c[2])) as usize;
        let inside = |c: Cell| (0..3).all(|a| c[a] >= 0 && c[a] < [w, h, d][a]);
        // Item number of every cell of the box (0: not part of the target).
        let mut item = vec![0usize; problem.dims.iter().product()];
        let mut item_cell = vec![usize::MAX; singles + 1];
        // The result's colour at every cell of the box.
        let mut colour_at = vec![0u8; item.len()];
        let target = problem.required.iter().chain(&problem.optional);
        let target_colours = problem.colours.as_ref().map(|c| c.required.iter().chain(&c.optional).copied().collect());
        let target_colours: Vec<u8> = target_colours.unwrap_or_default();
        for (n, &c) in target.clone().enumerate().filter(|&(_, &c)| inside(c)) {
            colour_at[index(c)] = target_colours.get(n).copied().unwrap_or(0);
        }
        for (n, &c) in target.filter(|&&c| inside(c)).enumerate() {
            item[index(c)] = singles + 1 + n;
            item_cell.push(index(c));
        }
        // BurrTools' rule: the default colour matches anything; two custom colours match when
        // the problem lists the pair.
        let allowed = problem.colours.as_ref().map_or(&[][..], |c| c.allowed.as_slice());
        let matches = |piece: u8, result: u8| piece == 0 || result == 0 || allowed.contains(&(piece, result));
        let required = problem.required.iter().filter(|&&c| inside(c)).count();
        let optional = item_cell.len() - 1 - singles - required;
        let first_tag = item_cell.len();
        let mut options = Vec::new();
        let mut tag_class = Vec::new();
        let coloured = problem.colours.is_some();
        let mut tag_colours: Vec<Vec<u8>> = Vec::new();
        let mut cells_held = 0usize;
        // Single pieces in piece order, then one set of placements per counted class.
        let sources = single_piece
            .iter()
            .enumerate()
            .map(|(s, &p)| (p, None, s + 1))
            .chain(class_pieces.iter().enumerate().map(|(c, ps)| (ps[0], Some(c as u32), 0)));
        let anchor = symmetry.filter(|s| s.len() > 1).and_then(|_| {
            single_piece
                .iter()
                .copied()
                .max_by_key(|&p| (self_mirror(p), shapes.of_class(classes[p]).len(), problem.pieces[p].len()))
        });
        let reflecting = anchor.is_some_and(self_mirror);
        // Without such a piece (every piece repeated), the required cell with the most
        // rotations fixing it: the option that covers it keeps only the placements that are the
        // smallest of their images under those rotations (every assembly has such an image).
        let pinned = match (anchor, symmetry) {
            (None, Some(s)) => s.most_fixed_cell(&problem.required),
            _ => None,
        };
        for (p, class, single_item) in sources {
            let mut turned = shapes.of_class(classes[p]).to_vec();
            if let Breaking::Orientations(breaker, target) = breaking
                && breaker == p
            {
                turned = crate::rotations::one_per_orbit(turned, target);
            }
            for o in turned {
                if stop() {
                    return Ok(None);
                }
                let size = [0, 1, 2].map(|a| o.iter().map(|v| v.0[a]).max().unwrap_or(0) + 1);
                for z in 0..=(d - size[2]) {
                    for y in 0..=(h - size[1]) {
                        for x in 0..=(w - size[0]) {
                            // Items ascending, as the exact cover wants them: a single
                            // piece's item first, then the cells, a tag (the largest) last.
                            let mut cells_here: Vec<(usize, u8)> = Vec::with_capacity(o.len());
                            let fits = o.iter().all(|&(c, colour)| {
                                let at = index([c[0] + x, c[1] + y, c[2] + z]);
                                cells_here.push((item[at], colour));
                                item[at] != 0 && matches(colour, colour_at[at])
                            });
                            let placed = || -> Vec<Voxel> {
                                o.iter().map(|&(c, k)| ([c[0] + x, c[1] + y, c[2] + z], k)).collect()
                            };
                            let breaks = |s: &Symmetry| {
                                let here = placed();
                                !s.is_smallest_image(&here, s.rotations())
                                    || reflecting && !s.is_smallest_mirror_image(&here)
                            };
                            if fits && anchor == Some(p) && symmetry.is_some_and(breaks) {
                                continue;
                            }
                            let off_the_pin = |(cell, fixing): &(Cell, Vec<(usize, Cell)>)| {
                                let here = placed();
                                here.iter().any(|v| v.0 == *cell)
                                    && symmetry.is_some_and(|s| !s.is_smallest_image(&here, fixing))
                            };
                            if fits && pinned.as_ref().is_some_and(off_the_pin) {
                                continue;
                            }
                            if fits {
                                cells_here.sort_unstable();
                                let mut row = Vec::with_capacity(o.len() + 2);
                                if class.is_none() {
                                    row.push(single_item);
                                }
                                row.extend(cells_here.iter().map(|&(i, _)| i));
                                // Counted classes need their tag; with colours every option
                                // has one, so that its colours are known from a cover.
                                if class.is_some() || coloured {
                                    row.push(first_tag + tag_class.len());
                                    tag_class.push(class.unwrap_or(NOT_COUNTED));
                                    if coloured {
                                        tag_colours.push(cells_here.iter().map(|&(_, k)| k).collect());
                                    }
                                }
                                cells_held += row.len();
                                if cells_held > cell_budget {
                                    return Err(AssembleError::over_cell_budget(cell_budget));
                                }
                                options.push(row);
                                if options.len() > budget {
                                    return Err(AssembleError::TooManyPlacements(budget));
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(Some(Table {
            options,
            primary: singles + required,
            secondary: optional + tag_class.len(),
            first_tag,
            tag_class,
            tag_colours,
            counted,
            single_piece,
            class_pieces,
            item_cell,
        }))
    }

    /// The labels of a cover (options as their items): piece k labelled k (from 1), copies of
    /// a counted class in the order of its pieces; and, for a coloured problem, the colour of
    /// the piece voxel in every cell (empty otherwise).
    pub(crate) fn labels(&self, cover: &[&[usize]], cells: usize) -> (Vec<u8>, Vec<u8>) {
        let mut labels = vec![0u8; cells];
        let mut colours = if self.tag_colours.is_empty() { Vec::new() } else { vec![0u8; cells] };
        let mut next_copy = vec![0usize; self.class_pieces.len()];
        for items in cover {
            let (Some(&first), Some(&last)) = (items.first(), items.last()) else { continue };
            let tag = last.checked_sub(self.first_tag);
            let class = tag.map(|t| self.tag_class[t]).filter(|&c| c != NOT_COUNTED);
            let piece = match class {
                Some(c) => {
                    next_copy[c as usize] += 1;
                    self.class_pieces[c as usize][next_copy[c as usize] - 1]
                }
                None => self.single_piece[first - 1],
            };
            let from = usize::from(class.is_none());
            let to = items.len() - usize::from(tag.is_some());
            for (j, &item) in items[from..to].iter().enumerate() {
                labels[self.item_cell[item]] = piece as u8 + 1;
                if let Some(k) = tag.and_then(|t| self.tag_colours.get(t)) {
                    colours[self.item_cell[item]] = k[j];
                }
            }
        }
        (labels, colours)
    }
}

/// `c` mirrored in the plane x = 0.
fn mirror(c: Cell) -> Cell {
    [-c[0], c[1], c[2]]
}

/// `c` mirrored first when `flip`, turned by rotation `t`, then moved by `shift`.
pub(crate) fn isometry(c: Cell, t: usize, flip: bool, shift: Cell) -> Cell {
    let r = rotate(t, if flip { mirror(c) } else { c });
    [0, 1, 2].map(|a| r[a] + shift[a])
}

/// The image of `voxels` (colours kept) under [`isometry`], sorted: what every symmetry test
/// here compares.
pub(crate) fn image(voxels: &[Voxel], t: usize, flip: bool, shift: Cell) -> Vec<Voxel> {
    let mut v: Vec<Voxel> = voxels.iter().map(|&(c, k)| (isometry(c, t, flip, shift), k)).collect();
    v.sort_unstable();
    v
}

/// For every shape class (1-based ids of [`Shapes::classes`]), the class of its mirror image, or
/// 0 when that image is not among the pieces with the same range of copies (the same number,
/// as many of them skippable; so the mirror image of an assembly using it is no assembly of
/// the problem).
/// `None` when `stop` says so between two pieces.
pub(crate) fn mirror_classes(problem: &AssemblyProblem, shapes: &Shapes, stop: &dyn Fn() -> bool) -> Option<Vec<u8>> {
    // Per class: copies, and how many of them an assembly may leave out.
    let mut count: FxHashMap<u8, (usize, usize)> = FxHashMap::default();
    for (p, &c) in shapes.classes.iter().enumerate() {
        let n = count.entry(c).or_default();
        n.0 += 1;
        n.1 += usize::from(problem.skippable.get(p).copied().unwrap_or(false));
    }
    // Several classes may share a solid (separate shapes of a BurrTools file): the k-th class
    // of a solid pairs with the k-th class of its image's solid, so an achiral class is its own
    // image and the pairing is one to one. The image's solid is the one among whose
    // orientations the mirrored class is.
    let of_solid = |solid: usize| shapes.each_class().filter(move |&d| shapes.solid(d) == solid);
    let mut out = vec![0u8; shapes.turned.len() + 1];
    for c in shapes.each_class() {
        if stop() {
            return None;
        }
        let first = &shapes.of_class(c)[0];
        let image = normalised(first.iter().map(|&(v, k)| (mirror(v), k)).collect());
        let image_solid = shapes
            .each_class()
            .find(|&d| shapes.of_class(d)[0].len() == image.len() && shapes.of_class(d).contains(&image))
            .map(|d| shapes.solid(d));
        let rank = of_solid(shapes.solid(c)).position(|d| d == c);
        let partner = image_solid.zip(rank).and_then(|(solid, r)| of_solid(solid).nth(r));
        out[usize::from(c)] = partner.filter(|m| count.get(m) == count.get(&c)).unwrap_or(0);
    }
    Some(out)
}

/// An assembly as its pieces: each one's shape class and its cells (with their colours), in
/// no particular order.
pub(crate) type Image = Vec<(u8, Vec<Voxel>)>;

/// The pieces of the assembly `labels` (x fastest in a `dims` box), each as its class (of
/// `classes`) and its cells with their colours, sorted: equal for assemblies that differ only by
/// swapping identical pieces.
pub(crate) fn pieces_of(labels: &[u8], colours: &[u8], classes: &[u8], dims: [usize; 3]) -> Image {
    let [w, h, _] = dims;
    let mut pieces: FxHashMap<u8, Vec<Voxel>> = FxHashMap::default();
    for (i, &l) in labels.iter().enumerate().filter(|&(_, &l)| l != 0) {
        let c = [(i % w) as i32, ((i / w) % h) as i32, (i / (w * h)) as i32];
        pieces.entry(l).or_default().push((c, colours.get(i).copied().unwrap_or(0)));
    }
    let mut pieces: Image = pieces.into_iter().map(|(l, v)| (classes[l as usize - 1], v)).collect();
    pieces.sort_unstable();
    pieces
}

/// The isometries that map the target (required and optional cells) onto itself, each with
/// the shift that brings the moved target back onto its own cells: its rotations, and (for
/// mirror-image assemblies) the rotations after a mirroring.
pub(crate) struct Symmetry {
    rotations: Vec<(usize, Cell)>,
    reflections: Vec<(usize, Cell)>,
}

impl Symmetry {
    pub(crate) fn of(problem: &AssemblyProblem) -> Symmetry {
        let all: Vec<Cell> = problem.required.iter().chain(&problem.optional).copied().collect();
        let lo_of = |cells: &[Cell]| [0, 1, 2].map(|a| cells.iter().map(|c| c[a]).min().unwrap_or(0));
        // The target's cells with their colours: a symmetry must keep the colours too.
        let coloured = |cells: &[Cell], colours: Option<&Vec<u8>>| -> Vec<Voxel> {
            cells.iter().enumerate().map(|(i, &c)| (c, colours.and_then(|k| k.get(i)).copied().unwrap_or(0))).collect()
        };
        let required = coloured(&problem.required, problem.colours.as_ref().map(|c| &c.required));
        let optional = coloured(&problem.optional, problem.colours.as_ref().map(|c| &c.optional));
        let base = lo_of(&all);
        // Every target cell with its kind (required or optional) and colour: an isometry is a
        // symmetry when it takes every cell to a cell of the same kind and colour (the cells are
        // distinct, so that is a bijection). A look-up per cell, stopping at the first that
        // fails, where sorting every image took seconds for a 64³ target.
        let kinds: FxHashMap<Cell, (bool, u8)> = required
            .iter()
            .map(|&(c, k)| (c, (true, k)))
            .chain(optional.iter().map(|&(c, k)| (c, (false, k))))
            .collect();
        let fixing = |flip: bool| -> Vec<(usize, Cell)> {
            (0..24)
                .filter_map(|t| {
                    let moved: Vec<Cell> = all.iter().map(|&c| isometry(c, t, flip, [0; 3])).collect();
                    let lo = lo_of(&moved);
                    let shift = [0, 1, 2].map(|a| base[a] - lo[a]);
                    let keeps = |cells: &[Voxel], kind: bool| {
                        cells.iter().all(|&(c, k)| kinds.get(&isometry(c, t, flip, shift)) == Some(&(kind, k)))
                    };
                    (kinds.len() == required.len() + optional.len()
                        && keeps(&required, true)
                        && keeps(&optional, false))
                    .then_some((t, shift))
                })
                .collect()
        };
        Symmetry { rotations: fixing(false), reflections: fixing(true) }
    }

    /// The rotations that map the target onto itself.
    pub(crate) fn len(&self) -> usize {
        self.rotations.len()
    }

    /// The target's rotations, each with its shift.
    pub(crate) fn rotations(&self) -> &[(usize, Cell)] {
        &self.rotations
    }

    /// The target's mirror images onto itself (a mirroring, then the rotation), each with its
    /// shift.
    pub(crate) fn reflections(&self) -> &[(usize, Cell)] {
        &self.reflections
    }

    /// The cell of `cells` that the most of the target's rotations fix (more than one), with
    /// those rotations.
    pub(crate) fn most_fixed_cell(&self, cells: &[Cell]) -> Option<(Cell, Vec<(usize, Cell)>)> {
        let fixing = |c: Cell| -> Vec<(usize, Cell)> {
            self.rotations.iter().copied().filter(|&(t, shift)| isometry(c, t, false, shift) == c).collect()
        };
        let mut best: Option<(Cell, Vec<(usize, Cell)>)> = None;
        for &c in cells {
            let f = fixing(c);
            if f.len() > best.as_ref().map_or(1, |b| b.1.len()) {
                best = Some((c, f));
            }
        }
        best
    }

    /// Whether `placed` (cells of the target's box, with colours) is the smallest of its images
    /// under `rotations` (some of the target's).
    pub(crate) fn is_smallest_image(&self, placed: &[Voxel], rotations: &[(usize, Cell)]) -> bool {
        let own = image(placed, 0, false, [0; 3]);
        rotations.iter().all(|&(t, shift)| own <= image(placed, t, false, shift))
    }

    /// Whether `placed` is no larger than any of its images under the target's reflections.
    pub(crate) fn is_smallest_mirror_image(&self, placed: &[Voxel]) -> bool {
        let own = image(placed, 0, false, [0; 3]);
        self.reflections.iter().all(|&(t, shift)| own <= image(placed, t, true, shift))
    }

    /// Whether the target is its own mirror image (up to a rotation).
    pub(crate) fn is_mirror_symmetric(&self) -> bool {
        !self.reflections.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientations_count_a_shapes_own_symmetry() {
        let plain = |cells: &[Cell]| -> Vec<Voxel> { cells.iter().map(|&c| (c, 0)).collect() };
        assert_eq!(orientations(&plain(&[[0, 0, 0]])).len(), 1);
        assert_eq!(orientations(&plain(&[[0, 0, 0], [1, 0, 0]])).len(), 3);
        assert_eq!(orientations(&plain(&[[0, 0, 0], [1, 0, 0], [0, 1, 0]])).len(), 12);
        assert_eq!(orientations(&plain(&[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])).len(), 24);
        // A domino with one end coloured has six orientations, not three.
        assert_eq!(orientations(&[([0, 0, 0], 1), ([1, 0, 0], 0)]).len(), 6);
    }
}
