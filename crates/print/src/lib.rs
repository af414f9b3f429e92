//! Print-ready pieces of a puzzle, as `interlock export`, the studio and the Python package
//! write them: the voxel pieces with the fabrication gap, optionally bevelled along their
//! convex edges and numbered on an outer face, each piece or one plate laid out on a bed; and,
//! from a smooth mesh, the smooth pieces with their mechanical check.
//!
//! The voxel piece is [`interlock_mesh::piece_mesh`] (closed, 2-manifold, each face not
//! touching its own piece moved in by the gap); bevels and numbers are subtracted from it with
//! the robust boolean ([`interlock_boolean::ManifoldBoolean::subtract`]), so they only remove
//! material: a finished piece stays inside its cells less the gap, and the pieces still go
//! together. Whenever pieces are bevelled or numbered, the [`mechanical_check`] of the smooth
//! pieces runs on them too, and says whether each is still one solid with material in every
//! voxel.
//!
//! References: puzzlecad (OpenSCAD) bevels burr pieces' outer edges the same way; PrusaSlicer's
//! and Cura's "arrange" put parts on their largest flat face (see [`layout`]).

mod cutters;
pub mod layout;

use std::path::Path;

use interlock_boolean::{CHECK_SAMPLES, CheckedPieces, MIN_MATERIAL, ManifoldBoolean, PrintCheck, mechanical_check};
use interlock_mesh::{TriMesh, piece_mesh, write_3mf, write_obj, write_stl};
use interlock_model::Puzzle;
use rayon::prelude::*;

pub use layout::{LayoutError, PLATE_SPACING, largest_flat_face, lay_out};

/// Voxel sizes accepted in millimetres: a micrometre to 100 m, so that a grid of the largest
/// size still has finite single-precision coordinates in every file format.
pub const VOXEL_MM_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e5;

/// How deep a piece's number is engraved, as a fraction of the voxel.
pub const ENGRAVE_DEPTH: f64 = 0.06;

/// Mesh file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MeshFormat {
    /// One 3MF file, every piece a separate object.
    #[default]
    ThreeMf,
    /// One binary STL file per piece (a plate: one STL of all pieces).
    Stl,
    /// One OBJ file per piece, and all pieces in one.
    Obj,
}

/// What to print and how.
#[derive(Clone, Debug, PartialEq)]
pub struct PrintOptions {
    /// The gap: every face not touching the same piece moves in by this fraction of the voxel.
    pub tolerance: f64,
    /// Scale so that one voxel measures this many millimetres; `None` keeps the puzzle's units.
    pub voxel_mm: Option<f64>,
    /// File format.
    pub format: MeshFormat,
    /// Chamfer every convex edge of every voxel piece by this fraction of the voxel (0: none).
    pub bevel: f64,
    /// Engrave each piece's number (from 1) into one of its outer faces.
    pub engrave: bool,
    /// Lay every piece out on one plate of this bed size (x, y), in millimetres.
    pub layout: Option<[f64; 2]>,
    /// When the work must stop ([`PrintError::Stopped`]): looked at between the stages and
    /// before every piece's boolean.
    pub deadline: Option<std::time::Instant>,
}

impl Default for PrintOptions {
    fn default() -> Self {
        PrintOptions {
            tolerance: interlock_mesh::DEFAULT_TOLERANCE,
            voxel_mm: None,
            format: MeshFormat::ThreeMf,
            bevel: 0.0,
            engrave: false,
            layout: None,
            deadline: None,
        }
    }
}

/// Why pieces could not be made or written. The messages name the CLI flag that fixes them.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PrintError {
    /// An option out of range: which one, and why (in words of no front end: the command line
    /// and Python name the option their own way).
    #[error("{message}")]
    BadOption {
        /// The option.
        option: PrintOption,
        /// What is wrong and what would do.
        message: String,
    },
    /// The pieces do not fit the bed.
    #[error(transparent)]
    Layout(#[from] LayoutError),
    /// A boolean (bevel, engraving, smooth cut) failed.
    #[error("{what}: {source}")]
    Boolean {
        /// What was being made.
        what: String,
        /// The boolean's error.
        source: interlock_boolean::BooleanError,
    },
    /// A mesh could not be made or encoded.
    #[error(transparent)]
    Mesh(#[from] interlock_mesh::MeshError),
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] interlock_output::OutputError),
    /// [`PrintOptions::deadline`] came first.
    #[error("stopped at the time limit while {0}")]
    Stopped(&'static str),
}

/// The option of [`PrintOptions`] a [`PrintError::BadOption`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum PrintOption {
    /// [`PrintOptions::tolerance`].
    Tolerance,
    /// [`PrintOptions::voxel_mm`].
    VoxelMm,
    /// [`PrintOptions::bevel`] (alone, or with the tolerance).
    Bevel,
    /// [`PrintOptions::layout`] (or the voxel size it needs).
    Layout,
}

/// One written piece.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct PieceSummary {
    /// From 1.
    pub piece: usize,
    /// Triangles of its mesh.
    pub triangles: usize,
    /// Its volume, in the output's units.
    pub volume: f64,
    /// Whether its mesh is closed and 2-manifold.
    pub closed: bool,
}

