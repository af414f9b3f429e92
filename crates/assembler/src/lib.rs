//! How many ways the pieces of a puzzle go together: the assemblies of K voxel pieces, each
//! rotated (the 24 rotations of the cube) and translated, into a target shape, counted up to the
//! rotations of the whole shape and with identical pieces interchangeable, as BurrTools'
//! assembler counts them (docs/notes/solver.md §7). A designer wants exactly one; the authors' tool never
//! asks.
//!
//! The search is Knuth's Algorithm X with dancing links ([`xcov`], minimum-remaining-values
//! item choice) over one item per piece and one per target cell (optional cells secondary), one
//! option per placement. Every exact cover found is reduced to a canonical form (the smallest
//! of its images under the shape's rotations, pieces replaced by their shape class) and kept
//! once; by default, as in BurrTools, an assembly and its mirror image are one, where the
//! mirror image is an assembly of the same pieces ([`AssembleOptions::keep_mirrors`]);
//! [`RotationRule`] picks BurrTools' two other rules for rotated copies (keep them, or merge
//! copies under any rotation and shift).
//! Identical pieces and BurrTools' ranges of copies are counted during the search, not
//! ordered (`counted` module). [`check_disassembly`] then tells, per assembly, whether the solver can take it apart
//! (BurrTools' "solutions").

mod canonical;
mod counted;
mod extras;
mod placements;
mod reduce;
mod report;
mod rotations;

use std::time::Instant;

use interlock_model::{Dims, Puzzle};
use interlock_solver::{Completion, Solver, SolverOptions};
use rustc_hash::FxHashSet;
use xcov::{DlxBuilder, ExactCoverProblem};

pub use report::{AssembleFailure, AssembleReport, AssemblyCheck, MirrorRule, count_assemblies};
pub use rotations::RotationRule;

/// A voxel cell.
pub type Cell = [i32; 3];

/// Pieces and the shape they must fill.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct AssemblyProblem {
    /// The target's box.
    pub dims: [usize; 3],
    /// Cells every assembly fills.
    pub required: Vec<Cell>,
    /// Cells an assembly may fill (BurrTools' variable cells).
    pub optional: Vec<Cell>,
    /// Each piece's cells, anywhere (placements normalise them).
    pub pieces: Vec<Vec<Cell>>,
    /// Per piece, whether an assembly may leave it out (BurrTools' ranges: the copies of a
    /// shape beyond its fewest); empty or short: the rest must be used.
    pub skippable: Vec<bool>,
    /// Per piece, its BurrTools piece group (0: none; empty: no groups): a part that cannot be
    /// taken apart is accepted when all its pieces share a group.
    pub groups: Vec<u32>,
    /// BurrTools' colour constraints, if the problem has custom colours.
    pub colours: Option<Colours>,
    /// Per piece, the entry of the file's shape list it is a copy of. BurrTools counts pieces
    /// from different entries as different pieces even when their solids are the same (so
    /// assemblies that swap them are distinct); empty: pieces with the same solid are
    /// interchangeable, whatever they came from (a `.puz`, whose pieces are all listed apart).
    pub shape_entries: Vec<u32>,
    /// BurrTools' `maxHoles`: at most this many optional cells stay empty.
    pub max_holes: Option<usize>,
}

/// Colours of the cells and which piece colour may fill which result colour. Colour 0 is the
/// default colour, which matches anything; two custom colours match when `allowed` lists them
/// as (piece colour, result colour), as BurrTools' colour constraints say.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Colours {
    /// Per piece, the colour of each of its cells (in the order of its cells).
    pub pieces: Vec<Vec<u8>>,
    /// The colour of each required cell.
    pub required: Vec<u8>,
    /// The colour of each optional cell.
    pub optional: Vec<u8>,
    /// The (piece colour, result colour) pairs that match.
    pub allowed: Vec<(u8, u8)>,
}

