//! Printable meshes of voxel pieces (docs/notes/fabrication.md, done differently).
//!
//! A piece is the union of its voxels, shrunk by the fabrication gap: with `tolerance` t (a
//! fraction of the voxel size, as in the authors' code) every face, edge and corner that does not
//! touch the same piece moves inward by t — the L∞ erosion of the union by t, computed exactly on
//! a grid that splits every voxel at t and 1 − t along each axis. Its surface is extracted from
//! that grid, coplanar unit faces are merged into maximal rectangles, and every rectangle is
//! triangulated together with all mesh vertices lying on its sides, so there are no T-junctions
//! and no internal faces. Where the piece touches itself only along an edge or at a corner, each
//! touching sheet gets its own copy of the vertices (vertices are keyed by grid point and by the
//! fan of faces around it, see [`Fans`]), so the mesh is 2-manifold; the authors' mesher leaves
//! non-manifold edges there.

use std::collections::{HashMap, HashSet};

use interlock_model::{Axis, Direction, Puzzle};

use crate::MeshError;
use crate::tri_mesh::{Point, TriMesh};

/// The cells of the fine grid a piece's eroded shape occupies.
struct FineGrid {
    dims: [i32; 3],
    inside: Vec<bool>,
    /// Coordinates of the grid planes along each axis.
    planes: [Vec<f64>; 3],
}

impl FineGrid {
    fn new(puzzle: &Puzzle, piece: usize, tolerance: f64) -> FineGrid {
        let sub: i32 = if tolerance > 0.0 { 3 } else { 1 };
        let size = puzzle.dims().as_array().map(|d| d as i32);
        let dims = size.map(|d| d * sub);
        let voxel = puzzle.voxel_size();
        let planes = [0, 1, 2].map(|a| {
            (0..=dims[a])
                .map(|i| {
                    let (v, r) = (i / sub, i % sub);
                    let t = tolerance * voxel[a];
                    let within = [0.0, t, voxel[a] - t][r as usize];
                    v as f64 * voxel[a] + within - size[a] as f64 * voxel[a] / 2.0
                })
                .collect()
        });
        let cells = (dims[0] * dims[1] * dims[2]) as usize;
        let mut inside = vec![false; cells];
        for (i, slot) in inside.iter_mut().enumerate() {
            let i = i as i32;
            let x = [i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1])];
            let v = x.map(|c| c / sub);
            // The sub-cell's t-neighbourhood reaches into the neighbour voxels on the sides of
            // the strips it lies in; all of them must belong to the piece.
            let reach = |a: usize| -> &'static [i32] {
                if sub == 1 {
                    return &[0];
                }
                match x[a] % 3 {
                    0 => &[0, -1],
                    1 => &[0],
                    _ => &[0, 1],
                }
            };
            *slot = reach(0).iter().all(|&dx| {
                reach(1).iter().all(|&dy| {
                    reach(2).iter().all(|&dz| puzzle.piece_at([v[0] + dx, v[1] + dy, v[2] + dz]) == Some(piece))
                })
            });
        }
        FineGrid { dims, inside, planes }
    }

    fn at(&self, c: [i32; 3]) -> bool {
        if (0..3).any(|a| c[a] < 0 || c[a] >= self.dims[a]) {
            return false;
        }
        self.inside[(c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])) as usize]
    }

    /// The position of a point given in doubled grid coordinates.
    fn position(&self, doubled: [i32; 3]) -> Point {
        [0, 1, 2].map(|a| {
            let d = doubled[a];
            (self.planes[a][(d / 2) as usize] + self.planes[a][((d + 1) / 2) as usize]) / 2.0
        })
    }
}

/// A vertex: a position in doubled grid coordinates (grid points are even, the midpoints of
/// split edges odd along one axis) and which sheet it belongs to there: at a grid point, the
/// lowest face id `cell·3 + axis` of its fan (cells numbered 0..8 in the 2×2×2 block around the
/// point); at an edge midpoint, 24 or 25 for the two cells touching along that edge.
type VertexKey = ([i32; 3], u8);

