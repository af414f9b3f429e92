//! The whole voxelisation of a mesh as a user runs it: [`voxelize`](crate::voxelize), then
//! [`deform_best`](crate::deform_best), the shape as a [`Puzzle`], the mesh placed on the grid,
//! and a typed [`VoxelizeReport`] with the [`Warning`]s a designer should read before printing.
//!
//! The CLI, the viewer and other front ends share this one schema: the report serialises to
//! the `report.json` that `interlock voxelize` writes (keys sorted, as `interlock-formats`
//! writes every report).

use std::fmt;
use std::time::Instant;

use interlock_mesh::TriMesh;
use interlock_model::{Dims, ParseError, Puzzle};
use serde::Serialize;

use crate::{DeformOptions, GridSize, MAX_EMPTY, MIN_FILLED, OccupancyStats, VoxelizeError, VoxelizeOptions};

/// Outer margins (in voxels) the deformation tries in turn: see [`deform_best`](crate::deform_best).
pub const MARGINS: [f64; 2] = [0.05, 0.15];

/// Something about the input or the result that the designer should know.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// The input is not a closed 2-manifold.
    NotClosed {
        /// Edges with one triangle.
        boundary_edges: usize,
        /// Edges with more than two triangles.
        non_manifold_edges: usize,
    },
    /// The input intersects itself.
    InputSelfIntersects,
    /// The naive grid (no placement search) leaves outer layers empty, named like `x = 0`.
    EmptyOuterLayers(Vec<String>),
    /// The shape is not one 6-connected part, so it cannot be designed as it is.
    SplitShape {
        /// Its 6-connected parts.
        parts: usize,
    },
    /// Voxels miss the occupancy targets ([`MIN_FILLED`], [`MAX_EMPTY`]).
    OffTarget {
        /// How many.
        voxels: usize,
    },
    /// The deformation moved the look by more than half a voxel.
    MovedFar {
        /// The Hausdorff distance, in the mesh's units.
        distance: f64,
        /// The same, in voxels.
        voxels: f64,
    },
    /// The deformed mesh intersects itself although the input did not.
    OutputSelfIntersects,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::NotClosed { boundary_edges, non_manifold_edges } => write!(
                f,
                "the mesh is not closed ({boundary_edges} boundary, {non_manifold_edges} non-manifold edges); winding numbers still decide inside and outside"
            ),
            Warning::InputSelfIntersects => {
                f.write_str("the mesh intersects itself; winding numbers still decide inside and outside")
            }
            Warning::EmptyOuterLayers(layers) => write!(
                f,
                "the naive grid leaves the outer layer(s) {} empty (a searched grid placement spans the grid)",
                layers.join(", ")
            ),
            Warning::SplitShape { parts } => write!(
                f,
                "the voxelised shape falls into {parts} parts; `design` needs one 6-connected shape (try another size)"
            ),
            Warning::OffTarget { voxels } => {
                write!(f, "{voxels} voxels miss the targets (filled ≥ {MIN_FILLED}, empty ≤ {MAX_EMPTY} of material)")
            }
            Warning::MovedFar { distance, voxels } => write!(
                f,
                "the mesh moved up to {distance:.3} ({voxels:.2} voxels) to fit the voxels; its look may have changed"
            ),
            Warning::OutputSelfIntersects => f.write_str(
                "the deformed mesh intersects itself; smooth pieces then need the robust boolean (used automatically)",
            ),
        }
    }
}

/// Warnings are written as their sentences, which is what a reader of report.json wants.
impl Serialize for Warning {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl schemars::JsonSchema for Warning {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Warning".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({ "description": "A warning, in words.", "type": "string" })
    }
}

/// The grid's placement: `translation` is added to the mesh's coordinates, so that the grid's
/// centre is the origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Transform {
    /// Added to the mesh's coordinates.
    pub translation: [f64; 3],
    /// Always 1: the grid's voxel size is chosen, the mesh is not scaled.
    pub scale: f64,
}

/// Whether a mesh intersects itself; `None` when the test could not run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SelfIntersection {
    /// The input mesh.
    pub input: Option<bool>,
    /// The deformed mesh (`None` without deformation).
    pub output: Option<bool>,
}

/// E_voxel (lattice estimate) of the grids, and of the chosen one by direct sampling.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Energies {
    /// The naive grid.
    pub naive_grid: f64,
    /// The chosen grid.
    pub chosen_grid: f64,
    /// The chosen grid, sampled again.
    pub sampled: f64,
}

/// E_voxel · w²: ambiguity per unit of surface, what the search compares across voxel sizes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ScaleFreeEnergies {
    /// The naive grid.
    pub naive_grid: f64,
    /// The chosen grid.
    pub chosen_grid: f64,
}

/// How well the voxels meet the occupancy targets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Occupancy {
    /// Least material of a filled voxel.
    pub min_filled: f64,
    /// Most material of an empty voxel.
    pub max_empty: f64,
    /// Voxels off target.
    pub ambiguous: usize,
}

