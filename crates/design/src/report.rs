//! The report of a design or modify run (the report.json of `interlock design` and `interlock
//! modify`), typed so that every front end writes and reads the same schema; it serialises with
//! `interlock_output::report_json`.

use interlock_formats::{CompleteSizes, KernelSizes};
use interlock_model::{Cell, Puzzle};
use interlock_solver::Analysis;
use serde::Serialize;

use crate::{DesignOptions, DesignOutcome, HUNT};

/// The level a run aims at: a number, or `"max"` for a hunt.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetLevel {
    /// Stop at the first puzzle of at least this level.
    Level(usize),
    /// Raise the level until the time limit.
    Max,
}

impl TargetLevel {
    /// The target of `options`.
    pub fn of(options: &DesignOptions) -> TargetLevel {
        if options.target_level == HUNT { TargetLevel::Max } else { TargetLevel::Level(options.target_level) }
    }
}

impl std::fmt::Display for TargetLevel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TargetLevel::Level(l) => write!(f, "{l}"),
            TargetLevel::Max => f.write_str("max"),
        }
    }
}

impl Serialize for TargetLevel {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TargetLevel::Level(l) => s.serialize_u64(*l as u64),
            TargetLevel::Max => s.serialize_str("max"),
        }
    }
}

impl schemars::JsonSchema for TargetLevel {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "TargetLevel".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "The level a run aims at: a number, or \"max\" for a hunt.",
            "oneOf": [{ "type": "integer", "minimum": 1 }, { "const": "max" }]
        })
    }
}

/// A rise of the best level during the search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Improvement {
    /// Seconds since the start.
    pub seconds: f64,
    /// The new best level.
    pub level: usize,
}

/// How the search went (absent while a hunt is still running).
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SearchRecord {
    /// Construction trials.
    pub trials: u64,
    /// Candidate puzzles evaluated.
    pub evaluations: u64,
    /// Seconds of search.
    pub seconds: f64,
    /// Every rise of the best level.
    pub history: Vec<Improvement>,
    /// The voxel emptied so a key piece could slide (an "E1" shape), if any.
    pub emptied_voxel: Option<Cell>,
    /// Whether the target level was reached (always for a hunt).
    pub reached: bool,
    /// Why not, when it was not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
}

impl SearchRecord {
    /// The record of `outcome`, whose puzzle has `level` (`None` without a puzzle), run for
    /// `target`; `emptied` as in [`SearchRecord::emptied_voxel`].
    pub fn of(outcome: &DesignOutcome, level: Option<usize>, target: TargetLevel, emptied: Option<Cell>) -> Self {
        let (reached, message) = match (level, target) {
            (None, _) => (false, Some("no valid puzzle was found within the time limit".to_string())),
            (Some(_), TargetLevel::Max) => (true, None),
            (Some(l), TargetLevel::Level(t)) if l >= t => (true, None),
            (Some(l), TargetLevel::Level(t)) => (false, Some(format!("time limit reached; best level {l} of {t}"))),
        };
        SearchRecord {
            trials: outcome.trials,
            evaluations: outcome.evaluations,
            seconds: outcome.seconds,
            history: outcome.history.iter().map(|&(seconds, level)| Improvement { seconds, level }).collect(),
            emptied_voxel: emptied,
            reached,
            message,
        }
    }
}

/// The written puzzle, as verified from its file.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PuzzleRecord {
    /// Voxels per piece.
    pub piece_sizes: Vec<usize>,
    /// Whether the pieces go together only one way; `None` when undecided in time.
    pub unique: Option<bool>,
    /// Kernel graph sizes (a design's verification builds it whole).
    pub kernel_graph: Option<KernelSizes>,
    /// Complete graph sizes, when the disassembly finished.
    pub complete_graph: Option<CompleteSizes>,
    /// When the search found it (seconds since the start).
    pub found_at_seconds: Option<f64>,
    /// With `--rotation-safe`: its level when the printed pieces may also turn.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotations: Option<RotationRecord>,
}

/// The level with turns of a rotation-safe design (docs/notes/rotation.md).
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RotationRecord {
    /// The printed gap the turns were tested with.
    pub gap: f64,
    /// The printed bevel (0 for none).
    pub bevel: f64,
    /// The level with turns; `null` when the search did not end within its budget and time.
    pub level_with_rotations: Option<usize>,
    /// Whether it is at least the target level: the puzzle stays as hard when printed.
    pub safe: bool,
}

