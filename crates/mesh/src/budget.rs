//! What reading a mesh file may cost, checked while its bytes arrive, before any parser
//! allocates for them.
//!
//! A small file can claim a huge mesh: 1.5 MB of gzip unpack to 134 million `f 1 2 3` lines,
//! and a PLY header can announce 178 million vertices in a few bytes. The parsers (tobj,
//! ply-rs, stl_io) allocate for what they read, so such a file used to exhaust memory before
//! [`TriMesh::new`](crate::TriMesh::new) could count its triangles. Here every file is read in
//! chunks (through gzip when it is compressed) into at most [`MAX_UNPACKED`] bytes, and a
//! `Gate` for its format counts what each chunk adds: vertex and face lines of OBJ and ASCII
//! STL, the element counts of a PLY header, the count in a binary STL header. The read stops
//! at the first chunk that takes a count over [`MAX_VERTICES`] or
//! [`MAX_TRIANGLES`], so no input costs more than its budget whatever it
//! claims. (3MF is counted by its own streaming reader, `three_mf`.)

use std::io::Read;

use crate::{MAX_TRIANGLES, MeshError};

/// Most bytes a mesh file may hold, after gzip or zip unpacking: a file that unpacks to more is
/// refused rather than read (a gzip bomb). A 5 M-triangle OBJ takes about 250 MB.
pub const MAX_UNPACKED: u64 = 1 << 30;

/// Most vertices (and normals, texture coordinates) a mesh file may list: three per triangle
/// of the largest triangle soup.
pub const MAX_VERTICES: usize = 3 * MAX_TRIANGLES;

/// Counts what a format's bytes will make, chunk by chunk.
pub(crate) trait Gate {
    /// Takes the next `chunk` of the file.
    ///
    /// # Errors
    /// When what was read so far is over a budget.
    fn feed(&mut self, chunk: &[u8]) -> Result<(), MeshError>;

    /// Called with the whole file once it is read.
    ///
    /// # Errors
    /// When the whole is over a budget.
    fn finish(&mut self, _all: &[u8]) -> Result<(), MeshError> {
        Ok(())
    }
}

/// No counting (a format whose reader counts for itself).
pub(crate) struct Open;

impl Gate for Open {
    fn feed(&mut self, _: &[u8]) -> Result<(), MeshError> {
        Ok(())
    }
}

/// Reads `source` to its end within [`MAX_UNPACKED`] bytes, each chunk through `gate`.
/// `unpack` names the decompression for its error (`gzip`), `None` for a plain file.
///
/// # Errors
/// [`MeshError::TooLarge`], the gate's error, or the read's ([`MeshError::Io`], or
/// [`MeshError::Parse`] for data that does not unpack).
pub(crate) fn read_counted(
    mut source: impl Read,
    gate: &mut dyn Gate,
    unpack: Option<&str>,
) -> Result<Vec<u8>, MeshError> {
    let mut out = Vec::new();
    let mut chunk = vec![0u8; 1 << 20];
    loop {
        let n = match source.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => {
                return Err(match unpack {
                    Some(format) => MeshError::Parse(format!("not valid {format} data ({e})")),
                    None => e.into(),
                });
            }
        };
        if out.len() as u64 + n as u64 > MAX_UNPACKED {
            return Err(MeshError::TooLarge { max_bytes: MAX_UNPACKED });
        }
        gate.feed(&chunk[..n])?;
        interlock_model::bounded::reserve_within(&mut out, n, MAX_UNPACKED as usize);
        out.extend_from_slice(&chunk[..n]);
    }
    gate.finish(&out)?;
    Ok(out)
}

/// Counts `bytes` whole through `gate` (a file already in memory).
///
/// # Errors
/// As [`read_counted`].
pub(crate) fn check_counted(bytes: &[u8], gate: &mut dyn Gate) -> Result<(), MeshError> {
    if bytes.len() as u64 > MAX_UNPACKED {
        return Err(MeshError::TooLarge { max_bytes: MAX_UNPACKED });
    }
    gate.feed(bytes)?;
    gate.finish(bytes)
}

/// What a line's first word adds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Adds {
    /// One vertex (or normal, texture coordinate).
    Vertex,
    /// One triangle.
    Triangle,
    /// A polygon of the line's remaining words: words − 2 triangles.
    Polygon,
}

/// Counts the lines of a line-based format by their first word: OBJ (`v`, `vn`, `vt` a vertex
/// each, `f` a polygon) and ASCII STL (`vertex`, `facet`). A byte-at-a-time state machine, so
/// a line split between chunks counts once and nothing is buffered.
pub(crate) struct LineGate {
    words: &'static [(&'static [u8], Adds)],
    vertices: usize,
    triangles: usize,
    /// The first word so far (longer ones are no keyword).
    word: [u8; 8],
    word_len: usize,
    /// `None` while in the first word; then what the line adds.
    adds: Option<Option<Adds>>,
    /// Words after the first, and whether a word is being read (polygon lines).
    polygon_words: usize,
    in_word: bool,
}

