//! Slider locks: three pieces, two of which move. A pin on one slider runs through a maze cut in
//! a plate that slides across it, so every turn of the maze is a move of the other piece, and
//! the level is the maze's number of straight runs (in the hundreds, where a solid key in a
//! tunnel of the same size reaches about a hundred). Built here for the corpus of hard cases:
//! the multi-piece, high-level puzzles a designer builds by hand, with a level known from the
//! maze alone (a plane search, independent of the solver).

use std::collections::VecDeque;

use interlock_model::{Dims, Puzzle};

use crate::shapes::Draw;

/// Label of the pin slider (moves along x), the plate (along y) and the frame in
/// [`slider_lock`].
const PIN: u8 = 1;
const PLATE: u8 = 2;
const FRAME: u8 = 3;

/// A maze cut through a `w` × `h` plate: the cells the pin may be in. Passages join the nodes at
/// odd coordinates, the border is solid but for one exit in the last row, and `start` is where
/// the pin sits when the puzzle is assembled.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlateMaze {
    w: usize,
    h: usize,
    open: Vec<bool>,
    start: [usize; 2],
}

impl PlateMaze {
    /// A maze of `rows` × `columns` nodes with nothing open yet.
    fn solid(rows: usize, columns: usize) -> PlateMaze {
        let (w, h) = (2 * columns + 1, 2 * rows + 1);
        PlateMaze { w, h, open: vec![false; w * h], start: [1, 1] }
    }

    /// The plate's size in cells, `[w, h]`.
    pub fn size(&self) -> [usize; 2] {
        [self.w, self.h]
    }

    /// Where the pin starts.
    pub fn start(&self) -> [usize; 2] {
        self.start
    }

    /// Whether the pin may be in cell `(x, y)` of the plate.
    pub fn is_open(&self, x: usize, y: usize) -> bool {
        x < self.w && y < self.h && self.open[x + self.w * y]
    }

    /// Opens the cells between two nodes of the same row or column, both included.
    fn carve(&mut self, a: [usize; 2], b: [usize; 2]) {
        let cell = |n: [usize; 2]| [1 + 2 * n[0], 1 + 2 * n[1]];
        let (a, b) = (cell(a), cell(b));
        for x in a[0].min(b[0])..=a[0].max(b[0]) {
            for y in a[1].min(b[1])..=a[1].max(b[1]) {
                self.open[x + self.w * y] = true;
            }
        }
    }

    /// Opens the border below node `(column, last row)`: the way out.
    fn exit_below(&mut self, column: usize) {
        let x = 1 + 2 * column;
        self.open[x + self.w * (self.h - 1)] = true;
    }

    /// One passage that turns at every node: bands of two node rows, crossed as a square wave
    /// (down, across, up, across, …), each band the other way from the last, out below the
    /// last. `columns` is rounded up to odd (so that each band ends where the next begins).
    /// Level `2·bands·(columns − 1) + 1`: every run but the joins between bands is its own move.
    pub fn square_wave(bands: usize, columns: usize) -> PlateMaze {
        let bands = bands.max(1);
        let columns = columns.max(3) | 1;
        let mut maze = PlateMaze::solid(2 * bands, columns);
        let mut path: Vec<[usize; 2]> = Vec::new();
        for band in 0..bands {
            let (top, bottom) = (2 * band, 2 * band + 1);
            for t in 0..columns {
                let c = if band.is_multiple_of(2) { t } else { columns - 1 - t };
                let rows = if t.is_multiple_of(2) { [top, bottom] } else { [bottom, top] };
                path.extend(rows.map(|r| [c, r]));
            }
        }
        for pair in path.windows(2) {
            maze.carve(pair[0], pair[1]);
        }
        maze.exit_below(path[path.len() - 1][0]);
        maze.start = [1 + 2 * path[0][0], 1 + 2 * path[0][1]];
        maze
    }

    /// A staircase of `steps` steps in `2·steps` node rows (at least `steps` columns wide, the
    /// rest solid): down one node in the first column, then one across and two down in every
    /// next column, out below the last. Beside a [`PlateMaze::square_wave`] of as many bands in
    /// a [`crate::ChainedLock`], its column `k` holds exactly the rows of band `k` (and the
    /// join to the band before), so each band needs C moved one step.
    pub fn staircase(steps: usize, columns: usize) -> PlateMaze {
        let steps = steps.max(1);
        let mut maze = PlateMaze::solid(2 * steps, columns.max(steps));
        let mut path = vec![[0, 0], [0, 1]];
        for k in 1..steps {
            path.push([k, 2 * k - 1]);
            path.push([k, 2 * k + 1]);
        }
        for pair in path.windows(2) {
            maze.carve(pair[0], pair[1]);
        }
        maze.exit_below(steps - 1);
        maze
    }

