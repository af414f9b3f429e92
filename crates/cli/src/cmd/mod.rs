//! One module per subcommand.

pub mod analyze;
pub mod assemble;
pub mod cluster;
pub mod cluster_search;
pub mod convert;
pub mod design;
pub mod docs;
pub mod export;
pub mod render;
pub mod schema;
pub mod studio;
pub mod view;
pub mod voxelize;
