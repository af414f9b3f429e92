//! The answers and events of the studio's JSON API, typed (their JSON Schemas are in
//! docs/schema/, generated from these types): what the page reads.

use interlock_deform::VoxelizeReport;
use interlock_design::DesignReport;
use interlock_viewer::api::{CompleteInfo, KernelInfo, PlanInfo};
use schemars::JsonSchema;
use serde::Serialize;

/// The solver's verdict on the current puzzle (`POST /api/verdict`, and inside every answer
/// that changes the puzzle).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Verdict {
    /// The puzzle's name (control characters stripped).
    pub name: String,
    /// `[W, H, D]`.
    pub dims: [usize; 3],
    /// Every cell's piece (0 empty, pieces from 1), x fastest, then y, then z.
    pub labels: Vec<u8>,
    /// Pieces.
    pub pieces: usize,
    /// Voxels per piece.
    pub sizes: Vec<usize>,
    /// The level of difficulty; `null` when nothing can be taken out.
    pub level: Option<usize>,
    /// Each piece's colour, `#rrggbb` (as the viewer draws it).
    pub colours: Vec<String>,
    /// Whether only the key can move in the assembled puzzle.
    pub interlocking: bool,
    /// The interlocking test, in words.
    pub lock: String,
    /// Whether the puzzle comes fully apart.
    pub disassemblable: bool,
    /// Whether the pieces go together only one way; `null` when not decided in time.
    pub unique: Option<bool>,
    /// The level when the printed pieces (gap 0.02, no bevel) may also turn a quarter turn;
    /// `null` when nothing comes out, or not decided in time (`rotations_decided`).
    pub level_with_rotations: Option<usize>,
    /// Whether the search with turns ended within its time.
    pub rotations_decided: bool,
    /// The kernel graph's sizes.
    pub kernel: KernelInfo,
    /// The complete graph's sizes, when it comes fully apart.
    pub complete: Option<CompleteInfo>,
    /// Whether the shape was voxelised from a mesh.
    pub from_mesh: bool,
    /// Seconds of analysis.
    pub seconds: f64,
    /// The voxelisation's report, when the shape was just voxelised.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub voxelize: Option<VoxelizeReport>,
}

/// The limits of this studio, for the page to check before it asks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Limits {
    /// Largest upload, bytes.
    pub max_upload: usize,
    /// Most cells of a grid.
    pub max_cells: usize,
    /// Longest job, seconds.
    pub max_seconds: f64,
    /// Largest grid size per axis.
    pub max_dim: usize,
    /// Most pieces.
    pub max_pieces: usize,
}

/// `GET /api/state`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum State {
    /// A puzzle is open.
    Open {
        /// Its verdict.
        verdict: Box<Verdict>,
        /// The limits.
        limits: Limits,
    },
    /// Nothing is open yet.
    Empty {
        /// Always `true`.
        empty: bool,
        /// The limits.
        limits: Limits,
    },
}

/// The answer to a request that starts a job (202): follow it at `/api/job/events?id=`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct JobStarted {
    /// Its id.
    pub job: u64,
}

/// `POST /api/job/cancel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct Cancelled {
    /// Whether a running job was asked to stop.
    pub cancelled: bool,
}

/// A job's `progress` event: how the search goes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ProgressEvent {
    /// Seconds since the start.
    pub seconds: f64,
    /// Construction trials.
    pub trials: u64,
    /// Candidate puzzles evaluated.
    pub evaluations: u64,
    /// Evaluations a second.
    pub per_second: f64,
    /// The best level so far.
    pub best_level: usize,
}

/// A job's `improved` event: a new best puzzle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct ImprovedEvent {
    /// Its level.
    pub level: usize,
    /// Its pieces.
    pub pieces: usize,
}

/// A voxelisation job's `stage` event.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct StageEvent {
    /// The stage starting (`Sampling { .. }`, `Deforming`).
    pub stage: String,
}

/// A job's `failed` event.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct FailedEvent {
    /// Why, in words.
    pub error: String,
}

/// A rise of the best level: `[seconds, level]`.
pub type Rise = (f64, usize);

/// A design job's `done` event.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct DesignDone {
    /// The designed puzzle's verdict (now the current puzzle).
    pub verdict: Verdict,
    /// Its level.
    pub level: usize,
    /// Whether the target was reached.
    pub reached: bool,
    /// Whether the job was cancelled (it ends with its best).
    pub cancelled: bool,
    /// Construction trials.
    pub trials: u64,
    /// Candidate puzzles evaluated.
    pub evaluations: u64,
    /// Seconds of search.
    pub seconds: f64,
    /// Every rise of the best level.
    pub history: Vec<Rise>,
    /// The run's report, as `interlock design` writes it (report.json).
    pub report: DesignReport,
}

/// A voxelisation job's `done` event.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct VoxelizeDone {
    /// The voxelised shape's verdict (now the current puzzle).
    pub verdict: Verdict,
}

/// `GET /api/export/report`: the verdict and the plan.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ReportDownload {
    /// The current puzzle's verdict.
    pub verdict: Verdict,
    /// Its disassembly plan.
    pub plan: PlanInfo,
}

/// `value` as a JSON value (keys sorted when written).
pub(crate) fn value<T: Serialize>(value: &T) -> serde_json::Value {
    serde_json::to_value(value).unwrap_or(serde_json::Value::Null)
}
