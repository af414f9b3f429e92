//! Groups of pieces as bit masks, and whether one holds together by face contact: the rule
//! both searches (slides in the solver, turns in the rotation search) apply to a moving group.

/// Whether the pieces of `group` (bit `i`: piece `i`) are connected, where `adjacent[i]` is the
/// mask of the pieces piece `i` touches. A flood from the lowest member, a mask at a time.
#[inline]
pub fn group_is_connected(group: u32, adjacent: &[u32]) -> bool {
    let mut reached = group & group.wrapping_neg();
    loop {
        let mut next = reached;
        let mut bits = reached;
        while bits != 0 {
            next |= adjacent[bits.trailing_zeros() as usize];
            bits &= bits - 1;
        }
        next &= group;
        if next == reached {
            return reached == group;
        }
        reached = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_holds_together_and_a_gap_splits_it() {
        // 0 - 1 - 2, and 3 alone.
        let adjacent = [0b010, 0b101, 0b010, 0];
        assert!(group_is_connected(0b111, &adjacent));
        assert!(!group_is_connected(0b101, &adjacent), "0 and 2 touch only through 1");
        assert!(!group_is_connected(0b1001, &adjacent));
        assert!(group_is_connected(0b1000, &adjacent));
    }
}
