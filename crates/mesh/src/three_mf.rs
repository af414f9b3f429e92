//! Reading 3MF: the meshes of every `.model` part of the archive, one per `<object>`.
//!
//! Written here rather than with `threemf::read` (still used to write): that one deserialises
//! a whole model into memory before anything can be counted, so a model of tens of millions of
//! tiny `<triangle/>` elements took gigabytes. This reader streams the XML (quick-xml) and
//! stops at the element that takes the vertices over [`MAX_VERTICES`] or the triangles over
//! [`MAX_TRIANGLES`]; the archive's declared sizes are checked against [`MAX_UNPACKED`] first
//! and each part is read no further than it declares (the zip reader's own bound), so a lying
//! archive is refused too. Components, build transforms and materials are not read (as before:
//! Interlock takes the shape, not the print settings).

use std::io::{BufReader, Cursor};

use quick_xml::events::{BytesStart, Event};

use crate::budget::{MAX_UNPACKED, MAX_VERTICES};
use crate::{MAX_TRIANGLES, MeshError, Point};

/// One object's vertices and triangles.
type Soup = (Vec<Point>, Vec<[u32; 3]>);

fn parse_error(message: impl std::fmt::Display) -> MeshError {
    MeshError::Parse(format!("not a readable 3MF file: {message}"))
}

/// The objects' meshes of the 3MF archive `bytes`.
///
/// # Errors
/// [`MeshError::TooLarge`], [`MeshError::TooManyVertices`], [`MeshError::OverTriangleBudget`]
/// past a budget; [`MeshError::Parse`] for anything that is not a readable 3MF file.
pub(crate) fn read_3mf(bytes: &[u8]) -> Result<Vec<Soup>, MeshError> {
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).map_err(parse_error)?;
    match archive.decompressed_size() {
        Some(n) if n <= u128::from(MAX_UNPACKED) => {}
        Some(_) => return Err(MeshError::TooLarge { max_bytes: MAX_UNPACKED }),
        None => return Err(parse_error("the archive does not declare its sizes; refusing to unpack it blind")),
    }
    let mut counts = Counts::default();
    let mut parts = Vec::new();
    for i in 0..archive.len() {
        let file = archive.by_index(i).map_err(parse_error)?;
        if !file.name().map_err(parse_error)?.ends_with(".model") {
            continue;
        }
        read_model(BufReader::new(file), &mut counts, &mut parts)?;
    }
    if parts.is_empty() {
        return Err(parse_error("no mesh in any model part"));
    }
    Ok(parts)
}

/// Vertices and triangles of the whole archive so far.
#[derive(Default)]
struct Counts {
    vertices: usize,
    triangles: usize,
}

impl Counts {
    fn add_vertex(&mut self) -> Result<(), MeshError> {
        self.vertices += 1;
        if self.vertices > MAX_VERTICES { Err(MeshError::TooManyVertices { max: MAX_VERTICES }) } else { Ok(()) }
    }

    fn add_triangle(&mut self) -> Result<(), MeshError> {
        self.triangles += 1;
        if self.triangles > MAX_TRIANGLES { Err(MeshError::OverTriangleBudget { max: MAX_TRIANGLES }) } else { Ok(()) }
    }
}

fn attribute<T: std::str::FromStr>(e: &BytesStart, name: &[u8]) -> Result<T, MeshError> {
    // Without the duplicate check: it is quadratic in the attributes of one element.
    for a in e.attributes().with_checks(false) {
        let a = a.map_err(parse_error)?;
        if a.key.local_name().as_ref() == name {
            let text = std::str::from_utf8(&a.value).map_err(parse_error)?;
            return text.trim().parse().map_err(|_| {
                parse_error(format!("attribute {}={text:?} is not a number", String::from_utf8_lossy(name)))
            });
        }
    }
    Err(parse_error(format!(
        "<{}> without {}",
        String::from_utf8_lossy(e.local_name().as_ref()),
        String::from_utf8_lossy(name)
    )))
}

/// Adds the meshes of one model part to `parts`.
fn read_model(source: impl std::io::BufRead, counts: &mut Counts, parts: &mut Vec<Soup>) -> Result<(), MeshError> {
    let mut reader = quick_xml::Reader::from_reader(source);
    let mut buf = Vec::new();
    // The mesh being read, if inside a <mesh>.
    let mut mesh: Option<Soup> = None;
    loop {
        let event = reader.read_event_into(&mut buf).map_err(parse_error)?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(event, Event::Empty(_));
                match e.local_name().as_ref() {
                    b"mesh" if !empty => mesh = Some((Vec::new(), Vec::new())),
                    b"vertex" if mesh.is_some() => {
                        counts.add_vertex()?;
                        let p = [attribute(e, b"x")?, attribute(e, b"y")?, attribute(e, b"z")?];
                        if let Some(m) = mesh.as_mut() {
                            m.0.push(p);
                        }
                    }
                    b"triangle" if mesh.is_some() => {
                        counts.add_triangle()?;
                        let t = [attribute(e, b"v1")?, attribute(e, b"v2")?, attribute(e, b"v3")?];
                        if let Some(m) = mesh.as_mut() {
                            m.1.push(t);
                        }
                    }
                    _ => {}
                }
            }
            Event::End(ref e) if e.local_name().as_ref() == b"mesh" => {
                if let Some(m) = mesh.take() {
                    parts.push(m);
                }
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    if mesh.is_some() {
        return Err(parse_error("a <mesh> is not closed"));
    }
    Ok(())
}
