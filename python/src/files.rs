//! Files: reading and writing puzzles by extension, voxelising a mesh, printable pieces.

use std::path::PathBuf;

use pyo3::prelude::*;

use interlock_model::puzzle_to_string;
use interlock_output::write_atomic;

use crate::puzzle::Puzzle;
use crate::{input_error, task_error};

/// The lower-case extension of `path`.
fn extension(path: &std::path::Path) -> String {
    path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default()
}

/// An `OSError` for a file that could not be written, a bad-input error otherwise.
fn output_error(e: interlock_output::OutputError) -> PyErr {
    pyo3::exceptions::PyOSError::new_err(e.to_string())
}

/// Reads a `.puz`, `.vol` or `.xmpuzzle` (its problem `problem`, from 1) with the CLI's readers.
#[pyfunction]
#[pyo3(signature = (path, problem = 1))]
pub(crate) fn read(py: Python<'_>, path: PathBuf, problem: usize) -> PyResult<Puzzle> {
    if !path.exists() {
        return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!("{}: no such file", path.display())));
    }
    py.detach(|| match extension(&path).as_str() {
        "puz" | "vol" | "xmpuzzle" => interlock_xmpuzzle::load_puzzle(&path, problem).map_err(input_error),
        _ => {
            Err(input_error(format!("{}: read opens .puz, .vol and .xmpuzzle (voxelize a mesh first)", path.display())))
        }
    })
    .map(Puzzle::of)
}

/// Writes `puzzle` to `path` by its extension: `.puz`, `.vol` (the shape: labels 0/1) or
/// `.xmpuzzle` (BurrTools, gzip), atomically.
#[pyfunction]
pub(crate) fn write(puzzle: &Puzzle, path: PathBuf) -> PyResult<()> {
    let p = &puzzle.inner;
    let bytes = match extension(&path).as_str() {
        "puz" => puzzle_to_string(p).into_bytes(),
        "vol" => puzzle_to_string(&p.shape()).into_bytes(),
        "xmpuzzle" => {
            let name = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            interlock_xmpuzzle::write_xmpuzzle(&interlock_xmpuzzle::XmPuzzle::from_puzzle(p, &name))
        }
        _ => return Err(input_error(format!("{}: write takes .puz, .vol or .xmpuzzle", path.display()))),
    };
    write_atomic(&path, &bytes).map_err(output_error)
}

/// Voxelises the mesh at `path` (OBJ, STL, PLY, 3MF) into `dims` or `resolution` voxels along
/// its longest side; with `optimize`, the grid search and deformation of Algorithm 1. Returns
/// the shape, the report (JSON) and the placed mesh (OBJ text); with `out`, also writes
/// volume.vol, optimized.obj and report.json there as `interlock voxelize` does.
#[pyfunction]
#[pyo3(signature = (path, dims = None, resolution = None, optimize = true, seed = 1, out = None, time_limit = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn voxelize(
    py: Python<'_>,
    path: PathBuf,
    dims: Option<(usize, usize, usize)>,
    resolution: Option<usize>,
    optimize: bool,
    seed: u64,
    out: Option<PathBuf>,
    time_limit: Option<f64>,
) -> PyResult<(Puzzle, String, String)> {
    let deadline = crate::deadline_in(time_limit)?;
    let size = match (dims, resolution) {
        (Some((w, h, d)), None) => interlock_deform::GridSize::Dims([w, h, d]),
        (None, Some(n)) => interlock_deform::GridSize::Resolution(n),
        _ => return Err(input_error("give dims=(W, H, D) or resolution=N, one of them")),
    };
    let mesh = py.detach(|| interlock_mesh::read_mesh(&path)).map_err(input_error)?;
    let input = path.display().to_string();
    let v = py
        .detach(|| interlock_deform::voxelize_mesh(&mesh, &input, size, optimize, seed, &|_| {}, deadline))
        .map_err(|e| match e {
            interlock_deform::VoxelizeMeshError::Stopped
            | interlock_deform::VoxelizeMeshError::Voxelize(interlock_deform::VoxelizeError::Stopped) => {
                task_error(format!("{e} (raise time_limit)"))
            }
            other => input_error(other),
        })?;
    let report = interlock_output::report_json(&v.report);
    let obj = interlock_mesh::write_obj(&[("optimized".to_string(), &v.placed_mesh)]);
    let vol = puzzle_to_string(&v.shape);
    if let Some(dir) = out {
        std::fs::create_dir_all(&dir)
            .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("creating {}: {e}", dir.display())))?;
        for (name, bytes) in
            [("volume.vol", vol.as_bytes()), ("optimized.obj", obj.as_bytes()), ("report.json", report.as_bytes())]
        {
            write_atomic(&dir.join(name), bytes).map_err(output_error)?;
        }
    }
    Ok((Puzzle::of(v.shape), report, obj))
}

/// Printable pieces of `puzzle` in `out` (replaced whole, as the CLI's `export --out`): the
/// options of `interlock export`. Returns the record (JSON): pieces, files, checks. A piece
/// that fails its check raises [`TaskError`](crate::TaskError) after the files are written.
#[pyfunction]
#[pyo3(signature = (puzzle, out, format = "3mf", tolerance = interlock_mesh::DEFAULT_TOLERANCE, voxel_mm = None, bevel = 0.0, engrave = false, layout = None, mesh = None, time_limit = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn export(
    py: Python<'_>,
    puzzle: &Puzzle,
    out: PathBuf,
    format: &str,
    tolerance: f64,
    voxel_mm: Option<f64>,
    bevel: f64,
    engrave: bool,
    layout: Option<(f64, f64)>,
    mesh: Option<PathBuf>,
    time_limit: Option<f64>,
) -> PyResult<String> {
    let deadline = crate::deadline_in(time_limit)?;
    use interlock_print::{MeshFormat, PrintError, PrintOptions};
    let format = match format {
        "3mf" => MeshFormat::ThreeMf,
        "stl" => MeshFormat::Stl,
        "obj" => MeshFormat::Obj,
        other => return Err(input_error(format!("format {other:?}: give \"3mf\", \"stl\" or \"obj\""))),
    };
    let options =
        PrintOptions { tolerance, voxel_mm, format, bevel, engrave, layout: layout.map(|(x, y)| [x, y]), deadline };
    let smooth = match &mesh {
        Some(path) => Some(py.detach(|| interlock_mesh::read_mesh(path)).map_err(input_error)?),
        None => None,
    };
    let shown = mesh.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
    let set = interlock_output::OutputSet::begin(&out, "export").map_err(output_error)?;
    let printed = py
        .detach(|| {
            interlock_print::print_pieces(
                &puzzle.inner,
                &options,
                smooth.as_ref().map(|m| (m, shown.as_str())),
                set.dir(),
            )
        })
        .map_err(|e| match e {
            PrintError::Write(w) => output_error(w),
            e @ PrintError::Stopped(_) => task_error(format!("{e} (raise time_limit)")),
            other => input_error(other),
        })?;
    set.commit().map_err(output_error)?;
    let record = serde_json::json!({
        "pieces": printed.pieces,
        "files": printed.files,
        "voxel_check": printed.voxel_check,
        "smooth_check": printed.smooth_check,
        "passes": printed.passes(),
    });
    if !printed.passes() {
        return Err(task_error(format!(
            "a piece fails its check, so the printed puzzle may not move as designed; the files are in {} (see the check records)",
            out.display()
        )));
    }
    Ok(interlock_output::report_json(&record))
}
