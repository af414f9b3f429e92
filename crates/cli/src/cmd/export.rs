//! `interlock export`: voxel and smooth piece meshes for printing, with the mechanical check.

use anyhow::{Context, bail};
use interlock_boolean::{CheckedPieces, PrintCheck, checked_smooth_pieces};
use interlock_formats::{OutputSet, report_json, write_atomic};
use interlock_mesh::{TriMesh, piece_mesh, read_mesh, write_3mf, write_obj, write_stl};
use interlock_model::read_puzzle;
use rayon::prelude::*;

use crate::Outcome;
use crate::args::{ExportArgs, MeshFormat};

/// Voxel sizes `--voxel-mm` accepts: a micrometre to 100 m, so that a grid of the largest
/// size still has finite single-precision coordinates in every file format.
const VOXEL_MM_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e5;

pub fn run(args: ExportArgs) -> anyhow::Result<Outcome> {
    let puzzle = read_puzzle(&args.puzzle)?;
    let set = OutputSet::begin(&args.out, "export")?;
    let shown = args.mesh.as_ref().map(|m| m.display().to_string());
    let mesh = args.mesh.as_deref().zip(shown.as_deref());
    let (outcome, _) = export_into(&puzzle, mesh, args.tolerance, args.format, args.voxel_mm, set.dir())?;
    set.commit()?;
    Ok(outcome)
}

/// Writes the voxel pieces of `puzzle` (and its smooth pieces cut from `mesh`, with their
/// mechanical check in check.json; the check names the mesh as the pair's second item) into `dir`. The outcome fails when a piece mesh is not closed
/// or a smooth piece fails the check; the check's record comes back for reports.
pub fn export_into(
    puzzle: &interlock_model::Puzzle,
    mesh: Option<(&std::path::Path, &str)>,
    tolerance: f64,
    format: MeshFormat,
    voxel_mm: Option<f64>,
    dir: &std::path::Path,
) -> anyhow::Result<(Outcome, Option<PrintCheck>)> {
    if !(0.0..0.5).contains(&tolerance) {
        bail!("--tolerance {tolerance}: give a fraction of the voxel size from 0 up to (not including) 0.5");
    }
    if let Some(mm) = voxel_mm.filter(|mm| !VOXEL_MM_RANGE.contains(mm)) {
        bail!("--voxel-mm {mm}: give a voxel size from 0.001 mm to 100000 mm");
    }
    let scale = voxel_mm.map_or(1.0, |mm| mm / puzzle.voxel_size()[0]);
    let meshes: Vec<TriMesh> = (0..puzzle.num_pieces())
        .into_par_iter()
        .map(|p| piece_mesh(puzzle, p, tolerance).map(|m| m.map_positions(|v| v.map(|c| c * scale))))
        .collect::<Result<_, _>>()?;
    let mut outcome = Outcome::Success;
    for (i, m) in meshes.iter().enumerate() {
        let topo = m.topology();
        if !topo.is_closed_manifold() {
            eprintln!("interlock: warning: piece {} is not a closed 2-manifold: {topo:?}", i + 1);
            outcome = Outcome::TaskFailed;
        }
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    write_set(dir, format, "piece", "pieces", &meshes)?;
    for (i, m) in meshes.iter().enumerate() {
        println!("piece{}: {} triangles, volume {:.6}", i + 1, m.triangles().len(), m.volume());
    }
    if let Some((path, shown)) = mesh {
        let smooth_input = read_mesh(path)?;
        let CheckedPieces { pieces: smooth, checks, record: report } =
            checked_smooth_pieces(puzzle, &smooth_input, tolerance, shown)
                .with_context(|| format!("cutting smooth pieces from {}", path.display()))?;
        let scaled: Vec<TriMesh> = smooth.iter().map(|m| m.clone().map_positions(|v| v.map(|c| c * scale))).collect();
        write_set(dir, format, "smooth_piece", "smooth_pieces", &scaled)?;
        for (c, m) in checks.iter().zip(&smooth) {
            let verdict = if c.passes() { "ok".to_string() } else { "FAILS the mechanical check".to_string() };
            println!(
                "smooth_piece{}: {} triangles, volume {:.6}, {} part(s), least material in a voxel {:.2}, {} vertices outside its cells: {verdict}",
                c.piece + 1,
                m.triangles().len(),
                m.volume(),
                c.components,
                c.min_material,
                c.outside_vertices
            );
            let reasons = c.failure_reasons();
            if !reasons.is_empty() {
                eprintln!(
                    "interlock: smooth piece {} fails the mechanical check, so the printed puzzle may not move as designed: {}",
                    c.piece + 1,
                    reasons.join("; ")
                );
                outcome = Outcome::TaskFailed;
            }
        }
        let check_path = dir.join("check.json");
        write_atomic(&check_path, report_json(&report).as_bytes())
            .with_context(|| format!("writing {}", check_path.display()))?;
        return Ok((outcome, Some(report)));
    }
    Ok((outcome, None))
}

/// Writes `meshes` as `<stem><i>.<ext>` files, or one `<all>.3mf` / `<all>.obj` as the format
/// asks.
fn write_set(
    dir: &std::path::Path,
    format: MeshFormat,
    stem: &str,
    all: &str,
    meshes: &[TriMesh],
) -> anyhow::Result<()> {
    let names: Vec<String> = (1..=meshes.len()).map(|i| format!("{stem}{i}")).collect();
    let named: Vec<(String, &TriMesh)> = names.iter().cloned().zip(meshes.iter()).collect();
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomic(&path, bytes).with_context(|| format!("writing {}", path.display()))
    };
    match format {
        MeshFormat::ThreeMf => write(&format!("{all}.3mf"), &write_3mf(&named)?)?,
        MeshFormat::Stl => {
            for (name, m) in &named {
                write(&format!("{name}.stl"), &write_stl(m)?)?;
            }
        }
        MeshFormat::Obj => {
            for (name, m) in &named {
                write(&format!("{name}.obj"), write_obj(&[(name.clone(), *m)]).as_bytes())?;
            }
            write(&format!("{all}.obj"), write_obj(&named).as_bytes())?;
        }
    }
    Ok(())
}
