//! What the page shows about one puzzle, computed once when the viewer starts: the pieces, the
//! analysis (level, graph sizes, plan), the kernel graph laid out, the smooth pieces when the
//! folder has them, and what the play mode needs to answer a move at once (every kernel
//! configuration and its distance to the nearest removal).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use interlock_formats::StepReport;
use interlock_mesh::{TriMesh, read_mesh, read_mesh_parts};
use interlock_model::{Direction, Puzzle, read_puzzle};
use interlock_render::{GRAPH_PALETTE, GraphLayout, hex, piece_rgb, plan_frames};
use interlock_solver::{Analysis, IllegalMove, KernelGraph, LockState, MoveOutcome, Solver, SolverOptions};
use serde_json::{Value, json};

use crate::ViewError;

/// Limits of a viewer session.
#[derive(Clone, Copy, Debug)]
pub struct ViewOptions {
    /// Configuration budget of the analysis (as `analyze --max-configs`).
    pub max_configs: usize,
    /// Largest kernel graph drawn on the page (play mode works for any size).
    pub max_graph_nodes: usize,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions { max_configs: SolverOptions::default().max_configs, max_graph_nodes: 4000 }
    }
}

/// One puzzle, analysed and ready to serve.
pub struct PuzzleView {
    /// `GET /api/puzzle`.
    pub(crate) puzzle_json: String,
    /// `GET /api/plan`.
    pub(crate) plan_json: String,
    /// `GET /api/graph`.
    pub(crate) graph_json: String,
    /// `GET /api/smooth`, when there are smooth pieces.
    pub(crate) smooth_json: Option<String>,
    /// Every kernel configuration → its node.
    nodes: HashMap<Vec<[i16; 3]>, u32>,
    /// Fewest moves from each node to a first removal, the removal included.
    to_removal: Vec<Option<u32>>,
    /// Checks moves (one at a time: the solver reuses its buffers).
    solver: Mutex<Solver>,
    num_pieces: usize,
    lock_state: LockState,
}

/// A move asked for by the page: `pieces` (0-based) slide `distance` cells along `direction`
/// from the configuration `offsets` (one per piece, the last at 0).
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveRequest {
    /// The current configuration.
    pub offsets: Vec<[i16; 3]>,
    /// The pieces to move, 0-based.
    pub pieces: Vec<usize>,
    /// `+x`, `-x`, `+y`, `-y`, `+z` or `-z`.
    pub direction: String,
    /// Cells, at least 1.
    pub distance: u32,
}

/// Why a move request is refused.
#[derive(Debug, thiserror::Error)]
pub enum MoveError {
    /// The direction is not one of the six.
    #[error("direction {0:?}: use +x, -x, +y, -y, +z or -z")]
    Direction(String),
    /// The solver says no.
    #[error(transparent)]
    Illegal(#[from] IllegalMove),
}

fn parse_direction(s: &str) -> Option<Direction> {
    Direction::ALL.into_iter().find(|d| d.to_string() == s)
}

impl PuzzleView {
    /// Loads `path`: a `.puz` file, or a folder holding `puzzle.puz` (as `design` writes) or a
    /// single `.puz` (as the reference folders do). Smooth pieces come from `smooth_piece{i}.obj`
    /// (or `.obj.gz`) beside the puzzle (the authors' layout) or `print/smooth_pieces.3mf` (ours).
    ///
    /// # Errors
    /// [`ViewError`] when nothing can be read or analysed.
    pub fn load(path: &Path, options: ViewOptions) -> Result<PuzzleView, ViewError> {
        let file = interlock_model::puzzle_in(path)?;
        let puzzle = read_puzzle(&file)?;
        PuzzleView::for_file(&file, &puzzle, options)
    }

    /// `puzzle`, read from `file` by the caller (any format), with the smooth pieces found
    /// beside it as [`PuzzleView::load`] finds them.
    ///
    /// # Errors
    /// As [`PuzzleView::new`].
    pub fn for_file(file: &Path, puzzle: &Puzzle, options: ViewOptions) -> Result<PuzzleView, ViewError> {
        let folder = file.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        let smooth = smooth_pieces(&folder, puzzle.num_pieces());
        let name = file.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        PuzzleView::new(&name, puzzle, smooth.as_deref(), options)
    }

