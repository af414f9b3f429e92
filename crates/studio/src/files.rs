//! Files in and out: uploads (and the file named on the command line) read by the CLI's own
//! readers, and the downloads of the current puzzle.
//!
//! An upload is written to the session's private work folder under a name the server makes
//! (`upload-<n>.<ext>`, the extension taken from a fixed list), never a path from the client,
//! then read back like any file the CLI opens; messages name the client's file, not the
//! temporary one. Meshes are voxelised at once without optimisation (a preview in the page),
//! and again with optimisation as a job when the page asks.

use std::path::Path;

use interlock_deform::{GridSize, voxelize_mesh};
use interlock_mesh::{TriMesh, piece_mesh, read_mesh, write_3mf, write_stl};
use interlock_model::{Puzzle, puzzle_to_string, read_puzzle};
use interlock_render::{Frame, Scene, render_png};

use crate::api::{ReportDownload, Verdict};
use crate::grid::check_cells;
use crate::verdict::set_current;
use crate::{Refusal, Studio, lock};

/// Extensions the studio opens, by kind.
const PUZZLE_EXTENSIONS: [&str; 2] = ["puz", "vol"];
const MESH_EXTENSIONS: [&str; 7] = ["obj", "stl", "ply", "3mf", "obj.gz", "stl.gz", "ply.gz"];

/// Voxels along a mesh's longest side when the page has not chosen.
pub(crate) const DEFAULT_RESOLUTION: usize = 8;

/// The extension of `name` that the studio knows, lower case (`cow.obj.gz` is `obj.gz`: a
/// whole-suffix match, so `obj` cannot take it).
fn known_extension(name: &str) -> Option<&'static str> {
    let lower = name.to_ascii_lowercase();
    PUZZLE_EXTENSIONS
        .iter()
        .chain(&["xmpuzzle"])
        .chain(&MESH_EXTENSIONS)
        .copied()
        .find(|e| lower.ends_with(&format!(".{e}")))
}

/// What the studio opens, for the refusal of anything else.
fn unknown_kind(shown: &str) -> Refusal {
    Refusal::unprocessable(format!("{shown}: open a .vol, .puz or .xmpuzzle puzzle, or an OBJ, STL, PLY or 3MF mesh"))
}

/// The base name of `name` as shown in messages: no folders, at most 80 characters.
fn shown_name(name: &str) -> String {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    base.chars().filter(|c| !c.is_control()).take(80).collect()
}

/// A puzzle's name as the studio keeps it, from a file name or a request: no folders, no
/// control characters (a CR/LF would end a header), at most 80 characters, `puzzle` when
/// nothing is left. The page shows it as text and downloads carry it in
/// [`content_disposition`], so it may hold any other character.
pub(crate) fn clean_name(name: &str) -> String {
    let shown = shown_name(name);
    let trimmed = shown.trim();
    if trimmed.is_empty() { "puzzle".to_string() } else { trimmed.to_string() }
}

/// `Content-Disposition: attachment` for a file called `name`, as RFC 6266 asks for a name
/// that may not be ASCII: `filename` with every character a header cannot carry plainly
/// replaced by `_`, and `filename*` with the exact name, percent-encoded UTF-8 (RFC 5987).
pub(crate) fn content_disposition(name: &str) -> String {
    let fallback: String = name
        .chars()
        .map(|c| if (c.is_ascii_graphic() || c == ' ') && !matches!(c, '"' | '\\' | '%') { c } else { '_' })
        .collect();
    let mut value = format!("attachment; filename=\"{fallback}\"");
    if fallback != name {
        // attr-char of RFC 5987: letters, digits and !#$&+-.^_`|~ stay; every other byte is %XX.
        let keep = |b: u8| b.is_ascii_alphanumeric() || b"!#$&+-.^_`|~".contains(&b);
        value.push_str("; filename*=UTF-8''");
        for b in name.bytes() {
            if keep(b) {
                value.push(char::from(b));
            } else {
                value.push_str(&format!("%{b:02X}"));
            }
        }
    }
    value
}

/// The stem of a file name (`cow.obj.gz` → `cow`).
fn stem(name: &str) -> String {
    let base = shown_name(name);
    base.split('.').next().filter(|s| !s.is_empty()).unwrap_or("puzzle").to_string()
}

