//! The breadth-first search over configurations with slides and turns, to the first removal:
//! the level with rotations (docs/notes/rotation.md §3).
//!
//! A configuration gives every piece a [`Pose`]; the last piece is pinned and never moves (a turn
//! of its complement is the same configuration, turned as a whole). Moves are the solver's
//! slides (a face-connected group of the other pieces, `k ≥ 1` free cells along ±x/±y/±z, each
//! `k` a move) and quarter [`Turn`]s of such a group about a line parallel to an axis through
//! its bounding box (its boundary included), when the turned cells land on free cells and the
//! printed parts sweep past every other piece ([`crate::sweep`]). A configuration from which
//! some group can slide to infinity is a target, as in the solver; the level is its distance plus
//! one for the removal. Without turns this is the solver's level exactly (the tests compare all
//! published puzzles).

use std::cell::OnceCell;
use std::time::Instant;

use interlock_model::{Axis, Cell, Direction, Puzzle, ROTATIONS};
use rustc_hash::FxHashMap;

use crate::RotationError;
use crate::pose::{Pose, Turn};
use crate::printed::{Part, printed_parts};
use crate::sweep::{Frame, Verdict, sweep};

/// At most this many pieces: groups are bit masks over the K − 1 movable ones.
pub const MAX_ROTATION_PIECES: usize = 16;

/// What to search.
#[derive(Clone, Copy, Debug)]
pub struct RotationOptions {
    /// The printed gap, a fraction of the voxel (as `export --tolerance`).
    pub gap: f64,
    /// The printed bevel, a fraction of the voxel (as `export --bevel`); 0 for none.
    pub bevel: f64,
    /// Whether turns are moves (false: slides only, the solver's level).
    pub turns: bool,
    /// Most configurations the search may create.
    pub max_configs: usize,
    /// Stop here.
    pub deadline: Option<Instant>,
}

impl RotationOptions {
    /// Refuses a gap or bevel that `interlock export` would refuse: `0 ≤ gap < 0.5`,
    /// `0 ≤ bevel ≤ 0.25`, and with a bevel `gap + bevel < 0.5` (or a thin piece is cut through).
    ///
    /// # Errors
    /// [`RotationError::BadPrint`] saying which.
    pub fn check(&self) -> Result<(), RotationError> {
        if !(0.0..0.5).contains(&self.gap) {
            return Err(RotationError::BadPrint(format!(
                "gap {}: give a fraction of the voxel size from 0 up to (not including) 0.5",
                self.gap
            )));
        }
        if !(0.0..=0.25).contains(&self.bevel) {
            return Err(RotationError::BadPrint(format!(
                "bevel {}: give a fraction of the voxel size from 0 to 0.25",
                self.bevel
            )));
        }
        if self.bevel > 0.0 && self.gap + self.bevel >= 0.5 {
            return Err(RotationError::BadPrint(format!(
                "bevel {} with a gap of {}: together they must stay under half a voxel, or a thin piece is cut through",
                self.bevel, self.gap
            )));
        }
        Ok(())
    }
}

impl Default for RotationOptions {
    fn default() -> RotationOptions {
        RotationOptions { gap: 0.02, bevel: 0.0, turns: true, max_configs: 1_000_000, deadline: None }
    }
}

/// One move of the plan; groups are 0-based piece numbers, ascending.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// The group slides `distance` cells along `direction`.
    Slide {
        /// The pieces that move.
        group: Vec<usize>,
        /// Where to.
        direction: Direction,
        /// How many cells.
        distance: u32,
    },
    /// The group turns.
    Turn {
        /// The pieces that turn.
        group: Vec<usize>,
        /// The turn.
        turn: Turn,
    },
    /// The group leaves to infinity along `direction`: the first removal.
    Remove {
        /// The pieces that leave.
        group: Vec<usize>,
        /// Where to.
        direction: Direction,
    },
}

/// The result of [`level_with_rotations`].
#[derive(Clone, Debug)]
pub struct RotationLevel {
    /// Moves to the first removal, the removal included; `None` when nothing can come out.
    pub level: Option<usize>,
    /// A shortest plan to the first removal (empty when `level` is `None`).
    pub plan: Vec<Step>,
    /// Configurations created.
    pub configurations: usize,
    /// Turns whose cells landed free, so that their sweep was tested.
    pub turns_tested: usize,
    /// Of those, the turns that were free.
    pub turns_free: usize,
    /// Turns the sweep test could not settle within its step budget (counted as blocked).
    pub turns_undecided: usize,
}