    /// Analyses `puzzle` and prepares everything the page asks for.
    ///
    /// # Errors
    /// [`ViewError::Solver`] when the puzzle is beyond the solver or its budget.
    pub fn new(
        name: &str,
        puzzle: &Puzzle,
        smooth: Option<&[TriMesh]>,
        options: ViewOptions,
    ) -> Result<PuzzleView, ViewError> {
        let solver_options = SolverOptions::with_budget(options.max_configs);
        let mut solver = Solver::new(puzzle, solver_options)?;
        let analysis = solver.analyze()?;
        let g = analysis.kernel.graph();
        let nodes: HashMap<Vec<[i16; 3]>, u32> = (0..g.len() as u32).map(|v| (g.offsets(v).to_vec(), v)).collect();
        let to_removal = distances_to_removal(&analysis.kernel);
        Ok(PuzzleView {
            puzzle_json: puzzle_json(name, puzzle, &analysis, smooth.is_some()).to_string(),
            plan_json: plan_json(puzzle, &analysis).to_string(),
            graph_json: graph_json(&analysis.kernel, &to_removal, options.max_graph_nodes).to_string(),
            smooth_json: smooth.map(|s| smooth_json(puzzle, s).to_string()),
            nodes,
            to_removal,
            solver: Mutex::new(solver),
            num_pieces: puzzle.num_pieces(),
            lock_state: analysis.lock_state,
        })
    }

    /// Checks `request` with the solver; the reply says where the pieces went (or that a group
    /// left) and how far the new configuration is from the nearest removal.
    ///
    /// # Errors
    /// [`MoveError`] for a bad direction or an illegal move.
    pub fn check_move(&self, request: &MoveRequest) -> Result<Value, MoveError> {
        let direction =
            parse_direction(&request.direction).ok_or_else(|| MoveError::Direction(request.direction.clone()))?;
        // A poisoned lock only means an earlier request panicked; the solver state is rebuilt
        // by every call, so it is safe to go on.
        let mut solver = self.solver.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let outcome = solver.try_move(&request.offsets, &request.pieces, direction, request.distance)?;
        Ok(match outcome {
            MoveOutcome::Moved(offsets) => {
                let node = self.nodes.get(&offsets).copied();
                json!({
                    "outcome": "moved",
                    "offsets": offsets,
                    "node": node,
                    "to_removal": node.and_then(|v| self.to_removal[v as usize]),
                })
            }
            MoveOutcome::Removed { pieces, directions } => json!({
                "outcome": "removed",
                "offsets": request.offsets,
                "removed": pieces,
                "directions": directions.iter().map(|d| d.to_string()).collect::<Vec<_>>(),
                "to_removal": 0,
            }),
        })
    }

    /// What `GET /api/puzzle` answers: name, dims, pieces, level, graph sizes.
    pub fn puzzle_json(&self) -> &str {
        &self.puzzle_json
    }

    /// What `GET /api/plan` answers: the disassembly plan with every piece's offsets.
    pub fn plan_json(&self) -> &str {
        &self.plan_json
    }

    /// The interlocking test of the assembled puzzle.
    pub fn lock_state(&self) -> LockState {
        self.lock_state
    }