/// Fans of boundary faces around each grid point, memoised.
///
/// Faces around a point are joined across every grid edge they share; where four faces share an
/// edge (two cells of the piece touching only along it), only the two faces of the same cell are
/// joined. Each fan then gets its own vertex, which makes every edge of the mesh 2-manifold.
struct Fans<'a> {
    grid: &'a FineGrid,
    memo: HashMap<[i32; 3], [u8; 24]>,
}

impl Fans<'_> {
    /// The key of the vertex at `p` for the face of piece cell `cell` perpendicular to `axis`.
    fn key(&mut self, p: [i32; 3], cell: [i32; 3], axis: usize) -> VertexKey {
        let grid = self.grid;
        let fan = self.memo.entry(p).or_insert_with(|| {
            let inside: [bool; 8] = std::array::from_fn(|b| {
                grid.at([p[0] - 1 + (b & 1) as i32, p[1] - 1 + (b >> 1 & 1) as i32, p[2] - 1 + (b >> 2) as i32])
            });
            // Face (b, a): the side of cell b on the plane through p across axis a.
            let exists = |b: usize, a: usize| inside[b] && !inside[b ^ (1 << a)];
            let mut id: [u8; 24] = std::array::from_fn(|f| f as u8);
            fn root(id: &mut [u8; 24], f: usize) -> usize {
                let mut r = f;
                while id[r] as usize != r {
                    r = id[r] as usize;
                }
                id[f] = r as u8;
                r
            }
            let join = |id: &mut [u8; 24], f: usize, g: usize| {
                let (rf, rg) = (root(id, f), root(id, g));
                let (lo, hi) = (rf.min(rg), rf.max(rg));
                id[hi] = lo as u8;
            };
            for a in 0..3 {
                for side in 0..2 {
                    let faces: Vec<usize> = (0..8)
                        .filter(|b| (b >> a) & 1 == side)
                        .flat_map(|b| (0..3).filter(move |&u| u != a).map(move |u| (b, u)))
                        .filter(|&(b, u)| exists(b, u))
                        .map(|(b, u)| b * 3 + u)
                        .collect();
                    match faces.len() {
                        2 => join(&mut id, faces[0], faces[1]),
                        4 => {
                            for (i, &f) in faces.iter().enumerate() {
                                for &g in &faces[i + 1..] {
                                    if f / 3 == g / 3 {
                                        join(&mut id, f, g);
                                    }
                                }
                            }
                        }
                        _ => {}
                    }
                }
            }
            std::array::from_fn(|f| root(&mut id, f) as u8)
        });
        let b = (cell[0] - p[0] + 1) | (cell[1] - p[1] + 1) << 1 | (cell[2] - p[2] + 1) << 2;
        (p.map(|c| 2 * c), fan[b as usize * 3 + axis])
    }
}

/// Where the piece touches itself only along the unit grid edge `q`–`r` (two diagonal cells of
/// the four around it), the key of the edge's midpoint for the sheet of `cell`: the two sheets
/// get separate midpoints, so neither edge half is shared by four triangles.
fn split_midpoint(grid: &FineGrid, q: [i32; 3], r: [i32; 3], cell: [i32; 3]) -> Option<VertexKey> {
    let e = (0..3).find(|&a| q[a] != r[a])?;
    let (f, g) = Axis::ALL[e].others();
    let (f, g) = (f.index(), g.index());
    let around: Vec<[i32; 3]> = [(-1, -1), (0, -1), (-1, 0), (0, 0)]
        .iter()
        .map(|&(df, dg)| {
            let mut c = q;
            c[e] = q[e].min(r[e]);
            c[f] += df;
            c[g] += dg;
            c
        })
        .collect();
    let inside: Vec<bool> = around.iter().map(|&c| grid.at(c)).collect();
    let diagonal =
        (inside[0] && inside[3] && !inside[1] && !inside[2]) || (inside[1] && inside[2] && !inside[0] && !inside[3]);
    if !diagonal {
        return None;
    }
    let first = around.iter().zip(&inside).find(|(_, i)| **i).map(|(c, _)| *c)?;
    Some(([0, 1, 2].map(|a| q[a] + r[a]), if cell == first { 24 } else { 25 }))
}

