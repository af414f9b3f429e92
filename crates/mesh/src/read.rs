//! Reading meshes: OBJ (tobj), STL ASCII and binary (stl_io), PLY ASCII and binary (ply-rs-bw)
//! and 3MF (threemf), chosen by the file extension, each also gzip-compressed (`.obj.gz`, flate2). Every reader ends in [`TriMesh::new`], so a
//! mesh that is empty, has NaN coordinates or only degenerate triangles is refused the same way
//! whatever its format. Polygons are fan-triangulated.

use std::io::Cursor;
use std::path::Path;

use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{Property, PropertyAccess, PropertyAccessResult};

use crate::budget::{MAX_UNPACKED, check_counted, gate_for, read_counted};
use crate::error::in_file;
use crate::three_mf::read_3mf;
use crate::{MAX_TRIANGLES, MeshError, Point, TriMesh};

/// Reads the mesh at `path`.
///
/// # Errors
/// [`MeshError::InFile`] naming `path`, around [`MeshError::UnknownFormat`] for another
/// extension, [`MeshError::Io`] or [`MeshError::Parse`] when the file cannot be read, or a
/// validation error of [`TriMesh::new`] ([`MeshError::root`] gives the cause alone).
pub fn read_mesh(path: &Path) -> Result<TriMesh, MeshError> {
    in_file(
        path,
        read_soups(path).and_then(|soups| {
            let (positions, triangles) = merge(soups);
            TriMesh::new(positions, triangles)
        }),
    )
}

/// Reads the separate objects of the file at `path`: the objects of a 3MF file or the
/// objects/groups of an OBJ file (one mesh for STL and PLY), each validated as [`read_mesh`]
/// validates the whole, so a file of several pieces gives one mesh per piece.
///
/// # Errors
/// As [`read_mesh`], for the file or any of its objects.
pub fn read_mesh_parts(path: &Path) -> Result<Vec<TriMesh>, MeshError> {
    in_file(path, read_soups(path).and_then(|soups| soups.into_iter().map(|(p, t)| TriMesh::new(p, t)).collect()))
}

/// Parses mesh file contents in `format` (`obj`, `stl`, `ply` or `3mf`), as [`read_mesh`] does
/// for a file; the errors then name no file.
///
/// # Errors
/// As [`read_mesh`], without [`MeshError::InFile`].
pub fn parse_mesh(bytes: &[u8], format: &str) -> Result<TriMesh, MeshError> {
    let (positions, triangles) = merge(parse_soups(bytes, format)?);
    TriMesh::new(positions, triangles)
}

/// The mesh format of `path` by its extension (`obj`, `stl`, `ply`, `3mf`, lower case), looking
/// through a `.gz` suffix, and whether it is gzip-compressed; `None` for other files.
pub fn mesh_format(path: &Path) -> Option<(String, bool)> {
    let name = path.file_name()?.to_string_lossy().to_lowercase();
    let (inner, gz) = match name.strip_suffix(".gz") {
        Some(inner) => (inner.to_string(), true),
        None => (name, false),
    };
    let ext = Path::new(&inner).extension()?.to_string_lossy().to_string();
    matches!(ext.as_str(), "obj" | "stl" | "ply" | "3mf").then_some((ext, gz))
}

/// The file's bytes, unpacked and counted by its format's gate within the budgets of
/// [`crate::budget`] (a plain file over [`MAX_UNPACKED`] is refused by its size, unread).
fn read_soups(path: &Path) -> Result<Vec<Soup>, MeshError> {
    let Some((ext, gz)) = mesh_format(path) else {
        let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
        return Err(MeshError::UnknownFormat(ext));
    };
    let file = std::fs::File::open(path)?;
    let mut gate = gate_for(&ext);
    let bytes = if gz {
        read_counted(flate2::read::MultiGzDecoder::new(std::io::BufReader::new(file)), gate.as_mut(), Some("gzip"))?
    } else {
        if file.metadata()?.len() > MAX_UNPACKED {
            return Err(MeshError::TooLarge { max_bytes: MAX_UNPACKED });
        }
        read_counted(file, gate.as_mut(), None)?
    };
    parse_counted(&bytes, &ext)
}

/// Parses bytes the format's gate has already counted.
fn parse_counted(bytes: &[u8], format: &str) -> Result<Vec<Soup>, MeshError> {
    let named = MeshError::Parse;
    Ok(match format {
        "obj" => obj(bytes).map_err(named)?,
        "stl" => vec![stl(bytes).map_err(named)?],
        "ply" => vec![ply(bytes)?],
        "3mf" => read_3mf(bytes)?,
        other => return Err(MeshError::UnknownFormat(other.to_string())),
    })
}

fn parse_soups(bytes: &[u8], format: &str) -> Result<Vec<Soup>, MeshError> {
    check_counted(bytes, gate_for(format).as_mut())?;
    parse_counted(bytes, format)
}

type Soup = (Vec<Point>, Vec<[u32; 3]>);

/// One soup of all `parts`, indices shifted.
fn merge(parts: Vec<Soup>) -> Soup {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for (p, t) in parts {
        let base = positions.len() as u32;
        positions.extend(p);
        triangles.extend(t.into_iter().map(|t| t.map(|i| i + base)));
    }
    (positions, triangles)
}

fn fan(polygon: &[u32], triangles: &mut Vec<[u32; 3]>) {
    for k in 1..polygon.len().saturating_sub(1) {
        triangles.push([polygon[0], polygon[k], polygon[k + 1]]);
    }
}

