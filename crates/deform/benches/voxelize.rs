//! Voxelise and deform the reference meshes on the grids of the paper's volumes, once each, and
//! print the README's table: our filled voxels against the paper's, the share of voxels on which
//! both agree (after the best shift of up to two layers), the occupancy targets, the Hausdorff
//! distance and the seconds. `cargo bench -p interlock-deform` (one run each: these are
//! end-to-end times of seconds, not micro-benchmarks).
//!
//! A second table fits the published (already optimised) meshes to the paper's *own* volumes on
//! the paper's own grids (centred at the origin, the volume's voxel size; no empty voxel of the
//! volume holds any of the mesh there): how many of the paper's filled voxels hold little of the
//! mesh, and how far our deformation must move it to put ≥ 0.25 into every one of them.

use std::time::Instant;

use interlock_deform::{DeformOptions, Grid, GridSize, VoxelizeOptions, deform_best, sampled_occupancy, voxelize};
use interlock_mesh::read_mesh;
use interlock_model::read_puzzle;
use interlock_testkit::{best_agreement, reference_dir, reference_mesh};

/// (model, input mesh name, the paper's volume). Owl has no input mesh in the reference data.
const MODELS: [(&str, &str, &str); 5] = [
    ("Cow", "Cow_after_optimization", "fig_14_fabrication/Cow/Cow_4x7x8_E1.vol"),
    ("Moai", "Moai", "fig_13_results_smooth/Moai/Moai_8x6x9_E1.vol"),
    ("AngryBird", "AngryBird_after_optimization", "fig_13_results_smooth/AngryBird/AngryBird_7x8x6_E1.vol"),
    ("Pumpkin", "Pumpkin_after_optimization", "fig_13_results_smooth/Pumpkin/Pumpkin_9x9x9_E1.vol"),
    ("Squirrel", "Squirrel_after_optimization", "fig_13_results_smooth/Squirrel/Squirrel_6x9x8_E1.vol"),
];

fn main() {
    if std::env::args().any(|a| a == "--test") {
        return; // `cargo test --benches`: nothing quick to prove here.
    }
    let filter = std::env::var("INTERLOCK_BENCH_FILTER").unwrap_or_default();
    println!(
        "| model | grid | paper: filled (voxel) | ours: filled (voxel) | count | agreement | empty outer layers | min filled | max empty | off target | Hausdorff / voxel | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let reference = reference_dir();
    // What the second table reuses: each published optimised mesh, its paper volume and ours.
    let mut optimised = Vec::new();
    for (name, mesh, vol) in MODELS.iter().filter(|m| m.0.contains(filter.as_str())) {
        let paper = read_puzzle(&reference.join("volumes").join(vol)).expect("the paper's volume");
        let dims = paper.dims().as_array();
        let mesh = read_mesh(&reference_mesh(mesh)).expect("mesh");
        let t = Instant::now();
        let v = voxelize(&mesh, &VoxelizeOptions::new(GridSize::Dims(dims))).expect("voxelises");
        let d = deform_best(&mesh, &v, &DeformOptions::default(), &[0.05, 0.15], 6).expect("deforms");
        let seconds = t.elapsed().as_secs_f64();
        let ours = d.labels.iter().filter(|&&l| l > 0).count();
        let theirs = paper.filled_voxels();
        let (agree, _) = best_agreement(&d.labels, paper.labels(), dims, 2);
        let empty = interlock_deform::empty_outer_layers(dims, &d.labels);
        let s = d.stats;
        println!(
            "| {name} | {}×{}×{} | {theirs} ({}) | {ours} ({:.3}) | {:+.0} % | {:.1} % | {} | {:.2} | {:.3} | {} | {:.2} | {seconds:.1} |",
            dims[0],
            dims[1],
            dims[2],
            paper.voxel_size()[0],
            v.grid.voxel_size,
            100.0 * (ours as f64 / theirs as f64 - 1.0),
            100.0 * agree,
            if empty.is_empty() { "none".to_string() } else { format!("{empty:?}") },
            s.min_filled,
            s.max_empty,
            s.ambiguous,
            d.hausdorff / v.grid.voxel_size,
        );
        // Moai's published mesh is the input, not the authors' output: its grid is not centred.
        if *name != "Moai" {
            optimised.push((name, paper, mesh, v));
        }
    }
    println!();
    println!(
        "| model | the paper's filled voxels | of them holding < 0.1 / < 0.25 of the mesh | deformed into the paper's volume: min filled | off target | Hausdorff / voxel |"
    );
    println!("|---|---|---|---|---|---|");
    for (name, paper, mesh, mut v) in optimised {
        let dims = paper.dims().as_array();
        let w = paper.voxel_size()[0];
        v.grid = Grid { origin: [0, 1, 2].map(|a| -(dims[a] as f64) * w / 2.0), voxel_size: w, dims };
        v.labels = paper.shape().labels().to_vec();
        let before = sampled_occupancy(&mesh, &v.grid, 6);
        let filled: Vec<f64> = before.iter().zip(&v.labels).filter(|(_, l)| **l > 0).map(|(o, _)| *o).collect();
        let under = |t: f64| filled.iter().filter(|&&o| o < t).count();
        let d = deform_best(&mesh, &v, &DeformOptions::default(), &[0.05, 0.15], 6).expect("deforms");
        println!(
            "| {name} | {} | {} / {} | {:.2} | {} | {:.2} |",
            filled.len(),
            under(0.1),
            under(0.25),
            d.stats.min_filled,
            d.stats.ambiguous,
            d.hausdorff / w
        );
    }
}
