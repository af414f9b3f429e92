//! Fast generalised winding numbers: a bounding volume hierarchy over the triangles, where a
//! node far enough from the query point is replaced by a second-order expansion and near nodes
//! are summed exactly.
//!
//! The solid angle of a surface element is n·f(p) dA with f(p) = (p − q)/|p − q|³. Each node
//! keeps the area-weighted centroid p̃ of its triangles, their summed area vector
//! N = Σ a_t n_t, the moment M = Σ a_t n_t ⊗ (c_t − p̃) (c_t the triangle centroids) and the
//! radius r of a ball around p̃ holding them. When |q − p̃| > β·r the node contributes
//! N·f(p̃) + Σ_ij M_ij ∂_j f_i(p̃), over 4π, with ∂f = I/|r|³ − 3 r rᵀ/|r|⁵; otherwise its
//! children are visited, and the triangles of a leaf are summed exactly
//! ([`crate::winding_number`]).
//! Built once in O(#F log #F), evaluated many times in about O(log #F) per point.
//!
//! Written here because no crate implements it (see docs/notes/dependencies.md); the tests compare it with
//! the exact sum on random points.
//!
//! # Reference
//! Barill, Dickson, Schmidt, Levin, Jacobson 2018, "Fast Winding Numbers for Soups and Clouds",
//! §3 (their expansion to second order; the third-order term is left out).

use crate::tri_mesh::{Point, TriMesh};
use crate::vector::{cross, norm, sub};
use crate::winding_number::solid_angle;

const LEAF_SIZE: usize = 8;

/// Subtrees over more triangles than this are built on two threads.
const PARALLEL_BUILD: usize = 4096;

/// Triangles with an edge longer than the mesh's bounding diagonal over this are split (for the
/// hierarchy only) before it is built. A long thin triangle, as CAD exports make by the
/// thousand, has a bounding ball far larger than its area, so no node holding it is ever far
/// enough for the expansion and every query sums it exactly: a 4,000-triangle cylinder cost
/// as much as the brute-force sum. The winding number is additive over any subdivision of the
/// surface, so splitting changes nothing but the speed.
const SPLIT_FRACTION: f64 = 32.0;

/// Pushes `t` onto `out`, halved at the middle of its longest edge until no edge exceeds
/// `longest` (a triangle already that small, or a degenerate bound, is pushed as it is).
fn split_long(t: [Point; 3], longest: f64, out: &mut Vec<[Point; 3]>) {
    let longest_edge = |[a, b, c]: [Point; 3]| norm(sub(b, a)).max(norm(sub(c, b))).max(norm(sub(a, c)));
    if !(longest > 0.0 && longest_edge(t) > longest) {
        // Most triangles: nothing to split, and no work list to allocate.
        out.push(t);
        return;
    }
    let mut pending = vec![t];
    while let Some([a, b, c]) = pending.pop() {
        let edges = [norm(sub(b, a)), norm(sub(c, b)), norm(sub(a, c))];
        let (k, len) = edges.iter().copied().enumerate().fold((0, 0.0), |m, e| if e.1 > m.1 { e } else { m });
        if !(len > longest && longest > 0.0) {
            out.push([a, b, c]);
            continue;
        }
        let corners = [a, b, c];
        let (p, q, r) = (corners[k], corners[(k + 1) % 3], corners[(k + 2) % 3]);
        let m = [0, 1, 2].map(|i| (p[i] + q[i]) / 2.0);
        pending.push([p, m, r]);
        pending.push([m, q, r]);
    }
}

struct Node {
    centroid: Point,
    area_vector: Point,
    /// Σ a_t n_t ⊗ (c_t − p̃), row-major.
    moment: [f64; 9],
    radius: f64,
    /// Children, or the range of `order` holding this leaf's triangles.
    kind: NodeKind,
}

enum NodeKind {
    Inner(u32, u32),
    Leaf(u32, u32),
}

/// A winding-number evaluator for one mesh.
pub struct FastWindingNumber {
    corners: Vec<[Point; 3]>,
    order: Vec<u32>,
    nodes: Vec<Node>,
    beta: f64,
}

impl FastWindingNumber {
    /// The accuracy used by Interlock: on the Moai mesh the largest difference to the exact
    /// sum over random points is 0.014 at β = 3 (0.039 at 2, 0.007 at 4; the second-order
    /// term halves the error of the dipole alone); at the centre of a 2,300-triangle sphere it
    /// is 0.035 (0.0016 at β = 6). Measured speed on Moai: 9.6 µs per point at β = 3 against
    /// 760 µs for the exact sum.
    pub const DEFAULT_BETA: f64 = 3.0;

    /// Builds the hierarchy of `mesh` with accuracy `beta` (far-field use when the distance
    /// exceeds β node radii: larger is more accurate and slower).
    pub fn new(mesh: &TriMesh, beta: f64) -> FastWindingNumber {
        let (lo, hi) = mesh.bounds();
        let longest = norm(sub(hi, lo)) / SPLIT_FRACTION;
        let mut corners: Vec<[Point; 3]> = Vec::with_capacity(mesh.triangles.len());
        for t in &mesh.triangles {
            split_long(t.map(|i| mesh.positions[i as usize]), longest, &mut corners);
        }
        let mut fwn =
            FastWindingNumber { order: (0..corners.len() as u32).collect(), corners, nodes: Vec::new(), beta };
        fwn.nodes = build(&fwn.corners, &mut fwn.order, 0);
        fwn
    }

