//! Where a piece is once turns are allowed: a [`Pose`] (one of the 24 grid rotations and a
//! shift), and the [`Turn`]s that take poses to poses.
//!
//! Cells are integer indices; cell `c` spans `[c, c + 1]` in voxel units. A quarter turn about a
//! line parallel to an axis maps the cell grid to itself exactly when the line passes through
//! cell corners or cell centres in the plane across it: in doubled coordinates (corners even,
//! centres odd) both of its coordinates are even or both odd ([`Turn::new`]).

use interlock_model::{Axis, Cell, ROTATIONS};

/// A piece's pose: its cells are `ROTATIONS[rotation] · c + shift` for its assembled cells `c`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pose {
    /// Index into [`interlock_model::ROTATIONS`] (0: as assembled).
    pub rotation: u8,
    /// Integer shift, in cells.
    pub shift: [i16; 3],
}

impl Pose {
    /// The assembled pose.
    pub const ASSEMBLED: Pose = Pose { rotation: 0, shift: [0; 3] };

    /// Where the assembled cell `c` is in this pose.
    pub fn place(&self, c: Cell) -> Cell {
        let r = interlock_model::rotate(self.rotation as usize, c);
        [0, 1, 2].map(|a| r[a] + i32::from(self.shift[a]))
    }
}

/// A quarter turn about a line parallel to `axis`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Turn {
    /// The axis the line is parallel to.
    pub axis: Axis,
    /// +90° (counter-clockwise seen from the axis's positive end, the right-hand rule) or −90°.
    pub positive: bool,
    /// The line's coordinates along the two other axes (in x, y, z order), doubled: 2·(3, 4)
    /// is the line through the cell corners at (3, 4).
    pub line: [i32; 2],
}

impl Turn {
    /// The turn, or `None` when the line does not map the grid to itself.
    pub fn new(axis: Axis, positive: bool, line: [i32; 2]) -> Option<Turn> {
        ((line[0] + line[1]) % 2 == 0).then_some(Turn { axis, positive, line })
    }

    /// The two axes across the turn's axis, in x, y, z order.
    pub fn across(&self) -> (usize, usize) {
        match self.axis {
            Axis::X => (1, 2),
            Axis::Y => (0, 2),
            Axis::Z => (0, 1),
        }
    }

    /// The turn's matrix on vectors (row-major, `v' = Q v`). With `(u, v)` the axes across in
    /// cyclic order after the axis (y, z for x; z, x for y; x, y for z), +90° takes u to v.
    pub fn matrix(&self) -> [i32; 9] {
        let a = self.axis.index();
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        let s = if self.positive { 1 } else { -1 };
        let mut m = [0; 9];
        m[3 * a + a] = 1;
        // +90°: e_u ↦ e_v, e_v ↦ −e_u, so (Q x)_v = x_u and (Q x)_u = −x_v.
        m[3 * v + u] = s;
        m[3 * u + v] = -s;
        m
    }

    /// The line as a point in voxel units (its coordinate along the axis is 0).
    pub fn point(&self) -> [f64; 3] {
        let (u, v) = self.across();
        let mut p = [0.0; 3];
        p[u] = f64::from(self.line[0]) / 2.0;
        p[v] = f64::from(self.line[1]) / 2.0;
        p
    }

    /// The line doubled, as a cell-space vector (0 along the axis).
    fn doubled(&self) -> [i32; 3] {
        let (u, v) = self.across();
        let mut p = [0; 3];
        p[u] = self.line[0];
        p[v] = self.line[1];
        p
    }

    /// Where cell `c` lands: its centre `c + ½` turned about the line.
    pub fn cell(&self, c: Cell) -> Cell {
        let q = self.matrix();
        let p = self.doubled();
        let centre = [0, 1, 2].map(|a| 2 * c[a] + 1 - p[a]);
        let turned = mul(&q, centre);
        [0, 1, 2].map(|a| (turned[a] + p[a] - 1).div_euclid(2))
    }

    /// The pose of a piece in `pose` after the turn.
    pub fn pose(&self, pose: Pose) -> Pose {
        let q = self.matrix();
        let rotation = compose(&q, &ROTATIONS[pose.rotation as usize]);
        // c' = Q(2(Mc + t) + 1 − P)/2 + (P − 1)/2 = QMc + (Q(2t + 1 − P) + P − 1)/2.
        let p = self.doubled();
        let t = pose.shift.map(i32::from);
        let inner = [0, 1, 2].map(|a| 2 * t[a] + 1 - p[a]);
        let turned = mul(&q, inner);
        let shift = [0, 1, 2].map(|a| ((turned[a] + p[a] - 1).div_euclid(2)) as i16);
        Pose { rotation, shift }
    }

    /// The same turn written for people: "+90° about z through (3, 4)" (half-integers for lines
    /// through cell centres).
    pub fn describe(&self) -> String {
        let half = |d: i32| if d % 2 == 0 { (d / 2).to_string() } else { format!("{}", f64::from(d) / 2.0) };
        format!(
            "{}90° about {} through ({}, {})",
            if self.positive { "+" } else { "-" },
            self.axis.name(),
            half(self.line[0]),
            half(self.line[1])
        )
    }
}

fn mul(m: &[i32; 9], v: [i32; 3]) -> [i32; 3] {
    [0, 1, 2].map(|r| m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2])
}

/// The index of `a · b` in [`ROTATIONS`].
fn compose(a: &[i32; 9], b: &[i32; 9]) -> u8 {
    let mut m = [0; 9];
    for r in 0..3 {
        for c in 0..3 {
            m[3 * r + c] = (0..3).map(|k| a[3 * r + k] * b[3 * k + c]).sum();
        }
    }
    ROTATIONS.iter().position(|x| *x == m).expect("invariant: quarter turns compose to grid rotations") as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_turns_are_the_identity_and_cells_follow_the_pose() {
        let start = Pose { rotation: 5, shift: [2, -1, 3] };
        for axis in Axis::ALL {
            for positive in [false, true] {
                for line in [[0, 0], [3, 5], [-4, 2], [7, -1]] {
                    let t = Turn::new(axis, positive, line).expect("admissible");
                    let mut p = start;
                    for _ in 0..4 {
                        p = t.pose(p);
                    }
                    assert_eq!(p, start, "{t:?}");
                    for c in [[0, 0, 0], [1, 2, 3], [-2, 5, 1]] {
                        assert_eq!(t.pose(start).place(c), t.cell(start.place(c)), "{t:?} {c:?}");
                    }
                }
            }
        }
        assert!(Turn::new(Axis::Z, true, [1, 2]).is_none(), "a line through an edge midpoint");
    }

    #[test]
    fn a_positive_turn_about_z_takes_x_to_y() {
        // About the corner line (0, 0): the cell at x ∈ [0, 1], y ∈ [0, 1] goes to x ∈ [−1, 0].
        let t = Turn::new(Axis::Z, true, [0, 0]).expect("admissible");
        assert_eq!(t.cell([0, 0, 4]), [-1, 0, 4]);
        assert_eq!(t.cell([2, 0, 0]), [-1, 2, 0]);
        // About the centre line of cell (1, 1): that cell stays.
        let c = Turn::new(Axis::Z, true, [3, 3]).expect("admissible");
        assert_eq!(c.cell([1, 1, 0]), [1, 1, 0]);
        assert_eq!(c.describe(), "+90° about z through (1.5, 1.5)");
    }
}
