//! Breadth-first search over the configurations of one (sub)assembly: the building block of
//! the kernel graph (docs/notes/solver.md §3) and of every step of the complete disassembly (§4 there).
//!
//! Configurations are stored as flat `i16` offset triples in one arena and deduplicated with a
//! hash table of (packed key, arena index) pairs, so a node costs `6·n` bytes plus its bookkeeping; the authors'
//! code keeps heap objects and finds duplicates by a linear scan. The queue holds every node once
//! (the authors queue duplicates and re-expand them, which changes nothing but time).
//!
//! Links are kept without a set of all seen pairs: moves are reversible, so the link between `a`
//! and `b` is met once from each end, and it is recorded from the end expanded first (the other
//! end is then not expanded yet). The exception is a node where a group can be removed: its
//! expansion stops at the removal ([`expand`]), so it may not have met all its links; the few
//! links recorded from such nodes are kept in a set and checked. A per-node stamp drops a second
//! move from one node to the same neighbour. Small configurations are found by a key packed into
//! the hash table ([`Packing`]).
//!
//! A large graph is memory-bound: every link is a lookup at a random place of a table of 10^7
//! configurations and a read of the per-node marks of the node it finds. So the queue is worked
//! off in batches (expand the next nodes, look all their neighbours up at once in the table's
//! order, then record the links node by node as before), and what a link asks of its node is
//! one 8-byte [`Mark`], prefetched a few links ahead. Memory per configuration and links per
//! second stay flat from 10^4 to 10^7 configurations (`cargo bench -p interlock-solver --bench
//! growth`).

use std::collections::VecDeque;
use std::hash::Hasher;

use rustc_hash::{FxHashSet, FxHasher};

use crate::expand::{Removal, Workspace, expand};
use crate::movement_cache::MovementCache;
use crate::node_table::{MISSING, NodeTable, UNPACKED};
use crate::{Budget, SolveError};

/// Where a search stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SearchMode {
    /// Expand everything reachable; removal-capable nodes are leaves (the kernel graph).
    Exhaustive,
    /// Stop at the first removal-capable node popped (each sub-search of docs/notes/solver.md §4).
    StopAtFirstRemoval,
    /// [`SearchMode::Exhaustive`] while the graph has at most this many configurations; past
    /// that, [`SearchMode::StopAtFirstRemoval`] (or stop at once when the first removal is
    /// already known), and the graph is marked [`SearchGraph::is_truncated`]. Both searches pop
    /// configurations in the same order up to the first removal, so the level and the chosen
    /// target are those of the whole kernel graph.
    ExhaustiveWithin(usize),
    /// [`SearchMode::Exhaustive`] while the graph has at most `limit` configurations; past
    /// that, stop at once, marked [`SearchGraph::is_truncated`] (with the first removal if it
    /// was already popped): for [`crate::Solver::analyze`], which then takes the level and the
    /// plan from the search of [`crate::Solver::analyze_path`], holding 8 bytes a
    /// configuration instead of the graph. With `growth`, the first removal lowers the limit to
    /// [`crate::KernelGrowth::limit`] of the configurations created so far.
    ExhaustiveUpTo { limit: usize, growth: Option<crate::KernelGrowth> },
    /// [`SearchMode::Exhaustive`] unless the first removal comes at a level (depth + 1) below
    /// this one: then stop at once, marked [`SearchGraph::is_truncated`]. Breadth-first order
    /// pops the nearest target first, so the stop decides "level below the bound" exactly and a
    /// designer rejects most of its candidates after a fraction of their kernel graph.
    ExhaustiveAtLevel(usize),
}

/// Index of a node in its [`SearchGraph`], in creation order.
pub type NodeId = u32;

const NO_PARENT: NodeId = NodeId::MAX;

/// The configurations one search created and the links between them.
#[derive(Clone, Debug)]
pub struct SearchGraph {
    pieces: Vec<u8>,
    offsets: Vec<[i16; 3]>,
    edges: Vec<[NodeId; 2]>,
    parent: Vec<NodeId>,
    depth: Vec<u32>,
    removal: Vec<Option<Removal>>,
    expanded: Vec<bool>,
    first_removal: Option<NodeId>,
    truncated: bool,
    truncated_beyond_level: bool,
}

