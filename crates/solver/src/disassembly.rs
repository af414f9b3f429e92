//! The complete disassembly after the first removal (docs/notes/solver.md §4).
//!
//! Starting from the chosen target, the puzzle splits into the pieces that stay and the group
//! that leaves. The staying part is searched again from where it is, up to its first
//! removal-capable configuration, and split again, until one piece is left; every group of two
//! or more pieces that left is put aside and afterwards taken apart the same way (the part that
//! stays first, then the one that leaves). In each sub-search the highest-numbered piece is
//! pinned. Like the authors' method this is greedy: a sub-search keeps its first removal and
//! never backtracks, so a part that then cannot be taken apart makes the puzzle
//! "not disassemblable" although another order might have worked.

use std::collections::VecDeque;

use crate::expand::Workspace;
use crate::movement_cache::MovementCache;
use crate::plan::Plan;
use crate::search::{NodeId, SearchGraph, SearchMode, search};
use crate::{Budget, SolveError};

/// Which graph a node lives in: the kernel graph or one of the sub-searches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GraphRef {
    /// The kernel graph.
    Kernel,
    /// `parts[i]` of the [`Disassembly`].
    Part(usize),
}

/// One side of a separation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SeparatedPart {
    /// A single piece (0-based) at its offset: a leaf of the complete graph.
    Piece {
        /// The piece.
        piece: usize,
        /// Its offset when it came free.
        offset: [i16; 3],
    },
    /// Two or more pieces, taken apart by the sub-search `parts[index]` (its root is node 0).
    Assembly {
        /// The index into [`Disassembly::parts`].
        index: usize,
    },
    /// Two or more pieces whose sub-search was never run (the disassembly stopped earlier).
    Pending {
        /// The pieces.
        pieces: Vec<usize>,
    },
}

/// A removal: the configuration it happens in and the two parts it leaves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Separation {
    /// Where the removal happens.
    pub graph: GraphRef,
    /// The removal-capable configuration.
    pub node: NodeId,
    /// The pieces that stay.
    pub remaining: SeparatedPart,
    /// The group that leaves.
    pub removed: SeparatedPart,
}

/// How far the complete disassembly got.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Completion {
    /// Every piece came apart.
    Complete,
    /// A part of two or more pieces has no removable group: the puzzle cannot be taken apart
    /// with this (greedy) order.
    Stuck {
        /// The pieces of that part (0-based).
        pieces: Vec<usize>,
    },
    /// The budget ran out.
    TooLarge(SolveError),
}

impl std::fmt::Display for Completion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Completion::Complete => f.write_str("every piece comes apart"),
            Completion::Stuck { pieces } => {
                let names: Vec<String> = pieces.iter().map(|p| (p + 1).to_string()).collect();
                write!(f, "pieces {} stay locked together", names.join(", "))
            }
            Completion::TooLarge(e) => write!(f, "{e}"),
        }
    }
}

/// Complete-graph node and edge counts (Table 1's complete graph), the kernel's real nodes
/// included, pseudo nodes not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GraphStats {
    /// Configurations, single pieces included.
    pub nodes: usize,
    /// Distinct undirected links, the two links of every separation included.
    pub edges: usize,
}

/// The sub-searches, separations and plan that take a puzzle apart after the kernel phase.
#[derive(Clone, Debug)]
pub struct Disassembly {
    /// The sub-searches in the order they ran.
    pub parts: Vec<SearchGraph>,
    /// The separations in the order they happened.
    pub separations: Vec<Separation>,
    /// The plan: kernel moves and removal, then every later step.
    pub plan: Plan,
    /// Parts that could not be taken apart but whose pieces (0-based) share a piece group, so
    /// they may stay together ([`crate::SolverOptions::groups`]).
    pub kept_together: Vec<Vec<usize>>,
    /// Whether it finished.
    pub completion: Completion,
}

impl Disassembly {
    /// The graph a [`GraphRef`] names.
    pub fn graph<'a>(&'a self, kernel: &'a SearchGraph, which: GraphRef) -> &'a SearchGraph {
        match which {
            GraphRef::Kernel => kernel,
            GraphRef::Part(i) => &self.parts[i],
        }
    }

    /// Counts of the complete graph whose kernel part is `kernel`.
    pub fn stats(&self, kernel: &SearchGraph) -> GraphStats {
        self.stats_given(kernel.len(), kernel.num_edges())
    }

    /// Counts of the complete graph whose kernel part has `configurations` and `links` (no
    /// pseudo nodes): for a kernel graph counted elsewhere (over a cluster), this disassembly
    /// having started from its nearest target.
    pub fn stats_given(&self, configurations: usize, links: usize) -> GraphStats {
        let singles = self
            .separations
            .iter()
            .flat_map(|s| [&s.remaining, &s.removed])
            .filter(|p| !matches!(p, SeparatedPart::Assembly { .. }))
            .count();
        GraphStats {
            nodes: configurations + self.parts.iter().map(SearchGraph::len).sum::<usize>() + singles,
            edges: links + self.parts.iter().map(SearchGraph::num_edges).sum::<usize>() + 2 * self.separations.len(),
        }
    }
}

