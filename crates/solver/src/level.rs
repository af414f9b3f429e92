//! The level alone, in the memory of three breadth-first fronts.
//!
//! Moves are reversible, so in a breadth-first search over configurations the neighbours of
//! the front at depth `d` lie at depths `d − 1`, `d` and `d + 1`: keeping those three fronts is
//! enough to tell new configurations from seen ones (BurrTools' disassembler keeps the same
//! three). The search stops at the first front with a removal-capable configuration; the level
//! is its depth plus one, as [`crate::KernelGraph::level`] gives it from the whole graph. With
//! no links, parents or removals stored, a configuration costs its offsets and a table slot
//! while it is in one of the three fronts, and nothing after.

use hashbrown::HashTable;

use crate::expand::{Removal, Workspace, expand};
use crate::movement_cache::MovementCache;
use crate::search::hash_offsets as hash_of;
use crate::{Budget, SolveError};

/// What [`Solver::level`](crate::Solver::level) found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LevelSearch {
    /// Fewest moves to take out the first subassembly, the removal included; `None` when no
    /// group can ever be removed.
    pub level: Option<usize>,
    /// Configurations seen.
    pub explored: usize,
    /// The most configurations held at once (three fronts).
    pub peak: usize,
}

/// One front: configurations of `n` pieces in an arena, found by hash.
struct Front {
    n: usize,
    offsets: Vec<[i16; 3]>,
    table: HashTable<(u64, u32)>,
}

impl Front {
    fn new(n: usize) -> Front {
        Front { n, offsets: Vec::new(), table: HashTable::new() }
    }

    fn len(&self) -> usize {
        self.offsets.len() / self.n.max(1)
    }

    fn get(&self, i: usize) -> &[[i16; 3]] {
        &self.offsets[i * self.n..(i + 1) * self.n]
    }

    fn contains(&self, hash: u64, c: &[[i16; 3]]) -> bool {
        self.table.find(hash, |&(h, i)| h == hash && self.get(i as usize) == c).is_some()
    }

    fn insert(&mut self, hash: u64, c: &[[i16; 3]]) {
        let i = self.len() as u32;
        self.offsets.extend_from_slice(c);
        self.table.insert_unique(hash, (hash, i), |&(h, _)| h);
    }

    fn clear(&mut self) {
        self.offsets.clear();
        self.table.clear();
    }
}

/// The level of the listed `pieces` from `root` (module docs).
pub(crate) fn level_search(
    cache: &mut MovementCache,
    ws: &mut Workspace,
    pieces: &[u8],
    root: &[[i16; 3]],
    budget: &mut Budget,
) -> Result<LevelSearch, SolveError> {
    fronts(cache, ws, pieces, root, budget, false).map(|f| f.found)
}

/// Configurations from the root to a target, each one move from the last.
pub(crate) type ConfigPath = Vec<Vec<[i16; 3]>>;

/// The path to the first removal-capable configuration that the single solver's search finds
/// (its target and its parents), root first, with what [`level_search`] reports; `None` when no
/// group can ever be removed. The search is [`level_search`]'s, and it also remembers for every
/// configuration the index of its first discoverer in the previous front and the number of the
/// move from it: 8 bytes a configuration. Fronts are popped in the order the single solver's
/// queue pops them (each front in the order its configurations were created, and before the
/// first removal no configuration is removal-capable), so the first discoverer is the single
/// solver's parent. The path is then replayed from the root, move by move; it comes with the
/// target's removal.
pub(crate) fn first_removal_path(
    cache: &mut MovementCache,
    ws: &mut Workspace,
    pieces: &[u8],
    root: &[[i16; 3]],
    budget: &mut Budget,
) -> Result<(LevelSearch, Option<(ConfigPath, Removal)>), SolveError> {
    let f = fronts(cache, ws, pieces, root, budget, true)?;
    let (Some(mut at), Some(removal)) = (f.target, f.removal) else { return Ok((f.found, None)) };
    let mut moves = Vec::with_capacity(f.trail.len());
    for front in f.trail.iter().rev() {
        let (parent, m) = front[at as usize];
        moves.push(m);
        at = parent;
    }
    let n = pieces.len();
    let mut path = vec![root.to_vec()];
    let mut next = root.to_vec();
    for &m in moves.iter().rev() {
        let config = path.last().expect("invariant: the root is there").clone();
        ws.prepare(cache, pieces, &config);
        expand(ws, n);
        ws.moves[m as usize].apply(&config, &mut next);
        path.push(next.clone());
    }
    Ok((f.found, Some((path, removal))))
}

/// What [`fronts`] found.
struct FrontSearch {
    found: LevelSearch,
    /// Per front after the root's: (index of the first discoverer in the front before, number
    /// of its move), when asked for.
    trail: Vec<Vec<(u32, u32)>>,
    /// The index of the first removal-capable configuration in the last front.
    target: Option<u32>,
    /// Its removal.
    removal: Option<Removal>,
}

/// The three-front search of the module docs, recording the trail when `record`.
fn fronts(
    cache: &mut MovementCache,
    ws: &mut Workspace,
    pieces: &[u8],
    root: &[[i16; 3]],
    budget: &mut Budget,
    record: bool,
) -> Result<FrontSearch, SolveError> {
    let n = pieces.len();
    let (mut previous, mut current, mut next) = (Front::new(n), Front::new(n), Front::new(n));
    budget.spend(1)?;
    current.insert(hash_of(root), root);
    let (mut explored, mut peak) = (1, 1);
    let mut config = root.to_vec();
    let mut neighbour = root.to_vec();
    let mut trail: Vec<Vec<(u32, u32)>> = Vec::new();
    let mut discovered: Vec<(u32, u32)> = Vec::new();
    for depth in 0.. {
        if current.len() == 0 {
            let found = LevelSearch { level: None, explored, peak };
            return Ok(FrontSearch { found, trail, target: None, removal: None });
        }
        for i in 0..current.len() {
            config.copy_from_slice(current.get(i));
            ws.prepare(cache, pieces, &config);
            if let Some(removal) = expand(ws, n) {
                let found = LevelSearch { level: Some(depth + 1), explored, peak };
                return Ok(FrontSearch { found, trail, target: Some(i as u32), removal: Some(removal) });
            }
            budget.expanded(ws.moves.len())?;
            for (m, mv) in ws.moves.iter().enumerate() {
                mv.apply(&config, &mut neighbour);
                let hash = hash_of(&neighbour);
                if previous.contains(hash, &neighbour)
                    || current.contains(hash, &neighbour)
                    || next.contains(hash, &neighbour)
                {
                    continue;
                }
                budget.spend(1)?;
                next.insert(hash, &neighbour);
                if record {
                    discovered.push((i as u32, m as u32));
                }
                explored += 1;
            }
        }
        peak = peak.max(previous.len() + current.len() + next.len());
        if record {
            trail.push(std::mem::take(&mut discovered));
        }
        std::mem::swap(&mut previous, &mut current);
        std::mem::swap(&mut current, &mut next);
        next.clear();
    }
    unreachable!("the loop returns")
}