    /// Pieces of the puzzle.
    pub fn num_pieces(&self) -> usize {
        self.num_pieces
    }
}

/// The smooth pieces in `folder`, if a complete set is there.
fn smooth_pieces(folder: &Path, pieces: usize) -> Option<Vec<TriMesh>> {
    let piece = |i: usize| {
        let plain = folder.join(format!("smooth_piece{i}.obj"));
        read_mesh(&plain).or_else(|_| read_mesh(&plain.with_extension("obj.gz"))).ok()
    };
    let each: Option<Vec<TriMesh>> = (1..=pieces).map(piece).collect();
    each.or_else(|| {
        let parts = read_mesh_parts(&folder.join("print/smooth_pieces.3mf")).ok()?;
        (parts.len() == pieces).then_some(parts)
    })
}

/// Moves to the nearest removal from every configuration: links to the nearest target, plus one
/// for the removal.
fn distances_to_removal(kernel: &KernelGraph) -> Vec<Option<u32>> {
    let g = kernel.graph();
    g.distances_from(g.targets()).into_iter().map(|d| d.map(|d| d + 1)).collect()
}

fn colour(p: usize) -> String {
    hex(piece_rgb(p))
}

fn puzzle_json(name: &str, puzzle: &Puzzle, analysis: &Analysis, smooth: bool) -> Value {
    let k = analysis.kernel.stats();
    let pieces: Vec<Value> = (0..puzzle.num_pieces())
        .map(|p| {
            let cells = puzzle.piece_cells(p);
            json!({ "index": p, "size": cells.len(), "colour": colour(p), "cells": cells })
        })
        .collect();
    json!({
        "name": name,
        "dims": puzzle.dims().as_array(),
        "voxel_size": puzzle.voxel_size(),
        "pieces": pieces,
        "level": analysis.level,
        "interlocking": analysis.lock_state.is_interlocking(),
        "kernel": { "nodes": k.nodes, "edges": k.edges, "targets": k.targets },
        "complete": analysis.complete_stats().map(|c| json!({ "nodes": c.nodes, "edges": c.edges })),
        "smooth": smooth,
    })
}

/// The plan as `interlock analyze --json` reports it (pieces numbered from 1), each step with
/// the offsets of every piece after it (`null` once removed).
fn plan_json(puzzle: &Puzzle, analysis: &Analysis) -> Value {
    let Some(d) = &analysis.disassembly else { return json!({ "steps": [] }) };
    let frames = plan_frames(puzzle, &d.plan);
    let steps: Vec<Value> = d
        .plan
        .steps
        .iter()
        .zip(&frames)
        .map(|(s, f)| {
            let mut step = serde_json::to_value(StepReport::of(s)).unwrap_or(Value::Null);
            step["offsets"] = json!(f.scene.offsets);
            step
        })
        .collect();
    json!({ "steps": steps })
}

/// The graph colours of every picture, as the page wants them.
fn palette_json() -> Value {
    let p = GRAPH_PALETTE;
    json!({
        "root": hex(p.root), "target": hex(p.target), "removed": hex(p.target), "node": hex(p.node),
        "path": hex(p.path), "edge": hex(p.edge), "outline": hex(p.outline), "chosen": hex(p.chosen),
    })
}

fn graph_json(kernel: &KernelGraph, to_removal: &[Option<u32>], max_nodes: usize) -> Value {
    let g = kernel.graph();
    let stats = kernel.stats();
    if stats.nodes > max_nodes {
        return json!({ "too_large": true, "nodes": stats.nodes, "max_nodes": max_nodes, "palette": palette_json() });
    }
    let layout = GraphLayout::new(kernel);
    let n = g.len();
    let targets: Vec<u32> = g.targets().collect();
    let path: Vec<u32> = kernel.nearest_target().map(|t| g.path_to(t)).unwrap_or_default();
    let nodes: Vec<Value> = layout
        .positions()
        .enumerate()
        .map(|(v, (x, y))| {
            if v < n {
                let id = v as u32;
                let kind = if v == 0 {
                    "root"
                } else if g.removal(id).is_some() {
                    "target"
                } else {
                    "node"
                };
                json!({
                    "id": v, "x": x, "y": y, "kind": kind, "depth": g.depth(id), "parent": g.parent(id),
                    "to_removal": to_removal[v], "offsets": g.offsets(id),
                })
            } else {
                json!({ "id": v, "x": x, "y": y, "kind": "removed", "parent": targets[v - n] })
            }
        })
        .collect();
    let edges: Vec<Value> = layout.edges().iter().map(|&(a, b, on)| json!([a, b, on])).collect();
    json!({
        "too_large": false, "nodes": nodes, "edges": edges, "shortest_path": path, "level": kernel.level(),
        "palette": palette_json(),
    })
}

/// Smooth pieces in cell units of the puzzle's grid (the files centre the grid at the origin, as
/// the authors' do), flattened for a WebGL buffer.
fn smooth_json(puzzle: &Puzzle, pieces: &[TriMesh]) -> Value {
    let dims = puzzle.dims().as_array();
    let w = puzzle.voxel_size();
    let parts: Vec<Value> = pieces
        .iter()
        .map(|m| {
            let positions: Vec<f64> = m
                .positions()
                .iter()
                .flat_map(|p| [0, 1, 2].map(|a| ((p[a] / w[a] + dims[a] as f64 / 2.0) * 1e4).round() / 1e4))
                .collect();
            let triangles: Vec<u32> = m.triangles().iter().flatten().copied().collect();
            json!({ "positions": positions, "triangles": triangles })
        })
        .collect();
    json!({ "pieces": parts })
}