/// Limits of [`assemble`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AssembleOptions {
    /// Stop after this many distinct assemblies.
    pub max: Option<usize>,
    /// Most placements (options of the exact cover) built before giving up.
    pub max_placements: usize,
    /// Most cells over all placements (the exact cover's nodes, about 40 bytes each): the
    /// memory budget, since a placement of a big piece holds many cells.
    pub max_placement_cells: usize,
    /// When the search must stop, counting what it found so far ([`Assemblies::stopped`]).
    pub deadline: Option<Instant>,
    /// Count an assembly and its mirror image as two (BurrTools' "keep mirror solutions");
    /// by default they are one, as BurrTools counts, where the mirror image is an assembly of
    /// the same pieces.
    pub keep_mirrors: bool,
    /// Break the target's rotational symmetry at the root: one piece keeps only placements that
    /// are the smallest of their images, so covers that differ by a rotation of the whole are
    /// mostly not visited (the assemblies found are the same; off: every cover is visited).
    pub break_symmetry: bool,
    /// How rotated copies of an assembly count (BurrTools' "keep rotated solutions" and
    /// "expensive rotation check"; by default one per orbit under the target's rotations).
    pub rotations: RotationRule,
    /// Drop the placements no assembly can use before the search ([`Assemblies::pruned`]; the
    /// assemblies found are the same, the search visits fewer dead ends).
    pub prune: bool,
    /// Most bytes the assemblies found may hold (a label, and a colour when coloured, per cell
    /// of the box each): past it the search stops ([`Stopped::MemoryBudget`]). Thousands of
    /// assemblies of a 64³ puzzle are gigabytes.
    pub max_kept_bytes: usize,
}

/// The time limit of a count when none is given, in seconds (the CLI's and Python's).
pub const DEFAULT_TIME_LIMIT: f64 = 600.0;

/// The default of [`AssembleOptions::max_kept_bytes`]: 256 MiB.
pub const DEFAULT_MAX_KEPT_BYTES: usize = 256 << 20;

impl Default for AssembleOptions {
    fn default() -> Self {
        AssembleOptions {
            max: None,
            max_placements: 5_000_000,
            max_placement_cells: 25_000_000,
            deadline: None,
            keep_mirrors: false,
            break_symmetry: true,
            rotations: RotationRule::Merged,
            prune: true,
            max_kept_bytes: DEFAULT_MAX_KEPT_BYTES,
        }
    }
}

/// Why a search ended before it had seen everything.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stopped {
    /// It found `max` assemblies.
    AtMax,
    /// The deadline came.
    TimeLimit,
    /// The assemblies found so far fill [`AssembleOptions::max_kept_bytes`].
    MemoryBudget,
}

/// One assembly: a label per cell of the target's box (x fastest), 0 empty, k piece k.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Assembly {
    /// The labels.
    pub labels: Vec<u8>,
    /// For a problem with colours, the colour of the piece voxel in every cell (empty
    /// otherwise): a coloured piece turned within its own cells is another assembly.
    pub colours: Vec<u8>,
}

/// What [`assemble`] found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Assemblies {
    /// The distinct assemblies, in the order found.
    pub assemblies: Vec<Assembly>,
    /// Why the search ended before it had seen everything; `None` when it ran to the end.
    pub stopped: Option<Stopped>,
    /// Exact covers visited: with [`AssembleOptions::break_symmetry`] about one per assembly
    /// and symmetry of the anchor piece's placement, without it every rotated copy too.
    pub covers: u64,
    /// Rotations that map the target onto itself (1 to 24).
    pub symmetries: usize,
    /// Whether mirror images were counted as one assembly (the target is its own mirror
    /// image, [`AssembleOptions::keep_mirrors`] is off, and every piece's mirror image is a
    /// piece of the problem, as often: then every assembly's mirror image is one too).
    pub mirrors_merged: bool,
    /// Mirror images merged per assembly: the problem has ranges of copies and some piece has
    /// no mirror partner, so an assembly merges with its mirror image exactly when every piece
    /// it uses has one (BurrTools decides per assembly; without ranges every assembly uses
    /// every piece, so the whole problem's rule is the same thing).
    pub mirrors_per_assembly: bool,
    /// Whether pieces of different shape entries have the same solid
    /// ([`AssemblyProblem::shape_entries`]): they were counted as different pieces, as
    /// BurrTools counts them.
    pub shapes_share_solids: bool,
    /// Placements of the pieces in the target (after the symmetry breaking).
    pub placements: usize,
    /// Of those, the ones dropped before the exact cover because no assembly can use them
    /// (after them some required cell or piece has no placement left; BurrTools' `reduce`).
    pub pruned: usize,
}

impl Assemblies {
    /// Whether the search ran to the end (not stopped at `max`, the deadline or the memory
    /// budget).
    pub fn is_complete(&self) -> bool {
        self.stopped.is_none()
    }

    /// Exactly one assembly, and the search was complete.
    pub fn is_unique(&self) -> bool {
        self.is_complete() && self.assemblies.len() == 1
    }
}

