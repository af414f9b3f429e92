//! Copies of counted pieces that sit wholly in optional (variable) cells.
//!
//! The exact cover branches on primary items only: required cells and single pieces. A
//! placement of a counted class (identical pieces, BurrTools' ranges) that covers optional cells
//! alone holds no primary item, so the search never chooses it. Yet BurrTools counts an
//! assembly with such a copy: three unit cubes in a 4×1×1 result with two fixed and two
//! variable cells fill the fixed cells and one variable cell, two assemblies. So every cover
//! the search finds is extended here by every set of such placements (each set once: in
//! ascending order) that fits beside it and beside each other, within each class's count. A
//! cover below a class's fewest copies is then kept only as far as the extensions fill it.
//!
//! An assembly splits one way into the placements that hold a primary item (its cover) and
//! those that do not (its extension), so nothing is counted twice. Without such placements
//! (no optional cells, or none a counted piece fits wholly into) every cover is its own only
//! extension, and the search is what it was.

use rustc_hash::FxHashSet;

use crate::placements::{NOT_COUNTED, Table};

/// The placements of counted classes that hold no primary item.
pub(crate) struct Extras<'a> {
    table: &'a Table,
    /// Indices into `table.options`, ascending.
    options: Vec<usize>,
}

impl<'a> Extras<'a> {
    /// The live placements (`alive`) of `table` that cover optional cells only.
    pub(crate) fn new(table: &'a Table, alive: &[bool]) -> Extras<'a> {
        let options = (0..table.options.len())
            .filter(|&o| alive[o] && table.options[o].first().is_some_and(|&i| i > table.primary))
            .filter(|&o| class_of(table, &table.options[o]).is_some())
            .collect();
        Extras { table, options }
    }

    /// Whether there are none: covers are then complete as found.
    pub(crate) fn is_empty(&self) -> bool {
        self.options.is_empty()
    }

    /// Calls `each` with every extension of `cover` into an assembly (the cover's placements and
    /// the added ones), until it returns false; false when it was stopped.
    pub(crate) fn each<'c>(&'c self, cover: &[&'c [usize]], each: &mut dyn FnMut(&[&'c [usize]]) -> bool) -> bool {
        // Nothing to add: the search kept only full covers, each its one assembly (no set of
        // its items to build per cover: that was a sixth of counting 12 dominoes).
        if self.options.is_empty() {
            return each(cover);
        }
        let classes = &self.table.counted;
        let mut used = vec![0usize; classes.len()];
        let mut taken: FxHashSet<usize> = FxHashSet::default();
        for items in cover {
            if let Some(c) = class_of(self.table, items) {
                used[c] += 1;
            }
            taken.extend(items.iter().copied());
        }
        let mut chosen: Vec<&'c [usize]> = cover.to_vec();
        self.extend(0, &mut used, &mut taken, &mut chosen, each)
    }

    fn extend<'c>(
        &'c self,
        start: usize,
        used: &mut [usize],
        taken: &mut FxHashSet<usize>,
        chosen: &mut Vec<&'c [usize]>,
        each: &mut dyn FnMut(&[&'c [usize]]) -> bool,
    ) -> bool {
        let classes = &self.table.counted;
        if classes.iter().zip(used.iter()).all(|(c, &u)| u >= c.min && u <= c.max) && !each(chosen) {
            return false;
        }
        for k in start..self.options.len() {
            let items: &'c [usize] = &self.table.options[self.options[k]];
            let Some(c) = class_of(self.table, items) else { continue };
            if used[c] >= classes[c].max || items.iter().any(|i| taken.contains(i)) {
                continue;
            }
            used[c] += 1;
            taken.extend(items.iter().copied());
            chosen.push(items);
            let go_on = self.extend(k + 1, used, taken, chosen, each);
            chosen.pop();
            for i in items {
                taken.remove(i);
            }
            used[c] -= 1;
            if !go_on {
                return false;
            }
        }
        true
    }
}

/// The counted class of the placement `items` (its tag is its last item).
fn class_of(table: &Table, items: &[usize]) -> Option<usize> {
    let tag = items.last()?.checked_sub(table.first_tag)?;
    table.tag_class.get(tag).copied().filter(|&c| c != NOT_COUNTED).map(|c| c as usize)
}
