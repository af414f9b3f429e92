//! Design tests.
