//! What can be wrong with a mesh or a mesh file.

/// A mesh that cannot be used, or a mesh file that cannot be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// No triangles: nothing to voxelise or print.
    #[error("the mesh has no triangles")]
    Empty,
    /// A fabrication gap outside `0 ≤ t < 0.5` of the voxel size (at 0.5 a piece vanishes).
    #[error("gap {0} is outside 0 ≤ t < 0.5 of the voxel size")]
    BadTolerance(f64),
    /// More triangles than [`crate::MAX_TRIANGLES`].
    #[error("{found} triangles (at most {max}); simplify the mesh first (a decimation in MeshLab or Blender)")]
    TooManyTriangles {
        /// Triangles in the file.
        found: usize,
        /// The limit.
        max: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a coordinate that is not a finite number")]
    NotFinite {
        /// Index of the vertex.
        vertex: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to a vertex beyond the {vertices} there are")]
    BadIndex {
        /// Index of the triangle.
        triangle: usize,
        /// Number of vertices.
        vertices: usize,
    },
    /// Every triangle has zero area.
    #[error("every triangle is degenerate (zero area)")]
    AllDegenerate,
    /// The file's format is not one Interlock reads or writes.
    #[error("unknown mesh format {0:?}: use .obj, .stl, .ply or .3mf (each may be gzip-compressed: .obj.gz)")]
    UnknownFormat(String),
    /// The file could not be parsed or written.
    #[error("{0}")]
    Format(String),
}
