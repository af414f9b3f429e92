//! The groups that can move, found by closure instead of by trying every subset.
//!
//! Cutler's observation (used by his burr programs and by BurrTools): along a direction `d`, a
//! group can take a step exactly when it is *closed* under "touches in direction `d`": every
//! piece that a member touches along `d` is a member too. The smallest closed group holding a
//! piece is its closure under that relation, and the closed groups are exactly the unions of
//! closures. So instead of testing all `2^(n−1)` subsets, we compute the `n` closures per
//! direction and enumerate their unions once each; pieces whose closure holds the pinned piece
//! never move along `d`. The groups come out lazily in ascending mask order.
//!
//! This gives the same candidate groups as the subset loop (every movable group, connected or
//! not), only without visiting the subsets that cannot move; [`crate::expand`] then filters and
//! orders them exactly as before, so the kernel graph, the level and the moves' order are
//! unchanged. The work is proportional to `n` times the number of movable groups, which in a
//! tight puzzle is a small fraction of `2^(n−1)`.

/// The movable groups of one configuration in ascending mask order, produced lazily so that a
/// search that stops at the first removable group pays only for the groups before it.
#[derive(Default)]
pub(crate) struct MovableGroups {
    /// `closures[d * n + i]`: the smallest group holding piece `i` that can step along `d`.
    closures: Vec<u32>,
    /// Per direction, the depth-first stack of partial decisions `(piece, group, excluded)`.
    stacks: [Vec<(i32, u32, u32)>; 6],
    /// Per direction, the next group it yields (`None`: exhausted).
    heads: [Option<u32>; 6],
    n: usize,
    /// Groups below `1 << skip_bits` are not produced (the caller tried them already).
    skip_bits: i32,
}

impl MovableGroups {
    /// Starts the enumeration for `n` pieces whose contacts are `contact[i][d]` (the pieces
    /// that `i` touches along `d`); the last piece is pinned. Only groups of at least
    /// `1 << skip_bits` are produced.
    pub(crate) fn start(&mut self, contact: &[[u32; 6]], n: usize, skip_bits: u32) {
        self.n = n;
        self.skip_bits = skip_bits as i32;
        self.closures.clear();
        for d in 0..6 {
            self.closures.extend(contact[..n].iter().enumerate().map(|(i, c)| (1u32 << i) | c[d]));
            close(&mut self.closures[d * n..]);
        }
        for d in 0..6 {
            self.stacks[d].clear();
            if n >= 2 {
                self.stacks[d].push((n as i32 - 2, 0, 0));
            }
            self.heads[d] = self.advance(d);
        }
    }

    /// The next closed group along `d`: pieces are decided from the highest index down, a
    /// piece already in the group is in, otherwise it is first left out for good (`excluded`)
    /// and then tried in with its closure, which must not bring back a piece left out or the
    /// pinned one. Leaving out first yields the groups in ascending order, each once.
    fn advance(&mut self, d: usize) -> Option<u32> {
        let n = self.n;
        let pinned = 1u32 << (n - 1);
        while let Some((j, group, excluded)) = self.stacks[d].pop() {
            if j < 0 {
                if group != 0 {
                    return Some(group);
                }
                continue;
            }
            if j < self.skip_bits && group >> self.skip_bits == 0 {
                // Every group below is under `1 << skip_bits`: all higher pieces are decided.
                continue;
            }
            let bit = 1u32 << j;
            if group & bit != 0 {
                self.stacks[d].push((j - 1, group, excluded));
                continue;
            }
            let c = self.closures[d * n + j as usize];
            if c & (pinned | excluded) == 0 {
                self.stacks[d].push((j - 1, group | c, excluded));
            }
            self.stacks[d].push((j - 1, group, excluded | bit));
        }
        None
    }
}

impl Iterator for MovableGroups {
    type Item = u32;

    /// The smallest group movable along some direction and not yet given.
    fn next(&mut self) -> Option<u32> {
        let smallest = self.heads.iter().flatten().min().copied()?;
        for d in 0..6 {
            if self.heads[d] == Some(smallest) {
                self.heads[d] = self.advance(d);
            }
        }
        Some(smallest)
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

    /// The closed groups by brute force: every subset that contains what its members touch.
    fn brute_force(contact: &[[u32; 6]], n: usize) -> Vec<u32> {
        (1u32..1 << (n - 1))
            .filter(|&g| {
                (0..6).any(|d| {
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
    fn unions_of_closures_are_exactly_the_movable_subsets() {
        // Random contact relations (not necessarily physical), 2 to 11 pieces.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut draw = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut groups = MovableGroups::default();
        for trial in 0..400 {
            let n = 2 + trial % 10;
            let density = 1 + trial % 4;
            let contact: Vec<[u32; 6]> = (0..n)
                .map(|i| {
                    std::array::from_fn(|_| {
                        let mut m = 0u32;
                        for _ in 0..density {
                            if draw() % 3 == 0 {
                                m |= 1 << (draw() as usize % n);
                            }
                        }
                        m & !(1 << i)
                    })
                })
                .collect();
            let skip = (trial % 3) as u32;
            groups.start(&contact, n, skip);
            let found: Vec<u32> = groups.by_ref().collect();
            let expected: Vec<u32> = brute_force(&contact, n).into_iter().filter(|&g| g >= 1 << skip).collect();
            assert_eq!(found, expected, "trial {trial}, {n} pieces, skipping below 2^{skip}");
        }
    }

    #[test]
    fn nothing_moves_when_everything_leans_on_the_pinned_piece() {
        // A chain 0 → 1 → 2 (pinned) along every direction: no group avoids the pinned piece.
        let contact = vec![[0b010; 6], [0b100; 6], [0; 6]];
        let mut groups = MovableGroups::default();
        groups.start(&contact, 3, 0);
        assert_eq!(groups.next(), None);
    }
}