impl PuzzleRecord {
    /// The record of `puzzle` with its `analysis`.
    pub fn of(puzzle: &Puzzle, analysis: &Analysis, unique: Option<bool>, found_at_seconds: Option<f64>) -> Self {
        PuzzleRecord {
            piece_sizes: puzzle.piece_sizes(),
            unique,
            kernel_graph: KernelSizes::of(analysis),
            complete_graph: CompleteSizes::of(analysis),
            found_at_seconds,
            rotations: None,
        }
    }
}

/// The report.json of a design or modify run.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct DesignReport {
    /// `design` or `modify`.
    pub command: String,
    /// The input's path as given.
    pub input: String,
    /// K.
    pub pieces: usize,
    /// The target.
    pub target_level: TargetLevel,
    /// The seed.
    pub seed: u64,
    /// The time limit.
    pub time_limit_seconds: f64,
    /// The graph goal (`big`, `small`), when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph: Option<String>,
    /// Its stop bound on the kernel graph's nodes, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph_nodes: Option<usize>,
    /// The level of the written puzzle, `None` without one.
    pub level: Option<usize>,
    /// Set while a hunt is still running (the report of its best so far).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_progress: Option<bool>,
    /// How the search went, once it ended.
    #[serde(flatten)]
    pub search: Option<SearchRecord>,
    /// The puzzle, when there is one.
    #[serde(flatten)]
    pub puzzle: Option<PuzzleRecord>,
}

impl DesignReport {
    /// The report of a `command` run on `input` with `options`, before any result.
    pub fn new(command: &str, input: &str, options: &DesignOptions, time_limit_seconds: f64) -> DesignReport {
        DesignReport {
            command: command.to_string(),
            input: input.to_string(),
            pieces: options.pieces,
            target_level: TargetLevel::of(options),
            seed: options.seed,
            time_limit_seconds,
            graph: (options.graph != crate::GraphGoal::Any).then(|| options.graph.name().to_string()),
            graph_nodes: options.graph_nodes,
            level: None,
            in_progress: None,
            search: None,
            puzzle: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome() -> DesignOutcome {
        DesignOutcome {
            puzzle: None,
            level: 0,
            reached: false,
            trials: 3,
            evaluations: 40,
            seconds: 1.5,
            history: vec![(0.5, 2), (1.0, 4)],
            emptied: Some([1, 2, 3]),
        }
    }

    #[test]
    fn the_search_record_says_whether_and_why_not() {
        let o = outcome();
        let none = SearchRecord::of(&o, None, TargetLevel::Level(5), None);
        assert!(!none.reached && none.message.as_deref().is_some_and(|m| m.contains("no valid puzzle")));
        let short = SearchRecord::of(&o, Some(4), TargetLevel::Level(5), o.emptied);
        assert_eq!(short.message.as_deref(), Some("time limit reached; best level 4 of 5"));
        assert!(SearchRecord::of(&o, Some(5), TargetLevel::Level(5), None).reached);
        let hunt = SearchRecord::of(&o, Some(4), TargetLevel::Max, None);
        assert!(hunt.reached && hunt.message.is_none());
        assert_eq!(short.history, vec![Improvement { seconds: 0.5, level: 2 }, Improvement { seconds: 1.0, level: 4 }]);
    }

    #[test]
    fn the_report_flattens_into_one_object_with_the_target_as_a_number_or_max() {
        let mut options = DesignOptions::new(4, HUNT);
        options.seed = 9;
        let mut report = DesignReport::new("design", "shape.vol", &options, 30.0);
        let json = serde_json::to_value(&report).expect("serialises");
        assert_eq!(json["target_level"], "max");
        assert_eq!(json["level"], serde_json::Value::Null);
        assert!(json.get("trials").is_none() && json.get("in_progress").is_none());
        report.search = Some(SearchRecord::of(&outcome(), Some(4), TargetLevel::Level(5), Some([1, 2, 3])));
        report.target_level = TargetLevel::Level(5);
        let json = serde_json::to_value(&report).expect("serialises");
        assert_eq!((json["target_level"].as_u64(), json["trials"].as_u64()), (Some(5), Some(3)));
        assert_eq!(json["emptied_voxel"], serde_json::json!([1, 2, 3]));
        assert_eq!(json["reached"], false);
    }
}