/// Why the assemblies cannot be counted.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum AssembleError {
    /// A piece without cells.
    #[error("piece {0} has no cells")]
    EmptyPiece(usize),
    /// More pieces than labels.
    #[error("{0} pieces (at most 255)")]
    TooManyPieces(usize),
    /// The exact cover would need more placements than the budget.
    #[error("more than {0} placements of the pieces; the problem is too large for the budget")]
    TooManyPlacements(usize),
    /// The placements would hold more cells than the memory budget.
    #[error(
        "the placements of the pieces would hold more than {0} cells (about {1} MB); the problem is too large for the budget"
    )]
    TooManyPlacementCells(usize, usize),
}

impl AssembleError {
    /// The error for placements over `cells`, with the memory that many would take (about 40
    /// bytes a cell in the exact cover).
    pub(crate) fn over_cell_budget(cells: usize) -> AssembleError {
        AssembleError::TooManyPlacementCells(cells, cells.saturating_mul(40) >> 20)
    }
}

/// The exact-cover search with a deadline: once it has passed, the search reports itself
/// exhausted at the next step (its state is not used again).
struct TimedSearch {
    search: counted::CountedSearch,
    deadline: Option<Instant>,
    steps: u32,
    stopped: bool,
}

impl TimedSearch {
    /// Whether to stop now; the clock is read every 4096 steps.
    fn must_stop(&mut self) -> bool {
        self.steps = self.steps.wrapping_add(1);
        if !self.stopped && self.steps & 4095 == 0 {
            self.stopped = self.deadline.is_some_and(|d| Instant::now() >= d);
        }
        self.stopped
    }
}

impl ExactCoverProblem for TimedSearch {
    fn try_next_item(&mut self) -> bool {
        self.search.try_next_item()
    }

    fn select_option_or_undo_item(&mut self) -> bool {
        !self.must_stop() && self.search.select_option_or_undo_item()
    }

    fn try_undo_option(&mut self) -> bool {
        !self.stopped && self.search.try_undo_option()
    }
}

impl AssemblyProblem {
    /// The pieces of `puzzle` into its own filled cells.
    pub fn from_puzzle(puzzle: &Puzzle) -> AssemblyProblem {
        let dims = puzzle.dims();
        let labels = puzzle.labels();
        let required = (0..labels.len()).filter(|&i| labels[i] != 0).map(|i| dims.cell(i)).collect();
        AssemblyProblem {
            dims: dims.as_array(),
            required,
            optional: Vec::new(),
            pieces: (0..puzzle.num_pieces()).map(|p| puzzle.piece_cells(p)).collect(),
            skippable: Vec::new(),
            groups: Vec::new(),
            colours: None,
            shape_entries: Vec::new(),
            max_holes: None,
        }
    }
}