/// A maximal rectangle of coplanar boundary faces.
struct Rect {
    direction: Direction,
    /// Grid plane index along the direction's axis.
    plane: i32,
    /// Lower corner and size in the two other axes (ascending axis order).
    u0: i32,
    v0: i32,
    w: i32,
    h: i32,
}

impl Rect {
    fn axes(&self) -> (usize, usize, usize) {
        let a = self.direction.axis();
        let (u, v) = a.others();
        (a.index(), u.index(), v.index())
    }

    fn point(&self, pu: i32, pv: i32) -> [i32; 3] {
        let (a, u, v) = self.axes();
        let mut p = [0; 3];
        p[a] = self.plane;
        p[u] = pu;
        p[v] = pv;
        p
    }

    /// The piece cell of this rectangle that touches its boundary point (pu, pv).
    fn cell_at(&self, pu: i32, pv: i32) -> [i32; 3] {
        let cu = if pu == self.u0 { pu } else { pu - 1 };
        let cv = if pv == self.v0 { pv } else { pv - 1 };
        let mut c = self.point(cu, cv);
        let (a, _, _) = self.axes();
        if self.direction.sign() > 0 {
            c[a] -= 1;
        }
        c
    }

    /// The piece cell of this rectangle whose face runs along the boundary unit edge from
    /// (pu, pv) to (nu, nv).
    fn face_cell_along(&self, pu: i32, pv: i32, nu: i32, nv: i32) -> [i32; 3] {
        let cu = if pu == nu { if pu == self.u0 { pu } else { pu - 1 } } else { pu.min(nu) };
        let cv = if pv == nv { if pv == self.v0 { pv } else { pv - 1 } } else { pv.min(nv) };
        let mut c = self.point(cu, cv);
        let (a, _, _) = self.axes();
        if self.direction.sign() > 0 {
            c[a] -= 1;
        }
        c
    }

    /// The boundary points counter-clockwise seen from outside.
    fn boundary(&self) -> Vec<(i32, i32)> {
        let (u1, v1) = (self.u0 + self.w, self.v0 + self.h);
        let mut pts = Vec::with_capacity(2 * (self.w + self.h) as usize);
        pts.extend((self.u0..u1).map(|u| (u, self.v0)));
        pts.extend((self.v0..v1).map(|v| (u1, v)));
        pts.extend((self.u0 + 1..=u1).rev().map(|u| (u, v1)));
        pts.extend((self.v0 + 1..=v1).rev().map(|v| (self.u0, v)));
        // (u, v, axis) is right-handed for x and z, left-handed for y.
        let flip = (self.direction.axis() == Axis::Y) != (self.direction.sign() < 0);
        if flip {
            pts.reverse();
        }
        pts
    }
}

/// The fabrication gap used unless asked otherwise: every face not touching the same piece moves
/// inward by this fraction of the voxel size (the paper's user study printed with it).
pub const DEFAULT_TOLERANCE: f64 = 0.02;

