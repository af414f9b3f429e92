//! Integration tests of the solver: the published puzzles and properties on random ones.

mod properties;
mod reference;