/// Counts the assemblies of `problem`.
///
/// # Errors
/// [`AssembleError`] for empty or too many pieces, or a placement budget exceeded.
pub fn assemble(problem: &AssemblyProblem, options: &AssembleOptions) -> Result<Assemblies, AssembleError> {
    let k = problem.pieces.len();
    if k > usize::from(u8::MAX) {
        return Err(AssembleError::TooManyPieces(k));
    }
    if let Some(p) = problem.pieces.iter().position(Vec::is_empty) {
        return Err(AssembleError::EmptyPiece(p + 1));
    }
    // Every piece is turned 24 ways before it is placed: bound that before computing them.
    let turned = problem.pieces.iter().map(Vec::len).fold(0usize, |a, n| a.saturating_add(n.saturating_mul(24)));
    if turned > options.max_placement_cells {
        return Err(AssembleError::over_cell_budget(options.max_placement_cells));
    }
    // Past the deadline during the set-up (a big target turned 48 ways, big pieces 24 ways):
    // stopped, nothing found.
    let past_deadline = || options.deadline.is_some_and(|d| Instant::now() >= d);
    let symmetry = placements::Symmetry::of(problem);
    let stopped_in_setup = |symmetries| Assemblies {
        assemblies: Vec::new(),
        stopped: Some(Stopped::TimeLimit),
        covers: 0,
        symmetries,
        mirrors_merged: false,
        mirrors_per_assembly: false,
        shapes_share_solids: false,
        placements: 0,
        pruned: 0,
    };
    let Some(shapes) = placements::shapes_until(problem, &past_deadline) else {
        return Ok(stopped_in_setup(symmetry.len()));
    };
    let classes = &shapes.classes;
    let rule = options.rotations;
    let mirror_check = !options.keep_mirrors && rule != RotationRule::Kept && symmetry.is_mirror_symmetric();
    // Mirror classes only matter where mirror images may merge.
    let mirrored = if mirror_check {
        let Some(m) = placements::mirror_classes(problem, &shapes, &past_deadline) else {
            return Ok(stopped_in_setup(symmetry.len()));
        };
        m
    } else {
        vec![0; usize::from(classes.iter().copied().max().unwrap_or(0)) + 1]
    };
    // Keeping rotated copies skips BurrTools' whole check, the mirror one with it. The
    // canonical forms merge an assembly with its mirror image only when every piece it uses
    // has a mirror partner; without ranges every assembly uses every piece, so that asks every
    // piece to have one; with ranges an unused chiral piece stops nothing.
    let ranged = problem.skippable.iter().any(|&s| s);
    let partnered = &mirrored[1..];
    let every_partner = partnered.iter().all(|&m| m != 0);
    let merge_mirrors = mirror_check && (every_partner || ranged && partnered.iter().any(|&m| m != 0));
    // Where every assembly merges with its mirror image, the symmetry breaking may use the
    // target's reflections too.
    let whole_mirrors = (merge_mirrors && every_partner).then_some(mirrored.as_slice());
    let breaking = match rule {
        RotationRule::Kept => rotations::burrtools_breaker(problem, classes, &symmetry)
            .map_or(placements::Breaking::Off, |p| placements::Breaking::Orientations(p, &symmetry)),
        _ if options.break_symmetry => placements::Breaking::Placements(&symmetry, whole_mirrors),
        _ => placements::Breaking::Off,
    };
    let table = placements::Table::new(
        problem,
        &shapes,
        options.max_placements,
        options.max_placement_cells,
        breaking,
        &past_deadline,
    )?;
    let Some(table) = table else {
        return Ok(stopped_in_setup(symmetry.len()));
    };
    // BurrTools checks nothing when the target has no symmetry at all.
    let complete = rule == RotationRule::Complete && (symmetry.len() > 1 || symmetry.is_mirror_symmetric());
    let mirrors = merge_mirrors.then_some(mirrored.as_slice());
    // Placements in no assembly are dropped first (their tag items stay, unused).
    let alive = if options.prune {
        reduce::alive_options(&table.options, table.primary, reduce::WORK_BUDGET)
    } else {
        vec![true; table.options.len()]
    };
    let mut builder = DlxBuilder::new(table.primary, table.secondary);
    for (items, _) in table.options.iter().zip(&alive).filter(|(_, alive)| **alive) {
        builder.add_option(items);
    }
    let extras = extras::Extras::new(&table, &alive);
    let mut search = TimedSearch {
        search: counted::CountedSearch::new(
            builder.build(),
            table.first_tag,
            table.tag_class.clone(),
            table.counted.clone(),
        )
        .keeping_short(!extras.is_empty()),
        deadline: options.deadline,
        steps: 0,
        stopped: false,
    };
    let canonical = canonical::Canonical::new(problem, &symmetry);
    // Fingerprints of the assemblies kept (canonical.rs), and the bytes their labels hold.
    let mut seen: FxHashSet<u128> = FxHashSet::default();
    let mut kept_bytes = 0usize;
    let mut out = Assemblies {
        assemblies: Vec::new(),
        stopped: None,
        covers: 0,
        symmetries: symmetry.len(),
        mirrors_merged: merge_mirrors,
        mirrors_per_assembly: merge_mirrors && !every_partner,
        shapes_share_solids: shapes.share_solids(),
        placements: table.options.len(),
        pruned: alive.iter().filter(|&&a| !a).count(),
    };
    let cells = problem.dims.iter().product::<usize>();
    // Keeps one assembly once (up to the rules above); says whether to go on.
    let mut keep = |labels: Vec<u8>, colours: Vec<u8>| -> Flow {
        let holes = || {
            let [w, h, _] = problem.dims.map(|v| v as i32);
            let inside = |c: &Cell| (0..3).all(|a| c[a] >= 0 && (c[a] as usize) < problem.dims[a]);
            let at = |c: &Cell| (c[0] + w * (c[1] + h * c[2])) as usize;
            problem.optional.iter().filter(|c| inside(c) && labels[at(c)] == 0).count()
        };
        if problem.max_holes.is_some_and(|m| holes() > m) {
            return Flow::Go;
        }
        let key = match rule {
            RotationRule::Kept => {
                Some(canonical::fingerprint(&placements::pieces_of(&labels, &colours, classes, problem.dims)))
            }
            _ if complete => rotations::free_canonical(
                &placements::pieces_of(&labels, &colours, classes, problem.dims),
                mirrors,
                &past_deadline,
            )
            .map(|k| canonical::fingerprint(&k)),
            _ => canonical.key(&labels, &colours, classes, mirrors, &past_deadline),
        };
        let Some(key) = key else { return Flow::Stopped };
        if seen.insert(key) {
            kept_bytes += labels.len() + colours.len();
            if kept_bytes > options.max_kept_bytes {
                out.stopped = Some(Stopped::MemoryBudget);
                return Flow::Done;
            }
            out.assemblies.push(Assembly { labels, colours });
            if options.max.is_some_and(|m| out.assemblies.len() >= m) {
                out.stopped = Some(Stopped::AtMax);
                return Flow::Done;
            }
        }
        Flow::Go
    };
    // With no primary item at all (only variable cells, every piece counted) the search finds
    // nothing to branch on: its one cover is the empty one.
    let mut empty_cover = table.primary == 0;
    loop {
        if !std::mem::take(&mut empty_cover) && !search.search() {
            break;
        }
        out.covers += 1;
        // A cover of a big target costs a canonical form over all its cells: look at the clock
        // at every one, not only every 4096 steps of the search.
        if past_deadline() {
            search.stopped = true;
            break;
        }
        let cover = search.search.solution().unwrap_or_default();
        // Each assembly the cover extends to (itself alone, without copies in optional cells).
        let mut flow = Flow::Go;
        extras.each(&cover, &mut |full| {
            let (labels, colours) = table.labels(full, cells);
            flow = keep(labels, colours);
            flow == Flow::Go
        });
        match flow {
            Flow::Go => {}
            Flow::Stopped => {
                search.stopped = true;
                break;
            }
            Flow::Done => break,
        }
    }
    if search.stopped && out.stopped.is_none() {
        out.stopped = Some(Stopped::TimeLimit);
    }
    Ok(out)
}

