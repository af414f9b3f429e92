//! The JSON object `interlock analyze --json` prints for every file.

use interlock_model::Puzzle;
use interlock_solver::{Analysis, Completion, SolveError};
use serde::Serialize;

/// What one analysed file came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum State {
    /// A group can be removed and the assembled puzzle interlocks (docs/notes/solver.md §5).
    Interlocking,
    /// A group can be removed but the assembled puzzle does not interlock.
    NotInterlocking,
    /// No group can ever be removed.
    NoRemoval,
    /// The configuration budget ran out.
    TooLarge,
    /// The time limit came before the analysis ended.
    Stopped,
    /// The file could not be read or analysed.
    Error,
}

/// Kernel graph sizes (paper convention).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
pub struct KernelSizes {
    /// Nodes incl. one pseudo node per target.
    pub nodes: usize,
    /// Edges incl. one pseudo edge per target.
    pub edges: usize,
    /// Targets.
    pub targets: usize,
}

/// How much of a maze the kernel graph is ([`interlock_solver::MazeStats`]).
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct KernelMaze {
    /// Configurations on some shortest path from the assembled state to a nearest target.
    pub on_shortest_paths: usize,
    /// Configurations on none: every move into them leads away from a shortest solution.
    pub dead_ends: usize,
    /// Links at each configuration of the chosen shortest path, assembled state first.
    pub branching: Vec<usize>,
    /// Their mean.
    pub mean_branching: f64,
}

impl KernelMaze {
    /// The maze of `analysis`'s kernel graph, when it was built whole and has a target.
    pub fn of(analysis: &Analysis) -> Option<KernelMaze> {
        analysis.kernel.maze().map(|m| KernelMaze {
            on_shortest_paths: m.on_shortest_paths,
            dead_ends: m.dead_ends,
            mean_branching: (m.mean_branching() * 1000.0).round() / 1000.0,
            branching: m.branching,
        })
    }
}

/// Why a report has no kernel graph sizes although the level is known.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum KernelGraphStatus {
    /// The kernel graph has more configurations than its budget
    /// ([`interlock_solver::SolverOptions::kernel_budget`]); the level and the plan come from
    /// the breadth-first search up to the first removal.
    OverKernelBudget,
    /// Once the level was known, the kernel graph grew past
    /// [`interlock_solver::SolverOptions::kernel_growth`] times the configurations the level
    /// needed, within its budget: not worth building unless asked for; the level and the
    /// plan are those of the whole graph.
    BeyondLevel,
}

/// Complete graph sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
pub struct CompleteSizes {
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
}

/// One plan step, pieces numbered from 1 as in the files.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
pub struct StepReport {
    /// Pieces shown moving.
    pub pieces: Vec<usize>,
    /// `+x`, `-y`, …
    pub direction: String,
    /// Cells, `null` for a removal.
    pub distance: Option<u32>,
    /// Whether the pieces leave for good.
    pub removed: bool,
}

/// The report of one file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, schemars::JsonSchema)]
pub struct FileReport {
    /// The path as given.
    pub file: String,
    /// `[W, H, D]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dims: Option<[usize; 3]>,
    /// Voxel edge lengths.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub voxel_size: Option<[f64; 3]>,
    /// K.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pieces: Option<usize>,
    /// Voxels per piece.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub piece_sizes: Option<Vec<usize>>,
    /// Filled cells.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub filled_voxels: Option<usize>,
    /// Empty cells of the grid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub empty_voxels: Option<usize>,
    /// Empty cells not connected to the outside.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub holes: Option<usize>,
    /// Pieces (numbered from 1) that are not 6-connected.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub disconnected_pieces: Option<Vec<usize>>,
    /// The outcome.
    pub state: Option<State>,
    /// The authors' lock state of the assembled puzzle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lock_state: Option<&'static str>,
    /// Level of difficulty, `null` when nothing can be removed or it was not computed.
    pub level: Option<usize>,
    /// Kernel graph sizes (`null` when it was not built whole: see `kernel_graph_status`).
    pub kernel_graph: Option<KernelSizes>,
    /// Present when the level is known but the kernel graph was not built whole.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kernel_graph_status: Option<KernelGraphStatus>,
    /// Dead ends and branching of the kernel graph, when it was built whole and has a target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kernel_maze: Option<KernelMaze>,
    /// Complete graph sizes, when the disassembly finished.
    pub complete_graph: Option<CompleteSizes>,
    /// Whether the puzzle comes apart into single pieces.
    pub disassemblable: Option<bool>,
    /// The disassembly plan (as far as it got).
    pub plan: Vec<StepReport>,
    /// With `--rotations`: the level when groups may also turn a quarter turn (at the printed
    /// gap and bevel of `rotations`), `null` when nothing can come out or the search stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level_with_rotations: Option<Option<usize>>,
    /// With `--rotations`: the search with turns and its plan.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotations: Option<crate::RotationReport>,
    /// Warnings about the input.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// Why the file failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

impl StepReport {
    /// The report of a plan step.
    pub fn of(step: &interlock_solver::PlanStep) -> StepReport {
        StepReport {
            pieces: step.pieces.iter().map(|p| p + 1).collect(),
            direction: step.direction.to_string(),
            distance: step.distance,
            removed: step.removed,
        }
    }
}

impl KernelSizes {
    /// The kernel graph sizes of `analysis`, when its kernel graph was built whole.
    pub fn of(analysis: &Analysis) -> Option<KernelSizes> {
        analysis.kernel_stats().map(|k| KernelSizes { nodes: k.nodes, edges: k.edges, targets: k.targets })
    }
}

impl CompleteSizes {
    /// The complete graph sizes of `analysis`, when its disassembly finished.
    pub fn of(analysis: &Analysis) -> Option<CompleteSizes> {
        analysis.complete_stats().map(|c| CompleteSizes { nodes: c.nodes, edges: c.edges })
    }
}

impl FileReport {
    /// A report for a file that failed before or during analysis.
    pub fn failed(file: &str, puzzle: Option<&Puzzle>, error: String, state: State) -> FileReport {
        let mut r = puzzle
            .map(|p| FileReport::describe(file, p))
            .unwrap_or_else(|| FileReport { file: file.to_string(), ..Default::default() });
        r.state = Some(state);
        r.error = Some(error);
        r
    }