/// The closed, 2-manifold mesh of piece `piece` (0-based) of `puzzle`, shrunk by `tolerance`
/// (a fraction of the voxel size, `0 ≤ tolerance < 0.5`), in the frame of the authors' files
/// (grid centred at the origin, x fastest, no axis flip).
///
/// # Errors
/// [`MeshError::BadTolerance`] for a gap outside `0 ≤ tolerance < 0.5` (it was once clamped
/// silently).
pub fn piece_mesh(puzzle: &Puzzle, piece: usize, tolerance: f64) -> Result<TriMesh, MeshError> {
    if !(0.0..0.5).contains(&tolerance) {
        return Err(MeshError::BadTolerance(tolerance));
    }
    let grid = FineGrid::new(puzzle, piece, tolerance);
    let rects = merged_faces(&grid);
    let mut fans = Fans { grid: &grid, memo: HashMap::new() };
    let mut corners: HashSet<VertexKey> = HashSet::new();
    for r in &rects {
        for (pu, pv) in [(r.u0, r.v0), (r.u0 + r.w, r.v0), (r.u0 + r.w, r.v0 + r.h), (r.u0, r.v0 + r.h)] {
            let key = fans.key(r.point(pu, pv), r.cell_at(pu, pv), r.direction.axis().index());
            corners.insert(key);
        }
    }
    let mut index: HashMap<VertexKey, u32> = HashMap::new();
    let mut positions: Vec<Point> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    for r in &rects {
        let is_corner = |(pu, pv): (i32, i32)| (pu == r.u0 || pu == r.u0 + r.w) && (pv == r.v0 || pv == r.v0 + r.h);
        let mut polygon: Vec<u32> = Vec::new();
        let mut vertex = |key: VertexKey, polygon: &mut Vec<u32>| {
            let next = positions.len() as u32;
            let id = *index.entry(key).or_insert_with(|| {
                positions.push(grid.position(key.0));
                next
            });
            polygon.push(id);
        };
        let boundary = r.boundary();
        for (k, &(pu, pv)) in boundary.iter().enumerate() {
            let cell = r.cell_at(pu, pv);
            let key = fans.key(r.point(pu, pv), cell, r.direction.axis().index());
            if is_corner((pu, pv)) || corners.contains(&key) {
                vertex(key, &mut polygon);
            }
            let (nu, nv) = boundary[(k + 1) % boundary.len()];
            // The face of this rectangle along the unit edge to the next boundary point.
            let face_cell = r.face_cell_along(pu, pv, nu, nv);
            if let Some(mid) = split_midpoint(&grid, r.point(pu, pv), r.point(nu, nv), face_cell) {
                vertex(mid, &mut polygon);
            }
        }
        if polygon.len() == 4 {
            triangles.push([polygon[0], polygon[1], polygon[2]]);
            triangles.push([polygon[0], polygon[2], polygon[3]]);
        } else {
            let centre = {
                let lo = grid.position(r.point(r.u0, r.v0).map(|c| 2 * c));
                let hi = grid.position(r.point(r.u0 + r.w, r.v0 + r.h).map(|c| 2 * c));
                [0, 1, 2].map(|a| (lo[a] + hi[a]) / 2.0)
            };
            let c = positions.len() as u32;
            positions.push(centre);
            for k in 0..polygon.len() {
                triangles.push([c, polygon[k], polygon[(k + 1) % polygon.len()]]);
            }
        }
    }
    Ok(TriMesh { positions, triangles })
}

/// The boundary faces of the grid's cells, merged per plane into maximal rectangles (greedy).
fn merged_faces(grid: &FineGrid) -> Vec<Rect> {
    let mut rects = Vec::new();
    for direction in Direction::ALL {
        let a = direction.axis().index();
        let (u, v) = direction.axis().others();
        let (u, v) = (u.index(), v.index());
        let (nu, nv) = (grid.dims[u], grid.dims[v]);
        let unit = direction.unit();
        for layer in 0..grid.dims[a] {
            let mut present = vec![false; (nu * nv) as usize];
            let mut any = false;
            for cv in 0..nv {
                for cu in 0..nu {
                    let mut c = [0; 3];
                    c[a] = layer;
                    c[u] = cu;
                    c[v] = cv;
                    let n = [c[0] + unit[0], c[1] + unit[1], c[2] + unit[2]];
                    if grid.at(c) && !grid.at(n) {
                        present[(cu + cv * nu) as usize] = true;
                        any = true;
                    }
                }
            }
            if !any {
                continue;
            }
            let plane = if direction.sign() > 0 { layer + 1 } else { layer };
            for cv in 0..nv {
                for cu in 0..nu {
                    if !present[(cu + cv * nu) as usize] {
                        continue;
                    }
                    let mut w = 1;
                    while cu + w < nu && present[(cu + w + cv * nu) as usize] {
                        w += 1;
                    }
                    let mut h = 1;
                    while cv + h < nv && (cu..cu + w).all(|x| present[(x + (cv + h) * nu) as usize]) {
                        h += 1;
                    }
                    for y in cv..cv + h {
                        for x in cu..cu + w {
                            present[(x + y * nu) as usize] = false;
                        }
                    }
                    rects.push(Rect { direction, plane, u0: cu, v0: cv, w, h });
                }
            }
        }
    }
    rects
}
