//! BurrTools' three rules for rotated copies of an assembly (its solver settings "Keep Rotated
//! Solutions" and "Expnsv Rot Check", beside "Keep Mirror Solutions"), reproduced from what its
//! assembler does (`assembler_0/1::prepare`, `assembly_c::smallerRotationExists`; docs/notes/solver.md
//! §7):
//!
//! * by default an assembly is dropped when an image of it under a symmetry of the result is
//!   smaller, so one assembly per orbit under the result's rotations remains (our canonical
//!   form, [`crate::placements::Symmetry::canonical`]);
//! * "keep rotated solutions" skips that check (the mirror check with it), so what remains is
//!   what its *symmetry breaker* leaves: the piece (of one copy, when no shape has a range of
//!   copies) that shares the fewest symmetries with the result is placed in one orientation of
//!   each orbit of its orientations under the result's rotations, in every position;
//! * the "expensive rotation check" drops an assembly when any rotation of it (any mirror image
//!   too, where mirror images merge), moved anywhere it fits in the result, is smaller: copies
//!   that differ by a turn outside the result's symmetry or a shift within its variable cells
//!   are one. BurrTools makes neither check when the result has no symmetry at all.

use crate::placements::{Image, Symmetry, Voxel, image, isometry, normalised};
use crate::{AssemblyProblem, Cell};

/// How rotated copies of one assembly are counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RotationRule {
    /// One assembly per orbit under the target's rotations (BurrTools' default).
    #[default]
    Merged,
    /// Rotated copies are not merged (BurrTools' "keep rotated solutions"; mirror images are
    /// then kept too, as there): every cover BurrTools' symmetry breaker leaves is an assembly
    /// (that breaker, whatever [`crate::AssembleOptions::break_symmetry`] says, since the count
    /// depends on it).
    Kept,
    /// Copies that differ by any rotation, or a shift within the target's optional cells, are
    /// one (BurrTools' "expensive rotation check"), where the target has any symmetry.
    Complete,
}

impl std::str::FromStr for RotationRule {
    type Err = String;

    /// A rule by its [`RotationRule::name`].
    fn from_str(name: &str) -> Result<RotationRule, String> {
        [RotationRule::Merged, RotationRule::Kept, RotationRule::Complete]
            .into_iter()
            .find(|r| r.name() == name)
            .ok_or_else(|| format!("rotations {name:?}: give \"merged\", \"kept\" or \"complete\""))
    }
}

impl RotationRule {
    /// The name the JSON gives the rule.
    pub fn name(self) -> &'static str {
        match self {
            RotationRule::Merged => "merged",
            RotationRule::Kept => "kept",
            RotationRule::Complete => "complete",
        }
    }
}

/// The 48 isometries of the cube grid as (rotation, mirrored first).
fn isometries() -> impl Iterator<Item = (usize, bool)> {
    (0..24).flat_map(|t| [(t, false), (t, true)])
}

/// The matrix of an isometry: the images of the unit vectors (its columns).
fn matrix(t: usize, flip: bool) -> [Cell; 3] {
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]].map(|e| isometry(e, t, flip, [0; 3]))
}

/// `a` after `b`, as matrices.
fn compose(a: &[Cell; 3], b: &[Cell; 3]) -> [Cell; 3] {
    let apply = |m: &[Cell; 3], v: Cell| [0, 1, 2].map(|r| (0..3).map(|k| m[k][r] * v[k]).sum::<i32>());
    [0, 1, 2].map(|k| apply(a, b[k]))
}

/// The isometries (as matrices) that map `voxels` onto themselves up to a shift.
fn self_symmetries(voxels: &[Voxel]) -> Vec<[Cell; 3]> {
    let own = normalised(voxels.to_vec());
    isometries().filter(|&(t, f)| normalised(image(voxels, t, f, [0; 3])) == own).map(|(t, f)| matrix(t, f)).collect()
}

/// BurrTools' symmetry breaker: the piece whose self-symmetries share the fewest with the
/// result's in any orientation of it (the conjugates of the result's group, BurrTools'
/// "unified" symmetries), the first on ties, among the shapes of one copy; none when some
/// shape has a range of copies, every shape has several, or the result has no symmetry.
pub(crate) fn burrtools_breaker(problem: &AssemblyProblem, classes: &[u8], target: &Symmetry) -> Option<usize> {
    let group: Vec<[Cell; 3]> = target
        .rotations()
        .iter()
        .map(|&(t, _)| matrix(t, false))
        .chain(target.reflections().iter().map(|&(t, _)| matrix(t, true)))
        .collect();
    if group.len() <= 1 || problem.skippable.iter().any(|&s| s) {
        return None;
    }
    let rotations: Vec<[Cell; 3]> = (0..24).map(|t| matrix(t, false)).collect();
    let inverse = |m: &[Cell; 3]| -> [Cell; 3] {
        let mut inv = [[0; 3]; 3];
        for (k, col) in m.iter().enumerate() {
            for (r, &v) in col.iter().enumerate() {
                inv[r][k] = v;
            }
        }
        inv
    };
    let mut unified: Vec<[Cell; 3]> =
        rotations.iter().flat_map(|g| group.iter().map(move |s| compose(g, &compose(s, &inverse(g))))).collect();
    unified.sort_unstable();
    unified.dedup();
    let copies = |c: u8| classes.iter().filter(|&&k| k == c).count();
    (0..problem.pieces.len()).filter(|&p| copies(classes[p]) == 1).min_by_key(|&p| {
        let shared = self_symmetries(&crate::placements::voxels(problem, p))
            .iter()
            .filter(|m| unified.binary_search(m).is_ok())
            .count();
        (shared, p)
    })
}

