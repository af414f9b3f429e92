//! `interlock export`: voxel and smooth piece meshes for printing, with the mechanical check
//! (the work is `interlock_print`'s; this module reads the inputs and says what was written).

use interlock_boolean::PrintCheck;
use interlock_mesh::read_mesh;
use interlock_model::read_puzzle;
use interlock_output::OutputSet;
use interlock_print::{PrintOptions, print_pieces};

use crate::Outcome;
use crate::args::{ExportArgs, MeshFormat};

pub fn run(args: ExportArgs) -> anyhow::Result<Outcome> {
    let puzzle = read_puzzle(&args.puzzle)?;
    let set = OutputSet::begin(&args.out, "export")?;
    let shown = args.mesh.as_ref().map(|m| m.display().to_string());
    let mesh = args.mesh.as_deref().zip(shown.as_deref());
    let options = PrintOptions {
        tolerance: args.tolerance,
        voxel_mm: args.voxel_mm,
        format: format_of(args.format),
        bevel: args.bevel,
        engrave: args.engrave,
        layout: args.layout,
        deadline: args.time_limit.map(|t| std::time::Instant::now() + std::time::Duration::from_secs_f64(t)),
    };
    let (outcome, _) = export_into(&puzzle, mesh, &options, set.dir())?;
    set.commit()?;
    Ok(outcome)
}

/// The library's format for the flag's.
pub fn format_of(format: MeshFormat) -> interlock_print::MeshFormat {
    match format {
        MeshFormat::ThreeMf => interlock_print::MeshFormat::ThreeMf,
        MeshFormat::Stl => interlock_print::MeshFormat::Stl,
        MeshFormat::Obj => interlock_print::MeshFormat::Obj,
    }
}

/// Writes the pieces of `puzzle` (and its smooth pieces cut from `mesh`, given as its path and
/// the name the check records) into `dir`, saying what was written. The outcome fails when a
/// piece mesh is not closed or a piece fails its check; the smooth check comes back for reports.
pub fn export_into(
    puzzle: &interlock_model::Puzzle,
    mesh: Option<(&std::path::Path, &str)>,
    options: &PrintOptions,
    dir: &std::path::Path,
) -> anyhow::Result<(Outcome, Option<PrintCheck>)> {
    let smooth = mesh.map(|(path, shown)| read_mesh(path).map(|m| (m, shown))).transpose()?;
    std::fs::create_dir_all(dir).map_err(|e| interlock_output::OutputError::write(dir, e))?;
    // A write failure stays an OutputError at the top of the chain, so it exits with 3.
    let printed = print_pieces(puzzle, options, smooth.as_ref().map(|(m, s)| (m, *s)), dir).map_err(|e| match e {
        interlock_print::PrintError::Write(w) => anyhow::Error::from(w),
        other => anyhow::Error::from(other),
    })?;
    for p in &printed.pieces {
        println!("piece{}: {} triangles, volume {:.6}", p.piece, p.triangles, p.volume);
        if !p.closed {
            say!("interlock: warning: piece {} is not a closed 2-manifold", p.piece);
        }
    }
    let report = |check: &PrintCheck, what: &str| {
        for p in &check.pieces {
            let verdict = if p.passes { "ok" } else { "FAILS the mechanical check" };
            println!(
                "{what}{}: {} part(s), least material in a voxel {:.2}, {} vertices outside its cells: {verdict}",
                p.piece, p.parts, p.least_material, p.vertices_outside_cells
            );
            if !p.passes {
                say!(
                    "interlock: {} {} fails the mechanical check, so the printed puzzle may not move as designed: {}",
                    what.replace('_', " "),
                    p.piece,
                    p.reasons.join("; ")
                );
            }
        }
    };
    if let Some(check) = &printed.voxel_check {
        report(check, "bevelled piece");
    }
    if let Some(check) = &printed.smooth_check {
        report(check, "smooth_piece");
    }
    if options.layout.is_some() {
        println!(
            "plate: every piece on its largest flat face, written to {}",
            printed.files.iter().find(|f| f.starts_with("plate")).map_or("", String::as_str)
        );
    }
    let outcome = if printed.passes() { Outcome::Success } else { Outcome::TaskFailed };
    Ok((outcome, printed.smooth_check))
}