/// What [`print_pieces`] wrote.
#[derive(Clone, Debug)]
pub struct Printed {
    /// The voxel pieces.
    pub pieces: Vec<PieceSummary>,
    /// The check of bevelled or numbered voxel pieces (`None` for plain ones, which are the
    /// cells less the gap by construction).
    pub voxel_check: Option<PrintCheck>,
    /// The smooth pieces' check (check.json), when a mesh was given.
    pub smooth_check: Option<PrintCheck>,
    /// The files written, relative to the output folder.
    pub files: Vec<String>,
}

impl Printed {
    /// Whether every piece is closed and every check passes.
    pub fn passes(&self) -> bool {
        self.pieces.iter().all(|p| p.closed)
            && self.voxel_check.as_ref().is_none_or(|c| c.passes)
            && self.smooth_check.as_ref().is_none_or(|c| c.passes)
    }
}

fn check_options(o: &PrintOptions) -> Result<(), PrintError> {
    let bad = |option: PrintOption, message: String| Err(PrintError::BadOption { option, message });
    if !(0.0..0.5).contains(&o.tolerance) {
        return bad(
            PrintOption::Tolerance,
            format!("gap {}: give a fraction of the voxel size from 0 up to (not including) 0.5", o.tolerance),
        );
    }
    if let Some(mm) = o.voxel_mm.filter(|mm| !VOXEL_MM_RANGE.contains(mm)) {
        return bad(PrintOption::VoxelMm, format!("voxel size {mm} mm: give a voxel size from 0.001 mm to 100000 mm"));
    }
    if !(0.0..=0.25).contains(&o.bevel) {
        return bad(PrintOption::Bevel, format!("bevel {}: give a fraction of the voxel size from 0 to 0.25", o.bevel));
    }
    if o.bevel > 0.0 && o.tolerance + o.bevel >= 0.5 {
        return bad(
            PrintOption::Bevel,
            format!(
                "bevel {} with a gap of {}: together they must stay under half a voxel, or a thin piece is cut through",
                o.bevel, o.tolerance
            ),
        );
    }
    if let Some(bed) = o.layout {
        if o.voxel_mm.is_none() {
            return bad(
                PrintOption::Layout,
                "a plate layout needs the voxel size in mm: the bed is in millimetres".into(),
            );
        }
        if bed.iter().any(|b| !(1.0..=1e5).contains(b)) {
            return bad(
                PrintOption::Layout,
                format!("bed {}x{}: give the bed's sides in mm, 1 to 100000", bed[0], bed[1]),
            );
        }
    }
    Ok(())
}

/// The voxel piece meshes of `puzzle` as `options` ask (gap, bevel, number), in the puzzle's
/// units, with the check of the bevelled or numbered ones.
///
/// # Errors
/// [`PrintError`] for options out of range or a failed boolean.
pub fn voxel_pieces(puzzle: &Puzzle, options: &PrintOptions) -> Result<(Vec<TriMesh>, Option<PrintCheck>), PrintError> {
    check_options(options)?;
    let (gap, bevel) = (options.tolerance, options.bevel);
    let meshes: Vec<TriMesh> = (0..puzzle.num_pieces())
        .into_par_iter()
        .map(|p| {
            let plain = piece_mesh(puzzle, p, gap)?;
            let mut cutters = if bevel > 0.0 { cutters::bevel_wedges(puzzle, p, gap, bevel) } else { Vec::new() };
            if options.engrave {
                cutters.extend(cutters::number_cutters(puzzle, p, p + 1, gap, ENGRAVE_DEPTH));
            }
            if cutters.is_empty() {
                return Ok(plain);
            }
            ManifoldBoolean
                .subtract(&plain, &cutters)
                .map_err(|source| PrintError::Boolean { what: format!("bevelling piece {}", p + 1), source })
        })
        .collect::<Result<_, PrintError>>()?;
    let check = (bevel > 0.0 || options.engrave).then(|| {
        let checks = mechanical_check(puzzle, &meshes, CHECK_SAMPLES, MIN_MATERIAL);
        PrintCheck::new("voxel pieces".into(), gap, &checks, &vec![0; checks.len()])
    });
    Ok((meshes, check))
}

/// Scales `meshes` from the puzzle's units to `voxel_mm` per voxel (unchanged without it).
fn scaled(puzzle: &Puzzle, meshes: Vec<TriMesh>, voxel_mm: Option<f64>) -> Vec<TriMesh> {
    let scale = voxel_mm.map_or(1.0, |mm| mm / puzzle.voxel_size()[0]);
    meshes.into_iter().map(|m| m.map_positions(|v| v.map(|c| c * scale))).collect()
}