impl LineGate {
    fn new(words: &'static [(&'static [u8], Adds)]) -> LineGate {
        LineGate {
            words,
            vertices: 0,
            triangles: 0,
            word: [0; 8],
            word_len: 0,
            adds: None,
            polygon_words: 0,
            in_word: false,
        }
    }

    /// The gate of OBJ files.
    pub(crate) fn obj() -> LineGate {
        LineGate::new(&[(b"v", Adds::Vertex), (b"vn", Adds::Vertex), (b"vt", Adds::Vertex), (b"f", Adds::Polygon)])
    }

    /// The gate of ASCII STL files.
    pub(crate) fn ascii_stl() -> LineGate {
        LineGate::new(&[(b"vertex", Adds::Vertex), (b"facet", Adds::Triangle)])
    }

    fn end_word(&mut self) {
        let word = &self.word[..self.word_len];
        let adds = self.words.iter().find(|(w, _)| *w == word).map(|&(_, a)| a);
        match adds {
            Some(Adds::Vertex) => self.vertices += 1,
            Some(Adds::Triangle) => self.triangles += 1,
            _ => {}
        }
        self.adds = Some(adds);
    }

    fn end_line(&mut self) {
        if self.adds.is_none() && self.word_len > 0 {
            self.end_word();
        }
        if self.adds == Some(Some(Adds::Polygon)) {
            self.triangles += self.polygon_words.saturating_sub(2);
        }
        self.word_len = 0;
        self.adds = None;
        self.polygon_words = 0;
        self.in_word = false;
    }

    fn check(&self) -> Result<(), MeshError> {
        if self.vertices > MAX_VERTICES {
            return Err(MeshError::TooManyVertices { max: MAX_VERTICES });
        }
        if self.triangles > MAX_TRIANGLES {
            return Err(MeshError::OverTriangleBudget { max: MAX_TRIANGLES });
        }
        Ok(())
    }
}

impl Gate for LineGate {
    fn feed(&mut self, chunk: &[u8]) -> Result<(), MeshError> {
        for &b in chunk {
            let space = b == b' ' || b == b'\t' || b == b'\r';
            if b == b'\n' {
                self.end_line();
                continue;
            }
            match self.adds {
                None if space => {
                    if self.word_len > 0 {
                        self.end_word();
                    }
                }
                None => {
                    if self.word_len < self.word.len() {
                        self.word[self.word_len] = b;
                    }
                    // A word longer than the buffer is no keyword: make it not match.
                    self.word_len = (self.word_len + 1).min(self.word.len());
                }
                Some(Some(Adds::Polygon)) => {
                    if space {
                        self.in_word = false;
                    } else if !self.in_word {
                        self.in_word = true;
                        self.polygon_words += 1;
                    }
                }
                Some(_) => {}
            }
        }
        self.check()
    }

    fn finish(&mut self, _: &[u8]) -> Result<(), MeshError> {
        self.end_line();
        self.check()
    }
}

/// STL, ASCII or binary (which one is known only at the end: binary files may start with
/// `solid` too): ASCII lines are counted as they come; a binary file's count (its header's,
/// which must match its length) is checked at the end.
pub(crate) struct StlGate {
    ascii: LineGate,
}

impl StlGate {
    pub(crate) fn new() -> StlGate {
        StlGate { ascii: LineGate::ascii_stl() }
    }
}

impl Gate for StlGate {
    fn feed(&mut self, chunk: &[u8]) -> Result<(), MeshError> {
        self.ascii.feed(chunk)
    }

    fn finish(&mut self, all: &[u8]) -> Result<(), MeshError> {
        self.ascii.finish(all)?;
        if self.ascii.triangles == 0
            && let Some(count) = all.get(80..84)
        {
            let claimed = u32::from_le_bytes([count[0], count[1], count[2], count[3]]) as usize;
            if claimed > MAX_TRIANGLES {
                return Err(MeshError::TooManyTriangles { found: claimed, max: MAX_TRIANGLES });
            }
        }
        Ok(())
    }
}

/// PLY: the element counts its header announces, checked as soon as the header is in (the
/// data after it can only hold fewer). Vertices within [`MAX_VERTICES`], faces within
/// [`MAX_TRIANGLES`] (every face is a triangle at least), and no element with more entries
/// than bytes after the header or with no properties (a reader would loop over nothing).
pub(crate) struct PlyGate {
    head: Vec<u8>,
    checked: bool,
}

/// An element a PLY header announces: its name, count and number of properties.
type PlyElement = (String, u64, usize);

/// Longest PLY header read (comments included).
const MAX_PLY_HEADER: usize = 1 << 16;

impl PlyGate {
    pub(crate) fn new() -> PlyGate {
        PlyGate { head: Vec::new(), checked: false }
    }