/// The cells and printed parts of every piece in every rotation, made when first needed.
struct Shapes {
    /// `cells[piece][rotation]`: the assembled cells turned (no shift).
    cells: Vec<Vec<Vec<Cell>>>,
    parts: Vec<Vec<OnceCell<Vec<Part>>>>,
    gap: f64,
    bevel: f64,
}

impl Shapes {
    fn new(puzzle: &Puzzle, gap: f64, bevel: f64) -> Shapes {
        let k = puzzle.num_pieces();
        let cells = (0..k)
            .map(|p| {
                let own = puzzle.piece_cells(p);
                (0..ROTATIONS.len()).map(|r| own.iter().map(|&c| interlock_model::rotate(r, c)).collect()).collect()
            })
            .collect();
        let parts = (0..k).map(|_| (0..ROTATIONS.len()).map(|_| OnceCell::new()).collect()).collect();
        Shapes { cells, parts, gap, bevel }
    }

    fn parts(&self, piece: usize, rotation: u8) -> &[Part] {
        self.parts[piece][rotation as usize]
            .get_or_init(|| printed_parts(&self.cells[piece][rotation as usize], self.gap, self.bevel))
    }
}

/// Free steps: no piece is met along the ray.
const FREE: u32 = u32::MAX;

/// One expanded configuration: where every cell is, and the pairwise slide limits.
struct Layout {
    k: usize,
    /// Current cells per piece.
    cells: Vec<Vec<Cell>>,
    lo: [i32; 3],
    size: [i32; 3],
    /// Piece at each cell of the box `lo .. lo + size` (u8::MAX: empty).
    grid: Vec<u8>,
    /// `limits[(i * k + j) * 6 + d]`: free steps of piece i along d before it meets j.
    limits: Vec<u32>,
    adjacent: Vec<u32>,
}

impl Layout {
    fn new(shapes: &Shapes, poses: &[Pose]) -> Layout {
        let k = poses.len();
        let cells: Vec<Vec<Cell>> = poses
            .iter()
            .enumerate()
            .map(|(p, pose)| {
                let s = pose.shift.map(i32::from);
                shapes.cells[p][pose.rotation as usize]
                    .iter()
                    .map(|c| [c[0] + s[0], c[1] + s[1], c[2] + s[2]])
                    .collect()
            })
            .collect();
        let mut lo = [i32::MAX; 3];
        let mut hi = [i32::MIN; 3];
        for c in cells.iter().flatten() {
            for a in 0..3 {
                lo[a] = lo[a].min(c[a]);
                hi[a] = hi[a].max(c[a]);
            }
        }
        let size = [0, 1, 2].map(|a| hi[a] - lo[a] + 1);
        let mut grid = vec![u8::MAX; (size[0] * size[1] * size[2]) as usize];
        for (p, list) in cells.iter().enumerate() {
            for c in list {
                grid[index(lo, size, *c).expect("invariant: inside the box")] = p as u8;
            }
        }
        let mut layout = Layout { k, cells, lo, size, grid, limits: vec![FREE; k * k * 6], adjacent: vec![0; k] };
        layout.fill_limits();
        layout
    }

    fn at(&self, c: Cell) -> Option<usize> {
        index(self.lo, self.size, c).and_then(|i| (self.grid[i] != u8::MAX).then_some(self.grid[i] as usize))
    }

    /// Walks every ray from every cell: the first cell of each other piece along it.
    fn fill_limits(&mut self) {
        let k = self.k;
        for i in 0..k {
            for c in &self.cells[i] {
                for d in Direction::ALL {
                    let u = d.unit();
                    let mut seen = 1u32 << i;
                    let mut p = *c;
                    let mut steps = 0u32;
                    loop {
                        p = [p[0] + u[0], p[1] + u[1], p[2] + u[2]];
                        if index(self.lo, self.size, p).is_none() {
                            break;
                        }
                        if let Some(j) = self.at(p).filter(|&j| seen & (1 << j) == 0) {
                            seen |= 1 << j;
                            let slot = &mut self.limits[(i * k + j) * 6 + d.index()];
                            *slot = (*slot).min(steps);
                        }
                        steps += 1;
                    }
                }
            }
        }
        for i in 0..k {
            for j in 0..k {
                if (0..6).any(|d| self.limits[(i * k + j) * 6 + d] == 0) {
                    self.adjacent[i] |= 1 << j;
                }
            }
        }
    }

    fn connected(&self, group: u32) -> bool {
        interlock_model::group_is_connected(group, &self.adjacent)
    }

