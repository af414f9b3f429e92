//! The groups that can move, found by closure instead of by trying every subset.
//!
//! Cutler's observation (used by his burr programs and by BurrTools): along a direction `d`, a
//! group can take a step exactly when it is *closed* under "touches in direction `d`": every
//! piece that a member touches along `d` is a member too. The smallest closed group holding a
//! piece is its closure under that relation, and the closed groups are exactly the unions of
//! closures; pieces whose closure holds the pinned piece never move along `d`.
//!
//! Only *connected* groups make moves, so only connected unions are enumerated. A closure is
//! connected (each step of it is a face contact), and a union of connected closures is
//! connected exactly when the closures chain together by sharing a piece or touching, so every
//! connected closed group is reached from one of its closures by adding, one at a time,
//! closures that touch what is there: a depth-first search over those unions, each visited once
//! per direction. The work is proportional to `n` times the number of connected movable groups,
//! which are moves the caller makes anyway. (Enumerating every union first, connected or not,
//! made 19 cubes apart in a box 2^19 candidate groups per direction and configuration.)
//!
//! The groups are then handed out in ascending mask order, which is the subset loop's order, so
//! [`crate::expand`] yields the same moves in the same order as before.

use rustc_hash::FxHashSet;

/// The connected movable groups of one configuration, in ascending mask order.
#[derive(Default)]
pub(crate) struct MovableGroups {
    /// `closures[d * n + i]`: the smallest group holding piece `i` that can step along `d`.
    closures: Vec<u32>,
    /// The groups found, ascending, and the next to hand out.
    found: Vec<u32>,
    next: usize,
    /// Unions already reached, as `d << 32 | mask`.
    seen: FxHashSet<u64>,
    /// The search's unvisited unions.
    stack: Vec<u32>,
}

impl MovableGroups {
    /// Finds the connected movable groups of `n` pieces whose contacts are `contact[i][d]` (the
    /// pieces that `i` touches along `d`) and face neighbours `adjacent[i]`; the last piece is
    /// pinned. Only groups of at least `1 << skip_bits` are kept.
    pub(crate) fn start(&mut self, contact: &[[u32; 6]], adjacent: &[u32], n: usize, skip_bits: u32) {
        self.closures.clear();
        self.found.clear();
        self.seen.clear();
        self.next = 0;
        if n < 2 {
            return;
        }
        let pinned = 1u32 << (n - 1);
        for d in 0..6 {
            self.closures.extend(contact[..n].iter().enumerate().map(|(i, c)| (1u32 << i) | c[d]));
            close(&mut self.closures[d * n..]);
        }
        let neighbours = |group: u32| {
            let mut around = group;
            let mut members = group;
            while members != 0 {
                around |= adjacent[members.trailing_zeros() as usize];
                members &= members - 1;
            }
            around
        };
        for d in 0..6 {
            let closures = &self.closures[d * n..(d + 1) * n];
            for &seed in &closures[..n - 1] {
                if seed & pinned != 0 || !self.seen.insert(key(d, seed)) {
                    continue;
                }
                self.stack.push(seed);
                while let Some(group) = self.stack.pop() {
                    if group >> skip_bits != 0 {
                        self.found.push(group);
                    }
                    let around = neighbours(group);
                    for &c in &closures[..n - 1] {
                        if c & pinned == 0 && c & !group != 0 && c & around != 0 {
                            let union = group | c;
                            if self.seen.insert(key(d, union)) {
                                self.stack.push(union);
                            }
                        }
                    }
                }
            }
        }
        self.found.sort_unstable();
        self.found.dedup();
    }
}

fn key(d: usize, group: u32) -> u64 {
    (d as u64) << 32 | u64::from(group)
}

impl Iterator for MovableGroups {
    type Item = u32;

    /// The smallest connected group movable along some direction and not yet given.
    fn next(&mut self) -> Option<u32> {
        let group = self.found.get(self.next).copied()?;
        self.next += 1;
        Some(group)
    }
}

