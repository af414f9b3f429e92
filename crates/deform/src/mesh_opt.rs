//! MeshOpt of Algorithm 1: minimise E_shape + λ·Σ_i a_i d_S(v_i)² over the vertex positions
//! with L-BFGS (argmin, Moré–Thuente line search), rotations fixed, analytic gradients:
//! ∂E_shape/∂v_i = 2 Σ_j w_ij [2(v_i − v_j) − (R_i + R_j)(v0_i − v0_j)] and
//! ∂E_voxel/∂v_i = 2 a_i d_S ∇d_S.

use argmin::core::{CostFunction, Error, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use crate::arap::{ArapSolver, Rotation};
use crate::shell::Shell;

struct Problem<'a> {
    arap: &'a ArapSolver,
    shell: &'a Shell,
    rotations: &'a [Rotation],
    /// Vertices held at a point of the shell instead of the nearest one (λ a_i |v_i − t_i|²).
    anchors: &'a [Option<[f64; 3]>],
    /// The voxel terms of the last parameter asked for: the line search asks for the cost and
    /// the gradient at the same point, and the shell distances are most of the work.
    cache: Mutex<Option<(Vec<f64>, VoxelTerms)>>,
}

/// Each vertex's voxel term and its gradient.
type VoxelTerms = Arc<Vec<(f64, [f64; 3])>>;

impl Problem<'_> {
    /// The voxel term of vertex i and its gradient: the squared distance to the shell, or to
    /// its anchor when it has one.
    fn voxel_term(&self, i: usize, p: [f64; 3]) -> (f64, [f64; 3]) {
        let a = self.arap.weights.areas[i];
        if let Some(Some(t)) = self.anchors.get(i) {
            let d = [0, 1, 2].map(|k| p[k] - t[k]);
            return (a * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), d.map(|x| 2.0 * a * x));
        }
        let (d, grad) = self.shell.distance(p);
        (a * d * d, grad.map(|x| 2.0 * a * d * x))
    }
}

impl Problem<'_> {
    /// Every vertex's voxel term and gradient at `x` (positions `v`).
    fn voxel_terms(&self, x: &[f64], v: &[[f64; 3]]) -> VoxelTerms {
        let mut cache = self.cache.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, terms)) = cache.as_ref().filter(|(cx, _)| cx.as_slice() == x) {
            return Arc::clone(terms);
        }
        let terms: VoxelTerms = Arc::new(v.par_iter().enumerate().map(|(i, p)| self.voxel_term(i, *p)).collect());
        *cache = Some((x.to_vec(), Arc::clone(&terms)));
        terms
    }
}

fn unpack(x: &[f64]) -> Vec<[f64; 3]> {
    x.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        let v = unpack(x);
        let (shape, _) = self.arap.shape_energy(&v, self.rotations);
        // Summed in a fixed order after a parallel map, so the result does not depend on threads.
        let terms = self.voxel_terms(x, &v);
        Ok(shape + self.arap.lambda * terms.iter().map(|t| t.0).sum::<f64>())
    }
}

impl Gradient for Problem<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, x: &Vec<f64>) -> Result<Vec<f64>, Error> {
        let v = unpack(x);
        let rest = &self.arap.rest;
        let terms = self.voxel_terms(x, &v);
        let per_vertex: Vec<[f64; 3]> = (0..v.len())
            .into_par_iter()
            .map(|i| {
                let mut g = [0.0; 3];
                for &(j, w) in &self.arap.weights.neighbours[i] {
                    let j = j as usize;
                    let e0 = [0, 1, 2].map(|a| rest[i][a] - rest[j][a]);
                    let (ri, rj) = (&self.rotations[i], &self.rotations[j]);
                    for a in 0..3 {
                        let rot = (0..3).map(|b| (ri[a][b] + rj[a][b]) * e0[b]).sum::<f64>();
                        g[a] += 2.0 * w * (2.0 * (v[i][a] - v[j][a]) - rot);
                    }
                }
                let grad = terms[i].1;
                for a in 0..3 {
                    g[a] += self.arap.lambda * grad[a];
                }
                g
            })
            .collect();
        Ok(per_vertex.into_iter().flatten().collect())
    }
}

/// Runs L-BFGS from `v` for at most `iterations` and until `deadline`; returns the best
/// positions found (or `v` unchanged if the solver fails).
pub(crate) fn mesh_opt(
    arap: &ArapSolver,
    shell: &Shell,
    rotations: &[Rotation],
    anchors: &[Option<[f64; 3]>],
    v: Vec<[f64; 3]>,
    iterations: u64,
    deadline: Option<std::time::Instant>,
) -> Vec<[f64; 3]> {
    let start: Vec<f64> = v.iter().flatten().copied().collect();
    let problem = Problem { arap, shell, rotations, anchors, cache: Mutex::new(None) };
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), 7);
    let mut executor = Executor::new(problem, solver).configure(|s| s.param(start).max_iters(iterations));
    if let Some(d) = deadline {
        executor = executor.timeout(d.saturating_duration_since(std::time::Instant::now()));
    }
    let result = executor.run();
    match result {
        Ok(r) => r.state().get_best_param().map(|p| unpack(p)).unwrap_or(v),
        Err(_) => v,
    }
}

#[cfg(test)]
mod tests {
    use interlock_mesh::TriMesh;

    use super::*;
    use crate::transformation_opt::Grid;

    #[test]
    fn lbfgs_lowers_the_energy() {
        // An octahedron of radius 1.3 around a 2×2×2 block of filled voxels of size 1: its
        // tips stick out of the block, so the voxel term is positive.
        let p = vec![
            [1.3, 0.0, 0.0],
            [-1.3, 0.0, 0.0],
            [0.0, 1.3, 0.0],
            [0.0, -1.3, 0.0],
            [0.0, 0.0, 1.3],
            [0.0, 0.0, -1.3],
        ];
        let t = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        let mesh = TriMesh::new(p, t).expect("valid");
        let grid = Grid { origin: [-1.0; 3], voxel_size: 1.0, dims: [2, 2, 2] };
        let shell = Shell::new(grid, &[1; 8], 0.5, 0.0);
        let arap = ArapSolver::new(&mesh, 1.0).expect("factors");
        let rotations = arap.rotations(mesh.positions());
        // One anchored vertex, so the anchor term is checked too.
        let anchors = [Some([1.0, 0.1, 0.0]), None, None, None, None, None];
        let problem =
            Problem { arap: &arap, shell: &shell, rotations: &rotations, anchors: &anchors, cache: Mutex::new(None) };
        let x0: Vec<f64> = mesh.positions().iter().flatten().copied().collect();
        let before = problem.cost(&x0).expect("cost");
        assert!(before > 0.0);
        let after_v = mesh_opt(&arap, &shell, &rotations, &anchors, mesh.positions().to_vec(), 50, None);
        let x1: Vec<f64> = after_v.iter().flatten().copied().collect();
        let after = problem.cost(&x1).expect("cost");
        assert!(after < 0.9 * before, "{before} -> {after}");
        // The analytic gradient matches finite differences.
        let g = problem.gradient(&x0).expect("gradient");
        for k in 0..x0.len() {
            let mut xp = x0.clone();
            xp[k] += 1e-6;
            let fd = (problem.cost(&xp).expect("cost") - before) / 1e-6;
            assert!((fd - g[k]).abs() < 1e-3 * (1.0 + g[k].abs()), "component {k}: {fd} vs {}", g[k]);
        }
    }
}
