//! The 3MF reader (a zip of XML): never a panic; a mesh that reads is valid.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(m) = interlock_mesh::parse_mesh(data, "3mf") else { return };
    assert!(m.positions.iter().flatten().all(|c| c.is_finite()));
    assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.positions.len()));
    let _ = (m.volume(), m.topology());
});
