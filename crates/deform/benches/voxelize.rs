//! Voxelise and deform the reference meshes end to end, once each, and print the seconds and
//! the quality figures the geometry issue asks for: `cargo bench -p interlock-deform`.

use std::time::Instant;

use interlock_deform::{DeformOptions, GridSize, VoxelizeOptions, deform_best, voxelize};
use interlock_mesh::read_mesh;
use interlock_testkit::reference_dir;

fn main() {
    if std::env::args().any(|a| a == "--test") {
        return; // `cargo test --benches`: nothing quick to prove here.
    }
    println!(
        "{:<36} {:>8} {:>8} {:>8} {:>10} {:>10} {:>9} {:>11}",
        "mesh", "dims", "seconds", "filled", "min filled", "max empty", "ambiguous", "hausdorff/w"
    );
    for (name, dims) in [
        ("Moai.obj", [8, 6, 9]),
        ("Cow_after_optimization.obj", [4, 7, 8]),
        ("AngryBird_after_optimization.obj", [7, 6, 8]),
    ] {
        let mesh = read_mesh(&reference_dir().join("meshes").join(name)).expect("mesh");
        let t = Instant::now();
        let v = voxelize(&mesh, &VoxelizeOptions::new(GridSize::Dims(dims))).expect("voxelises");
        let d = deform_best(&mesh, &v, &DeformOptions::default(), &[0.05, 0.15], 6).expect("deforms");
        let s = d.stats;
        println!(
            "{name:<36} {:>8} {:>8.2} {:>8} {:>10.3} {:>10.3} {:>9} {:>11.2}",
            format!("{}x{}x{}", dims[0], dims[1], dims[2]),
            t.elapsed().as_secs_f64(),
            v.labels.iter().filter(|&&l| l > 0).count(),
            s.min_filled,
            s.max_empty,
            s.ambiguous,
            d.hausdorff / v.grid.voxel_size
        );
    }
}