/// Writes the voxel pieces of `puzzle` and, with `mesh` (the smooth model in the puzzle's
/// frame, and its name for the record), its smooth pieces with their check (check.json), into
/// `dir`, which must exist; files are written atomically.
///
/// # Errors
/// [`PrintError`] for options out of range, a failed boolean, a layout that does not fit, or a
/// file that cannot be written.
pub fn print_pieces(
    puzzle: &Puzzle,
    options: &PrintOptions,
    mesh: Option<(&TriMesh, &str)>,
    dir: &Path,
) -> Result<Printed, PrintError> {
    let past = |stage: &'static str| {
        if options.deadline.is_some_and(|d| std::time::Instant::now() >= d) {
            Err(PrintError::Stopped(stage))
        } else {
            Ok(())
        }
    };
    past("making the voxel pieces")?;
    let (meshes, voxel_check) = voxel_pieces(puzzle, options)?;
    past("making the voxel pieces")?;
    let meshes = scaled(puzzle, meshes, options.voxel_mm);
    let pieces = meshes
        .iter()
        .enumerate()
        .map(|(i, m)| PieceSummary {
            piece: i + 1,
            triangles: m.triangles().len(),
            volume: m.volume(),
            closed: m.topology().is_closed_manifold(),
        })
        .collect();
    let mut files = write_set(dir, options.format, "piece", "pieces", &meshes)?;
    if let Some(bed) = options.layout {
        let plate = lay_out(&meshes, bed)?;
        files.extend(write_plate(dir, options.format, &plate)?);
    }
    if let Some(check) = &voxel_check {
        files.push(write_json(dir, "voxel_check.json", check)?);
    }
    let smooth_check = match mesh {
        Some((smooth, shown)) => {
            past("cutting the smooth pieces")?;
            let CheckedPieces { pieces, record, .. } =
                interlock_boolean::checked_smooth_pieces(puzzle, smooth, options.tolerance, shown, options.deadline)
                    .map_err(|source| match source {
                        interlock_boolean::BooleanError::Stopped => PrintError::Stopped("cutting the smooth pieces"),
                        source => PrintError::Boolean { what: format!("cutting smooth pieces from {shown}"), source },
                    })?;
            let pieces = scaled(puzzle, pieces, options.voxel_mm);
            files.extend(write_set(dir, options.format, "smooth_piece", "smooth_pieces", &pieces)?);
            files.push(write_json(dir, "check.json", &record)?);
            Some(record)
        }
        None => None,
    };
    Ok(Printed { pieces, voxel_check, smooth_check, files })
}

fn write_json(dir: &Path, name: &str, record: &PrintCheck) -> Result<String, PrintError> {
    interlock_output::write_atomic(&dir.join(name), interlock_output::report_json(record).as_bytes())?;
    Ok(name.to_string())
}

/// Writes `meshes` as `<stem><i>.<ext>` files, or one `<all>.3mf` (and `<all>.obj` besides the
/// single OBJs) as the format asks; the names written.
fn write_set(
    dir: &Path,
    format: MeshFormat,
    stem: &str,
    all: &str,
    meshes: &[TriMesh],
) -> Result<Vec<String>, PrintError> {
    let named: Vec<(String, &TriMesh)> =
        meshes.iter().enumerate().map(|(i, m)| (format!("{stem}{}", i + 1), m)).collect();
    let mut files = Vec::new();
    let mut write = |name: String, bytes: &[u8]| -> Result<(), PrintError> {
        interlock_output::write_atomic(&dir.join(&name), bytes)?;
        files.push(name);
        Ok(())
    };
    match format {
        MeshFormat::ThreeMf => write(format!("{all}.3mf"), &write_3mf(&named)?)?,
        MeshFormat::Stl => {
            for (name, m) in &named {
                write(format!("{name}.stl"), &write_stl(m)?)?;
            }
        }
        MeshFormat::Obj => {
            for (name, m) in &named {
                write(format!("{name}.obj"), write_obj(&[(name.clone(), *m)]).as_bytes())?;
            }
            write(format!("{all}.obj"), write_obj(&named).as_bytes())?;
        }
    }
    Ok(files)
}

/// Writes a laid-out plate: `plate.3mf` (every piece an object, placed), or one `plate.stl` /
/// `plate.obj` holding all pieces.
fn write_plate(dir: &Path, format: MeshFormat, plate: &[TriMesh]) -> Result<Vec<String>, PrintError> {
    let named: Vec<(String, &TriMesh)> =
        plate.iter().enumerate().map(|(i, m)| (format!("piece{}", i + 1), m)).collect();
    let (name, bytes) = match format {
        MeshFormat::ThreeMf => ("plate.3mf", write_3mf(&named)?),
        MeshFormat::Stl => ("plate.stl", write_stl(&merged(plate))?),
        MeshFormat::Obj => ("plate.obj", write_obj(&named).into_bytes()),
    };
    interlock_output::write_atomic(&dir.join(name), &bytes)?;
    Ok(vec![name.to_string()])
}

/// All of `meshes` as one mesh (separate shells), for one-file formats without objects.
fn merged(meshes: &[TriMesh]) -> TriMesh {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for m in meshes {
        let base = positions.len() as u32;
        positions.extend_from_slice(m.positions());
        triangles.extend(m.triangles().iter().map(|t| t.map(|i| i + base)));
    }
    TriMesh::from_parts(positions, triangles).expect("invariant: indices stay in range")
}