/// Turns each `closures[i]` (piece `i` and what it touches) into its transitive closure.
fn close(closures: &mut [u32]) {
    loop {
        let mut changed = false;
        for i in 0..closures.len() {
            let mut c = closures[i];
            let mut members = c;
            while members != 0 {
                let j = members.trailing_zeros() as usize;
                members &= members - 1;
                c |= closures[j];
            }
            if c != closures[i] {
                closures[i] = c;
                changed = true;
            }
        }
        if !changed {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The connected closed groups by brute force: every subset that holds what its members
    /// touch along some direction and is connected through `adjacent`.
    fn brute_force(contact: &[[u32; 6]], adjacent: &[u32], n: usize) -> Vec<u32> {
        let connected = |g: u32| {
            let mut reached = g & g.wrapping_neg();
            loop {
                let mut next = reached;
                for (i, a) in adjacent.iter().enumerate() {
                    if reached & (1 << i) != 0 {
                        next |= a & g;
                    }
                }
                if next == reached {
                    return reached == g;
                }
                reached = next;
            }
        };
        (1u32..1 << (n - 1))
            .filter(|&g| {
                connected(g)
                    && (0..6).any(|d| {
                        let mut touched = 0;
                        for (i, c) in contact.iter().enumerate() {
                            if g & (1 << i) != 0 {
                                touched |= c[d];
                            }
                        }
                        touched & !g == 0
                    })
            })
            .collect()
    }

    #[test]
    fn the_connected_unions_of_closures_are_exactly_the_connected_movable_subsets() {
        // Random contact relations, physical in one respect: i touches j along d exactly when j
        // touches i along the opposite direction (as face contacts do); 2 to 13 pieces.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut draw = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut groups = MovableGroups::default();
        for trial in 0..400 {
            let n = 2 + trial % 12;
            let density = 1 + trial % 4;
            let mut contact = vec![[0u32; 6]; n];
            for i in 0..n {
                for d in 0..6 {
                    for _ in 0..density {
                        let j = draw() as usize % n;
                        if draw() % 3 == 0 && j != i {
                            contact[i][d] |= 1 << j;
                            contact[j][d ^ 1] |= 1 << i;
                        }
                    }
                }
            }
            let adjacent: Vec<u32> = contact.iter().map(|c| c.iter().fold(0, |a, m| a | m)).collect();
            let skip = (trial % 3) as u32;
            groups.start(&contact, &adjacent, n, skip);
            let found: Vec<u32> = groups.by_ref().collect();
            let expected: Vec<u32> =
                brute_force(&contact, &adjacent, n).into_iter().filter(|&g| g >= 1 << skip).collect();
            assert_eq!(found, expected, "trial {trial}, {n} pieces, skipping below 2^{skip}");
        }
    }

    #[test]
    fn loose_pieces_apart_make_one_group_each() {
        // Nineteen pieces touching nothing but the pinned box below them: each moves alone up
        // and sideways; no union of two is connected.
        let n = 20;
        let pinned = 1u32 << (n - 1);
        let contact: Vec<[u32; 6]> = (0..n).map(|i| if i + 1 < n { [0, 0, 0, 0, pinned, 0] } else { [0; 6] }).collect();
        let adjacent: Vec<u32> = (0..n).map(|i| if i + 1 < n { pinned } else { pinned - 1 }).collect();
        let mut groups = MovableGroups::default();
        groups.start(&contact, &adjacent, n, 0);
        assert_eq!(groups.by_ref().collect::<Vec<_>>(), (0..n - 1).map(|i| 1u32 << i).collect::<Vec<_>>());
    }

    #[test]
    fn nothing_moves_when_everything_leans_on_the_pinned_piece() {
        // A chain 0 → 1 → 2 (pinned) along every direction: no group avoids the pinned piece.
        let contact = vec![[0b010; 6], [0b100; 6], [0; 6]];
        let mut groups = MovableGroups::default();
        groups.start(&contact, &[0b110, 0b101, 0b011], 3, 0);
        assert_eq!(groups.next(), None);
    }
}
