//! The OBJ reader: see [`interlock_fuzz::check_mesh`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| interlock_fuzz::check_mesh(data, "obj"));
