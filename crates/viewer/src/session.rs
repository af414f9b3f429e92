//! What the page shows about one puzzle, computed once when the viewer starts: the pieces, the
//! analysis (level, graph sizes, plan), the kernel graph laid out, the smooth pieces when the
//! folder has them, and what the play mode needs to answer a move at once (every kernel
//! configuration and its distance to the nearest removal).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use interlock_mesh::{TriMesh, read_mesh, read_mesh_parts};
use interlock_model::{Direction, Puzzle, read_puzzle};
use interlock_solver::{IllegalMove, KernelGraph, LockState, MoveOutcome, Solver, SolverOptions};

use crate::ViewError;
use crate::api::{GraphInfo, MoveAnswer, PlanInfo, PuzzleInfo, RotationPlanInfo, SmoothInfo};
use interlock_output::json_line;

/// Limits of a viewer session.
#[derive(Clone, Copy, Debug)]
pub struct ViewOptions {
    /// Configuration budget of the analysis (as `analyze --max-configs`).
    pub max_configs: usize,
    /// Largest kernel graph drawn on the page (play mode works for any size).
    pub max_graph_nodes: usize,
    /// `view --rotations`: also the plan with quarter turns of the printed pieces.
    pub rotations: Option<interlock_rotation::RotationOptions>,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions { max_configs: SolverOptions::default().max_configs, max_graph_nodes: 4000, rotations: None }
    }
}

/// One puzzle, analysed and ready to serve.
#[cfg_attr(not(feature = "server"), expect(dead_code, reason = "the prepared answers are the server's to send"))]
pub struct PuzzleView {
    /// `GET /api/puzzle`, typed.
    puzzle: PuzzleInfo,
    /// `GET /api/plan`, typed.
    plan: PlanInfo,
    /// `GET /api/puzzle`.
    pub(crate) puzzle_json: String,
    /// `GET /api/plan`.
    pub(crate) plan_json: String,
    /// `GET /api/graph`.
    pub(crate) graph_json: String,
    /// `GET /api/smooth`, when there are smooth pieces.
    pub(crate) smooth_json: Option<String>,
    /// `GET /api/rotation-plan`, with `view --rotations`.
    pub(crate) rotation_plan_json: Option<String>,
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
        let mut info = PuzzleInfo::of(name, puzzle, &analysis, smooth.is_some());
        info.rotation_plan = options.rotations.is_some();
        let plan = PlanInfo::of(puzzle, &analysis);
        let rotation_plan = match &options.rotations {
            Some(o) => {
                let found = interlock_rotation::level_with_rotations(puzzle, o)?;
                Some(json_line(&RotationPlanInfo::of(puzzle, &found, o.gap, o.bevel)))
            }
            None => None,
        };
        Ok(PuzzleView {
            rotation_plan_json: rotation_plan,
            puzzle_json: json_line(&info),
            plan_json: json_line(&plan),
            puzzle: info,
            plan,
            graph_json: json_line(&GraphInfo::of(&analysis.kernel, &to_removal, options.max_graph_nodes)),
            smooth_json: smooth.map(|s| json_line(&SmoothInfo::of(puzzle, s))),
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
    pub fn check_move(&self, request: &MoveRequest) -> Result<MoveAnswer, MoveError> {
        let direction =
            parse_direction(&request.direction).ok_or_else(|| MoveError::Direction(request.direction.clone()))?;
        // A poisoned lock only means an earlier request panicked; the solver state is rebuilt
        // by every call, so it is safe to go on.
        let mut solver = self.solver.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let outcome = solver.try_move(&request.offsets, &request.pieces, direction, request.distance)?;
        Ok(match outcome {
            MoveOutcome::Moved(offsets) => {
                let node = self.nodes.get(&offsets).copied();
                let to_removal = node.and_then(|v| self.to_removal[v as usize]);
                MoveAnswer::Moved { offsets, node, to_removal }
            }
            MoveOutcome::Removed { pieces, directions } => MoveAnswer::Removed {
                offsets: request.offsets.clone(),
                removed: pieces,
                directions: directions.iter().map(|d| d.to_string()).collect(),
                to_removal: 0,
            },
        })
    }

    /// What `GET /api/puzzle` answers: name, dims, pieces, level, graph sizes.
    pub fn puzzle(&self) -> &PuzzleInfo {
        &self.puzzle
    }

    /// What `GET /api/plan` answers: the disassembly plan with every piece's offsets.
    pub fn plan(&self) -> &PlanInfo {
        &self.plan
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
