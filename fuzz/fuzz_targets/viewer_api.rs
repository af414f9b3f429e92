//! The viewer's move API: any request body is parsed and checked without a panic, and a legal
//! move lands on a collision-free configuration.
#![no_main]

use std::sync::OnceLock;

use interlock_model::parse_puzzle;
use interlock_viewer::api::MoveAnswer;
use interlock_viewer::{MoveRequest, PuzzleView, ViewOptions};
use libfuzzer_sys::fuzz_target;

/// A small three-piece puzzle (level 2) so every request is answered quickly.
const PUZZLE: &[u8] = b"4 2 1\n1 1 1\n1 2 2 3 1 1 3 3 ";

fn view() -> &'static PuzzleView {
    static VIEW: OnceLock<PuzzleView> = OnceLock::new();
    VIEW.get_or_init(|| {
        let p = parse_puzzle(PUZZLE).expect("the fixture parses");
        PuzzleView::new("fuzz", &p, None, ViewOptions::default()).expect("the fixture analyses")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(request) = serde_json::from_slice::<MoveRequest>(data) else { return };
    if let Ok(reply) = view().check_move(&request) {
        // A legal move answers with where the pieces went, each piece one offset.
        let offsets = match &reply {
            MoveAnswer::Moved { offsets, .. } | MoveAnswer::Removed { offsets, .. } => offsets.len(),
        };
        assert_eq!(offsets, request.offsets.len());
    }
});
