//! The answers of the viewer's JSON API, typed: each route's document is one of these types,
//! whose JSON Schema (docs/schema/, from `schemars`) is what the pages read. The studio embeds
//! them as they are (no JSON text read back).

use interlock_formats::StepReport;
use interlock_mesh::TriMesh;
use interlock_model::Puzzle;
use interlock_render::{GRAPH_PALETTE, GraphLayout, hex, piece_rgb, plan_frames};
use interlock_solver::{Analysis, KernelGraph};
use schemars::JsonSchema;
use serde::Serialize;

/// One piece as the page draws it.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PieceInfo {
    /// From 0.
    pub index: usize,
    /// Voxels.
    pub size: usize,
    /// `#rrggbb`, the colour of every picture.
    pub colour: String,
    /// Its cells, `[x, y, z]`.
    pub cells: Vec<[i32; 3]>,
}

/// Kernel graph sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct KernelInfo {
    /// Configurations plus one pseudo node per target.
    pub nodes: usize,
    /// Links plus one pseudo edge per target.
    pub edges: usize,
    /// Configurations from which a group can be taken out.
    pub targets: usize,
}

/// Complete graph sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct CompleteInfo {
    /// Configurations of every subassembly.
    pub nodes: usize,
    /// Their links.
    pub edges: usize,
}

/// `GET /api/puzzle`: the puzzle and its analysis.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PuzzleInfo {
    /// The file's stem (or the name given).
    pub name: String,
    /// `[W, H, D]`.
    pub dims: [usize; 3],
    /// The voxel's size along each axis.
    pub voxel_size: [f64; 3],
    /// Every piece.
    pub pieces: Vec<PieceInfo>,
    /// The level of difficulty; `null` when nothing can be taken out.
    pub level: Option<usize>,
    /// Whether the assembled puzzle interlocks (only the key can move).
    pub interlocking: bool,
    /// The kernel graph's sizes.
    pub kernel: KernelInfo,
    /// The complete graph's sizes, when the puzzle comes fully apart.
    pub complete: Option<CompleteInfo>,
    /// Whether `GET /api/smooth` has smooth pieces.
    pub smooth: bool,
    /// Whether `GET /api/rotation-plan` has the plan with turns (`view --rotations`).
    pub rotation_plan: bool,
}

impl PuzzleInfo {
    /// The document of `puzzle` named `name` with its `analysis`.
    pub fn of(name: &str, puzzle: &Puzzle, analysis: &Analysis, smooth: bool) -> PuzzleInfo {
        let k = analysis.kernel.stats();
        let pieces = (0..puzzle.num_pieces())
            .map(|p| {
                let cells = puzzle.piece_cells(p);
                PieceInfo { index: p, size: cells.len(), colour: colour(p), cells }
            })
            .collect();
        PuzzleInfo {
            name: name.to_string(),
            dims: puzzle.dims().as_array(),
            voxel_size: puzzle.voxel_size(),
            pieces,
            level: analysis.level,
            interlocking: analysis.lock_state.is_interlocking(),
            kernel: KernelInfo { nodes: k.nodes, edges: k.edges, targets: k.targets },
            complete: analysis.complete_stats().map(|c| CompleteInfo { nodes: c.nodes, edges: c.edges }),
            smooth,
            rotation_plan: false,
        }
    }
}

/// The colour of piece `p` (from 0) in every picture.
fn colour(p: usize) -> String {
    hex(piece_rgb(p))
}

/// One step of the plan with where every piece is after it.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PlanStep {
    /// The step, as `interlock analyze --json` reports it (pieces from 1).
    #[serde(flatten)]
    pub step: StepReport,
    /// Every piece's offset after the step, `null` once removed (in cells; a removal's last
    /// step moves the pieces away by a fraction of the grid).
    pub offsets: Vec<Option<[f64; 3]>>,
}

/// `GET /api/plan`: the disassembly plan (no steps when the puzzle does not come apart).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PlanInfo {
    /// The steps, in order.
    pub steps: Vec<PlanStep>,
}

impl PlanInfo {
    /// The plan of `analysis`.
    pub fn of(puzzle: &Puzzle, analysis: &Analysis) -> PlanInfo {
        let Some(d) = &analysis.disassembly else { return PlanInfo { steps: Vec::new() } };
        let frames = plan_frames(puzzle, &d.plan);
        let steps = d
            .plan
            .steps
            .iter()
            .zip(&frames)
            .map(|(s, f)| PlanStep { step: StepReport::of(s), offsets: f.scene.offsets.clone() })
            .collect();
        PlanInfo { steps }
    }
}

/// The graph colours of every picture, `#rrggbb`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Palette {
    /// The assembled configuration.
    pub root: String,
    /// Configurations a group can be taken out of.
    pub target: String,
    /// The pseudo nodes of the removals.
    pub removed: String,
    /// Other configurations.
    pub node: String,
    /// The shortest path to a removal.
    pub path: String,
    /// Links.
    pub edge: String,
    /// Node outlines.
    pub outline: String,
    /// The configuration the page stands on.
    pub chosen: String,
}

