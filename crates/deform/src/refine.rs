//! Keeping thin features where they are: the voxelisation's second look at the mesh.
//!
//! At coarse grids an ear or a leg often fills only a sliver of a voxel, so the fill rule
//! leaves that voxel empty and the shell then pushes the whole feature out of it, by most of a
//! voxel: the look changes. After
//! a first fit, [`deform_best`] *refills* the empty voxels that hold some material of the input
//! (≥ [`REFILLS`]) under the vertices that moved more than half a voxel, and then *thickens*
//! filled voxels that keep too little material (< [`THIN`]): the vertices in them are anchored a
//! little outward ([`PUSH`] voxel along their normal, inside the shell) from where the last fit
//! put them, and the mesh is fitted again, round after round. A refilled voxel that still holds
//! less than 0.25 after [`MAX_PUSHES`] rounds is emptied again for good. It keeps the fit with the
//! fewest voxels off target, then the smallest Hausdorff distance; if the first threshold leaves
//! voxels off target, the next one is tried. Once material leaks into an empty voxel (> 0.01), the
//! vertices there and all later pulls are held 0.1 voxel deeper inside the shell. A fit is done
//! when every voxel is on target with 0.01 to spare (another sampling must agree). On the
//! reference meshes the Hausdorff distance ends at 0.39–0.44 voxel with every voxel on target
//! (our addition to Algorithm 1, which fixes the voxels after TransformationOpt).

use rayon::prelude::*;

use interlock_mesh::TriMesh;

use crate::arap::ArapSolver;
use crate::deform::fit;
use crate::{DeformOptions, Deformation, Grid, MAX_EMPTY, MIN_FILLED, Voxelization, shell};

/// Material (of the input mesh) an empty voxel needs before it is refilled, tried in turn.
pub const REFILLS: [f64; 2] = [0.1, 0.2];
/// A filled voxel with less material than this is thickened.
pub const THIN: f64 = 0.28;
/// Outward pull per thickening round, in voxels (up to twice that where much is missing).
pub const PUSH: f64 = 0.08;
/// Thickening rounds a voxel gets before a refilled one is given up.
pub const MAX_PUSHES: usize = 4;
/// An empty voxel with more material than this after a fit is leaky (the target is 0.02).
const LEAK: f64 = 0.01;
/// How much deeper (in voxels) the vertices in a leaky voxel are held.
const TIGHTER: f64 = 0.1;
/// Fits after the first, per threshold.
const ROUNDS: usize = 6;
/// Later fits run this fraction (1/n) of the iterations of the first.
const ROUND_SHARE: usize = 3;

/// [`crate::deform_to_shell`] with the outer margin of `options` and, while voxels still miss
/// the targets, with the other margins of `margins` in turn (a larger margin keeps triangles
/// out of empty voxels, a smaller one leaves more material in thin filled voxels: Moai and
/// AngryBird want 0.1, the Cow 0.05); then refined as the module says. `None` if the ARAP
/// system cannot be factored.
pub fn deform_best(
    mesh: &TriMesh,
    voxels: &Voxelization,
    options: &DeformOptions,
    margins: &[f64],
    report_samples: usize,
) -> Option<Deformation> {
    // Run on a worker of the pool: the fits make thousands of small parallel calls, and each one
    // made from outside the pool sleeps and wakes the caller through a futex (a fifth of Moai's
    // time went there).
    rayon::scope(|_| deform_best_in_pool(mesh, voxels, options, margins, report_samples))
}

fn deform_best_in_pool(
    mesh: &TriMesh,
    voxels: &Voxelization,
    options: &DeformOptions,
    margins: &[f64],
    report_samples: usize,
) -> Option<Deformation> {
    let solver = ArapSolver::new(mesh, options.stiffness)?;
    let grid = &voxels.grid;
    let mut best: Option<Deformation> = None;
    let mut chosen = *options;
    for margin in std::iter::once(options.margin).chain(margins.iter().copied()) {
        if options.past_deadline() {
            return None;
        }
        let opts = DeformOptions { margin, ..*options };
        let Some(d) = fit(mesh, &solver, grid, &voxels.labels, &opts, &[], report_samples) else { continue };
        if better(&d, best.as_ref()) {
            best = Some(d);
            chosen = opts;
        }
        if best.as_ref().is_some_and(|b| b.stats.ambiguous == 0) {
            break;
        }
    }
    let first = best.clone()?;
    let refine = Refine { mesh, solver: &solver, grid, voxels, report_samples, options: chosen };
    for refill in REFILLS {
        if options.past_deadline() {
            return None;
        }
        let d = refine.run(&first, refill);
        let done = d.as_ref().is_some_and(settled);
        if let Some(d) = d.filter(|d| better(d, best.as_ref())) {
            best = Some(d);
        }
        if done {
            break;
        }
    }
    best
}

/// Whether a fit is within 0.01 of a target somewhere, where another sampling could disagree.
fn marginal(d: &Deformation) -> bool {
    d.stats.min_filled < MIN_FILLED + 0.01 || d.stats.max_empty > MAX_EMPTY - 0.01
}

/// Every voxel on target with room to spare: nothing left to refine.
fn settled(d: &Deformation) -> bool {
    d.stats.ambiguous == 0 && !marginal(d)
}

