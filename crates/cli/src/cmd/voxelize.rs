//! `interlock voxelize`: mesh in, `.vol` shape, placed mesh and report out.

use std::time::Instant;

use anyhow::Context;
use interlock_deform::{DeformOptions, GridSize, VoxelizeOptions, deform_best, voxelize};
use interlock_formats::{OutputSet, write_atomic};
use interlock_mesh::{read_mesh, write_obj};
use interlock_model::{Dims, Puzzle, puzzle_to_string};
use serde_json::json;

use crate::Outcome;
use crate::args::VoxelizeArgs;

pub fn run(args: VoxelizeArgs) -> anyhow::Result<Outcome> {
    let size = match (args.dims, args.resolution) {
        (Some(d), _) => GridSize::Dims(d),
        (None, Some(n)) => GridSize::Resolution(n),
        (None, None) => unreachable!("clap requires --dims or --resolution"),
    };
    let set = OutputSet::begin(&args.out, "voxelize")?;
    voxelize_into(&args.mesh, size, args.no_optimize, args.seed, set.dir(), &args.out)?;
    set.commit()?;
    Ok(Outcome::Success)
}

/// Voxelises the mesh at `mesh_path` into `dir` (volume.vol, optimized.obj, report.json) and
/// returns the shape; messages call the folder `shown`.
pub fn voxelize_into(
    mesh_path: &std::path::Path,
    size: GridSize,
    no_optimize: bool,
    seed: u64,
    dir: &std::path::Path,
    shown: &std::path::Path,
) -> anyhow::Result<Puzzle> {
    let start = Instant::now();
    let mesh = read_mesh(mesh_path).map_err(|e| {
        let msg = e.to_string();
        let shown = mesh_path.display().to_string();
        anyhow::anyhow!(if msg.contains(&shown) { msg } else { format!("{shown}: {msg}") })
    })?;
    let topo = mesh.topology();
    let mut warnings = Vec::new();
    if topo.boundary_edges > 0 || topo.non_manifold_edges > 0 {
        warnings.push(format!(
            "the mesh is not closed ({} boundary, {} non-manifold edges); winding numbers still decide inside and outside",
            topo.boundary_edges, topo.non_manifold_edges
        ));
    }
    let input_self_intersects = interlock_boolean::has_self_intersections(&mesh);
    if input_self_intersects == Some(true) {
        warnings.push("the mesh intersects itself; winding numbers still decide inside and outside".to_string());
    }
    let mut options = VoxelizeOptions::new(size);
    if no_optimize {
        options.search = None;
    }
    let tell = |what: &str| {
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            eprintln!("interlock: voxelize: {what} ({:.1} s)", start.elapsed().as_secs_f64());
        }
    };
    tell(&format!("{} triangles read; sampling the inside and searching grid placements", mesh.triangles.len()));
    let v = voxelize(&mesh, &options)?;
    let g = v.grid;
    let layer_name = |&(axis, layer): &(usize, usize)| format!("{} = {layer}", ["x", "y", "z"][axis]);
    let empty_layers: Vec<String> = v.empty_outer_layers.iter().map(layer_name).collect();
    if !empty_layers.is_empty() {
        warnings.push(format!(
            "the naive grid leaves the outer layer(s) {} empty (without --no-optimize the model spans the grid)",
            empty_layers.join(", ")
        ));
    }
    for cell in &v.layer_fills {
        eprintln!(
            "interlock: filled the voxel {cell:?}, which holds {:.2} of material, so that its outer layer is used (no grid size fills it more)",
            v.occupancy[cell[0] + g.dims[0] * (cell[1] + g.dims[1] * cell[2])]
        );
    }
    if !no_optimize {
        tell("deforming the mesh into the shell (ARAP, then L-BFGS)");
    }
    let deformation = if no_optimize {
        None
    } else {
        Some(
            deform_best(&mesh, &v, &DeformOptions::default(), &[0.05, 0.15], options.report_samples)
                .context("factoring the ARAP system")?,
        )
    };
    let dims = Dims::new(g.dims[0], g.dims[1], g.dims[2]);
    let shape = Puzzle::new(
        dims,
        [g.voxel_size; 3],
        deformation.as_ref().map_or_else(|| v.labels.clone(), |d| d.labels.clone()),
    )
    .context("building the volume")?;
    if shape.shape_components() > 1 {
        warnings.push(format!(
            "the voxelised shape falls into {} parts; `design` needs one 6-connected shape (try another size)",
            shape.shape_components()
        ));
    }
    let after = deformation.as_ref().map_or(v.stats, |d| d.stats);
    if after.ambiguous > 0 {
        warnings.push(format!(
            "{} voxels miss the targets (filled ≥ {}, empty ≤ {} of material)",
            after.ambiguous,
            interlock_deform::MIN_FILLED,
            interlock_deform::MAX_EMPTY
        ));
    }
    if let Some(d) = deformation.as_ref().filter(|d| d.hausdorff > 0.5 * g.voxel_size) {
        warnings.push(format!(
            "the mesh moved up to {:.3} ({:.2} voxels) to fit the voxels; its look may have changed",
            d.hausdorff,
            d.hausdorff / g.voxel_size
        ));
    }
    let output_self_intersects = deformation.as_ref().and_then(|d| interlock_boolean::has_self_intersections(&d.mesh));
    if output_self_intersects == Some(true) && input_self_intersects != Some(true) {
        warnings.push(
            "the deformed mesh intersects itself; smooth pieces then need the robust boolean (used automatically)"
                .to_string(),
        );
    }
    let centre = g.centre();
    let output_mesh = deformation.as_ref().map_or(&mesh, |d| &d.mesh);
    let placed = output_mesh.clone().map_positions(|p| [0, 1, 2].map(|a| p[a] - centre[a]));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomic(&path, bytes).with_context(|| format!("writing {}", path.display()))
    };
    write("volume.vol", puzzle_to_string(&shape).as_bytes())?;
    write("optimized.obj", write_obj(&[("optimized".to_string(), &placed)]).as_bytes())?;
    let half = [0, 1, 2].map(|a| -(g.dims[a] as f64) * g.voxel_size / 2.0);
    let report = json!({
        "input": mesh_path.display().to_string(),
        "dims": g.dims,
        "voxel_size": g.voxel_size,
        "origin": half,
        "transform": { "translation": centre.map(|c| -c), "scale": 1.0 },
        "optimized_grid": !no_optimize,
        "deformed": deformation.is_some(),
        "self_intersecting": { "input": input_self_intersects, "output": output_self_intersects },
        "grids_tried": v.candidates,
        "grids_spanning": v.spanning_candidates,
        "fill_threshold": options.fill_threshold,
        "empty_outer_layers": empty_layers,
        "layer_fills": v.layer_fills,
        "lattice_points": v.lattice_points,
        "energy": { "naive_grid": v.naive_energy, "chosen_grid": v.energy, "sampled": v.stats.energy },
        // What the search compares: E_voxel · w², ambiguity per unit of surface.
        "energy_scale_free": {
            "naive_grid": v.naive_energy * v.naive_grid.voxel_size.powi(2),
            "chosen_grid": v.energy * g.voxel_size.powi(2),
        },
        "occupancy_before": { "min_filled": v.stats.min_filled, "max_empty": v.stats.max_empty, "ambiguous": v.stats.ambiguous },
        "occupancy_after": { "min_filled": after.min_filled, "max_empty": after.max_empty, "ambiguous": after.ambiguous },
        "iterations": deformation.as_ref().map(|d| d.iterations.iter().map(|(ev, es)| json!({ "e_voxel": ev, "e_shape": es })).collect::<Vec<_>>()),
        "arap_energy_normalized": deformation.as_ref().map(|d| d.arap_energy),
        "hausdorff": deformation.as_ref().map(|d| d.hausdorff),
        "hausdorff_voxels": deformation.as_ref().map(|d| d.hausdorff / g.voxel_size),
        "max_vertex_displacement": deformation.as_ref().map(|d| d.max_displacement),
        "filled_voxels": shape.filled_voxels(),
        "seed": seed,
        "seconds": start.elapsed().as_secs_f64(),
        "warnings": warnings,
    });
    write("report.json", serde_json::to_string_pretty(&report)?.as_bytes())?;
    for w in &warnings {
        eprintln!("interlock: warning: {w}");
    }
    println!(
        "{}x{}x{} voxels of {:.6}: {} filled, {}, E_voxel {:.3} (naive grid {:.3}), min filled {:.2}, max empty {:.3} -> {}",
        g.dims[0],
        g.dims[1],
        g.dims[2],
        g.voxel_size,
        shape.filled_voxels(),
        if empty_layers.is_empty() {
            "every outer layer used".to_string()
        } else {
            format!("empty outer layers {}", empty_layers.join(", "))
        },
        v.energy,
        v.naive_energy,
        after.min_filled,
        after.max_empty,
        shown.display()
    );
    Ok(shape)
}