/// What the assembly loop does after an assembly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Flow {
    /// Go on.
    Go,
    /// The time limit came (while taking a canonical form).
    Stopped,
    /// A budget or `max` was reached (`Assemblies::stopped` says which).
    Done,
}

/// Whether an assembly comes apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Disassembly {
    /// Into single pieces.
    Yes {
        /// The puzzle's level of difficulty.
        level: Option<usize>,
    },
    /// It cannot be taken apart (nothing can be removed, or a part gets stuck).
    No,
    /// The graphs went over the configuration budget.
    TooLarge,
}

/// Asks the solver whether `assembly` of `problem` can be taken apart, within `options`' budget
/// and deadline (past either: [`Disassembly::TooLarge`]).
pub fn check_disassembly(problem: &AssemblyProblem, assembly: &Assembly, options: &SolverOptions) -> Disassembly {
    let [w, h, d] = problem.dims;
    // Pieces left out (a range's spare copies) leave gaps in the labels: close them up.
    let mut used: Vec<u8> = assembly.labels.iter().copied().filter(|&l| l != 0).collect();
    used.sort_unstable();
    used.dedup();
    let labels = assembly.labels.iter().map(|&l| used.binary_search(&l).map_or(0, |i| i as u8 + 1)).collect();
    let Ok(puzzle) = Puzzle::new(Dims::new(w, h, d), [1.0; 3], labels) else {
        return Disassembly::No;
    };
    // Whether it comes apart and its level need only the search to the first removal. Groups
    // follow the pieces to their new labels.
    let groups = used.iter().map(|&l| problem.groups.get(usize::from(l) - 1).copied().unwrap_or(0)).collect();
    let options = SolverOptions { groups, ..options.clone() };
    let Ok(mut solver) = Solver::new(&puzzle, options) else {
        return Disassembly::TooLarge;
    };
    match solver.level_and_disassembly() {
        Err(_) => Disassembly::TooLarge,
        Ok((level, disassembly)) => match disassembly.map(|d| d.completion) {
            Some(Completion::Complete) => Disassembly::Yes { level },
            Some(Completion::TooLarge(_)) => Disassembly::TooLarge,
            Some(Completion::Stuck { .. }) | None => Disassembly::No,
        },
    }
}