    /// The winding number at `q`.
    pub fn evaluate(&self, q: Point) -> f64 {
        self.evaluate_counted(q).0
    }

    /// The winding number at `q`, and how many triangles were summed exactly for it (the cost
    /// of the query: the rest of the surface went through the expansion).
    pub fn evaluate_counted(&self, q: Point) -> (f64, usize) {
        let mut exact = 0;
        let mut total = 0.0;
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i as usize];
            let d = sub(node.centroid, q);
            let dist = norm(d);
            if dist > self.beta * node.radius {
                let n = node.area_vector;
                let d3 = dist * dist * dist;
                let m = &node.moment;
                let trace = m[0] + m[4] + m[8];
                let mut rmr = 0.0;
                for i in 0..3 {
                    for j in 0..3 {
                        rmr += d[i] * m[i * 3 + j] * d[j];
                    }
                }
                total += (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / d3 + trace / d3 - 3.0 * rmr / (d3 * dist * dist);
                continue;
            }
            match node.kind {
                NodeKind::Inner(l, r) => {
                    stack.push(l);
                    stack.push(r);
                }
                NodeKind::Leaf(lo, hi) => {
                    exact += (hi - lo) as usize;
                    for &t in &self.order[lo as usize..hi as usize] {
                        let [a, b, c] = self.corners[t as usize];
                        // The exact term is Ω/4π; the dipole term above is already divided by
                        // |d|³ only, so both are accumulated in units of 4π.
                        total += solid_angle(q, a, b, c);
                    }
                }
            }
        }
        (total / (4.0 * std::f64::consts::PI), exact)
    }
}

/// The subtree over the triangles `order` (which start at `base` in the whole order), root
/// first, children as indices into the returned nodes.
fn build(corners: &[[Point; 3]], order: &mut [u32], base: usize) -> Vec<Node> {
    let mut area_vector = [0.0; 3];
    let mut weighted = [0.0; 3];
    let mut area = 0.0;
    let mut lo_c = [f64::INFINITY; 3];
    let mut hi_c = [f64::NEG_INFINITY; 3];
    for &t in &*order {
        let [a, b, c] = corners[t as usize];
        let n = cross(sub(b, a), sub(c, a));
        let ar = 0.5 * norm(n);
        for k in 0..3 {
            area_vector[k] += 0.5 * n[k];
            let centre = (a[k] + b[k] + c[k]) / 3.0;
            weighted[k] += ar * centre;
            lo_c[k] = lo_c[k].min(centre);
            hi_c[k] = hi_c[k].max(centre);
        }
        area += ar;
    }
    let centroid = if area > 0.0 { weighted.map(|w| w / area) } else { [0, 1, 2].map(|k| (lo_c[k] + hi_c[k]) / 2.0) };
    let mut moment = [0.0; 9];
    for &t in &*order {
        let [a, b, c] = corners[t as usize];
        let n = cross(sub(b, a), sub(c, a));
        for i in 0..3 {
            for j in 0..3 {
                let centre = (a[j] + b[j] + c[j]) / 3.0;
                moment[i * 3 + j] += 0.5 * n[i] * (centre - centroid[j]);
            }
        }
    }
    let radius = order.iter().flat_map(|&t| corners[t as usize]).map(|p| norm(sub(p, centroid))).fold(0.0, f64::max);
    let (lo, hi) = (base, base + order.len());
    let mut nodes = vec![Node { centroid, area_vector, moment, radius, kind: NodeKind::Leaf(lo as u32, hi as u32) }];
    if hi - lo > LEAF_SIZE {
        // Median split along the longest axis of the triangle centres.
        let axis = (0..3).max_by(|&i, &j| (hi_c[i] - lo_c[i]).total_cmp(&(hi_c[j] - lo_c[j]))).unwrap_or(0);
        let corners = &corners;
        let key = |t: &u32| {
            let [a, b, c] = corners[*t as usize];
            a[axis] + b[axis] + c[axis]
        };
        let mid = (lo + hi) / 2;
        order.select_nth_unstable_by(mid - lo, |x, y| key(x).total_cmp(&key(y)));
        let (left_order, right_order) = order.split_at_mut(mid - lo);
        // The two halves are independent: built in parallel when large, then laid out in
        // the same pre-order (root, left subtree, right subtree) as a sequential build.
        let (left, right) = if hi - lo > PARALLEL_BUILD {
            rayon::join(|| build(corners, left_order, lo), || build(corners, right_order, mid))
        } else {
            (build(corners, left_order, lo), build(corners, right_order, mid))
        };
        let (l, r) = (1u32, 1 + left.len() as u32);
        nodes[0].kind = NodeKind::Inner(l, r);
        for (shift, subtree) in [(l, left), (r, right)] {
            nodes.extend(subtree.into_iter().map(|mut n| {
                if let NodeKind::Inner(a, b) = n.kind {
                    n.kind = NodeKind::Inner(a + shift, b + shift);
                }
                n
            }));
        }
    }
    nodes
}