    /// A random perfect maze of `rows` × `columns` nodes (a depth-first spanning tree drawn
    /// from `seed`), out below the middle of its last row, the pin starting where the most
    /// moves are needed. Its dead ends and branches make the kernel graph a tree of the
    /// maze's cells, not one path.
    pub fn random(seed: u64, rows: usize, columns: usize) -> PlateMaze {
        let (rows, columns) = (rows.max(1), columns.max(1));
        let mut maze = PlateMaze::solid(rows, columns);
        let mut draw = Draw(seed);
        let mut seen = vec![false; rows * columns];
        let mut stack = vec![[0usize, 0usize]];
        seen[0] = true;
        while let Some(&[c, r]) = stack.last() {
            let mut next = Vec::with_capacity(4);
            if c > 0 {
                next.push([c - 1, r]);
            }
            if c + 1 < columns {
                next.push([c + 1, r]);
            }
            if r > 0 {
                next.push([c, r - 1]);
            }
            if r + 1 < rows {
                next.push([c, r + 1]);
            }
            next.retain(|n| !seen[n[0] + columns * n[1]]);
            if next.is_empty() {
                stack.pop();
                continue;
            }
            let n = next[draw.range(0, next.len() - 1)];
            seen[n[0] + columns * n[1]] = true;
            maze.carve([c, r], n);
            stack.push(n);
        }
        maze.exit_below(columns / 2);
        let moves = maze.moves_to_exit();
        // The first cell (x fastest) of the most moves: deterministic.
        let far = (0..moves.len()).max_by_key(|&i| (moves[i], std::cmp::Reverse(i))).unwrap_or(0);
        maze.start = [far % maze.w, far / maze.w];
        maze
    }

    /// For every cell, the fewest slides (of any length, along x or y through open cells) that
    /// take a pin there out through the exit, the last one leaving the plate; 0 for solid
    /// cells. Slides are reversible, so this is a plane search outward from the exit.
    fn moves_to_exit(&self) -> Vec<u32> {
        let mut moves = vec![0u32; self.w * self.h];
        let mut queue = VecDeque::new();
        let exit_x = (0..self.w).find(|&x| self.is_open(x, self.h - 1)).expect("invariant: an exit");
        // One slide out: the open run up from the exit.
        for y in (0..self.h).rev().take_while(|&y| self.is_open(exit_x, y)) {
            moves[exit_x + self.w * y] = 1;
            queue.push_back([exit_x, y]);
        }
        while let Some([x, y]) = queue.pop_front() {
            let m = moves[x + self.w * y];
            for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
                let (mut cx, mut cy) = (x as i64 + dx, y as i64 + dy);
                while cx >= 0 && cy >= 0 && self.is_open(cx as usize, cy as usize) {
                    let i = cx as usize + self.w * cy as usize;
                    if moves[i] == 0 {
                        moves[i] = m + 1;
                        queue.push_back([cx as usize, cy as usize]);
                    }
                    cx += dx;
                    cy += dy;
                }
            }
        }
        moves
    }

    /// The fewest slides that take the pin from its start out of the plate: the level of
    /// [`slider_lock`] of this maze, found in the plane.
    pub fn level(&self) -> usize {
        self.moves_to_exit()[self.start[0] + self.w * self.start[1]] as usize
    }

    /// The number of open cells (where the pin may be).
    pub fn open_cells(&self) -> usize {
        self.open.iter().filter(|&&o| o).count()
    }
}

/// The three-piece lock of a maze: the plate (piece 2, the maze's solid cells) lies at z = 1 and
/// sticks out of a short frame (piece 3) that holds it to slides along y; the pin slider
/// (piece 1, a pin at z = 1 in the maze under a cap at z = 2 in the frame's track) slides along
/// x only. The pin's place in the maze is (the slider's x, minus the plate's y), so a run of
/// the maze along x is a move of the slider and one along y a move of the plate; nothing else
/// can move (the frame holds the slider in y and z, the plate in x and z). The plate comes out
/// first, when the pin leaves through the maze's exit, in the slide that takes the pin off the
/// plate: level [`PlateMaze::level`]. Then the slider leaves through a hole in the frame's wall.
/// Sizes up to 62 × 64 plate cells fit the solver's 64 cells per axis.
pub fn slider_lock(maze: &PlateMaze) -> Puzzle {
    let (w, h) = (maze.w, maze.h);
    let dims = Dims::new(w + 2, h, 4);
    let mut labels = vec![0u8; dims.cells()];
    let index = |x: usize, y: usize, z: usize| x + dims.w * (y + dims.h * z);
    let [sx, yt] = maze.start;
    let frame_rows = yt - 1..=yt + 1;
    for y in frame_rows.clone() {
        for x in 0..w + 2 {
            labels[index(x, y, 0)] = FRAME;
            labels[index(x, y, 3)] = FRAME;
            if y != yt {
                labels[index(x, y, 2)] = FRAME;
            }
        }
        labels[index(0, y, 1)] = FRAME;
        if y != yt {
            labels[index(w + 1, y, 1)] = FRAME;
        }
    }
    for y in 0..h {
        for x in 0..w {
            if !maze.is_open(x, y) {
                labels[index(x + 1, y, 1)] = PLATE;
            }
        }
    }
    labels[index(sx + 1, yt, 1)] = PIN;
    labels[index(sx + 1, yt, 2)] = PIN;
    Puzzle::new(dims, [1.0; 3], labels).expect("invariant: a valid grid")
}