impl SearchGraph {
    /// Whether a search with a kernel budget ([`crate::SolverOptions::kernel_budget`]) stopped before it had every
    /// configuration: the graph then holds the breadth-first search up to the first removal
    /// (the level, the target and the path to it are right; the sizes are not the kernel's).
    pub fn is_truncated(&self) -> bool {
        self.truncated
    }

    /// Whether it was truncated by [`crate::SolverOptions::kernel_growth`]: the graph grew past
    /// that many times what it held at the first removal (and past the floor), within the
    /// kernel budget.
    pub fn is_truncated_beyond_level(&self) -> bool {
        self.truncated_beyond_level
    }

    /// Global indices (0-based) of the pieces of this (sub)assembly, ascending; the last one is
    /// pinned.
    pub fn pieces(&self) -> &[u8] {
        &self.pieces
    }

    /// Number of configurations.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Whether the graph is empty (never: the root is always there).
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// Number of distinct undirected links.
    pub fn num_edges(&self) -> usize {
        self.edges.len()
    }

    /// The links in creation order.
    pub fn edges(&self) -> &[[NodeId; 2]] {
        &self.edges
    }

    /// Offsets of every listed piece in `node`, relative to the assembled state.
    pub fn offsets(&self, node: NodeId) -> &[[i16; 3]] {
        let n = self.pieces.len();
        &self.offsets[node as usize * n..(node as usize + 1) * n]
    }

    /// The node that created `node`, on a shortest path from the root.
    pub fn parent(&self, node: NodeId) -> Option<NodeId> {
        Some(self.parent[node as usize]).filter(|&p| p != NO_PARENT)
    }

    /// BFS depth of `node` when it was created.
    pub fn depth(&self, node: NodeId) -> u32 {
        self.depth[node as usize]
    }

    /// The largest creation depth: how far the search got from the assembled state.
    pub fn max_depth(&self) -> u32 {
        self.depth.iter().copied().max().unwrap_or(0)
    }

    /// The removable group found at `node` when it was expanded, if any.
    pub fn removal(&self, node: NodeId) -> Option<Removal> {
        self.removal[node as usize]
    }

    /// Whether `node` was expanded (nodes that only a target generated are not).
    pub fn is_expanded(&self, node: NodeId) -> bool {
        self.expanded[node as usize]
    }

    /// The first removal-capable node in BFS order: the chosen target.
    pub fn first_removal(&self) -> Option<NodeId> {
        self.first_removal
    }

    /// Expanded removal-capable nodes: the targets.
    pub fn targets(&self) -> impl Iterator<Item = NodeId> + '_ {
        (0..self.len() as NodeId).filter(|&v| self.removal[v as usize].is_some())
    }

    /// Every node's neighbours along the links, in the order the links were made (the one
    /// adjacency list that the graph files, pictures and the viewer all walk).
    pub fn adjacency(&self) -> Vec<Vec<NodeId>> {
        let mut adjacency = vec![Vec::new(); self.len()];
        for &[a, b] in &self.edges {
            adjacency[a as usize].push(b);
            adjacency[b as usize].push(a);
        }
        adjacency
    }

    /// Fewest links from any of `sources` to every node (`None`: not connected to them).
    pub fn distances_from(&self, sources: impl IntoIterator<Item = NodeId>) -> Vec<Option<u32>> {
        let adjacency = self.adjacency();
        let mut dist: Vec<Option<u32>> = vec![None; self.len()];
        let mut queue = VecDeque::new();
        for s in sources {
            if dist[s as usize].is_none() {
                dist[s as usize] = Some(0);
                queue.push_back(s);
            }
        }
        while let Some(v) = queue.pop_front() {
            let d = dist[v as usize].unwrap_or(0);
            for &w in &adjacency[v as usize] {
                if dist[w as usize].is_none() {
                    dist[w as usize] = Some(d + 1);
                    queue.push_back(w);
                }
            }
        }
        dist
    }

    /// The nodes from the root to `node` along creation links.
    pub fn path_to(&self, node: NodeId) -> Vec<NodeId> {
        let mut path = vec![node];
        let mut v = node;
        while let Some(p) = self.parent(v) {
            path.push(p);
            v = p;
        }
        path.reverse();
        path
    }
}