impl From<OccupancyStats> for Occupancy {
    fn from(s: OccupancyStats) -> Occupancy {
        Occupancy { min_filled: s.min_filled, max_empty: s.max_empty, ambiguous: s.ambiguous }
    }
}

/// The energies after one deformation iteration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Iteration {
    /// E_voxel.
    pub e_voxel: f64,
    /// Normalised E_shape.
    pub e_shape: f64,
}

/// What `interlock voxelize` reports (its report.json).
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct VoxelizeReport {
    /// The mesh's path as given.
    pub input: String,
    /// W, H, D.
    pub dims: [usize; 3],
    /// Voxel edge length, in the mesh's units.
    pub voxel_size: f64,
    /// The grid's minimum corner after the placement (the grid is centred on the origin).
    pub origin: [f64; 3],
    /// How the mesh was placed.
    pub transform: Transform,
    /// Whether the grid placement was searched.
    pub optimized_grid: bool,
    /// Whether the mesh was deformed into the voxels' shell.
    pub deformed: bool,
    /// Self-intersection of the input and the output.
    pub self_intersecting: SelfIntersection,
    /// Grids tried.
    pub grids_tried: usize,
    /// Grids whose voxelisation uses every outer layer.
    pub grids_spanning: usize,
    /// The fill rule.
    pub fill_threshold: f64,
    /// Outer layers left empty (naive grid only).
    pub empty_outer_layers: Vec<String>,
    /// Voxels filled so that an outer layer is used.
    pub layer_fills: Vec<[usize; 3]>,
    /// Lattice points sampled.
    pub lattice_points: usize,
    /// E_voxel.
    pub energy: Energies,
    /// E_voxel · w².
    pub energy_scale_free: ScaleFreeEnergies,
    /// Occupancy of the voxelisation.
    pub occupancy_before: Occupancy,
    /// Occupancy under the deformed mesh (the same without deformation).
    pub occupancy_after: Occupancy,
    /// Energies per deformation iteration.
    pub iterations: Option<Vec<Iteration>>,
    /// Normalised ARAP energy of the deformation.
    pub arap_energy_normalized: Option<f64>,
    /// Hausdorff distance between the input and the deformed mesh.
    pub hausdorff: Option<f64>,
    /// The same, in voxels.
    pub hausdorff_voxels: Option<f64>,
    /// Largest vertex displacement.
    pub max_vertex_displacement: Option<f64>,
    /// Filled voxels of the shape.
    pub filled_voxels: usize,
    /// The run's seed (recorded; the voxelisation itself draws nothing at random).
    pub seed: u64,
    /// Wall time.
    pub seconds: f64,
    /// What the designer should know.
    pub warnings: Vec<Warning>,
}

/// A voxelised and deformed mesh.
#[derive(Clone, Debug)]
pub struct Voxelized {
    /// The shape (labels 1 filled, 0 empty).
    pub shape: Puzzle,
    /// The (deformed) mesh moved so that the grid's centre is the origin.
    pub placed_mesh: TriMesh,
    /// For each of `report.layer_fills`, the material it holds.
    pub layer_fill_material: Vec<f64>,
    /// The report.
    pub report: VoxelizeReport,
}

/// What [`voxelize_mesh`] is doing, for progress messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Sampling the inside and searching grid placements.
    Sampling {
        /// Triangles of the input.
        triangles: usize,
    },
    /// Deforming the mesh into the shell.
    Deforming,
}

