//! `interlock export`: voxel piece meshes for printing.

use anyhow::{Context, bail};
use interlock_formats::write_atomic;
use interlock_mesh::{TriMesh, piece_mesh, write_3mf, write_obj, write_stl};
use interlock_model::read_puzzle;
use rayon::prelude::*;

use crate::Outcome;
use crate::args::{ExportArgs, MeshFormat};

pub fn run(args: ExportArgs) -> anyhow::Result<Outcome> {
    if !(0.0..0.5).contains(&args.tolerance) {
        bail!("--tolerance {}: give a fraction of the voxel size from 0 up to (not including) 0.5", args.tolerance);
    }
    if let Some(mm) = args.voxel_mm.filter(|mm| !(mm.is_finite() && *mm > 0.0)) {
        bail!("--voxel-mm {mm}: give a positive size");
    }
    let puzzle = read_puzzle(&args.puzzle)?;
    let scale = args.voxel_mm.map_or(1.0, |mm| mm / puzzle.voxel_size()[0]);
    let meshes: Vec<TriMesh> = (0..puzzle.num_pieces())
        .into_par_iter()
        .map(|p| piece_mesh(&puzzle, p, args.tolerance).map_positions(|v| v.map(|c| c * scale)))
        .collect();
    let mut outcome = Outcome::Success;
    for (i, m) in meshes.iter().enumerate() {
        let topo = m.topology();
        if !topo.is_closed_manifold() {
            eprintln!("interlock: warning: piece {} is not a closed 2-manifold: {topo:?}", i + 1);
            outcome = Outcome::TaskFailed;
        }
    }
    let dir = &args.out;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let names: Vec<String> = (1..=meshes.len()).map(|i| format!("piece{i}")).collect();
    let named: Vec<(String, &TriMesh)> = names.iter().cloned().zip(meshes.iter()).collect();
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomic(&path, bytes).with_context(|| format!("writing {}", path.display()))
    };
    match args.format {
        MeshFormat::ThreeMf => write("pieces.3mf", &write_3mf(&named)?)?,
        MeshFormat::Stl => {
            for (name, m) in &named {
                write(&format!("{name}.stl"), &write_stl(m)?)?;
            }
        }
        MeshFormat::Obj => {
            for (name, m) in &named {
                write(&format!("{name}.obj"), write_obj(&[(name.clone(), *m)]).as_bytes())?;
            }
            write("pieces.obj", write_obj(&named).as_bytes())?;
        }
    }
    for (name, m) in &named {
        println!("{name}: {} triangles, volume {:.6}", m.triangles.len(), m.volume());
    }
    Ok(outcome)
}
