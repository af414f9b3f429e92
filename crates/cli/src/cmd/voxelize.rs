//! `interlock voxelize`: mesh in, `.vol` shape, placed mesh and report out.

use std::time::Instant;

use interlock_deform::{GridSize, Stage, voxelize_mesh};
use interlock_mesh::{read_mesh, write_obj};
use interlock_model::{Puzzle, puzzle_to_string};
use interlock_output::{OutputSet, report_json, write_atomic};

use crate::Outcome;
use crate::args::VoxelizeArgs;

pub fn run(args: VoxelizeArgs) -> anyhow::Result<Outcome> {
    let size = match (args.dims, args.resolution) {
        (Some(d), _) => GridSize::Dims(d),
        (None, Some(n)) => GridSize::Resolution(n),
        (None, None) => unreachable!("clap requires --dims or --resolution"),
    };
    let set = OutputSet::begin(&args.out, "voxelize")?;
    let deadline = args.time_limit.map(|t| Instant::now() + std::time::Duration::from_secs_f64(t));
    voxelize_into(&args.mesh, size, args.no_optimize, args.seed, deadline, set.dir(), &args.out)?;
    set.commit()?;
    Ok(Outcome::Success)
}

/// Voxelises the mesh at `mesh_path` into `dir` (volume.vol, optimized.obj, report.json) by
/// `deadline` and returns the shape; messages call the folder `shown`.
pub fn voxelize_into(
    mesh_path: &std::path::Path,
    size: GridSize,
    no_optimize: bool,
    seed: u64,
    deadline: Option<Instant>,
    dir: &std::path::Path,
    shown: &std::path::Path,
) -> anyhow::Result<Puzzle> {
    let start = Instant::now();
    let mesh = read_mesh(mesh_path)?;
    let tell = |what: &str| {
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            say!("interlock: voxelize: {what} ({:.1} s)", start.elapsed().as_secs_f64());
        }
    };
    let stage = |s: Stage| match s {
        Stage::Sampling { triangles } => {
            tell(&format!("{triangles} triangles read; sampling the inside and searching grid placements"))
        }
        Stage::Deforming => tell("deforming the mesh into the shell (ARAP, then L-BFGS)"),
    };
    let input = mesh_path.display().to_string();
    let v = voxelize_mesh(&mesh, &input, size, !no_optimize, seed, &stage, deadline)?;
    let r = &v.report;
    for (cell, material) in r.layer_fills.iter().zip(&v.layer_fill_material) {
        say!(
            "interlock: filled the voxel {cell:?}, which holds {material:.2} of material, so that its outer layer is used (no grid size fills it more)"
        );
    }
    std::fs::create_dir_all(dir).map_err(|e| interlock_output::OutputError::write(dir, e))?;
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomic(&path, bytes).map_err(anyhow::Error::from)
    };
    write("volume.vol", puzzle_to_string(&v.shape).as_bytes())?;
    write("optimized.obj", write_obj(&[("optimized".to_string(), &v.placed_mesh)]).as_bytes())?;
    write("report.json", report_json(r).as_bytes())?;
    for w in &r.warnings {
        say!("interlock: warning: {w}");
    }
    println!(
        "{}x{}x{} voxels of {:.6}: {} filled, {}, E_voxel {:.3} (naive grid {:.3}), min filled {:.2}, max empty {:.3} -> {}",
        r.dims[0],
        r.dims[1],
        r.dims[2],
        r.voxel_size,
        r.filled_voxels,
        if r.empty_outer_layers.is_empty() {
            "every outer layer used".to_string()
        } else {
            format!("empty outer layers {}", r.empty_outer_layers.join(", "))
        },
        r.energy.chosen_grid,
        r.energy.naive_grid,
        r.occupancy_after.min_filled,
        r.occupancy_after.max_empty,
        shown.display()
    );
    Ok(v.shape)
}