/// Opens the uploaded `bytes`, named `name` by the client; `resolution` is the mesh grid size.
pub(crate) fn open_upload(studio: &Studio, name: &str, bytes: &[u8], resolution: usize) -> Result<Verdict, Refusal> {
    let Some(ext) = known_extension(name) else {
        return Err(unknown_kind(&shown_name(name)));
    };
    let n = studio.uploads.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let path = studio
        .work
        .write(&format!("upload-{n}.{ext}"), bytes)
        .map_err(|e| Refusal::unprocessable(format!("saving the upload: {e}")))?;
    let result = open_file(studio, &path, ext, &stem(name), resolution);
    let _ = std::fs::remove_file(&path);
    let temp = path.display().to_string();
    result.map_err(|mut r| {
        r.message = r.message.replace(&temp, &shown_name(name));
        r
    })
}

/// Opens `path` (the command line's file or folder).
pub(crate) fn open_path(studio: &Studio, path: &Path) -> Result<Verdict, Refusal> {
    let file = interlock_model::puzzle_in(path).map_err(|e| Refusal::bad(e.to_string()))?;
    let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let Some(ext) = known_extension(&name) else {
        return Err(unknown_kind(&file.display().to_string()));
    };
    open_file(studio, &file, ext, &stem(&name), DEFAULT_RESOLUTION)
}

fn open_file(studio: &Studio, path: &Path, ext: &str, name: &str, resolution: usize) -> Result<Verdict, Refusal> {
    let unprocessable = |e: &dyn std::fmt::Display| Refusal::unprocessable(e.to_string());
    let puzzle = if PUZZLE_EXTENSIONS.contains(&ext) {
        read_puzzle(path).map_err(|e| unprocessable(&e))?
    } else if ext == "xmpuzzle" {
        interlock_xmpuzzle::load_puzzle(path, 1).map_err(|e| unprocessable(&e))?
    } else {
        let mesh = read_mesh(path).map_err(|e| unprocessable(&e))?;
        *lock(&studio.mesh) = Some((mesh, name.to_string()));
        return voxelize_current_mesh(studio, resolution);
    };
    check_cells(puzzle.dims().as_array(), &studio.options)?;
    *lock(&studio.mesh) = None;
    set_current(studio, puzzle, name, None)
}

/// The grid size the page asked for: voxels along the longest side, 1 to 64.
pub(crate) fn check_resolution(resolution: usize) -> Result<GridSize, Refusal> {
    if !(1..=interlock_solver::MAX_SOLVER_DIM).contains(&resolution) {
        return Err(Refusal::unprocessable(format!(
            "{resolution} voxels along the longest side: give 1 to {}",
            interlock_solver::MAX_SOLVER_DIM
        )));
    }
    Ok(GridSize::Resolution(resolution))
}

/// Voxelises the last opened mesh at `resolution` without optimisation (the quick preview)
/// and makes it the current shape, the mesh shown over it.
pub(crate) fn voxelize_current_mesh(studio: &Studio, resolution: usize) -> Result<Verdict, Refusal> {
    voxelize_mesh_into(studio, resolution, false, 1, &|_| {})
}

/// [`voxelize_current_mesh`] with the grid search and deformation when `optimize` (slow: run
/// as a job, `stage` reporting).
pub(crate) fn voxelize_mesh_into(
    studio: &Studio,
    resolution: usize,
    optimize: bool,
    seed: u64,
    stage: &dyn Fn(interlock_deform::Stage),
) -> Result<Verdict, Refusal> {
    let size = check_resolution(resolution)?;
    let Some((mesh, name)) = lock(&studio.mesh).clone() else {
        return Err(Refusal::unprocessable("open a mesh first"));
    };
    // The studio's longest job bounds a voxelisation too.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs_f64(studio.options.max_seconds);
    let v = voxelize_mesh(&mesh, &name, size, optimize, seed, stage, Some(deadline))
        .map_err(|e| Refusal::unprocessable(e.to_string()))?;
    check_cells(v.shape.dims().as_array(), &studio.options)?;
    let mut verdict = set_current(studio, v.shape, &name, Some(v.placed_mesh))?;
    verdict.voxelize = Some(v.report);
    // The current puzzle's verdict says how it was voxelised too.
    if let Some(c) = lock(&studio.current).as_mut() {
        c.verdict.voxelize = verdict.voxelize.clone();
    }
    Ok(verdict)
}

/// The page's gap and voxel size, or why they cannot be printed.
fn check_sizes(gap: f64, voxel_mm: f64) -> Result<(), Refusal> {
    if !(0.0..0.5).contains(&gap) {
        return Err(Refusal::bad(format!("gap {gap}: give a fraction of the voxel from 0 up to 0.5")));
    }
    if !interlock_print::VOXEL_MM_RANGE.contains(&voxel_mm) {
        return Err(Refusal::bad(format!("voxel size {voxel_mm} mm: give 0.001 to 100000")));
    }
    Ok(())
}

