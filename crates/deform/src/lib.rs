//! From a smooth mesh to a voxel shape for puzzle design (Algorithm 1 of the paper's
//! supplementary material; our formulation in docs/notes/shape-optimization.md).
//!
//! [`voxelize`] samples the mesh's inside on a fine lattice once ([`InsideLattice`], fast
//! winding numbers), searches the grid placement that spans the grid (every outer layer used)
//! with the least ambiguous voxelisation (TransformationOpt, [`transformation_opt`](self)),
//! fills the voxels that hold at least [`FILL_THRESHOLD`] of the mesh, and measures the result
//! again by direct sampling.
//!
//! Then [`deform_to_shell`] moves the mesh into the shell of that voxelisation (ShellGeneration,
//! [`shell`](self)) as rigidly as possible ([`arap`](self) local/global steps with one
//! factorisation, then [`mesh_opt`](self) with L-BFGS), so that empty voxels hold no material
//! and filled ones keep about half of their depth. The outer loop of Algorithm 1 runs once: the
//! grid is not searched again for the deformed mesh.
//!
//! [`voxelize_mesh`] runs both as a user does, with a typed [`VoxelizeReport`] and its
//! [`Warning`]s.

mod arap;
mod cotmatrix;
mod deform;
mod mesh_opt;
mod occupancy;
mod refine;
mod report;
mod shell;
mod transformation_opt;
mod voxelize;

pub use deform::{DeformOptions, Deformation, deform_to_shell};
pub use occupancy::{InsideLattice, OccupancyStats, sampled_occupancy, sampled_occupancy_until};
pub use refine::deform_best;
pub use report::{
    Energies, Iteration, MARGINS, Occupancy, ScaleFreeEnergies, SelfIntersection, Stage, Transform, VoxelizeMeshError,
    VoxelizeReport, Voxelized, Warning, voxelize_mesh,
};
pub use transformation_opt::{
    Grid, GridSize, OUTER_LAYERS, Placement, SearchLattice, empty_outer_layers, voxel_energy,
};
pub use voxelize::{
    FILL_THRESHOLD, LAYER_FILL, MAX_EMPTY, MIN_FILLED, Voxelization, VoxelizeError, VoxelizeOptions, voxelize,
};