/// Two [`slider_lock`]s stacked along z, `a` in layers 0–3 and `b` in 4–7, their frames one
/// piece (a bridge of frame cells along y at x = 0 in layer 3 joins them): pieces 1 and 2 are
/// `a`'s slider and plate, 3 and 4 `b`'s, 5 the frames. The locks never meet, so a
/// configuration is a pair of theirs: the level is the lesser of their levels, and the kernel
/// graph holds every pair of states in which no plate is out. With a quick `a` and a long `b`
/// the kernel graph is far larger than the part of it the level needs (`b` goes on wandering
/// while `a` is one move from open), the shape of BurrTools' high-level burrs whose kernel
/// graphs dwarf their levels.
pub fn twin_slider_locks(a: &PlateMaze, b: &PlateMaze) -> Puzzle {
    let (la, lb) = (slider_lock(a), slider_lock(b));
    let dims = Dims::new(la.dims().w.max(lb.dims().w), la.dims().h.max(lb.dims().h), 8);
    let mut labels = vec![0u8; dims.cells()];
    let index = |x: usize, y: usize, z: usize| x + dims.w * (y + dims.h * z);
    for (lock, z0, [pin, plate]) in [(&la, 0, [1, 2]), (&lb, 4, [3, 4])] {
        let d = lock.dims();
        for (i, &l) in lock.labels().iter().enumerate() {
            let (x, y, z) = (i % d.w, (i / d.w) % d.h, i / (d.w * d.h));
            labels[index(x, y, z + z0)] = match l {
                PIN => pin,
                PLATE => plate,
                FRAME => 5,
                _ => 0,
            };
        }
    }
    // a's frame rows lie around its start row, b's around its own: the bridge runs between
    // them under b's bottom layer.
    let (ya, yb) = (a.start[1], b.start[1]);
    for y in ya.min(yb)..=ya.max(yb) {
        labels[index(0, y, 3)] = 5;
    }
    Puzzle::new(dims, [1.0; 3], labels).expect("invariant: a valid grid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_waves_turn_at_every_node() {
        for (bands, columns) in [(1, 3), (2, 5), (3, 9), (15, 29)] {
            let maze = PlateMaze::square_wave(bands, columns);
            assert_eq!(maze.level(), 2 * bands * (columns - 1) + 1, "{bands} × {columns}");
            // Every node and the passage between consecutive ones, plus the exit.
            assert_eq!(maze.open_cells(), 2 * (2 * bands * columns) - 1 + 1);
        }
        assert_eq!(PlateMaze::square_wave(2, 4), PlateMaze::square_wave(2, 5), "columns made odd");
    }

    #[test]
    fn a_staircase_alternates_down_and_across() {
        for steps in [1, 2, 5, 7] {
            let maze = PlateMaze::staircase(steps, steps + 3);
            assert_eq!(maze.level(), 2 * steps - 1, "{steps} steps");
            assert_eq!(maze.size(), [2 * (steps + 3) + 1, 4 * steps + 1]);
        }
    }

    #[test]
    fn random_mazes_are_trees_of_all_nodes_and_start_farthest_out() {
        for seed in 0..6 {
            let maze = PlateMaze::random(seed, 8, 11);
            // A spanning tree of 88 nodes: 88 nodes, 87 passages, one exit.
            assert_eq!(maze.open_cells(), 88 + 87 + 1, "seed {seed}");
            let moves = maze.moves_to_exit();
            assert!(moves.iter().zip(&maze.open).all(|(&m, &o)| (m > 0) == o), "every cell reaches the exit");
            assert_eq!(maze.level(), *moves.iter().max().expect("cells") as usize);
        }
        assert_eq!(PlateMaze::random(3, 8, 11), PlateMaze::random(3, 8, 11), "deterministic");
        assert_ne!(PlateMaze::random(3, 8, 11), PlateMaze::random(4, 8, 11), "seeds differ");
    }

    #[test]
    fn the_lock_is_three_connected_pieces_around_the_maze() {
        for maze in [PlateMaze::square_wave(2, 5), PlateMaze::random(1, 6, 7), PlateMaze::square_wave(15, 29)] {
            let p = slider_lock(&maze);
            assert_eq!(p.num_pieces(), 3);
            assert!(p.disconnected_pieces().is_empty(), "{:?}", p.disconnected_pieces());
            let [w, h] = maze.size();
            assert_eq!(p.piece_sizes()[0], 2, "pin and cap");
            assert_eq!(p.piece_sizes()[1], w * h - maze.open_cells(), "the plate is the maze's walls");
            assert!(p.dims().w <= 64 && p.dims().h <= 64);
        }
    }
}