/// Voxel meshes with `gap` (a fraction of a voxel taken off every side) at `voxel_mm` per voxel.
fn piece_meshes(puzzle: &Puzzle, gap: f64, voxel_mm: f64) -> Result<Vec<TriMesh>, Refusal> {
    check_sizes(gap, voxel_mm)?;
    let scale = voxel_mm / puzzle.voxel_size()[0];
    (0..puzzle.num_pieces())
        .map(|p| {
            piece_mesh(puzzle, p, gap)
                .map(|m| m.map_positions(|v| v.map(|c| c * scale)))
                .map_err(|e| Refusal::unprocessable(e.to_string()))
        })
        .collect()
}

/// The smooth pieces of `puzzle` cut from `mesh` (its placed mesh) with the page's gap, in one
/// 3MF at the page's voxel size, with the mechanical check of `interlock export --mesh`: a
/// piece that fails still downloads (the user sees why and decides), the reasons in `check`.
fn smooth_download(puzzle: &Puzzle, mesh: &TriMesh, name: &str, query: ExportQuery) -> Result<Download, Refusal> {
    check_sizes(query.gap, query.voxel_mm)?;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs_f64(EXPORT_SECONDS);
    let cut = interlock_boolean::checked_smooth_pieces(puzzle, mesh, query.gap, name, Some(deadline))
        .map_err(|e| Refusal::unprocessable(format!("cutting smooth pieces: {e}")))?;
    let scale = query.voxel_mm / puzzle.voxel_size()[0];
    let scaled: Vec<TriMesh> = cut.pieces.into_iter().map(|m| m.map_positions(|v| v.map(|c| c * scale))).collect();
    let named: Vec<(String, &TriMesh)> =
        scaled.iter().enumerate().map(|(i, m)| (format!("smooth_piece{}", i + 1), m)).collect();
    let bytes = write_3mf(&named).map_err(|e| Refusal::unprocessable(e.to_string()))?;
    let failures: Vec<String> = cut
        .record
        .pieces
        .iter()
        .filter(|p| !p.passes)
        .map(|p| format!("smooth piece {}: {}", p.piece, p.reasons.join(", ")))
        .collect();
    let check = if failures.is_empty() { "ok".to_string() } else { failures.join("; ") };
    Ok(Download {
        file_name: format!("{name}-smooth.3mf"),
        media_type: "model/3mf",
        bytes,
        check: Some(check.chars().map(|c| if c.is_ascii() && !c.is_ascii_control() { c } else { '?' }).collect()),
    })
}

/// Longest a download may take to make (the smooth pieces' booleans): a request is not a job.
const EXPORT_SECONDS: f64 = 120.0;

/// A download: its file name, media type and bytes.
pub(crate) struct Download {
    pub(crate) file_name: String,
    pub(crate) media_type: &'static str,
    pub(crate) bytes: Vec<u8>,
    /// The mechanical check of smooth pieces: `ok`, or why a piece fails (ASCII, for a header).
    pub(crate) check: Option<String>,
}

/// What the export options of the page ask for.
#[derive(Clone, Copy, Debug, serde::Deserialize)]
pub(crate) struct ExportQuery {
    #[serde(default = "default_gap")]
    pub(crate) gap: f64,
    #[serde(default = "default_voxel_mm")]
    pub(crate) voxel_mm: f64,
    /// The piece of an STL (1-based).
    #[serde(default)]
    pub(crate) piece: Option<usize>,
}

fn default_gap() -> f64 {
    interlock_mesh::DEFAULT_TOLERANCE
}

fn default_voxel_mm() -> f64 {
    10.0
}