impl SearchGraph {
    /// A graph of one path, `path[0]` the root, each configuration the parent of the next, the
    /// last one removal-capable with `removal` (what [`crate::Solver::analyze_path`] found):
    /// marked truncated, since it is not the kernel graph.
    pub(crate) fn from_path(pieces: Vec<u8>, path: &[Vec<[i16; 3]>], removal: Option<Removal>) -> SearchGraph {
        let len = path.len();
        let mut removals = vec![None; len];
        if let Some(last) = removals.last_mut() {
            *last = removal;
        }
        SearchGraph {
            pieces,
            offsets: path.iter().flatten().copied().collect(),
            edges: (1..len).map(|i| [i as NodeId - 1, i as NodeId]).collect(),
            parent: (0..len).map(|i| if i == 0 { NO_PARENT } else { i as NodeId - 1 }).collect(),
            depth: (0..len as u32).collect(),
            removal: removals,
            expanded: vec![true; len],
            first_removal: removal.is_some().then(|| len as NodeId - 1),
            truncated: true,
            truncated_beyond_level: false,
        }
    }
}

/// A configuration's key in the hash table when it is not packed (compared in the arena).
const NOT_PACKED: u64 = u64::MAX;

/// Packs the offsets of the movable pieces (all but the last, which no move of a search
/// touches) into 63 bits when they fit, so that a probe of the hash table compares the key it
/// holds instead of reading the configuration from the arena: at 10^7 configurations the arena
/// read is a cache miss per link. Configurations that do not fit (many pieces, far offsets) keep
/// [`NOT_PACKED`] and are compared in the arena as before.
#[derive(Clone, Copy, Debug)]
struct Packing {
    /// Bits per coordinate (0: never packed).
    bits: u32,
    movable: usize,
}

impl Packing {
    fn new(pieces: usize) -> Packing {
        let movable = pieces.saturating_sub(1);
        let coordinates = 3 * movable as u32;
        let bits = 63u32.checked_div(coordinates).map_or(0, |b| b.min(16));
        Packing { bits: if bits >= 4 { bits } else { 0 }, movable }
    }

    fn key(&self, offsets: &[[i16; 3]]) -> u64 {
        if self.bits == 0 {
            return if self.movable == 0 { 0 } else { NOT_PACKED };
        }
        let bias = 1i32 << (self.bits - 1);
        let mut key = 0u64;
        for o in &offsets[..self.movable] {
            for &c in o {
                let v = i32::from(c) + bias;
                if !(0..1 << self.bits).contains(&v) {
                    return NOT_PACKED;
                }
                key = key << self.bits | v as u64;
            }
        }
        key
    }
}

/// The table tag of a configuration with `key` (see [`Packing`]) and `offsets`: the key, or
/// for one that does not pack the hash of its offsets, top bit set ([`crate::node_table`]).
fn tag_of(key: u64, offsets: &[[i16; 3]]) -> u64 {
    if key == NOT_PACKED { hash_offsets(offsets) | UNPACKED } else { key }
}

/// The Fx hash of a configuration's offsets (also the three-front level search's hash).
pub(crate) fn hash_offsets(offsets: &[[i16; 3]]) -> u64 {
    let mut h = FxHasher::default();
    for o in offsets {
        h.write_u64((o[0] as u16 as u64) | (o[1] as u16 as u64) << 16 | (o[2] as u16 as u64) << 32);
    }
    h.finish()
}

/// Buffers of one search, kept in the [`Workspace`] so that searching allocates only the graph
/// it returns.
#[derive(Default)]
pub(crate) struct SearchScratch {
    table: NodeTable,
    /// The nodes of a batch: each with its removal and the end of its neighbours in `tags`.
    batch: Vec<(NodeId, Option<Removal>, usize)>,
    /// The neighbours of the batch's configurations, their tags and the nodes found for them.
    neighbours: Vec<[i16; 3]>,
    tags: Vec<u64>,
    found: Vec<NodeId>,
    order: Vec<(u64, u32)>,
    counts: Vec<u32>,
    /// Per node, what the search asks of it at every link that reaches it, in one place.
    marks: Vec<Mark>,
    /// Links recorded while expanding a node with a removal (whose move list is partial).
    from_removal_nodes: FxHashSet<u64>,
    queue: VecDeque<NodeId>,
    current: Vec<[i16; 3]>,
    neighbour: Vec<[i16; 3]>,
    reached: Vec<NodeId>,
}

