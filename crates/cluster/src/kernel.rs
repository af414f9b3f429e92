//! The kernel disassembly graph counted over many workers: configurations partitioned by hash,
//! one breadth-first wave per round.
//!
//! Each worker owns the configurations whose hash falls to it and keeps only those (K offset
//! triples each, as the single solver, plus a hash and a flag byte). A round: every worker
//! expands its frontier with the solver's own [`Expander`], sends each neighbour to its owner
//! through a timely exchange, and the owners add what is new and queue it (unless it came only
//! from a removal-capable configuration, which the kernel graph does not expand past); then the
//! workers exchange their counts and stop together when no frontier is left.
//!
//! The counts are those of the single solver's search (`search.rs`), which records each
//! undirected link once: the link {c, n} is seen from c when c is expanded and n is among its
//! moves. A link seen from both ends (both expanded, each in the other's move list) is counted by
//! the owner of the smaller end (by hash, then by global id); one seen from one end only is
//! counted by the owner of the end that did not see it. Every configuration expanded without a
//! removal has all its moves, and moves are reversible, so a link from such a configuration is
//! always seen from both ends; a removal-capable one keeps the hashes of its partial move list
//! to answer. Links to configurations not yet expanded wait with them (one frontier's worth)
//! until their expansion, or the end.

use std::cell::RefCell;
use std::hash::Hasher;
use std::rc::Rc;
use std::sync::Arc;

use hashbrown::HashTable;
use interlock_model::Puzzle;
use interlock_solver::Expander;
use rustc_hash::{FxHashMap, FxHashSet, FxHasher};
use timely::dataflow::channels::pact::Exchange;
use timely::dataflow::operators::Input;
use timely::dataflow::{InputHandle, ProbeHandle};
use timely::worker::Worker;

use crate::gather::{Gather, In, collect, wait};
use crate::network::Links;

/// A configuration reached from another, sent to its owner.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Reached {
    hash: u64,
    config: Vec<i16>,
    from_hash: u64,
    from_gid: u64,
    from_removal: bool,
}

const TALLY: usize = 6;
const FRONTIER: usize = 0;
const NODES: usize = 1;
const EDGES: usize = 2;
const TARGETS: usize = 3;
const OVER_BUDGET: usize = 4;
const SETTINGS: usize = 5;

/// Expansions between two steps of the worker during a round.
const STEP_EVERY: usize = 1024;

const QUEUED: u8 = 1;
const EXPANDED: u8 = 2;
const REMOVAL: u8 = 4;

/// The kernel graph's counts, as [`interlock_solver::KernelStats`] gives them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KernelCounts {
    /// Configurations plus one pseudo node per target.
    pub nodes: u64,
    /// Links plus one pseudo edge per target.
    pub edges: u64,
    /// Expanded removal-capable configurations.
    pub targets: u64,
    /// Breadth-first waves (rounds of the exchange).
    pub rounds: u64,
    /// Configurations this worker held at the end.
    pub held: u64,
}

/// Why a distributed count ended without counts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum KernelOutcome {
    /// Done.
    Counted(KernelCounts),
    /// A worker went over its share of the budget.
    OverBudget {
        /// Configurations all workers held together when it stopped.
        held: u64,
    },
    /// The processes were started on different inputs or settings.
    Mismatch,
}