impl Palette {
    fn of_pictures() -> Palette {
        let p = GRAPH_PALETTE;
        Palette {
            root: hex(p.root),
            target: hex(p.target),
            removed: hex(p.target),
            node: hex(p.node),
            path: hex(p.path),
            edge: hex(p.edge),
            outline: hex(p.outline),
            chosen: hex(p.chosen),
        }
    }
}

/// What a node of the drawn graph is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// The assembled configuration.
    Root,
    /// A group can be taken out of it.
    Target,
    /// Any other configuration.
    Node,
    /// The pseudo node of a removal.
    Removed,
}

/// A node of the drawn graph.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct GraphNode {
    /// Its number: the configuration's, or past them for the pseudo nodes of removals.
    pub id: usize,
    /// Where it is drawn.
    pub x: f64,
    /// Where it is drawn.
    pub y: f64,
    /// What it is.
    pub kind: NodeKind,
    /// Moves from the assembled configuration (configurations only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth: Option<u32>,
    /// The configuration it was first reached from (for a removal: its target).
    pub parent: Option<u32>,
    /// Fewest moves to a first removal, the removal included (configurations only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to_removal: Option<Option<u32>>,
    /// Every piece's offset (configurations only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offsets: Option<Vec<[i16; 3]>>,
}

/// `GET /api/graph`: the kernel graph laid out, or its size when it is too large to draw.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum GraphInfo {
    /// Drawn.
    Drawn {
        /// Always `false`.
        too_large: bool,
        /// Every node.
        nodes: Vec<GraphNode>,
        /// `[from, to, on the shortest path]`.
        edges: Vec<(usize, usize, bool)>,
        /// The nodes of the shortest path to a removal.
        shortest_path: Vec<u32>,
        /// The level of difficulty.
        level: Option<usize>,
        /// The colours.
        palette: Palette,
    },
    /// Over the viewer's largest graph.
    TooLarge {
        /// Always `true`.
        too_large: bool,
        /// Its configurations.
        nodes: usize,
        /// The most the page draws.
        max_nodes: usize,
        /// The colours.
        palette: Palette,
    },
}

impl GraphInfo {
    /// The drawing of `kernel` (at most `max_nodes` nodes), with every node's `to_removal`.
    pub fn of(kernel: &KernelGraph, to_removal: &[Option<u32>], max_nodes: usize) -> GraphInfo {
        let g = kernel.graph();
        let stats = kernel.stats();
        let palette = Palette::of_pictures();
        if stats.nodes > max_nodes {
            return GraphInfo::TooLarge { too_large: true, nodes: stats.nodes, max_nodes, palette };
        }
        let layout = GraphLayout::new(kernel);
        let n = g.len();
        let targets: Vec<u32> = g.targets().collect();
        let nodes = layout
            .positions()
            .enumerate()
            .map(|(v, (x, y))| {
                if v < n {
                    let id = v as u32;
                    let kind = if v == 0 {
                        NodeKind::Root
                    } else if g.removal(id).is_some() {
                        NodeKind::Target
                    } else {
                        NodeKind::Node
                    };
                    GraphNode {
                        id: v,
                        x,
                        y,
                        kind,
                        depth: Some(g.depth(id)),
                        parent: g.parent(id),
                        to_removal: Some(to_removal[v]),
                        offsets: Some(g.offsets(id).to_vec()),
                    }
                } else {
                    let parent = Some(targets[v - n]);
                    let kind = NodeKind::Removed;
                    GraphNode { id: v, x, y, kind, depth: None, parent, to_removal: None, offsets: None }
                }
            })
            .collect();
        GraphInfo::Drawn {
            too_large: false,
            nodes,
            edges: layout.edges().to_vec(),
            shortest_path: kernel.nearest_target().map(|t| g.path_to(t)).unwrap_or_default(),
            level: kernel.level(),
            palette,
        }
    }
}

/// One smooth piece, flattened for a WebGL buffer.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct SmoothPiece {
    /// `x, y, z` of every vertex in cell units of the puzzle's grid.
    pub positions: Vec<f64>,
    /// Three vertex indices a triangle.
    pub triangles: Vec<u32>,
}

/// `GET /api/smooth`: the smooth pieces.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct SmoothInfo {
    /// One per piece, in order.
    pub pieces: Vec<SmoothPiece>,
}