/// A part waiting for its sub-search.
struct PendingPart {
    pieces: Vec<u8>,
    offsets: Vec<[i16; 3]>,
    /// Where to record the sub-search index once it runs.
    separation: usize,
    removed_side: bool,
}

struct Run<'a> {
    cache: &'a mut MovementCache,
    ws: &'a mut Workspace,
    budget: &'a mut Budget,
    /// Piece groups (per piece, 0 none).
    groups: &'a [u32],
    out: Disassembly,
}

/// Takes the puzzle apart from the kernel's chosen `target`.
/// Takes the puzzle apart from `target` of `kernel`; `groups` as in
/// [`crate::SolverOptions::groups`].
pub(crate) fn disassemble(
    cache: &mut MovementCache,
    ws: &mut Workspace,
    budget: &mut Budget,
    kernel: &SearchGraph,
    target: NodeId,
    groups: &[u32],
) -> Disassembly {
    let mut run = Run {
        cache,
        ws,
        budget,
        groups,
        out: Disassembly {
            parts: Vec::new(),
            separations: Vec::new(),
            plan: Plan::default(),
            kept_together: Vec::new(),
            completion: Completion::Complete,
        },
    };
    run.out.plan.push_path_and_removal(kernel, target);
    if let Err(c) = run.all(kernel, target) {
        run.out.completion = c;
    }
    run.out
}

impl Run<'_> {
    fn all(&mut self, kernel: &SearchGraph, target: NodeId) -> Result<(), Completion> {
        let mut deferred = VecDeque::new();
        // The main chain: keep taking apart what stays, put removed groups aside.
        let (mut remaining, removed) = split(kernel, GraphRef::Kernel, target, &mut self.out.separations);
        deferred.extend(removed);
        while let Some(part) = remaining.take() {
            let (r, x) = self.sub_search_and_split(part)?;
            remaining = r;
            deferred.extend(x);
        }
        for part in deferred {
            self.take_apart(part)?;
        }
        Ok(())
    }

    /// Takes a put-aside group apart: what stays first, then what leaves.
    fn take_apart(&mut self, part: PendingPart) -> Result<(), Completion> {
        let (r, x) = self.sub_search_and_split(part)?;
        for p in r.into_iter().chain(x) {
            self.take_apart(p)?;
        }
        Ok(())
    }

    /// Searches `part` up to its first removal, records it and its plan steps, and splits it
    /// there.
    fn sub_search_and_split(
        &mut self,
        part: PendingPart,
    ) -> Result<(Option<PendingPart>, Option<PendingPart>), Completion> {
        let pieces_list: Vec<usize> = part.pieces.iter().map(|&p| p as usize).collect();
        let graph = search(self.cache, self.ws, part.pieces, part.offsets, SearchMode::StopAtFirstRemoval, self.budget)
            .map_err(Completion::TooLarge)?;
        let index = self.out.parts.len();
        let sep = &mut self.out.separations[part.separation];
        let side = if part.removed_side { &mut sep.removed } else { &mut sep.remaining };
        *side = SeparatedPart::Assembly { index };
        let stop = graph.first_removal();
        if let Some(stop) = stop {
            self.out.plan.push_path_and_removal(&graph, stop);
        }
        self.out.parts.push(graph);
        let Some(stop) = stop else {
            // A part that stays together is allowed when its pieces share a group.
            let group = |p: usize| self.groups.get(p).copied().unwrap_or(0);
            if group(pieces_list[0]) != 0 && pieces_list.iter().all(|&p| group(p) == group(pieces_list[0])) {
                self.out.kept_together.push(pieces_list);
                return Ok((None, None));
            }
            return Err(Completion::Stuck { pieces: pieces_list });
        };
        Ok(split(&self.out.parts[index], GraphRef::Part(index), stop, &mut self.out.separations))
    }
}

/// Records the separation at `node` and returns the parts of two or more pieces still to be
/// taken apart: (what stays, what leaves).
fn split(
    graph: &SearchGraph,
    which: GraphRef,
    node: NodeId,
    separations: &mut Vec<Separation>,
) -> (Option<PendingPart>, Option<PendingPart>) {
    let removal = graph.removal(node).expect("invariant: splitting at a removal");
    let offsets = graph.offsets(node);
    let index = separations.len();
    let side = |removed_side: bool| {
        let (pieces, offs): (Vec<u8>, Vec<[i16; 3]>) = graph
            .pieces()
            .iter()
            .zip(offsets)
            .enumerate()
            .filter(|(i, _)| (removal.group & (1 << i) != 0) == removed_side)
            .map(|(_, (&p, &o))| (p, o))
            .unzip();
        if pieces.len() == 1 {
            (SeparatedPart::Piece { piece: pieces[0] as usize, offset: offs[0] }, None)
        } else {
            let list = pieces.iter().map(|&p| p as usize).collect();
            (
                SeparatedPart::Pending { pieces: list },
                Some(PendingPart { pieces, offsets: offs, separation: index, removed_side }),
            )
        }
    };
    let (remaining, r) = side(false);
    let (removed, x) = side(true);
    separations.push(Separation { graph: which, node, remaining, removed });
    (r, x)
}
