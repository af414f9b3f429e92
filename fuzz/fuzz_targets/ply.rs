//! The PLY reader: never a panic; a mesh that reads has finite coordinates and valid indices.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(m) = interlock_mesh::parse_mesh(data, "ply") else { return };
    assert!(m.positions.iter().flatten().all(|c| c.is_finite()));
    assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.positions.len()));
    let _ = (m.volume(), m.topology());
});