fn obj(bytes: &[u8]) -> Result<Vec<Soup>, String> {
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let (models, _) = tobj::load_obj_buf(&mut Cursor::new(bytes), &options, |_| Ok(Default::default()))
        .map_err(|e| format!("not a readable OBJ file: {e}"))?;
    Ok(models
        .into_iter()
        .map(|m| {
            let positions = m.mesh.positions.chunks_exact(3).map(|c| [c[0] as f64, c[1] as f64, c[2] as f64]).collect();
            let triangles = m.mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
            (positions, triangles)
        })
        .collect())
}

fn stl(bytes: &[u8]) -> Result<Soup, String> {
    let mesh = stl_io::read_stl(&mut Cursor::new(bytes)).map_err(|e| format!("not a readable STL file: {e}"))?;
    let positions = mesh.vertices.iter().map(|v| [v[0] as f64, v[1] as f64, v[2] as f64]).collect();
    let triangles = mesh.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect();
    Ok((positions, triangles))
}

/// A PLY vertex: its coordinates, as they are read (the parser's default element, a hash map
/// per vertex, took hundreds of bytes each).
#[derive(Default)]
struct PlyVertex {
    p: [f64; 3],
    /// Which of x, y, z were numbers.
    set: u8,
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        PlyVertex::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let axis = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return PropertyAccessResult::Ignored,
        };
        let Some(v) = scalar(&property) else { return PropertyAccessResult::Ignored };
        self.p[axis] = v;
        self.set |= 1 << axis;
        PropertyAccessResult::Set
    }
}

/// A PLY face: its vertex indices, or why they cannot be used.
#[derive(Default)]
struct PlyFace {
    indices: Vec<u32>,
    error: Option<String>,
    seen: bool,
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        PlyFace::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        if name != "vertex_indices" && name != "vertex_index" {
            return PropertyAccessResult::Ignored;
        }
        self.seen = true;
        // A negative index is an error, not vertex 0 (it once was clamped there).
        let signed = |l: &mut dyn Iterator<Item = i64>| -> Result<Vec<u32>, String> {
            l.map(|i| u32::try_from(i).map_err(|_| format!("PLY face with the negative vertex index {i}"))).collect()
        };
        let indices = match property {
            Property::ListInt(l) => signed(&mut l.iter().map(|&i| i64::from(i))),
            Property::ListUInt(l) => Ok(l),
            Property::ListShort(l) => signed(&mut l.iter().map(|&i| i64::from(i))),
            Property::ListUShort(l) => Ok(l.iter().map(|&i| u32::from(i)).collect()),
            Property::ListChar(l) => signed(&mut l.iter().map(|&i| i64::from(i))),
            Property::ListUChar(l) => Ok(l.iter().map(|&i| u32::from(i)).collect()),
            _ => Err("PLY vertex_indices is not an integer list".into()),
        };
        match indices {
            Ok(i) => self.indices = i,
            Err(e) => self.error = Some(e),
        }
        PropertyAccessResult::Set
    }
}

/// Any other element, read past and forgotten.
struct PlySkip;

impl PropertyAccess for PlySkip {
    fn new() -> Self {
        PlySkip
    }
}

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

/// A PLY file (ASCII or binary) whose header [`crate::budget::PlyGate`] has checked: vertices
/// and faces into compact structs, other elements skipped.
fn ply(bytes: &[u8]) -> Result<Soup, MeshError> {
    let unreadable = |e: std::io::Error| MeshError::Parse(format!("not a readable PLY file: {e}"));
    let mut reader = Reader::new(std::io::BufReader::new(Cursor::new(bytes)));
    let header = Parser::<PlySkip>::new().read_header(&mut reader).map_err(|e| unreadable(e.into()))?;
    let mut positions: Option<Vec<Point>> = None;
    let mut triangles = Vec::new();
    for element in header.elements.values() {
        match element.name.as_str() {
            "vertex" => {
                let vertices = Parser::<PlyVertex>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(|e| unreadable(e.into()))?;
                let mut p = Vec::with_capacity(vertices.len());
                for v in vertices {
                    if v.set != 0b111 {
                        let missing = ["x", "y", "z"][(0..3).find(|a| v.set & 1 << a == 0).unwrap_or(0)];
                        return Err(MeshError::Parse(format!("PLY vertex without a numeric {missing}")));
                    }
                    p.push(v.p);
                }
                positions = Some(p);
            }
            "face" => {
                let faces = Parser::<PlyFace>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(|e| unreadable(e.into()))?;
                // Counted before the triangles are made: a face of n indices is n − 2 of them.
                let count: usize = faces.iter().map(|f| f.indices.len().saturating_sub(2)).sum();
                if count > MAX_TRIANGLES {
                    return Err(MeshError::TooManyTriangles { found: count, max: MAX_TRIANGLES });
                }
                triangles.reserve(count);
                for f in faces {
                    if let Some(e) = f.error {
                        return Err(MeshError::Parse(e));
                    }
                    if !f.seen {
                        return Err(MeshError::Parse("PLY face without vertex_indices".into()));
                    }
                    fan(&f.indices, &mut triangles);
                }
            }
            _ => {
                Parser::<PlySkip>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(|e| unreadable(e.into()))?;
            }
        }
    }
    let positions = positions.ok_or_else(|| MeshError::Parse("PLY file without a vertex element".into()))?;
    Ok((positions, triangles))
}
