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
    /// A file read that would list more triangles than [`crate::MAX_TRIANGLES`] (stopped there,
    /// before they were all read).
    #[error("more than {max} triangles; simplify the mesh first (a decimation in MeshLab or Blender)")]
    OverTriangleBudget {
        /// The limit.
        max: usize,
    },
    /// A file that lists more vertices than [`crate::MAX_VERTICES`] (stopped there).
    #[error("more than {max} vertices; simplify the mesh first (a decimation in MeshLab or Blender)")]
    TooManyVertices {
        /// The limit.
        max: usize,
    },
    /// A file that is, or unpacks to, more than [`crate::MAX_UNPACKED`] bytes.
    #[error("more than {} MiB of mesh data (after unpacking); simplify the mesh first", max_bytes >> 20)]
    TooLarge {
        /// The limit, in bytes.
        max_bytes: u64,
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
    /// The file could not be opened or read.
    #[error("{message}")]
    Io {
        /// What the system said, as a kind.
        kind: std::io::ErrorKind,
        /// What the system said.
        message: String,
    },
    /// The bytes do not parse as their format (the message says where, when the parser does).
    #[error("{0}")]
    Parse(String),
    /// A writer of the format failed.
    #[error("{0}")]
    Write(String),
    /// Any of the others, in the file at `path`: what [`crate::read_mesh`] returns, so every
    /// message names its file.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong with it (not a `source`: the message already includes it).
        error: Box<MeshError>,
    },
}

impl MeshError {
    /// What is wrong, without the file it was found in.
    pub fn root(&self) -> &MeshError {
        match self {
            MeshError::InFile { error, .. } => error.root(),
            other => other,
        }
    }

    fn in_file(self, path: &std::path::Path) -> MeshError {
        MeshError::InFile { path: path.to_path_buf(), error: Box::new(self) }
    }
}

impl From<std::io::Error> for MeshError {
    fn from(e: std::io::Error) -> MeshError {
        MeshError::Io { kind: e.kind(), message: e.to_string() }
    }
}

/// Names `path` in any error of `result`.
pub(crate) fn in_file<T>(path: &std::path::Path, result: Result<T, MeshError>) -> Result<T, MeshError> {
    result.map_err(|e| e.in_file(path))
}