/// Why [`voxelize_mesh`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VoxelizeMeshError {
    /// The grid could not be chosen.
    #[error(transparent)]
    Voxelize(#[from] VoxelizeError),
    /// The ARAP system is singular (a degenerate mesh).
    #[error("factoring the ARAP system failed: the mesh has degenerate triangles or isolated vertices")]
    Factorization,
    /// The labels do not make a volume.
    #[error("building the volume: {0}")]
    Shape(#[from] ParseError),
    /// The deadline came while the mesh was being deformed.
    #[error("stopped at the time limit while deforming the mesh into the voxels")]
    Stopped,
}

/// Voxelises `mesh` (named `input` in the report) at `size`; with `optimize`, the grid placement
/// is searched and the mesh deformed into the voxels' shell, as Algorithm 1 does. Every stage
/// ends at `deadline` (within a fraction of a second: between grids, ARAP iterations and
/// L-BFGS steps) with [`VoxelizeMeshError::Stopped`] or [`VoxelizeError::Stopped`].
///
/// # Errors
/// [`VoxelizeMeshError`].
pub fn voxelize_mesh(
    mesh: &TriMesh,
    input: &str,
    size: GridSize,
    optimize: bool,
    seed: u64,
    stage: &dyn Fn(Stage),
    deadline: Option<Instant>,
) -> Result<Voxelized, VoxelizeMeshError> {
    let start = Instant::now();
    let topo = mesh.topology();
    let mut warnings = Vec::new();
    if topo.boundary_edges > 0 || topo.non_manifold_edges > 0 {
        warnings.push(Warning::NotClosed {
            boundary_edges: topo.boundary_edges,
            non_manifold_edges: topo.non_manifold_edges,
        });
    }
    let input_self_intersects = interlock_boolean::has_self_intersections(mesh);
    if input_self_intersects == Some(true) {
        warnings.push(Warning::InputSelfIntersects);
    }
    let mut options = VoxelizeOptions::new(size);
    options.deadline = deadline;
    if !optimize {
        options.search = None;
    }
    stage(Stage::Sampling { triangles: mesh.triangles().len() });
    let v = crate::voxelize(mesh, &options)?;
    let g = v.grid;
    let layer_name = |&(axis, layer): &(usize, usize)| format!("{} = {layer}", ["x", "y", "z"][axis]);
    let empty_outer_layers: Vec<String> = v.empty_outer_layers.iter().map(layer_name).collect();
    if !empty_outer_layers.is_empty() {
        warnings.push(Warning::EmptyOuterLayers(empty_outer_layers.clone()));
    }
    let cell_index = |c: &[usize; 3]| c[0] + g.dims[0] * (c[1] + g.dims[1] * c[2]);
    let layer_fill_material = v.layer_fills.iter().map(|c| v.occupancy[cell_index(c)]).collect();
    let deformation = if optimize {
        stage(Stage::Deforming);
        let deform = DeformOptions { deadline, ..DeformOptions::default() };
        let d = crate::deform_best(mesh, &v, &deform, &MARGINS, options.report_samples);
        if deform.past_deadline() {
            return Err(VoxelizeMeshError::Stopped);
        }
        Some(d.ok_or(VoxelizeMeshError::Factorization)?)
    } else {
        None
    };
    let dims = Dims::new(g.dims[0], g.dims[1], g.dims[2]);
    let labels = deformation.as_ref().map_or_else(|| v.labels.clone(), |d| d.labels.clone());
    let shape = Puzzle::new(dims, [g.voxel_size; 3], labels)?;
    if shape.shape_components() > 1 {
        warnings.push(Warning::SplitShape { parts: shape.shape_components() });
    }
    let after = deformation.as_ref().map_or(v.stats, |d| d.stats);
    if after.ambiguous > 0 {
        warnings.push(Warning::OffTarget { voxels: after.ambiguous });
    }
    if let Some(d) = deformation.as_ref().filter(|d| d.hausdorff > 0.5 * g.voxel_size) {
        warnings.push(Warning::MovedFar { distance: d.hausdorff, voxels: d.hausdorff / g.voxel_size });
    }
    let output_self_intersects = deformation.as_ref().and_then(|d| interlock_boolean::has_self_intersections(&d.mesh));
    if output_self_intersects == Some(true) && input_self_intersects != Some(true) {
        warnings.push(Warning::OutputSelfIntersects);
    }
    let centre = g.centre();
    let output_mesh = deformation.as_ref().map_or(mesh, |d| &d.mesh);
    let placed_mesh = output_mesh.clone().map_positions(|p| [0, 1, 2].map(|a| p[a] - centre[a]));
    let report = VoxelizeReport {
        input: input.to_string(),
        dims: g.dims,
        voxel_size: g.voxel_size,
        origin: [0, 1, 2].map(|a| -(g.dims[a] as f64) * g.voxel_size / 2.0),
        transform: Transform { translation: centre.map(|c| -c), scale: 1.0 },
        optimized_grid: optimize,
        deformed: deformation.is_some(),
        self_intersecting: SelfIntersection { input: input_self_intersects, output: output_self_intersects },
        grids_tried: v.candidates,
        grids_spanning: v.spanning_candidates,
        fill_threshold: options.fill_threshold,
        empty_outer_layers,
        layer_fills: v.layer_fills.clone(),
        lattice_points: v.lattice_points,
        energy: Energies { naive_grid: v.naive_energy, chosen_grid: v.energy, sampled: v.stats.energy },
        energy_scale_free: ScaleFreeEnergies {
            naive_grid: v.naive_energy * v.naive_grid.voxel_size.powi(2),
            chosen_grid: v.energy * g.voxel_size.powi(2),
        },
        occupancy_before: v.stats.into(),
        occupancy_after: after.into(),
        iterations: deformation
            .as_ref()
            .map(|d| d.iterations.iter().map(|&(e_voxel, e_shape)| Iteration { e_voxel, e_shape }).collect()),
        arap_energy_normalized: deformation.as_ref().map(|d| d.arap_energy),
        hausdorff: deformation.as_ref().map(|d| d.hausdorff),
        hausdorff_voxels: deformation.as_ref().map(|d| d.hausdorff / g.voxel_size),
        max_vertex_displacement: deformation.as_ref().map(|d| d.max_displacement),
        filled_voxels: shape.filled_voxels(),
        seed,
        seconds: start.elapsed().as_secs_f64(),
        warnings,
    };
    Ok(Voxelized { shape, placed_mesh, layer_fill_material, report })
}