/// The current puzzle as `kind`: `puz`, `xmpuzzle`, `report` (JSON), `png`, `3mf` (every
/// piece), `stl` (one piece).
pub(crate) fn export(studio: &Studio, kind: &str, query: ExportQuery) -> Result<Download, Refusal> {
    let guard = lock(&studio.current);
    let Some(current) = guard.as_ref() else {
        return Err(Refusal { status: 409, message: "there is no puzzle yet: make or open one first".into() });
    };
    let puzzle = &current.puzzle;
    let name = &current.name;
    let download =
        |ext: &str, media_type, bytes| Download { file_name: format!("{name}.{ext}"), media_type, bytes, check: None };
    Ok(match kind {
        "puz" => download("puz", "text/plain; charset=utf-8", puzzle_to_string(puzzle).into_bytes()),
        "xmpuzzle" => {
            let xm = interlock_xmpuzzle::XmPuzzle::from_puzzle(puzzle, name);
            download("xmpuzzle", "application/gzip", interlock_xmpuzzle::write_xmpuzzle(&xm))
        }
        "report" => {
            let report = ReportDownload { verdict: current.verdict.clone(), plan: current.view.plan().clone() };
            download("json", "application/json", interlock_output::report_json(&report).into_bytes())
        }
        "png" => {
            let frame = Frame::fitted(puzzle, Scene::assembled(puzzle));
            let png = render_png(puzzle, &frame, 900, 700)
                .ok_or_else(|| Refusal::unprocessable("the picture could not be drawn"))?;
            download("png", "image/png", png)
        }
        "3mf" => {
            let meshes = piece_meshes(puzzle, query.gap, query.voxel_mm)?;
            let named: Vec<(String, &TriMesh)> =
                meshes.iter().enumerate().map(|(i, m)| (format!("piece{}", i + 1), m)).collect();
            let bytes = write_3mf(&named).map_err(|e| Refusal::unprocessable(e.to_string()))?;
            download("3mf", "model/3mf", bytes)
        }
        "stl" => {
            let k = puzzle.num_pieces();
            let piece = query.piece.unwrap_or(1);
            if !(1..=k).contains(&piece) {
                return Err(Refusal::bad(format!("piece {piece}: the puzzle has pieces 1 to {k}")));
            }
            let meshes = piece_meshes(puzzle, query.gap, query.voxel_mm)?;
            let bytes = write_stl(&meshes[piece - 1]).map_err(|e| Refusal::unprocessable(e.to_string()))?;
            Download { file_name: format!("{name}-piece{piece}.stl"), media_type: "model/stl", bytes, check: None }
        }
        "smooth3mf" => {
            let Some(mesh) = current.mesh.as_ref() else {
                return Err(Refusal {
                    status: 409,
                    message:
                        "smooth pieces are cut from a mesh: open an OBJ, STL, PLY or 3MF and design from its voxels"
                            .into(),
                });
            };
            smooth_download(puzzle, mesh, name, query)?
        }
        other => {
            return Err(Refusal {
                status: 404,
                message: format!("no export {other:?}: puz, xmpuzzle, report, png, 3mf, stl, smooth3mf"),
            });
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extensions_are_taken_from_a_fixed_list_and_names_lose_their_folders() {
        assert_eq!(known_extension("Cow.OBJ.gz"), Some("obj.gz"));
        assert_eq!(known_extension("a.puz"), Some("puz"));
        assert_eq!(known_extension("x.xmpuzzle"), Some("xmpuzzle"));
        assert_eq!(known_extension("evil.sh"), None);
        assert_eq!(known_extension("puz"), None);
        assert_eq!(shown_name("../../etc/passwd"), "passwd");
        assert_eq!(shown_name("C:\\x\\y.vol"), "y.vol");
        assert_eq!(stem("cow.obj.gz"), "cow");
        assert_eq!(stem(".hidden"), "puzzle");
        assert_eq!(clean_name("  a\r\nSet-Cookie: x  "), "aSet-Cookie: x");
        assert_eq!(clean_name("\u{7}\t"), "puzzle");
    }

    #[test]
    fn downloads_name_any_file_in_a_header_value() {
        assert_eq!(content_disposition("cube.puz"), "attachment; filename=\"cube.puz\"");
        assert_eq!(
            content_disposition("Kuh-é.puz"),
            "attachment; filename=\"Kuh-_.puz\"; filename*=UTF-8''Kuh-%C3%A9.puz"
        );
        assert_eq!(
            content_disposition("日本.vol"),
            "attachment; filename=\"__.vol\"; filename*=UTF-8''%E6%97%A5%E6%9C%AC.vol"
        );
        assert_eq!(
            content_disposition("a\"b\\c d.puz"),
            "attachment; filename=\"a_b_c d.puz\"; filename*=UTF-8''a%22b%5Cc%20d.puz"
        );
        // Whatever the name (the studio removes control characters first), the value is one
        // a header can carry.
        for name in ["<img src=x onerror=alert(1)>.vol", "x\u{0}y", "ü\u{7f}", "\u{1F600}"] {
            assert!(axum::http::HeaderValue::from_str(&content_disposition(name)).is_ok(), "{name:?}");
        }
    }
}
