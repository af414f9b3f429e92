//! A disassembly plan: the moves and removals that take a puzzle apart, in order.

use interlock_model::Direction;

use crate::search::{NodeId, SearchGraph};

/// One step of a plan.
///
/// A group of `n` pieces moving one way is the same as the other pieces moving the other way;
/// like the authors' animation (docs/notes/solver.md §4), a step shows whichever side has fewer
/// pieces (the moved group on a tie).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanStep {
    /// The pieces shown moving (0-based, ascending).
    pub pieces: Vec<usize>,
    /// Where they go.
    pub direction: Direction,
    /// Cells moved; `None` for a removal (to infinity).
    pub distance: Option<u32>,
    /// Whether the pieces leave their subassembly for good.
    pub removed: bool,
    /// All pieces of the subassembly the step acts in (0-based, ascending).
    pub subassembly: Vec<usize>,
}

/// The steps that take a puzzle apart into single pieces.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Plan {
    /// In order.
    pub steps: Vec<PlanStep>,
}

impl Plan {
    /// Appends the moves along `graph`'s creation path from its root to `node`, then the removal
    /// found at `node`.
    pub(crate) fn push_path_and_removal(&mut self, graph: &SearchGraph, node: NodeId) {
        let pieces = graph.pieces();
        let path = graph.path_to(node);
        for w in path.windows(2) {
            let (a, b) = (graph.offsets(w[0]), graph.offsets(w[1]));
            let mut group = 0u32;
            let mut delta = [0i16; 3];
            for i in 0..pieces.len() {
                if a[i] != b[i] {
                    group |= 1 << i;
                    delta = [0, 1, 2].map(|k| b[i][k] - a[i][k]);
                }
            }
            let axis = (0..3).find(|&k| delta[k] != 0).expect("invariant: a move changes an offset");
            let direction = Direction::from_index(axis * 2 + usize::from(delta[axis] > 0));
            self.push(pieces, group, direction, Some(delta[axis].unsigned_abs() as u32));
        }
        let removal = graph.removal(node).expect("invariant: the path ends at a removal");
        self.push(pieces, removal.group, removal.direction(), None);
    }

    fn push(&mut self, pieces: &[u8], group: u32, direction: Direction, distance: Option<u32>) {
        let n = pieces.len() as u32;
        let (shown, direction) = if group.count_ones() * 2 > n {
            (!group & ((1 << n) - 1), direction.opposite())
        } else {
            (group, direction)
        };
        let select =
            |mask: u32| (0..pieces.len()).filter(|&i| mask & (1 << i) != 0).map(|i| pieces[i] as usize).collect();
        self.steps.push(PlanStep {
            pieces: select(shown),
            direction,
            distance,
            removed: distance.is_none(),
            subassembly: pieces.iter().map(|&p| p as usize).collect(),
        });
    }
}
