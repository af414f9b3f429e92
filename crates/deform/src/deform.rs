//! Deform to shell: the mesh moved as rigidly as possible into the shell of a voxelisation
//! (ShellGeneration, ARAP, MeshOpt with L-BFGS), with its Hausdorff distance to the input.

use std::time::Instant;

use interlock_mesh::TriMesh;
use rayon::prelude::*;

use crate::occupancy::{OccupancyStats, occupancy_stats, sampled_occupancy_until};
use crate::{Grid, Voxelization, arap, mesh_opt, shell};

/// Settings of [`deform_to_shell`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeformOptions {
    /// β: the shell keeps this fraction of a voxel's depth.
    pub beta: f64,
    /// Weight of the voxel term against the shape term (scaled to the mesh).
    pub stiffness: f64,
    /// Local/global ARAP iterations.
    pub arap_iterations: usize,
    /// L-BFGS iterations of MeshOpt after them.
    pub lbfgs_iterations: u64,
    /// The outer limit of the shell lies this fraction of a voxel inside the voxel surface.
    pub margin: f64,
    /// When the fitting must stop: checked at every ARAP iteration and bounding L-BFGS (a fit
    /// cut short is no fit: [`deform_to_shell`] gives `None`, and callers say why).
    pub deadline: Option<Instant>,
}

impl Default for DeformOptions {
    fn default() -> Self {
        DeformOptions {
            beta: 0.5,
            stiffness: 5.0,
            arap_iterations: 30,
            lbfgs_iterations: 150,
            margin: 0.1,
            deadline: None,
        }
    }
}

impl DeformOptions {
    /// Whether the deadline has passed.
    pub fn past_deadline(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// The deformed mesh and how far it moved.
#[derive(Clone, Debug)]
pub struct Deformation {
    /// The mesh, same triangles, moved vertices.
    pub mesh: TriMesh,
    /// The voxels it was fitted to: those of the voxelisation, plus any that [`deform_best`](crate::deform_best)
    /// filled to keep thin features where they were.
    pub labels: Vec<u8>,
    /// Fraction of material in every voxel under the deformed mesh (x fastest).
    pub occupancy: Vec<f64>,
    /// E_shape / Σ w_ij |v0_i − v0_j|² (0 for a rigid motion).
    pub arap_energy: f64,
    /// Largest vertex displacement: an upper bound of the Hausdorff distance to the input,
    /// since both meshes share their triangles.
    pub max_displacement: f64,
    /// Symmetric Hausdorff distance between the vertex sets of the input and the deformed mesh
    /// (each vertex to the nearest vertex of the other): how far the look moved.
    pub hausdorff: f64,
    /// Occupancy of the voxels under the deformed mesh, by direct sampling.
    pub stats: OccupancyStats,
    /// (E_voxel = Σ a_i d_S(v_i)², normalised E_shape) after every ARAP iteration and after
    /// L-BFGS.
    pub iterations: Vec<(f64, f64)>,
}

/// Deforms `mesh` as rigidly as possible into the shell of `voxels` (Algorithm 1's
/// RigidTransformation and MeshOpt); `None` if the linear system cannot be factored (or its
/// solution is not finite).
pub fn deform_to_shell(
    mesh: &TriMesh,
    voxels: &Voxelization,
    options: &DeformOptions,
    report_samples: usize,
) -> Option<Deformation> {
    let solver = arap::ArapSolver::new(mesh, options.stiffness)?;
    fit(mesh, &solver, &voxels.grid, &voxels.labels, options, &[], report_samples)
}

/// The deformation of `mesh` into the shell of `labels` on `grid`, from the rest positions;
/// vertex i with `anchors[i]` (empty: none) is pulled to that point instead of the shell;
/// `None` when the solution is not finite.
pub(crate) fn fit(
    mesh: &TriMesh,
    solver: &arap::ArapSolver,
    grid: &Grid,
    labels: &[u8],
    options: &DeformOptions,
    anchors: &[Option<[f64; 3]>],
    report_samples: usize,
) -> Option<Deformation> {
    let shell = shell::Shell::new(*grid, labels, options.beta, options.margin);
    let mut v = mesh.positions().to_vec();
    let mut rotations = solver.rotations(&v);
    let mut iterations = Vec::new();
    let mut record = |v: &[[f64; 3]], r: &[arap::Rotation]| {
        let voxel: f64 = v.iter().zip(&solver.weights.areas).map(|(p, a)| a * shell.distance(*p).0.powi(2)).sum();
        let (e, norm) = solver.shape_energy(v, r);
        iterations.push((voxel, if norm > 0.0 { e / norm } else { 0.0 }));
    };
    record(&v, &rotations);
    for _ in 0..options.arap_iterations {
        if options.past_deadline() {
            return None;
        }
        let targets: Vec<[f64; 3]> = v
            .par_iter()
            .enumerate()
            .map(|(i, p)| anchors.get(i).copied().flatten().unwrap_or_else(|| shell.project(*p)))
            .collect();
        v = solver.solve(&rotations, &targets);
        rotations = solver.rotations(&v);
        record(&v, &rotations);
    }
    if options.lbfgs_iterations > 0 {
        v = mesh_opt::mesh_opt(solver, &shell, &rotations, anchors, v, options.lbfgs_iterations, options.deadline);
        if options.past_deadline() {
            return None;
        }
        rotations = solver.rotations(&v);
        record(&v, &rotations);
    }
    let (e, norm) = solver.shape_energy(&v, &rotations);
    let max_displacement = v
        .iter()
        .zip(mesh.positions())
        .map(|(a, b)| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let cell = grid.voxel_size / 4.0;
    let hausdorff = vertex_hausdorff(&v, mesh.positions(), cell).max(vertex_hausdorff(mesh.positions(), &v, cell));
    let deformed = TriMesh::with_positions(mesh, v)?;
    let occupancy = sampled_occupancy_until(&deformed, grid, report_samples, options.deadline)?;
    let stats = occupancy_stats(&occupancy, labels);
    Some(Deformation {
        mesh: deformed,
        labels: labels.to_vec(),
        occupancy,
        arap_energy: if norm > 0.0 { e / norm } else { 0.0 },
        max_displacement,
        hausdorff,
        stats,
        iterations,
    })
}

/// Largest distance from a point of `from` to its nearest point of `to` (hashed into cells of
/// size `cell`, searched ring by ring).
fn vertex_hausdorff(from: &[[f64; 3]], to: &[[f64; 3]], cell: f64) -> f64 {
    use std::collections::HashMap;
    let key = |p: &[f64; 3]| p.map(|c| (c / cell).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<[f64; 3]>> = HashMap::new();
    for p in to {
        grid.entry(key(p)).or_default().push(*p);
    }
    from.par_iter()
        .map(|p| {
            let k = key(p);
            let mut best = f64::INFINITY;
            for r in 0..64i64 {
                // A point in ring r is at least (r − 1)·cell away: stop once that is no closer.
                if r > 0 && best.sqrt() <= (r - 1) as f64 * cell {
                    break;
                }
                for dz in -r..=r {
                    for dy in -r..=r {
                        for dx in -r..=r {
                            if dx.abs().max(dy.abs()).max(dz.abs()) != r {
                                continue;
                            }
                            for q in grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]).map(Vec::as_slice).unwrap_or(&[]) {
                                best = best.min((0..3).map(|a| (p[a] - q[a]).powi(2)).sum());
                            }
                        }
                    }
                }
            }
            best.sqrt()
        })
        .reduce(|| 0.0, f64::max)
}