    /// Free steps of `group` along `d` (FREE: it leaves to infinity).
    fn free(&self, group: u32, d: usize) -> u32 {
        let k = self.k;
        let mut best = FREE;
        for i in (0..k).filter(|i| group & (1 << i) != 0) {
            for j in (0..k).filter(|j| group & (1 << j) == 0) {
                best = best.min(self.limits[(i * k + j) * 6 + d]);
            }
        }
        best
    }
}

fn index(lo: [i32; 3], size: [i32; 3], c: Cell) -> Option<usize> {
    let r = [0, 1, 2].map(|a| c[a] - lo[a]);
    ((0..3).all(|a| r[a] >= 0 && r[a] < size[a])).then(|| (r[0] + size[0] * (r[1] + size[1] * r[2])) as usize)
}

fn members(group: u32, k: usize) -> Vec<usize> {
    (0..k).filter(|i| group & (1 << i) != 0).collect()
}

/// The level of `puzzle` when groups may also turn (or, with `options.turns` off, slide only).
///
/// # Errors
/// [`RotationError`]: a bad gap or bevel, too many pieces, voxels that are not cubes (with
/// turns), a breached budget or deadline.
pub fn level_with_rotations(puzzle: &Puzzle, options: &RotationOptions) -> Result<RotationLevel, RotationError> {
    options.check()?;
    let k = puzzle.num_pieces();
    if k > MAX_ROTATION_PIECES {
        return Err(RotationError::TooManyPieces(k));
    }
    let v = puzzle.voxel_size();
    if options.turns && ((v[1] - v[0]).abs() > 1e-9 * v[0] || (v[2] - v[0]).abs() > 1e-9 * v[0]) {
        return Err(RotationError::NotCubic(v));
    }
    let shapes = Shapes::new(puzzle, options.gap, options.bevel);
    let mut result = RotationLevel {
        level: None,
        plan: Vec::new(),
        configurations: 1,
        turns_tested: 0,
        turns_free: 0,
        turns_undecided: 0,
    };
    if k < 2 {
        return Ok(result);
    }
    let movable = (1u32 << (k - 1)) - 1;
    let core = core_radius(options.gap, options.bevel);
    let root = vec![Pose::ASSEMBLED; k];
    let mut configs: Vec<Vec<Pose>> = vec![root.clone()];
    let mut parent: Vec<Option<(u32, Step)>> = vec![None];
    let mut depth: Vec<u32> = vec![0];
    let mut seen: FxHashMap<Vec<Pose>, u32> = FxHashMap::default();
    seen.insert(root, 0);
    let mut head = 0usize;
    while head < configs.len() {
        if options.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(RotationError::Stopped { configurations: configs.len() });
        }
        let here = head;
        head += 1;
        let poses = configs[here].clone();
        let layout = Layout::new(&shapes, &poses);
        let groups: Vec<u32> = (1..=movable).filter(|&g| layout.connected(g)).collect();
        // A target: some group leaves to infinity.
        if let Some((group, d)) =
            groups.iter().find_map(|&g| (0..6).find(|&d| layout.free(g, d) == FREE).map(|d| (g, d)))
        {
            let mut plan = vec![Step::Remove { group: members(group, k), direction: Direction::from_index(d) }];
            let mut at = here;
            while let Some((from, step)) = &parent[at] {
                plan.push(step.clone());
                at = *from as usize;
            }
            plan.reverse();
            result.level = Some(depth[here] as usize + 1);
            result.plan = plan;
            result.configurations = configs.len();
            return Ok(result);
        }
        let mut push = |next: Vec<Pose>, step: Step, configs: &mut Vec<Vec<Pose>>| -> Result<(), RotationError> {
            if seen.contains_key(&next) {
                return Ok(());
            }
            if configs.len() >= options.max_configs {
                return Err(RotationError::TooLarge { configurations: configs.len(), budget: options.max_configs });
            }
            seen.insert(next.clone(), configs.len() as u32);
            configs.push(next);
            parent.push(Some((here as u32, step)));
            depth.push(depth[here] + 1);
            Ok(())
        };
        for &g in &groups {
            for d in 0..6 {
                let steps = layout.free(g, d);
                let u = Direction::from_index(d).unit();
                for distance in 1..=steps {
                    let mut next = poses.clone();
                    for i in members(g, k) {
                        for (s, &step) in next[i].shift.iter_mut().zip(&u) {
                            *s += (step * distance as i32) as i16;
                        }
                    }
                    let step = Step::Slide { group: members(g, k), direction: Direction::from_index(d), distance };
                    push(next, step, &mut configs)?;
                }
            }
        }
        if !options.turns {
            continue;
        }
        // Every piece's printed parts where it is now, made at the first turn that needs them.
        let placed: OnceCell<Vec<Vec<Part>>> = OnceCell::new();
        for &g in &groups {
            for turn in candidate_turns(&layout, g) {
                let inside = members(g, k);
                let lands = inside.iter().all(|&i| {
                    layout.cells[i].iter().all(|&c| layout.at(turn.cell(c)).is_none_or(|j| g & (1 << j) != 0))
                });
                if !lands || centres_collide(&layout, g, &turn, core) {
                    continue;
                }
                result.turns_tested += 1;
                let placed = placed.get_or_init(|| {
                    (0..k)
                        .map(|i| {
                            let pose = poses[i];
                            let shift = pose.shift.map(i32::from);
                            shapes.parts(i, pose.rotation).iter().map(|p| p.shifted(shift)).collect()
                        })
                        .collect()
                });
                let moving: Vec<&Part> = inside.iter().flat_map(|&i| &placed[i]).collect();
                let still: Vec<&Part> = (0..k).filter(|i| g & (1 << i) == 0).flat_map(|i| &placed[i]).collect();
                let frame = Frame::of(&turn);
                match sweep(&frame, &moving, &still) {
                    Verdict::Free => {}
                    Verdict::Blocked => continue,
                    Verdict::Undecided => {
                        result.turns_undecided += 1;
                        continue;
                    }
                }
                result.turns_free += 1;
                let mut next = poses.clone();
                for &i in &inside {
                    next[i] = turn.pose(next[i]);
                }
                push(next, Step::Turn { group: inside, turn }, &mut configs)?;
            }
        }
    }
    result.configurations = configs.len();
    Ok(result)
}