impl SmoothInfo {
    /// `pieces` in cell units of the puzzle's grid (the files centre the grid at the origin, as
    /// the authors' do).
    pub fn of(puzzle: &Puzzle, pieces: &[TriMesh]) -> SmoothInfo {
        let dims = puzzle.dims().as_array();
        let w = puzzle.voxel_size();
        let pieces = pieces
            .iter()
            .map(|m| SmoothPiece {
                positions: m
                    .positions()
                    .iter()
                    .flat_map(|p| [0, 1, 2].map(|a| ((p[a] / w[a] + dims[a] as f64 / 2.0) * 1e4).round() / 1e4))
                    .collect(),
                triangles: m.triangles().iter().flatten().copied().collect(),
            })
            .collect();
        SmoothInfo { pieces }
    }
}

/// `POST /api/move`: what a legal move did.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum MoveAnswer {
    /// The pieces moved.
    Moved {
        /// The new configuration.
        offsets: Vec<[i16; 3]>,
        /// Its node in the kernel graph, if it is one.
        node: Option<u32>,
        /// Fewest moves from it to a first removal, the removal included.
        to_removal: Option<u32>,
    },
    /// A group left the puzzle.
    Removed {
        /// The configuration it left from.
        offsets: Vec<[i16; 3]>,
        /// The pieces that left, from 0.
        removed: Vec<usize>,
        /// The directions it could leave in.
        directions: Vec<String>,
        /// Always 0.
        to_removal: u32,
    },
}

/// A refusal of any route: `{"error": …}` (a refused move adds `"legal": false`).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ErrorAnswer {
    /// What is wrong, in words.
    pub error: String,
    /// `false` for an illegal move.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub legal: Option<bool>,
}

/// Where a piece is in the plan with turns: cell points `x` go to `matrix · x + translation`
/// (grid units; the matrix row-major, one of the 24 grid rotations).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PoseInfo {
    /// Row-major 3×3 rotation.
    pub matrix: [f64; 9],
    /// Translation, in cells.
    pub translation: [f64; 3],
}

impl PoseInfo {
    /// The pose as an affine map of points: a cell's centre `c + ½` goes to `R c + s + ½`, so
    /// `x ↦ R x + (s + ½ − R ½)`.
    fn of(pose: interlock_rotation::Pose) -> PoseInfo {
        let r = interlock_model::ROTATIONS[pose.rotation as usize];
        let matrix = r.map(f64::from);
        let half = [0, 1, 2].map(|i| 0.5 * (r[3 * i] + r[3 * i + 1] + r[3 * i + 2]) as f64);
        let translation = [0, 1, 2].map(|a| f64::from(pose.shift[a]) + 0.5 - half[a]);
        PoseInfo { matrix, translation }
    }
}

/// One step of the plan with turns and every piece's pose after it.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct RotationPlanStep {
    /// The step, as `analyze --rotations --json` reports it (pieces from 1).
    #[serde(flatten)]
    pub step: interlock_formats::RotationStepReport,
    /// Every piece's pose after the step (a removal's pieces are moved a grid's length away).
    pub poses: Vec<PoseInfo>,
}

/// `GET /api/rotation-plan` (`view --rotations`): the shortest plan to the first removal when
/// printed pieces may also turn.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct RotationPlanInfo {
    /// The printed gap the turns were tested with.
    pub gap: f64,
    /// The printed bevel.
    pub bevel: f64,
    /// The level with turns (`null`: nothing comes out).
    pub level_with_rotations: Option<usize>,
    /// The steps, in order.
    pub steps: Vec<RotationPlanStep>,
}

impl RotationPlanInfo {
    /// The plan of `found` for `puzzle`, the poses replayed step by step.
    pub fn of(puzzle: &Puzzle, found: &interlock_rotation::RotationLevel, gap: f64, bevel: f64) -> RotationPlanInfo {
        use interlock_rotation::{Pose, Step};
        let mut poses = vec![Pose::ASSEMBLED; puzzle.num_pieces()];
        let away = puzzle.dims().as_array().into_iter().max().unwrap_or(1) as i32;
        let slide = |poses: &mut Vec<Pose>, group: &[usize], d: interlock_model::Direction, k: i32| {
            let u = d.unit();
            for &i in group {
                for (s, &step) in poses[i].shift.iter_mut().zip(&u) {
                    *s += (step * k) as i16;
                }
            }
        };
        let steps = found
            .plan
            .iter()
            .map(|step| {
                match step {
                    Step::Slide { group, direction, distance } => {
                        slide(&mut poses, group, *direction, *distance as i32)
                    }
                    Step::Turn { group, turn } => {
                        for &i in group {
                            poses[i] = turn.pose(poses[i]);
                        }
                    }
                    Step::Remove { group, direction } => slide(&mut poses, group, *direction, away),
                }
                RotationPlanStep {
                    step: interlock_formats::RotationStepReport::of(step),
                    poses: poses.iter().map(|&p| PoseInfo::of(p)).collect(),
                }
            })
            .collect();
        RotationPlanInfo { gap, bevel, level_with_rotations: found.level, steps }
    }
}
