//! The three axes and six sliding directions of the voxel grid, numbered as in the authors' code
//! (docs/notes/solver.md §1): 0 −x, 1 +x, 2 −y, 3 +y, 4 −z, 5 +z; the opposite of
//! direction `d` is `d ^ 1`.

use std::fmt;

/// A coordinate axis of the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Axis {
    /// The axis along which the label index varies fastest.
    X,
    /// The middle axis.
    Y,
    /// The slowest axis.
    Z,
}

impl Axis {
    /// All axes in index order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The two other axes, in ascending order.
    pub fn others(self) -> (Axis, Axis) {
        match self {
            Axis::X => (Axis::Y, Axis::Z),
            Axis::Y => (Axis::X, Axis::Z),
            Axis::Z => (Axis::X, Axis::Y),
        }
    }

    /// The lowercase name, `x`, `y` or `z`.
    pub fn name(self) -> char {
        ['x', 'y', 'z'][self as usize]
    }
}

/// One of the six directions a group can slide in.
///
/// The order is the one the authors' solver tries moves in, which decides the order nodes are
/// created in; keep it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Direction {
    /// −x
    NegX,
    /// +x
    PosX,
    /// −y
    NegY,
    /// +y
    PosY,
    /// −z
    NegZ,
    /// +z
    PosZ,
}

impl Direction {
    /// All directions in the solver's order.
    pub const ALL: [Direction; 6] =
        [Direction::NegX, Direction::PosX, Direction::NegY, Direction::PosY, Direction::NegZ, Direction::PosZ];

    /// The direction with index `i` (0..6).
    ///
    /// # Panics
    /// When `i >= 6`; indices come from this module, never from input.
    #[inline]
    pub fn from_index(i: usize) -> Direction {
        Self::ALL[i]
    }

    /// The index 0..6.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The axis this direction runs along.
    pub fn axis(self) -> Axis {
        Axis::ALL[self as usize / 2]
    }

    /// The direction pointing the other way.
    pub fn opposite(self) -> Direction {
        Self::ALL[self as usize ^ 1]
    }

    /// −1 or +1.
    pub fn sign(self) -> i32 {
        if self as u8 & 1 == 1 { 1 } else { -1 }
    }

    /// The positive direction along `axis`.
    pub fn positive(axis: Axis) -> Direction {
        Self::ALL[axis as usize * 2 + 1]
    }

    /// The unit step as a vector.
    #[inline]
    pub fn unit(self) -> [i32; 3] {
        let mut v = [0; 3];
        v[self.axis().index()] = self.sign();
        v
    }
}

impl fmt::Display for Direction {
    /// `-x`, `+x`, … as in the JSON plan.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = if self.sign() > 0 { '+' } else { '-' };
        write!(f, "{sign}{}", self.axis().name())
    }
}

/// A set of directions as a 6-bit mask (bit `d` for direction index `d`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct DirectionSet(pub u8);

impl DirectionSet {
    /// The empty set.
    pub const EMPTY: DirectionSet = DirectionSet(0);

    /// Adds `d`.
    pub fn insert(&mut self, d: Direction) {
        self.0 |= 1 << d.index();
    }

    /// Whether `d` is in the set.
    pub fn contains(self, d: Direction) -> bool {
        self.0 & (1 << d.index()) != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Number of directions in the set.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// The members in ascending order.
    pub fn iter(self) -> impl Iterator<Item = Direction> {
        Direction::ALL.into_iter().filter(move |d| self.contains(*d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_is_an_involution_that_flips_the_sign() {
        for d in Direction::ALL {
            assert_eq!(d.opposite().opposite(), d);
            assert_eq!(d.opposite().axis(), d.axis());
            assert_eq!(d.opposite().sign(), -d.sign());
            assert_eq!(Direction::from_index(d.index()), d);
        }
        assert_eq!(Direction::PosY.to_string(), "+y");
        assert_eq!(Direction::positive(Axis::Z), Direction::PosZ);
    }

    #[test]
    fn direction_set_iterates_in_order() {
        let mut s = DirectionSet::EMPTY;
        s.insert(Direction::PosZ);
        s.insert(Direction::NegX);
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![Direction::NegX, Direction::PosZ]);
        assert_eq!(s.len(), 2);
    }
}