/// The radius of the ball about a cell's centre that its printed part always holds, whatever
/// its neighbours: the central box's half-side `0.5 − gap`, or less where a chamfer cuts (the
/// plane `bevel` in from an edge of that box is `(1 − 2·gap − bevel)/√2` from the centre).
fn core_radius(gap: f64, bevel: f64) -> f64 {
    let half = 0.5 - gap;
    if bevel > 0.0 { half.min((1.0 - 2.0 * gap - bevel) / std::f64::consts::SQRT_2) } else { half }
}

/// A quick certain collision: at some angle on the way, a cell centre of the group comes within
/// `2·core` of the centre of another piece's cell, so the balls of radius `core` both parts hold
/// there overlap and the parts penetrate by more than EPS. (Turns that pass go to the exact
/// sweep; this only spares it the obvious cases.)
fn centres_collide(layout: &Layout, group: u32, turn: &Turn, core: f64) -> bool {
    let frame = Frame::of(turn);
    let quarter = std::f64::consts::FRAC_PI_2;
    let reach = 2.0 * core - 2.0 * crate::sweep::EPS;
    for angle in [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875] {
        for i in (0..layout.k).filter(|i| group & (1 << i) != 0) {
            for c in &layout.cells[i] {
                let centre = c.map(|x| f64::from(x) + 0.5);
                let p = frame.turn(centre, frame.sense * angle * quarter);
                let base = p.map(|x| (x - 0.5).floor() as i32);
                for corner in 0..8 {
                    let q = [base[0] + (corner & 1), base[1] + ((corner >> 1) & 1), base[2] + ((corner >> 2) & 1)];
                    let Some(j) = layout.at(q) else { continue };
                    if group & (1 << j) != 0 {
                        continue;
                    }
                    let d2: f64 = (0..3).map(|a| (p[a] - (f64::from(q[a]) + 0.5)).powi(2)).sum();
                    if d2 < reach * reach {
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// Every quarter turn of `group` about a line through its bounding box, boundary included.
fn candidate_turns(layout: &Layout, group: u32) -> Vec<Turn> {
    let mut lo = [i32::MAX; 3];
    let mut hi = [i32::MIN; 3];
    for i in (0..layout.k).filter(|i| group & (1 << i) != 0) {
        for c in &layout.cells[i] {
            for a in 0..3 {
                lo[a] = lo[a].min(c[a]);
                hi[a] = hi[a].max(c[a] + 1);
            }
        }
    }
    let mut out = Vec::new();
    for axis in Axis::ALL {
        let (u, v) = match axis {
            Axis::X => (1, 2),
            Axis::Y => (0, 2),
            Axis::Z => (0, 1),
        };
        for pu in 2 * lo[u]..=2 * hi[u] {
            for pv in 2 * lo[v]..=2 * hi[v] {
                for positive in [true, false] {
                    if let Some(t) = Turn::new(axis, positive, [pu, pv]) {
                        out.push(t);
                    }
                }
            }
        }
    }
    out
}
