//! The kernel disassembly graph and the level of difficulty (docs/notes/solver.md §3).
//!
//! The kernel graph holds every configuration reachable from the assembled state with all K
//! pieces present. A configuration from which some group can be removed is a *target* and is
//! not expanded; the neighbours a target generated before its removable group turned up stay in
//! the graph, unexpanded and not counted as targets. The level is the BFS distance from the
//! assembled state to the nearest target, plus one for the removal itself.

use crate::search::{NodeId, SearchGraph};

/// G_N / G_E / G_T of the paper's Table 1, counted the way the paper and the shipped `.dot`
/// files count them: one pseudo node and one pseudo edge per target included.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KernelStats {
    /// Configurations plus one pseudo node per target.
    pub nodes: usize,
    /// Links plus one pseudo edge per target.
    pub edges: usize,
    /// Expanded removal-capable configurations.
    pub targets: usize,
}

/// How much of a maze the kernel graph is (the paper's user study found two puzzles of the same
/// level took five times as long to solve when one kernel graph had 307 nodes and the other 11:
/// more configurations to get lost in).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MazeStats {
    /// Configurations on some shortest path from the assembled state to a nearest target
    /// (a target at distance level − 1).
    pub on_shortest_paths: usize,
    /// Configurations on none: every move into them leads away from a shortest solution.
    pub dead_ends: usize,
    /// Along the chosen shortest path (assembled state first, nearest target last), the links
    /// at each configuration: the moves a solver can choose from there.
    pub branching: Vec<usize>,
}

impl MazeStats {
    /// The mean of [`MazeStats::branching`].
    pub fn mean_branching(&self) -> f64 {
        self.branching.iter().sum::<usize>() as f64 / self.branching.len().max(1) as f64
    }
}

/// The kernel graph of a puzzle: the full-phase search from the assembled state.
#[derive(Clone, Debug)]
pub struct KernelGraph {
    graph: SearchGraph,
}

impl KernelGraph {
    pub(crate) fn new(graph: SearchGraph) -> KernelGraph {
        KernelGraph { graph }
    }

    /// The underlying search graph.
    pub fn graph(&self) -> &SearchGraph {
        &self.graph
    }

    /// Whether this is the whole kernel graph; otherwise it is the breadth-first search up to
    /// the first removal (see [`crate::SolverOptions::kernel_budget`]): the level, target and
    /// path are right, the counts are not the kernel graph's.
    pub fn is_complete(&self) -> bool {
        !self.graph.is_truncated()
    }

    /// Whether it is not the whole kernel graph because that grew past
    /// [`crate::SolverOptions::kernel_growth`] times the part its level needed.
    pub fn is_truncated_beyond_level(&self) -> bool {
        self.graph.is_truncated_beyond_level()
    }

    /// Node and edge counts in the paper's convention (of the graph built: see
    /// [`KernelGraph::is_complete`]).
    pub fn stats(&self) -> KernelStats {
        let targets = self.graph.targets().count();
        KernelStats { nodes: self.graph.len() + targets, edges: self.graph.num_edges() + targets, targets }
    }

    /// The chosen target: the first target in BFS order, which is the nearest.
    pub fn nearest_target(&self) -> Option<NodeId> {
        self.graph.first_removal()
    }

    /// The level of difficulty: fewest moves to take out the first subassembly, the removal
    /// included; `None` when no group can ever be removed.
    pub fn level(&self) -> Option<usize> {
        self.nearest_target().map(|t| self.graph.depth(t) as usize + 1)
    }

    /// The maze statistics of a whole kernel graph with a target (`None` otherwise). A
    /// configuration `v` is on a shortest path to a nearest target when its depth plus its
    /// distance to the nearest targets is their depth (two breadth-first searches).
    pub fn maze(&self) -> Option<MazeStats> {
        let g = &self.graph;
        let target = self.nearest_target().filter(|_| self.is_complete())?;
        let depth = g.depth(target);
        let nearest: Vec<NodeId> = g.targets().filter(|&t| g.depth(t) == depth).collect();
        let to_nearest = g.distances_from(nearest);
        let on_shortest_paths =
            (0..g.len() as NodeId).filter(|&v| to_nearest[v as usize].is_some_and(|d| g.depth(v) + d == depth)).count();
        let adjacency = g.adjacency();
        let branching = g.path_to(target).iter().map(|&v| adjacency[v as usize].len()).collect();
        Some(MazeStats { on_shortest_paths, dead_ends: g.len() - on_shortest_paths, branching })
    }
}