    /// The input facts of `puzzle`, without analysis.
    pub fn describe(file: &str, puzzle: &Puzzle) -> FileReport {
        let disconnected: Vec<usize> = puzzle.disconnected_pieces().into_iter().map(|p| p + 1).collect();
        let warnings = disconnected.iter().map(|p| format!("piece {p} is not 6-connected")).collect();
        FileReport {
            file: file.to_string(),
            dims: Some(puzzle.dims().as_array()),
            voxel_size: Some(puzzle.voxel_size()),
            pieces: Some(puzzle.num_pieces()),
            piece_sizes: Some(puzzle.piece_sizes()),
            filled_voxels: Some(puzzle.filled_voxels()),
            empty_voxels: Some(puzzle.empty_voxels()),
            holes: Some(puzzle.holes()),
            disconnected_pieces: Some(disconnected),
            warnings,
            ..Default::default()
        }
    }

    /// The full report of an analysed puzzle.
    pub fn analysed(file: &str, puzzle: &Puzzle, analysis: &Analysis) -> FileReport {
        let mut r = FileReport::describe(file, puzzle);
        r.lock_state = Some(analysis.lock_state.name());
        r.level = analysis.level;
        r.kernel_graph = KernelSizes::of(analysis);
        r.kernel_maze = KernelMaze::of(analysis);
        if analysis.kernel.is_truncated_beyond_level() {
            r.kernel_graph_status = Some(KernelGraphStatus::BeyondLevel);
        } else if !analysis.kernel.is_complete() {
            r.kernel_graph_status = Some(KernelGraphStatus::OverKernelBudget);
        }
        r.complete_graph = CompleteSizes::of(analysis);
        r.state = Some(if analysis.level.is_none() {
            State::NoRemoval
        } else if analysis.lock_state.is_interlocking() {
            State::Interlocking
        } else {
            State::NotInterlocking
        });
        if let Some(d) = &analysis.disassembly {
            r.plan = d.plan.steps.iter().map(StepReport::of).collect();
            for kept in &d.kept_together {
                let list: Vec<String> = kept.iter().map(|p| (p + 1).to_string()).collect();
                r.warnings.push(format!("pieces {} stay together, as their piece group allows", list.join(",")));
            }
            match &d.completion {
                Completion::Complete => r.disassemblable = Some(true),
                Completion::Stuck { pieces } => {
                    r.disassemblable = Some(false);
                    let list: Vec<String> = pieces.iter().map(|p| (p + 1).to_string()).collect();
                    r.warnings
                        .push(format!("pieces {} cannot be taken apart after the earlier removals", list.join(",")));
                }
                Completion::TooLarge(e) => {
                    r.state = Some(State::TooLarge);
                    r.error = Some(format!("complete disassembly: {e}"));
                }
            }
        } else {
            r.disassemblable = Some(false);
        }
        r
    }

    /// The report for a solver error on a readable puzzle.
    pub fn solver_failed(file: &str, puzzle: &Puzzle, e: &SolveError) -> FileReport {
        let state = match e {
            SolveError::GraphTooLarge { .. } => State::TooLarge,
            SolveError::TimeLimit { .. } | SolveError::Cancelled { .. } => State::Stopped,
            _ => State::Error,
        };
        FileReport::failed(file, Some(puzzle), e.to_string(), state)
    }

    /// One line of JSON.
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("invariant: reports serialise")
    }
}