    /// The announced elements `(name, count, properties)` of a complete header, with the
    /// header's length; `None` while the header is not complete.
    fn header(head: &[u8]) -> Option<(Vec<PlyElement>, usize)> {
        let end = head.windows(10).position(|w| w == b"end_header")?;
        let text = String::from_utf8_lossy(&head[..end]);
        let mut elements: Vec<PlyElement> = Vec::new();
        for line in text.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            match words.as_slice() {
                ["element", name, count, ..] => {
                    // A count that is no number is the parser's to refuse; u64::MAX here.
                    elements.push((name.to_string(), count.parse::<u64>().unwrap_or(u64::MAX), 0));
                }
                ["property", ..] => {
                    if let Some(e) = elements.last_mut() {
                        e.2 += 1;
                    }
                }
                _ => {}
            }
        }
        Some((elements, end + "end_header".len()))
    }

    fn check(elements: &[PlyElement], data: Option<usize>) -> Result<(), MeshError> {
        for (name, count, properties) in elements {
            let count = *count;
            let over = |max: usize| count > max as u64;
            if name == "vertex" && over(MAX_VERTICES) {
                return Err(MeshError::TooManyVertices { max: MAX_VERTICES });
            }
            if name == "face" && over(MAX_TRIANGLES) {
                return Err(MeshError::TooManyTriangles {
                    found: usize::try_from(count).unwrap_or(usize::MAX),
                    max: MAX_TRIANGLES,
                });
            }
            if count > 0 && *properties == 0 {
                return Err(MeshError::Parse(format!("PLY element {name} has {count} entries but no properties")));
            }
            if let Some(data) = data
                && count > data as u64
            {
                return Err(MeshError::Parse(format!(
                    "PLY element {name} claims {count} entries in {data} bytes of data"
                )));
            }
        }
        Ok(())
    }
}

impl Gate for PlyGate {
    fn feed(&mut self, chunk: &[u8]) -> Result<(), MeshError> {
        if self.checked || self.head.len() >= MAX_PLY_HEADER {
            return Ok(());
        }
        let take = chunk.len().min(MAX_PLY_HEADER - self.head.len());
        self.head.extend_from_slice(&chunk[..take]);
        if let Some((elements, _)) = PlyGate::header(&self.head) {
            self.checked = true;
            PlyGate::check(&elements, None)?;
        }
        Ok(())
    }

    fn finish(&mut self, all: &[u8]) -> Result<(), MeshError> {
        let head = &all[..all.len().min(MAX_PLY_HEADER)];
        match PlyGate::header(head) {
            Some((elements, end)) => PlyGate::check(&elements, Some(all.len().saturating_sub(end))),
            None => Ok(()),
        }
    }
}

/// The gate of `format` (`obj`, `stl`, `ply`; 3MF counts in its own reader).
pub(crate) fn gate_for(format: &str) -> Box<dyn Gate> {
    match format {
        "obj" => Box::new(LineGate::obj()),
        "stl" => Box::new(StlGate::new()),
        "ply" => Box::new(PlyGate::new()),
        _ => Box::new(Open),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(gate: &mut LineGate, text: &[u8], chunk: usize) -> (usize, usize) {
        for c in text.chunks(chunk) {
            gate.feed(c).expect("within budget");
        }
        gate.finish(text).expect("within budget");
        (gate.vertices, gate.triangles)
    }

    #[test]
    fn obj_lines_count_the_same_however_the_file_is_cut() {
        let text = b"# a comment with f 1 2 3\nv 0 0 0\r\nv 1 0 0\n  v 0 1 0\nvn 0 0 1\nvt 0 0\nf 1 2 3\nf 1/1 2/2 3/3 1/1\nfoo 1 2 3\nl 1 2\nf\t1 2 3 4 5";
        for chunk in [1, 2, 3, 7, 1000] {
            assert_eq!(counts(&mut LineGate::obj(), text, chunk), (5, 1 + 2 + 3), "chunks of {chunk}");
        }
        let stl = b"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n";
        assert_eq!(counts(&mut LineGate::ascii_stl(), stl, 5), (3, 1));
    }

    #[test]
    fn a_face_bomb_stops_at_the_first_chunk_over_budget() {
        let mut gate = LineGate::obj();
        let chunk = b"f 1 2 3\n".repeat(1 << 17);
        let mut fed = 0usize;
        let stopped = loop {
            if let Err(e) = gate.feed(&chunk) {
                break e;
            }
            fed += chunk.len();
            assert!(fed < 100 << 20, "never stopped");
        };
        assert_eq!(stopped, MeshError::OverTriangleBudget { max: MAX_TRIANGLES });
        assert!(fed <= (MAX_TRIANGLES + (1 << 17)) * 8, "{fed} bytes read");
    }

    #[test]
    fn ply_headers_are_checked_before_their_data() {
        let header = |vertices: u64| {
            format!(
                "ply\nformat ascii 1.0\nelement vertex {vertices}\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            )
        };
        let mut gate = PlyGate::new();
        assert_eq!(gate.feed(header(178_000_000).as_bytes()), Err(MeshError::TooManyVertices { max: MAX_VERTICES }));
        let mut gate = PlyGate::new();
        let small = header(3);
        gate.feed(small.as_bytes()).expect("a small header");
        let all = format!("{small}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        gate.finish(all.as_bytes()).expect("its data fits");
    }
}
