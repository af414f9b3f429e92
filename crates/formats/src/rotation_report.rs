//! The `rotations` object of `interlock analyze --rotations --json`: the level when groups may
//! also turn (docs/notes/rotation.md), and its plan.

use interlock_rotation::{RotationError, RotationLevel, Step};
use serde::Serialize;

/// How the search with turns ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RotationStatus {
    /// It found the level, or that nothing can come out.
    Done,
    /// The configuration budget (`--max-configs`) ran out first.
    TooLarge,
    /// The time limit came first.
    Stopped,
}

/// One move of the plan with turns, pieces numbered from 1.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RotationStepReport {
    /// `slide`, `turn` or `remove`.
    pub kind: &'static str,
    /// The pieces that move.
    pub pieces: Vec<usize>,
    /// `+x`, `-y`, … for a slide or a removal.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<String>,
    /// Cells, for a slide.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance: Option<u32>,
    /// `x`, `y` or `z`: the axis a turn's line is parallel to.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis: Option<String>,
    /// +90 or −90 (degrees, right-hand rule about the axis), for a turn.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle: Option<i32>,
    /// Where the turn's line crosses the plane of the two other axes (x, y, z order), in voxels
    /// from the grid's corner: whole numbers for cell corners, halves for cell centres.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub through: Option<[f64; 2]>,
    /// The move in words: "piece 2 turns +90° about z through (3, 4)".
    pub text: String,
}

/// The analysis with turns.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct RotationReport {
    /// The printed gap the turns were tested with (a fraction of the voxel).
    pub gap: f64,
    /// The printed bevel (a fraction of the voxel; 0 for none).
    pub bevel: f64,
    /// How the search ended.
    pub status: RotationStatus,
    /// Whether turns make the level lower than slides alone (`null` when either is unknown).
    pub shortens: Option<bool>,
    /// A shortest plan to the first removal with its turns.
    pub plan: Vec<RotationStepReport>,
    /// Configurations the search created.
    pub configurations: usize,
    /// Turns whose cells landed free and whose sweep was tested exactly.
    pub turns_tested: usize,
    /// Of those, the ones that were free.
    pub turns_free: usize,
    /// Turns the sweep test could not settle within its step budget (counted as blocked; 0 on
    /// every published puzzle).
    pub turns_undecided: usize,
    /// Why the search stopped early.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

fn names(group: &[usize]) -> Vec<usize> {
    group.iter().map(|p| p + 1).collect()
}

fn said(pieces: &[usize]) -> String {
    let list: Vec<String> = pieces.iter().map(usize::to_string).collect();
    if list.len() == 1 { format!("piece {}", list[0]) } else { format!("pieces {}", list.join("+")) }
}

impl RotationStepReport {
    /// The report of one step.
    pub fn of(step: &Step) -> RotationStepReport {
        let blank = |kind: &'static str, group: &[usize], text: String| RotationStepReport {
            kind,
            pieces: names(group),
            direction: None,
            distance: None,
            axis: None,
            angle: None,
            through: None,
            text,
        };
        match step {
            Step::Slide { group, direction, distance } => RotationStepReport {
                direction: Some(direction.to_string()),
                distance: Some(*distance),
                ..blank(
                    "slide",
                    group,
                    format!("{} {} by {distance}", said(&names(group)), slide_word(group, *direction)),
                )
            },
            Step::Turn { group, turn } => {
                let verb = if group.len() == 1 { "turns" } else { "turn" };
                RotationStepReport {
                    axis: Some(turn.axis.name().to_string()),
                    angle: Some(if turn.positive { 90 } else { -90 }),
                    through: Some(turn.line.map(|d| f64::from(d) / 2.0)),
                    ..blank("turn", group, format!("{} {verb} {}", said(&names(group)), turn.describe()))
                }
            }
            Step::Remove { group, direction } => RotationStepReport {
                direction: Some(direction.to_string()),
                ..blank("remove", group, format!("{} {} out along {direction}", said(&names(group)), leave_word(group)))
            },
        }
    }
}

fn slide_word(group: &[usize], direction: interlock_model::Direction) -> String {
    format!("{} {direction}", if group.len() == 1 { "slides" } else { "slide" })
}

fn leave_word(group: &[usize]) -> &'static str {
    if group.len() == 1 { "comes" } else { "come" }
}

impl RotationReport {
    /// The report of a search that ended; `slides` is the level without turns, when known.
    fn of(r: &RotationLevel, gap: f64, bevel: f64, slides: Option<usize>) -> RotationReport {
        RotationReport {
            gap,
            bevel,
            status: RotationStatus::Done,
            shortens: match (r.level, slides) {
                (Some(t), Some(s)) => Some(t < s),
                (Some(_), None) => Some(true),
                (None, _) => Some(false),
            },
            plan: r.plan.iter().map(RotationStepReport::of).collect(),
            configurations: r.configurations,
            turns_tested: r.turns_tested,
            turns_free: r.turns_free,
            turns_undecided: r.turns_undecided,
            error: None,
        }
    }

    /// The report of a search stopped by its budget or the time limit, or `None` for an error
    /// that is the input's (a bad gap, too many pieces, voxels that are not cubes).
    fn stopped(e: &RotationError, gap: f64, bevel: f64) -> Option<RotationReport> {
        let (status, configurations) = match e {
            RotationError::TooLarge { configurations, .. } => (RotationStatus::TooLarge, *configurations),
            RotationError::Stopped { configurations } => (RotationStatus::Stopped, *configurations),
            _ => return None,
        };
        Some(RotationReport {
            gap,
            bevel,
            status,
            shortens: None,
            plan: Vec::new(),
            configurations,
            turns_tested: 0,
            turns_free: 0,
            turns_undecided: 0,
            error: Some(e.to_string()),
        })
    }
}

impl crate::FileReport {
    /// Adds the level with turns of `puzzle` to the report (`level_with_rotations`, `rotations`),
    /// the level without being the report's own: what `analyze --rotations` and Python's
    /// `analyze(rotations=True)` both print. A search stopped by its budget or deadline is
    /// reported as such.
    ///
    /// # Errors
    /// The input's errors (a bad gap or bevel, too many pieces, voxels that are not cubes), for
    /// the caller to report its way.
    pub fn add_rotations(
        &mut self,
        puzzle: &interlock_model::Puzzle,
        options: &interlock_rotation::RotationOptions,
    ) -> Result<(), RotationError> {
        let (gap, bevel) = (options.gap, options.bevel);
        match interlock_rotation::level_with_rotations(puzzle, options) {
            Ok(r) => {
                self.level_with_rotations = Some(r.level);
                self.rotations = Some(RotationReport::of(&r, gap, bevel, self.level));
                Ok(())
            }
            Err(e) => {
                let stopped = RotationReport::stopped(&e, gap, bevel).ok_or(e)?;
                self.level_with_rotations = Some(None);
                self.rotations = Some(stopped);
                Ok(())
            }
        }
    }
}
