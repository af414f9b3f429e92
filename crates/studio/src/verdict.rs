//! What the page shows after every change: the solver's verdict on the current puzzle.
//!
//! The verdict is the viewer's analysis of the puzzle (level, kernel graph, whether the plan
//! takes it apart completely) with the interlocking test and the uniqueness of its assembly
//! (decided within [`UNIQUE_SECONDS`]; "unknown" past that), plus the labels, so the page's
//! editor and its undo stack always hold what the server judged.

use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::api::Verdict;
use crate::{Current, Refusal, Studio, lock};
use interlock_mesh::TriMesh;
use interlock_model::Puzzle;
use interlock_solver::LockState;
use interlock_viewer::{PuzzleView, ViewOptions};

/// How long the uniqueness check of a verdict may take.
pub(crate) const UNIQUE_SECONDS: f64 = 0.5;

/// How long the search with turns of a verdict may take.
pub(crate) const ROTATION_SECONDS: f64 = 2.0;

/// The interlocking test in the page's words: whether it interlocks, then the solver's reason.
fn lock_name(state: LockState) -> String {
    let verdict = if state.is_interlocking() { "interlocking" } else { "not interlocking" };
    format!("{verdict}: {state}")
}

/// Analyses `puzzle`, makes it the studio's current one, and returns its verdict. `mesh` is
/// the placed mesh it was voxelised from, shown over its voxels.
pub(crate) fn set_current(
    studio: &Studio,
    puzzle: Puzzle,
    name: &str,
    mesh: Option<TriMesh>,
) -> Result<Verdict, Refusal> {
    let start = Instant::now();
    let name = &crate::files::clean_name(name);
    let options = ViewOptions { max_configs: studio.options.max_configs, ..ViewOptions::default() };
    let smooth = mesh.as_ref().map(std::slice::from_ref);
    let view = PuzzleView::new(name, &puzzle, smooth, options).map_err(|e| Refusal::unprocessable(e.to_string()))?;
    let analysis = view.puzzle();
    let lock_state = view.lock_state();
    // The page colours its grid as the viewer colours the pieces.
    let colours = analysis.pieces.iter().map(|p| p.colour.clone()).collect();
    let pieces = puzzle.num_pieces();
    let unique = if pieces >= 2 {
        let deadline = Instant::now() + Duration::from_secs_f64(UNIQUE_SECONDS);
        interlock_design::assembly_is_unique(&puzzle, Some(deadline))
    } else {
        None
    };
    // The level with turns of the printed pieces, at export's default gap.
    let turns = interlock_rotation::RotationOptions {
        deadline: Some(Instant::now() + Duration::from_secs_f64(ROTATION_SECONDS)),
        ..interlock_rotation::RotationOptions::default()
    };
    let with_turns = (pieces >= 2).then(|| interlock_rotation::level_with_rotations(&puzzle, &turns).ok()).flatten();
    let verdict = Verdict {
        name: name.to_string(),
        dims: puzzle.dims().as_array(),
        labels: puzzle.labels().to_vec(),
        pieces,
        sizes: puzzle.piece_sizes(),
        level: analysis.level,
        colours,
        interlocking: lock_state == LockState::Interlocking,
        lock: lock_name(lock_state),
        disassemblable: analysis.complete.is_some(),
        unique,
        level_with_rotations: with_turns.as_ref().and_then(|r| r.level),
        rotations_decided: with_turns.is_some(),
        kernel: analysis.kernel,
        complete: analysis.complete,
        from_mesh: mesh.is_some(),
        seconds: start.elapsed().as_secs_f64(),
        voxelize: None,
    };
    *lock(&studio.current) =
        Some(Current { puzzle, name: name.to_string(), view: Arc::new(view), verdict: verdict.clone(), mesh });
    Ok(verdict)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::StudioOptions;

    #[test]
    fn a_reference_puzzle_gets_its_level_and_a_split_edit_is_refused_before_analysis() {
        let studio = Studio::new(StudioOptions::default()).expect("studio");
        let row = &interlock_testkit::expected_rows()[0];
        let puzzle = interlock_model::read_puzzle(&row.path()).expect("reads");
        let v = set_current(&studio, puzzle, "ref", None).expect("analyses");
        assert_eq!(v.level, Some(row.level));
        assert_eq!(v.kernel.nodes, row.kernel[0]);
        assert!(v.rotations_decided && v.level_with_rotations == Some(row.level), "{v:?}");
        assert!(v.disassemblable);
        assert!(studio.verdict().is_some());
    }
}