/// `orientations` of the breaker, one of each orbit under the target's rotations (the first):
/// what BurrTools places of it.
pub(crate) fn one_per_orbit(orientations: Vec<Vec<Voxel>>, target: &Symmetry) -> Vec<Vec<Voxel>> {
    let mut taken = rustc_hash::FxHashSet::default();
    orientations
        .into_iter()
        .filter(|o| {
            if taken.contains(o) {
                return false;
            }
            for &(t, _) in target.rotations() {
                taken.insert(normalised(image(o, t, false, [0; 3])));
            }
            true
        })
        .collect()
}

/// The smallest image of an assembly's `pieces` under every rotation of the grid (and, with
/// `mirrored` classes, every mirror image where each piece's mirror image is a piece), moved to
/// the origin: equal for copies that differ by any rotation or shift.
pub(crate) fn free_canonical(pieces: &Image, mirrored: Option<&[u8]>, stop: &dyn Fn() -> bool) -> Option<Image> {
    let mirrors = mirrored.filter(|m| pieces.iter().all(|(k, _)| m[*k as usize] != 0));
    let mut stopped = false;
    let smallest = isometries()
        .filter(|&(_, flip)| !flip || mirrors.is_some())
        .take_while(|_| {
            stopped = stopped || stop();
            !stopped
        })
        .map(|(t, flip)| {
            let relabel = |k: u8| mirrors.filter(|_| flip).map_or(k, |m| m[k as usize]);
            let moved: Image = pieces.iter().map(|(k, v)| (relabel(*k), image(v, t, flip, [0; 3]))).collect();
            let lo =
                [0, 1, 2].map(|a| moved.iter().flat_map(|(_, v)| v.iter().map(move |c| c.0[a])).min().unwrap_or(0));
            // `image` sorts each piece's cells, and a shift keeps their order.
            let mut whole: Image = moved
                .into_iter()
                .map(|(k, v)| {
                    (k, v.into_iter().map(|(c, col)| ([c[0] - lo[0], c[1] - lo[1], c[2] - lo[2]], col)).collect())
                })
                .collect();
            whole.sort_unstable();
            whole
        })
        .min()
        .unwrap_or_default();
    (!stopped).then_some(smallest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plain(cells: &[Cell]) -> Vec<Voxel> {
        cells.iter().map(|&c| (c, 0)).collect()
    }

    #[test]
    fn matrices_compose_as_the_isometries_do() {
        let c = [1, 2, 3];
        for (a, fa) in isometries() {
            for (b, fb) in isometries().step_by(5) {
                let twice = isometry(isometry(c, b, fb, [0; 3]), a, fa, [0; 3]);
                let m = compose(&matrix(a, fa), &matrix(b, fb));
                let by_matrix = [0, 1, 2].map(|r| (0..3).map(|k| m[k][r] * c[k]).sum::<i32>());
                assert_eq!(twice, by_matrix);
            }
        }
    }

    #[test]
    fn self_symmetries_of_classic_shapes() {
        assert_eq!(self_symmetries(&plain(&[[0, 0, 0]])).len(), 48);
        assert_eq!(self_symmetries(&plain(&[[0, 0, 0], [1, 0, 0]])).len(), 16);
        // The L tetromino: only the mirror in its own plane.
        assert_eq!(self_symmetries(&plain(&[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])).len(), 2);
        // The tripod: the six symmetries of a corner.
        assert_eq!(self_symmetries(&plain(&[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])).len(), 6);
    }

    #[test]
    fn copies_that_differ_by_a_turn_or_a_shift_are_one_freely() {
        let a: Image = vec![(1, plain(&[[0, 0, 0], [1, 0, 0]])), (2, plain(&[[2, 0, 0]]))];
        let b: Image = vec![(1, plain(&[[5, 3, 1], [5, 3, 2]])), (2, plain(&[[5, 3, 0]]))];
        let free = |i: &Image| free_canonical(i, None, &|| false).expect("not stopped");
        assert_eq!(free(&a), free(&b));
        let c: Image = vec![(1, plain(&[[0, 0, 0], [1, 0, 0]])), (2, plain(&[[0, 1, 0]]))];
        assert_ne!(free(&a), free(&c));
    }
}
