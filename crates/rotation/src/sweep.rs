//! Whether a group's printed parts can turn a quarter turn without meeting the others' parts:
//! a certified test on the continuum of angles, never a sampling (docs/notes/rotation.md §2).
//!
//! For an interval of angles `I` and a pair (moving part `A`, still part `B`), both convex:
//! * **free on `I`** when some direction `n` has `B` and the set `A` sweeps over `I` overlapping
//!   by at most [`EPS`] along `n`. The sweep's extent along `n` is exact: a vertex at radius `r`
//!   and angle `φ` about the line reaches `n_axis·p_axis + r|n⊥| max_{θ∈I} cos(φ + θ − ψ)`, and
//!   a convex part's sweep reaches no farther than its vertices' (so `A(θ)` for every `θ ∈ I`
//!   overlaps `B` by at most `EPS` along `n`, hence penetrates it by at most `EPS`);
//! * **blocked** when at the middle angle `θm` the parts overlap by more than `EPS` along every
//!   separating-axis candidate: their face normals and the cross products of their edge
//!   directions (the separating axis theorem: then the interiors meet, the penetration depth
//!   being that least overlap);
//! * otherwise `I` is halved. Once the farthest vertex of `A` moves at most `EPS` over `I` (the
//!   chord `2 R sin(|I|/4)` from `θm`), `I` is free: `A(θ) ⊂ A(θm) ⊕ ball(EPS)` and `A(θm)`
//!   penetrates `B` by at most `EPS`.
//!
//! So a turn reported blocked really collides (by more than `EPS`), and a turn reported free
//! penetrates nowhere by more than `2·EPS`: exact up to 2·10⁻⁹ voxels. A pair that still has
//! undecided intervals after [`MAX_STEPS`] halvings is reported undecided (never seen on the
//! published puzzles; the callers count it).

use crate::printed::{Part, cross, directions, dot};

/// The overlap the test tolerates, in voxels.
pub const EPS: f64 = 1e-9;

/// Interval tests one pair may take before it is undecided.
pub const MAX_STEPS: usize = 1 << 16;

/// The outcome for one turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// No printed part meets another at any angle (up to `2·EPS`).
    Free,
    /// Some part penetrates another by more than `EPS` at some angle.
    Blocked,
    /// [`MAX_STEPS`] did not settle a pair.
    Undecided,
}

/// The frame of one turn: the line's point and the axes across it, the sense.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// The axis (0, 1, 2).
    pub axis: usize,
    /// A point of the line.
    pub point: [f64; 3],
    /// +1 for +90°, −1 for −90° (right-hand rule about the axis).
    pub sense: f64,
}

impl Frame {
    /// The frame of `turn`.
    pub fn of(turn: &crate::Turn) -> Frame {
        Frame { axis: turn.axis.index(), point: turn.point(), sense: if turn.positive { 1.0 } else { -1.0 } }
    }

    fn uv(&self) -> (usize, usize) {
        ((self.axis + 1) % 3, (self.axis + 2) % 3)
    }

    /// `p` turned by `theta` (radians, signed by the sense already) about the line.
    pub fn turn(&self, p: [f64; 3], theta: f64) -> [f64; 3] {
        let (u, v) = self.uv();
        let (s, c) = theta.sin_cos();
        let (x, y) = (p[u] - self.point[u], p[v] - self.point[v]);
        let mut q = p;
        q[u] = self.point[u] + c * x - s * y;
        q[v] = self.point[v] + s * x + c * y;
        q
    }
}

/// A moving part seen from the line: its vertices' in-plane offsets and their largest radius.
struct Moving<'a> {
    part: &'a Part,
    offsets: Vec<[f64; 2]>,
    radius: f64,
}

/// Whether the parts `moving` can turn by a quarter turn in `frame` past every part of `still`.
pub fn sweep(frame: &Frame, moving: &[&Part], still: &[&Part]) -> Verdict {
    let (u, v) = frame.uv();
    let a = frame.axis;
    let movers: Vec<Moving> = moving
        .iter()
        .map(|p| {
            let offsets: Vec<[f64; 2]> =
                p.vertices.iter().map(|x| [x[u] - frame.point[u], x[v] - frame.point[v]]).collect();
            let radius = offsets.iter().map(|o| (o[0] * o[0] + o[1] * o[1]).sqrt()).fold(0.0, f64::max);
            Moving { part: p, offsets, radius }
        })
        .collect();
    // The pairs that can meet: overlapping along the axis by more than EPS (the turn keeps
    // every point's axial coordinate), and the still part within the moving part's radius.
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for (i, m) in movers.iter().enumerate() {
        for (j, s) in still.iter().enumerate() {
            let axial = m.part.hi[a].min(s.hi[a]) - m.part.lo[a].max(s.lo[a]);
            if axial <= EPS {
                continue;
            }
            let near = |k: usize| {
                let c = frame.point[k];
                if c < s.lo[k] {
                    s.lo[k] - c
                } else if c > s.hi[k] {
                    c - s.hi[k]
                } else {
                    0.0
                }
            };
            if near(u).hypot(near(v)) < m.radius - EPS {
                pairs.push((i, j));
            }
        }
    }
    let quarter = std::f64::consts::FRAC_PI_2;
    // First every pair at 45°: most blocked turns collide there.
    for &(i, j) in &pairs {
        if static_gap(frame, &movers[i], still[j], frame.sense * quarter / 2.0) < -EPS {
            return Verdict::Blocked;
        }
    }
    let mut undecided = false;
    for &(i, j) in &pairs {
        match pair(frame, &movers[i], still[j], 0.0, quarter) {
            Verdict::Free => {}
            Verdict::Blocked => return Verdict::Blocked,
            Verdict::Undecided => undecided = true,
        }
    }
    if undecided { Verdict::Undecided } else { Verdict::Free }
}

