//! Triangle meshes for Interlock.
//!
//! * [`TriMesh`]: an indexed triangle mesh, validated on construction, with its volume and a
//!   closed-2-manifold check ([`TriMesh::topology`]).
//! * [`piece_mesh`]: the printable mesh of one voxel piece with a fabrication gap.
//! * [`winding_number`] (exact) and [`FastWindingNumber`] (Barill et al. 2018): inside/outside
//!   that works for open and self-intersecting meshes too.
//! * [`read_mesh`]: OBJ, STL, PLY and 3MF in, plain or gzip-compressed; [`write_obj`], [`write_stl`], [`write_3mf`] out.
//!
//! The solver never sees a mesh; this crate depends only on the puzzle model.

pub mod budget;
mod error;
mod fast_winding_number;
mod files;
mod read;
mod three_mf;
mod tri_mesh;
pub mod vector;
mod voxel_mesh;
mod winding_number;

pub use budget::{MAX_UNPACKED, MAX_VERTICES};
pub use error::MeshError;
pub use fast_winding_number::FastWindingNumber;
pub use files::{write_3mf, write_obj, write_stl};
pub use read::{mesh_format, parse_mesh, read_mesh, read_mesh_parts};
pub use tri_mesh::{MAX_TRIANGLES, Point, Topology, TriMesh};
pub use voxel_mesh::{DEFAULT_TOLERANCE, piece_mesh};
pub use winding_number::winding_number;
