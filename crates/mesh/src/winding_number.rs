//! The generalised winding number of a triangle mesh at a point, summed exactly.
//!
//! w(q) = Σ_t Ω_t(q) / 4π, with the solid angle Ω_t of each triangle from the formula of
//! Van Oosterom & Strackee (1983). It is 1 inside and 0 outside a closed outward-oriented
//! mesh, and degrades gracefully (fractional values near holes) for open or self-intersecting
//! ones, which is why the occupancy test uses it.
//!
//! # Reference
//! Jacobson, Kavan, Sorkine-Hornung 2013, "Robust Inside-Outside Segmentation using Generalized
//! Winding Numbers".

use crate::tri_mesh::{Point, TriMesh};

/// Signed solid angle of the triangle (a, b, c) seen from `q`, in steradians.
pub(crate) fn solid_angle(q: Point, a: Point, b: Point, c: Point) -> f64 {
    let d = |p: Point| [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    let (a, b, c) = (d(a), d(b), d(c));
    let len = |v: Point| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let dot = |u: Point, v: Point| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (la, lb, lc) = (len(a), len(b), len(c));
    let det =
        a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    let den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    2.0 * det.atan2(den)
}

/// The exact generalised winding number of `mesh` at `q` (O(#F)).
pub fn winding_number(mesh: &TriMesh, q: Point) -> f64 {
    let total: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            solid_angle(q, a, b, c)
        })
        .sum();
    total / (4.0 * std::f64::consts::PI)
}