/// Fewer voxels off target, then not marginal, then a smaller Hausdorff distance.
fn better(d: &Deformation, than: Option<&Deformation>) -> bool {
    let key = |d: &Deformation| (d.stats.ambiguous, marginal(d), d.hausdorff);
    than.is_none_or(|b| key(d) < key(b))
}

struct Refine<'a> {
    mesh: &'a TriMesh,
    solver: &'a ArapSolver,
    grid: &'a Grid,
    voxels: &'a Voxelization,
    report_samples: usize,
    options: DeformOptions,
}

impl Refine<'_> {
    /// Refill and thicken rounds from `first` with the refill threshold `refill`; the best fit
    /// they made, if any.
    fn run(&self, first: &Deformation, refill: f64) -> Option<Deformation> {
        let (mesh, grid) = (self.mesh, self.grid);
        let w = grid.voxel_size;
        // Later fits run a third of the iterations: they start from the rest shape all the
        // same, but the anchors already say where most of it goes.
        let options = DeformOptions {
            arap_iterations: self.options.arap_iterations.div_ceil(ROUND_SHARE),
            lbfgs_iterations: self.options.lbfgs_iterations.div_ceil(ROUND_SHARE as u64),
            ..self.options
        };
        let mut current = first.clone();
        let mut best: Option<Deformation> = None;
        let mut labels = first.labels.clone();
        let mut banned = vec![false; labels.len()];
        let mut pushes = vec![0usize; labels.len()];
        let mut anchors: Vec<Option<[f64; 3]>> = vec![None; mesh.positions().len()];
        let mut leaked = false;
        for _ in 0..ROUNDS {
            if options.past_deadline() {
                return None;
            }
            let mut changed = false;
            for (p0, p) in mesh.positions().iter().zip(current.mesh.positions()) {
                let moved = (0..3).map(|a| (p[a] - p0[a]).powi(2)).sum::<f64>().sqrt();
                let wanted = |c: &usize| labels[*c] == 0 && !banned[*c] && self.voxels.occupancy[*c] >= refill;
                if let Some(c) = grid.index_of(*p0).filter(|c| moved > 0.5 * w && wanted(c)) {
                    labels[c] = 1;
                    changed = true;
                }
            }
            // How far to pull, per voxel: more where more material is missing.
            let mut thicken = vec![0.0f64; labels.len()];
            for c in 0..labels.len() {
                if labels[c] == 0 || current.labels[c] == 0 || current.occupancy[c] >= THIN {
                    continue;
                }
                if pushes[c] < MAX_PUSHES {
                    pushes[c] += 1;
                    thicken[c] = PUSH * ((THIN - current.occupancy[c]) / 0.09).clamp(1.0, 2.0);
                    changed = true;
                } else if self.voxels.labels[c] == 0 && current.occupancy[c] < MIN_FILLED {
                    labels[c] = 0;
                    banned[c] = true;
                    changed = true;
                }
            }
            // Empty voxels the last fit leaked material into: their vertices are held deeper in.
            let leaky: Vec<bool> = (0..labels.len()).map(|c| labels[c] == 0 && current.occupancy[c] > LEAK).collect();
            changed |= leaky.iter().any(|&l| l);
            if !changed {
                break;
            }
            let shell = shell::Shell::new(*grid, &labels, options.beta, options.margin);
            let tight = shell::Shell::new(*grid, &labels, options.beta, options.margin + TIGHTER);
            // Once material leaks, thickening keeps further from empty voxels from then on.
            leaked |= leaky.iter().any(|&l| l);
            let normals = vertex_normals(mesh.triangles(), current.mesh.positions());
            for (i, p) in current.mesh.positions().iter().enumerate() {
                anchors[i] = match grid.index_of(*p) {
                    Some(c) if thicken[c] > 0.0 => {
                        let pulled = [0, 1, 2].map(|a| p[a] + thicken[c] * w * normals[i][a]);
                        Some(if leaked { tight.project(pulled) } else { shell.project(pulled) })
                    }
                    Some(c) if leaky[c] => Some(tight.project(*p)),
                    Some(c) if labels[c] == 0 => None,
                    // Already thickened: stay where the last fit put it.
                    _ => anchors[i].map(|_| shell.project(*p)),
                };
            }
            current = fit(mesh, self.solver, grid, &labels, &options, &anchors, self.report_samples)?;
            if better(&current, best.as_ref()) {
                best = Some(current.clone());
            }
            if settled(&current) {
                break;
            }
        }
        best
    }
}

/// Area-weighted vertex normals of `positions` (unit length, zero for isolated vertices).
fn vertex_normals(triangles: &[[u32; 3]], positions: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let mut n = vec![[0.0; 3]; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let (u, v) = ([0, 1, 2].map(|k| b[k] - a[k]), [0, 1, 2].map(|k| c[k] - a[k]));
        let cross = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
        for &i in t {
            for k in 0..3 {
                n[i as usize][k] += cross[k];
            }
        }
    }
    n.par_iter_mut().for_each(|v| {
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if len > 0.0 {
            *v = v.map(|x| x / len);
        }
    });
    n
}
