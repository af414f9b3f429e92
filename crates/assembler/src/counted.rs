//! The exact-cover search with counted piece classes: Algorithm X with the
//! minimum-remaining-values rule over the primary items (single pieces and required cells),
//! where the copies of a piece that occurs several times, or may be left out, are not items at
//! all. Their placements carry a secondary *tag* item that names the class, and the search keeps
//! a count per class: an option of a class already at its most copies is skipped, and a cover
//! that leaves a class below its fewest copies is a dead end.
//!
//! So a set of placements of identical pieces is found once, not once per ordering of the
//! copies (ten unit cubes: 10! = 3.6 million orderings of every assembly), and a BurrTools
//! range "0 to n copies" is searched as a range. Without counted classes the search is the
//! plain MRV search of `xcov` and visits the same covers in the same order.

use xcov::{Dlx, DlxOption, ExactCoverProblem};

/// A class whose copies are counted rather than listed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct CountedClass {
    /// Fewest copies an assembly uses.
    pub min: usize,
    /// Most copies.
    pub max: usize,
}

/// Algorithm X with counted classes (module docs).
pub(crate) struct CountedSearch {
    dlx: Dlx,
    cursor: Option<DlxOption>,
    /// The first tag item; tag `first_tag + i` belongs to `tag_class[i]`.
    first_tag: usize,
    tag_class: Vec<u32>,
    classes: Vec<CountedClass>,
    used: Vec<usize>,
    /// Per selected option, its counted class (`u32::MAX`: none).
    chosen: Vec<u32>,
    /// `try_next_item` refused a cover that leaves a class short: the next
    /// `select_option_or_undo_item` backtracks without an item to undo.
    short: bool,
    /// Whether covers short of a class are found anyway, for copies in optional cells to fill
    /// them (`extras.rs`).
    keep_short: bool,
}

impl CountedSearch {
    pub(crate) fn new(dlx: Dlx, first_tag: usize, tag_class: Vec<u32>, classes: Vec<CountedClass>) -> CountedSearch {
        let used = vec![0; classes.len()];
        let chosen = Vec::new();
        CountedSearch {
            dlx,
            cursor: None,
            first_tag,
            tag_class,
            classes,
            used,
            chosen,
            short: false,
            keep_short: false,
        }
    }

    /// Finds covers short of a class too (they are extended into assemblies afterwards).
    pub(crate) fn keeping_short(mut self, keep: bool) -> CountedSearch {
        self.keep_short = keep;
        self
    }

    /// The counted class of `option`, if it has one.
    fn class_of(&self, option: DlxOption) -> Option<u32> {
        let last = *self.dlx.option_items(option).last()?;
        let class = last.checked_sub(self.first_tag).and_then(|t| self.tag_class.get(t).copied());
        class.filter(|&c| c != crate::placements::NOT_COUNTED)
    }

    /// The options of the cover found, as their items.
    pub(crate) fn solution(&self) -> Option<Vec<&[usize]>> {
        self.dlx.current_solution().map(|options| options.iter().map(|&o| self.dlx.option_items(o)).collect())
    }
}

impl ExactCoverProblem for CountedSearch {
    fn try_next_item(&mut self) -> bool {
        let item = self.dlx.primary_items().min_by_key(|&item| self.dlx.options_len(item));
        match item {
            Some(item) => {
                self.dlx.select_item(item);
                self.cursor = None;
                true
            }
            None => {
                let short = !self.keep_short && self.classes.iter().zip(&self.used).any(|(c, &u)| u < c.min);
                self.short = short;
                short
            }
        }
    }

    fn select_option_or_undo_item(&mut self) -> bool {
        if std::mem::take(&mut self.short) {
            return false;
        }
        let mut next = self.dlx.next_option(self.cursor);
        while let Some(option) = next {
            let class = self.class_of(option);
            if class.is_none_or(|c| self.used[c as usize] < self.classes[c as usize].max) {
                if let Some(c) = class {
                    self.used[c as usize] += 1;
                }
                self.chosen.push(class.unwrap_or(u32::MAX));
                self.dlx.select_option(option);
                return true;
            }
            next = self.dlx.next_option(Some(option));
        }
        self.dlx.undo_item();
        false
    }

    fn try_undo_option(&mut self) -> bool {
        match self.dlx.try_undo_option() {
            Some(option) => {
                if let Some(c) = self.chosen.pop().filter(|&c| c != u32::MAX) {
                    self.used[c as usize] -= 1;
                }
                self.cursor = Some(option);
                true
            }
            None => false,
        }
    }
}