/// The hash of a configuration (the same on every process).
fn hash_config(config: &[i16]) -> u64 {
    let mut h = FxHasher::default();
    for &c in config {
        h.write_u16(c as u16);
    }
    // The low bits pick the owner: mix so that they depend on every coordinate.
    let mut z = h.finish();
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// One worker's share of the configurations.
struct Share {
    width: usize,
    table: HashTable<u32>,
    arena: Vec<i16>,
    hashes: Vec<u64>,
    flags: Vec<u8>,
    /// Removal-capable configurations: the hashes of their partial move lists.
    partial: FxHashMap<u32, FxHashSet<u64>>,
    /// Links waiting for their configuration's expansion: (from hash, from global id).
    waiting: FxHashMap<u32, Vec<(u64, u64)>>,
    frontier: Vec<u32>,
    links: u64,
    targets: u64,
    index: u64,
}

impl Share {
    fn config(&self, id: u32) -> &[i16] {
        &self.arena[id as usize * self.width..(id as usize + 1) * self.width]
    }

    fn gid(&self, id: u32) -> u64 {
        self.index << 40 | u64::from(id)
    }

    /// The id of `config`, added (unqueued) when new; whether it was new.
    fn find_or_add(&mut self, hash: u64, config: &[i16]) -> (u32, bool) {
        let (arena, width) = (&self.arena, self.width);
        if let Some(&id) = self.table.find(hash, |&v| &arena[v as usize * width..(v as usize + 1) * width] == config) {
            return (id, false);
        }
        let id = self.hashes.len() as u32;
        self.arena.extend_from_slice(config);
        self.hashes.push(hash);
        self.flags.push(0);
        let hashes = &self.hashes;
        self.table.insert_unique(hash, id, |&v| hashes[v as usize]);
        (id, true)
    }

    /// Counts the link {id, from} met from `from`'s side, as the module says.
    fn link(&mut self, id: u32, from_hash: u64, from_gid: u64) {
        let flags = self.flags[id as usize];
        if flags & EXPANDED == 0 {
            self.waiting.entry(id).or_default().push((from_hash, from_gid));
            return;
        }
        let both = flags & REMOVAL == 0 || self.partial.get(&id).is_some_and(|p| p.contains(&from_hash));
        if !both || (self.hashes[id as usize], self.gid(id)) < (from_hash, from_gid) {
            self.links += 1;
        }
    }

    /// Takes in every record that has arrived, whatever its round: which configurations exist,
    /// which are queued and which links are counted do not depend on the order records come
    /// in (a record for a configuration not expanded yet waits with it), so a round's records
    /// are absorbed as they arrive instead of piling up until its end.
    fn absorb(&mut self, received: &Rc<RefCell<Vec<(u64, Reached)>>>) {
        let batch = std::mem::take(&mut *received.borrow_mut());
        for (_, m) in batch {
            // A process started on another puzzle: skipped here, refused at the round's tally.
            if m.config.len() != self.width {
                continue;
            }
            let (id, _) = self.find_or_add(m.hash, &m.config);
            if !m.from_removal && self.flags[id as usize] & QUEUED == 0 {
                self.flags[id as usize] |= QUEUED;
                self.frontier.push(id);
            }
            self.link(id, m.from_hash, m.from_gid);
        }
    }

    /// Links that waited for `id`, now that it is expanded.
    fn settle(&mut self, id: u32) {
        if let Some(list) = self.waiting.remove(&id) {
            for (h, g) in list {
                self.link(id, h, g);
            }
        }
    }
}

/// Counts the kernel graph of `puzzle` over all workers of `worker`'s computation, each holding
/// at most `max_configs` configurations; `settings` is a hash of the input and settings, which
/// must be the same on every process. Every worker returns the same outcome.
///
/// # Panics
/// Never on input (the puzzle has been checked by the caller's [`Expander::new`]).
pub fn count_kernel(worker: &mut Worker, puzzle: &Puzzle, max_configs: u64, settings: u64) -> KernelOutcome {
    // Its own links: a worker run by the caller's timely computation has no connections of ours.
    count_kernel_watching(worker, puzzle, max_configs, settings, &Arc::default())
        .expect("invariant: connections the run does not have cannot break")
}

/// [`count_kernel`] that stops, with `None`, when a connection of `network` breaks.
pub(crate) fn count_kernel_watching(
    worker: &mut Worker,
    puzzle: &Puzzle,
    max_configs: u64,
    settings: u64,
    network: &Arc<Links>,
) -> Option<KernelOutcome> {
    let index = worker.index() as u64;
    let peers = worker.peers() as u64;
    let mut expander = Expander::new(puzzle).expect("invariant: the caller checked the puzzle");
    let n = expander.num_pieces();
    let width = 3 * n;

    // What arrived, with its round (tallies are read a round at a time; configurations are
    // absorbed as they come, see `Share::absorb`).
    let received: Rc<RefCell<Vec<(u64, Reached)>>> = Rc::default();
    let mut reach_in: In<Reached> = InputHandle::new();
    let reach_probe = ProbeHandle::new();
    worker.dataflow::<u64, _, _>(|scope| {
        let stream = scope.input_from(&mut reach_in).container::<Vec<_>>();
        collect(stream, Exchange::new(|m: &Reached| m.hash), &received, &reach_probe);
    });
    let mut tally: Gather<[u64; TALLY]> = Gather::new(worker, network);
    let mut share = Share {
        width,
        table: HashTable::new(),
        arena: Vec::new(),
        hashes: Vec::new(),
        flags: Vec::new(),
        partial: FxHashMap::default(),
        waiting: FxHashMap::default(),
        frontier: Vec::new(),
        links: 0,
        targets: 0,
        index,
    };
    let root = vec![0i16; width];
    let root_hash = hash_config(&root);
    if root_hash % peers == index {
        let (id, _) = share.find_or_add(root_hash, &root);
        share.flags[id as usize] |= QUEUED;
        share.frontier.push(id);
    }

    let mut round = 0u64;
    let mut expanded = 0usize;
    let mut seen: FxHashSet<u64> = FxHashSet::default();
    let mut neighbours: Vec<[i16; 3]> = Vec::new();
    let mut config: Vec<[i16; 3]> = vec![[0; 3]; n];
    loop {
        // Expand this worker's frontier, sending every neighbour to its owner.
        let frontier = std::mem::take(&mut share.frontier);
        for &c in &frontier {
            for (k, o) in config.iter_mut().enumerate() {
                o.copy_from_slice(&share.config(c)[3 * k..3 * k + 3]);
            }
            neighbours.clear();
            let removal = expander.expand(&config, &mut neighbours);
            share.flags[c as usize] |= EXPANDED;
            let (c_hash, c_gid) = (share.hashes[c as usize], share.gid(c));
            seen.clear();
            for m in neighbours.chunks_exact(n) {
                let flat: Vec<i16> = m.iter().flatten().copied().collect();
                let hash = hash_config(&flat);
                if !seen.insert(hash) {
                    continue;
                }
                reach_in.send(Reached {
                    hash,
                    config: flat,
                    from_hash: c_hash,
                    from_gid: c_gid,
                    from_removal: removal,
                });
            }
            if removal {
                share.flags[c as usize] |= REMOVAL;
                share.targets += 1;
                share.partial.insert(c, seen.iter().copied().collect());
            }
            share.settle(c);
            // Let the exchange move what is sent so far, so that a round's messages do not all
            // wait in buffers at once.
            expanded += 1;
            if expanded.is_multiple_of(STEP_EVERY) {
                wait(worker, network, || false)?;
                worker.step();
                share.absorb(&received);
            }
        }
        round += 1;
        reach_in.advance_to(round);
        wait(worker, network, || {
            share.absorb(&received);
            reach_probe.less_than(reach_in.time())
        })?;
        share.absorb(&received);
        // Counts to every worker, then the sums.
        let held = share.hashes.len() as u64;
        let values =
            [share.frontier.len() as u64, held, share.links, share.targets, u64::from(held > max_configs), settings];
        let all = tally.exchange(worker, vec![values])?;
        if all.iter().any(|v| v[SETTINGS] != settings) {
            return Some(KernelOutcome::Mismatch);
        }
        let sum = |k: usize| all.iter().map(|v| v[k]).sum::<u64>();
        if sum(OVER_BUDGET) > 0 {
            return Some(KernelOutcome::OverBudget { held: sum(NODES) });
        }
        if sum(FRONTIER) == 0 {
            // Links still waiting belong to configurations that were never expanded: seen
            // from one end only.
            let mut values = [0; TALLY];
            values[EDGES] = share.waiting.values().map(|v| v.len() as u64).sum();
            let links = sum(EDGES) + tally.exchange(worker, vec![values])?.iter().map(|v| v[EDGES]).sum::<u64>();
            let targets = sum(TARGETS);
            return Some(KernelOutcome::Counted(KernelCounts {
                nodes: sum(NODES) + targets,
                edges: links + targets,
                targets,
                rounds: round,
                held,
            }));
        }
    }
}