/// The interval test of one pair over `[lo, hi]` (unsigned angles; the sense is the frame's).
fn pair(frame: &Frame, m: &Moving, s: &Part, lo: f64, hi: f64) -> Verdict {
    let mut stack = vec![(lo, hi)];
    let mut steps = 0;
    while let Some((a, b)) = stack.pop() {
        steps += 1;
        if steps > MAX_STEPS {
            return Verdict::Undecided;
        }
        let mid = 0.5 * (a + b);
        if swept_separated(frame, m, s, a, b, mid) {
            continue;
        }
        if static_gap(frame, m, s, frame.sense * mid) < -EPS {
            return Verdict::Blocked;
        }
        if 2.0 * m.radius * ((b - a) / 4.0).sin() <= EPS {
            continue;
        }
        stack.push((mid, b));
        stack.push((a, mid));
    }
    Verdict::Free
}

/// The separating-axis candidates for `A` turned by `theta` and `B`: face normals of both,
/// cross products of their edge directions (normalised; near-zero crosses dropped).
fn candidates(frame: &Frame, a: &Part, b: &Part, theta: f64) -> Vec<[f64; 3]> {
    let unit = directions();
    let origin = frame.turn([0.0; 3], theta);
    let turned = |d: [f64; 3]| {
        let p = frame.turn(d, theta);
        [0, 1, 2].map(|k| p[k] - origin[k])
    };
    let bits = |mask: u16| (0..13).filter(move |k| mask & (1 << k) != 0);
    let mut out: Vec<[f64; 3]> = bits(a.normals).map(|k| turned(unit[k])).collect();
    out.extend(bits(b.normals).map(|k| unit[k]));
    let a_edges: Vec<[f64; 3]> = bits(a.edges).map(|k| turned(unit[k])).collect();
    for k in bits(b.edges) {
        for e in &a_edges {
            let c = cross(*e, unit[k]);
            let len = dot(c, c).sqrt();
            if len > 1e-9 {
                out.push(c.map(|x| x / len));
            }
        }
    }
    out
}

/// The largest gap along the candidates between `A` turned by `theta` (signed) and `B`:
/// positive when they are apart, minus the penetration depth when they overlap.
fn static_gap(frame: &Frame, m: &Moving, b: &Part, theta: f64) -> f64 {
    let turned: Vec<[f64; 3]> = m.part.vertices.iter().map(|&p| frame.turn(p, theta)).collect();
    let mut best = f64::NEG_INFINITY;
    for n in candidates(frame, m.part, b, theta) {
        let (a_lo, a_hi) = extent(&turned, n);
        let (b_lo, b_hi) = extent(&b.vertices, n);
        best = best.max((b_lo - a_hi).max(a_lo - b_hi));
    }
    best
}

/// Whether some candidate direction (taken at `mid`) separates `B` from all that `A` sweeps
/// over `[a, b]` (to within EPS of overlap), with the sweep's extent computed exactly.
fn swept_separated(frame: &Frame, m: &Moving, s: &Part, a: f64, b: f64, mid: f64) -> bool {
    let (u, v) = frame.uv();
    let ax = frame.axis;
    // Each vertex's in-plane offset at both ends of the interval.
    let rot = |o: [f64; 2], t: f64| {
        let (sn, c) = (frame.sense * t).sin_cos();
        [c * o[0] - sn * o[1], sn * o[0] + c * o[1]]
    };
    let ends: Vec<([f64; 2], [f64; 2])> = m.offsets.iter().map(|&o| (rot(o, a), rot(o, b))).collect();
    let cross2 = |p: [f64; 2], q: [f64; 2]| p[0] * q[1] - p[1] * q[0];
    for n in candidates(frame, m.part, s, frame.sense * mid) {
        let w = [n[u], n[v]];
        let wlen = w[0].hypot(w[1]);
        // Largest and smallest n·x over the sweep.
        let mut hi = f64::NEG_INFINITY;
        let mut lo = f64::INFINITY;
        for (k, p) in m.part.vertices.iter().enumerate() {
            let base = n[ax] * p[ax] + n[u] * frame.point[u] + n[v] * frame.point[v];
            let (e0, e1) = ends[k];
            let (d0, d1) = (w[0] * e0[0] + w[1] * e0[1], w[0] * e1[0] + w[1] * e1[1]);
            let r = m.offsets[k][0].hypot(m.offsets[k][1]);
            // The arc from e0 to e1 (a quarter turn at most, in the frame's sense) passes the
            // direction ±w when w lies between its ends.
            let (f0, f1) = if frame.sense > 0.0 { (e0, e1) } else { (e1, e0) };
            let between = |t: [f64; 2]| cross2(f0, t) >= 0.0 && cross2(t, f1) >= 0.0;
            let top = if wlen > 0.0 && between(w) { r * wlen } else { d0.max(d1) };
            let bottom = if wlen > 0.0 && between([-w[0], -w[1]]) { -r * wlen } else { d0.min(d1) };
            hi = hi.max(base + top);
            lo = lo.min(base + bottom);
        }
        let (b_lo, b_hi) = extent(&s.vertices, n);
        if b_lo - hi >= -EPS || lo - b_hi >= -EPS {
            return true;
        }
    }
    false
}

fn extent(points: &[[f64; 3]], n: [f64; 3]) -> (f64, f64) {
    points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &p| {
        let x = dot(p, n);
        (lo.min(x), hi.max(x))
    })
}
