//! One module per subcommand.

pub mod analyze;
pub mod design;
pub mod export;
pub mod render;
pub mod view;
pub mod voxelize;
