//! Triangle meshes for Interlock.
//!
//! * [`TriMesh`]: an indexed triangle mesh, validated on construction, with its volume and a
//!   closed-2-manifold check ([`TriMesh::topology`]).
//! * [`piece_mesh`]: the printable mesh of one voxel piece with a fabrication gap.
//! * [`read_mesh`]: OBJ, STL, PLY and 3MF in; [`write_obj`], [`write_stl`], [`write_3mf`] out.
//!
//! The solver never sees a mesh; this crate depends only on the puzzle model.

mod error;
mod files;
mod read;
mod tri_mesh;
mod voxel_mesh;

pub use error::MeshError;
pub use files::{write_3mf, write_obj, write_stl};
pub use read::read_mesh;
pub use tri_mesh::{Point, Topology, TriMesh};
pub use voxel_mesh::piece_mesh;