/// Runs the search of docs/notes/solver.md §3 (or §4) from `root` for the listed `pieces`.
pub(crate) fn search(
    cache: &mut MovementCache,
    ws: &mut Workspace,
    pieces: Vec<u8>,
    root: Vec<[i16; 3]>,
    mode: SearchMode,
    budget: &mut Budget,
) -> Result<SearchGraph, SolveError> {
    let mut scratch = std::mem::take(&mut ws.search);
    let result = search_with(cache, ws, &mut scratch, pieces, root, mode, budget);
    ws.search = scratch;
    result
}

fn search_with(
    cache: &mut MovementCache,
    ws: &mut Workspace,
    s: &mut SearchScratch,
    pieces: Vec<u8>,
    root: Vec<[i16; 3]>,
    mode: SearchMode,
    budget: &mut Budget,
) -> Result<SearchGraph, SolveError> {
    let n = pieces.len();
    let mut g = SearchGraph {
        pieces,
        offsets: Vec::new(),
        edges: Vec::new(),
        parent: Vec::new(),
        depth: Vec::new(),
        removal: Vec::new(),
        expanded: Vec::new(),
        first_removal: None,
        truncated: false,
        truncated_beyond_level: false,
    };
    let mut mode = mode;
    // Whether the first removal lowered the limit of `ExhaustiveUpTo`.
    let mut lowered = false;
    s.table.clear();
    s.marks.clear();
    s.from_removal_nodes.clear();
    s.queue.clear();
    s.current.clear();
    s.current.extend_from_slice(&root);
    s.neighbour.clear();
    s.neighbour.extend_from_slice(&root);

    budget.spend(1)?;
    let packing = Packing::new(n);
    let root_key = packing.key(&root);
    let root_tag = tag_of(root_key, &root);
    add_node(&mut g, &root, NO_PARENT, 0);
    s.table.insert(root_tag, 0);
    s.marks.push(Mark { queued: true, ..Mark::NEW });
    s.queue.push_back(0 as NodeId);

    // The queue is worked off in batches: the next nodes are expanded, all their neighbours
    // looked up in the table at once (in the table's order, `NodeTable::find_all`), and then
    // the nodes are taken in queue order as one at a time would; a neighbour missing before the
    // batch is looked up again, as the batch may have created it since. The nodes, their
    // numbers and links are those of a search one node at a time; a batch is at most 1/32 of
    // the graph so far, so a search that stops early has expanded little for nothing, and only
    // a table past the caches is worked off in batches.
    'search: while !s.queue.is_empty() {
        // A table that stays in the caches gains nothing from a batch (no miss worth ordering),
        // and a batch expands nodes that a search stopping at its first removal may never need
        // (the sub-searches taking 19 loose cubes apart: 111 ms in batches, 39 ms one node at a
        // time): one node at a time until the table outgrows the caches.
        let cached = s.table.is_cached();
        let batch = if cached { 1 } else { s.queue.len().min((g.len() / BATCH_SHARE).max(1)) };
        s.batch.clear();
        s.neighbours.clear();
        s.tags.clear();
        while s.batch.len() < batch && s.tags.len() < BATCH_LINKS {
            let Some(c) = s.queue.pop_front() else { break };
            s.current.copy_from_slice(g.offsets(c));
            ws.prepare(cache, &g.pieces, &s.current);
            let removal = expand(ws, n);
            budget.expanded(ws.moves.len())?;
            for m in &ws.moves {
                m.apply(&s.current, &mut s.neighbour);
                s.tags.push(tag_of(packing.key(&s.neighbour), &s.neighbour));
                s.neighbours.extend_from_slice(&s.neighbour);
            }
            s.batch.push((c, removal, s.tags.len()));
        }
        s.found.clear();
        if cached {
            // Each neighbour is then looked up once, when its link is recorded (a lookup here
            // would be repeated there for every new configuration).
            for &tag in &s.tags {
                s.table.prefetch(tag);
            }
        } else {
            let neighbours = &s.neighbours;
            s.table.find_all(
                &s.tags,
                |k, v| g.offsets(v) == &neighbours[k * n..(k + 1) * n],
                &mut s.found,
                &mut s.order,
                &mut s.counts,
            );
        }
        let mut first = 0;
        for &(c, removal, end) in &s.batch {
            if let SearchMode::ExhaustiveUpTo { limit, .. } = mode
                && g.len() > limit
            {
                g.truncated = true;
                g.truncated_beyond_level = lowered;
                break 'search;
            }
            if let SearchMode::ExhaustiveWithin(limit) = mode
                && g.len() > limit
            {
                g.truncated = true;
                if g.first_removal.is_some() {
                    break 'search;
                }
                mode = SearchMode::StopAtFirstRemoval;
            }
            g.expanded[c as usize] = true;
            s.marks[c as usize].expanded = true;
            s.reached.clear();
            for k in first..end {
                if let Some(&ahead) = s.found.get(k + MARKS_AHEAD)
                    && let Some(mark) = s.marks.get(ahead as usize)
                {
                    mem_prefetch::prefetch_write_data::<Mark, 3>(mark);
                }
                let tag = s.tags[k];
                let neighbour = &s.neighbours[k * n..(k + 1) * n];
                let found = s.found.get(k).copied().filter(|&v| v != MISSING);
                let found = found.or_else(|| s.table.find(tag, |v| g.offsets(v) == neighbour));
                let id = match found {
                    Some(v) => v,
                    None => {
                        budget.spend(1)?;
                        s.marks.push(Mark::NEW);
                        let depth = g.depth[c as usize] + 1;
                        let id = add_node(&mut g, neighbour, c, depth);
                        s.table.insert(tag, id);
                        id
                    }
                };
                let mark = &mut s.marks[id as usize];
                if mark.reached_by == c {
                    continue;
                }
                mark.reached_by = c;
                let link = (c.min(id) as u64) << 32 | c.max(id) as u64;
                let recorded = if !mark.expanded {
                    false
                } else if mark.removal {
                    s.from_removal_nodes.contains(&link)
                } else {
                    true
                };
                if !recorded {
                    g.edges.push([c, id]);
                    if removal.is_some() {
                        s.from_removal_nodes.insert(link);
                    }
                }
                s.reached.push(id);
            }
            first = end;
            if let Some(r) = removal {
                g.removal[c as usize] = Some(r);
                s.marks[c as usize].removal = true;
                if g.first_removal.is_none() {
                    g.first_removal = Some(c);
                    if let SearchMode::ExhaustiveAtLevel(level) = mode
                        && (g.depth[c as usize] as usize) + 1 < level
                    {
                        g.truncated = true;
                        break 'search;
                    }
                    if let SearchMode::ExhaustiveUpTo { limit, growth: Some(growth) } = mode {
                        let beyond = growth.limit(g.len());
                        lowered = beyond < limit;
                        mode = SearchMode::ExhaustiveUpTo { limit: limit.min(beyond), growth: None };
                    }
                }
                if mode == SearchMode::StopAtFirstRemoval {
                    break 'search;
                }
            } else {
                for &id in &s.reached {
                    if !s.marks[id as usize].queued {
                        s.marks[id as usize].queued = true;
                        s.queue.push_back(id);
                    }
                }
            }
        }
    }
    Ok(g)
}

/// What the search asks of a node at a link that reaches it: 8 bytes, one cache miss in a
/// large graph (as four arrays they were four).
#[derive(Clone, Copy)]
struct Mark {
    /// The last node whose expansion reached it (drops a repeated link).
    reached_by: NodeId,
    queued: bool,
    expanded: bool,
    /// Whether its expansion found a removal (so its moves are partial).
    removal: bool,
}

impl Mark {
    const NEW: Mark = Mark { reached_by: NO_PARENT, queued: false, expanded: false, removal: false };
}

/// Links ahead of the one being recorded whose node's [`Mark`] is prefetched.
const MARKS_AHEAD: usize = 8;

/// A batch of the search expands at most 1/this of the configurations created so far ...
const BATCH_SHARE: usize = 32;
/// ... and stops taking nodes once they have this many neighbours.
const BATCH_LINKS: usize = 1 << 20;

fn add_node(g: &mut SearchGraph, offsets: &[[i16; 3]], parent: NodeId, depth: u32) -> NodeId {
    let id = g.parent.len() as NodeId;
    g.offsets.extend_from_slice(offsets);
    g.parent.push(parent);
    g.depth.push(depth);
    g.removal.push(None);
    g.expanded.push(false);
    id
}
