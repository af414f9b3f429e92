//! End-to-end tests of the `interlock` binary.

mod analyze;
mod atomic;
mod cluster;
mod conventions;
mod convert;
mod crafted;
mod design;
mod export;
mod front_ends;
mod render;
mod rotations;
mod schema;
mod studio;
mod time_limits;
mod util;
mod view;
mod voxelize;
