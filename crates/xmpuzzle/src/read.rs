//! Reading `.xmpuzzle` files (docs/notes/formats.md §4) with quick-xml's event reader.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

use interlock_model::{MAX_CELLS, MAX_DIM};

use crate::{CellState, Location, Part, Placement, Problem, Shape, XmError, XmPuzzle};

/// Largest decompressed file accepted (a gzip bomb gets a clear error instead of all memory).
pub(crate) const MAX_XML_BYTES: u64 = 256 << 20;

/// Most piece copies one problem may ask for (the sum of its parts' `max`), checked while
/// reading so that a count of 10^11 is an error, not 10^11 copies of a shape. BurrTools' own
/// sets stay far below it (the largest piece-generator sets: a few hundred).
pub const MAX_PIECE_COPIES: usize = 4096;

/// Largest magnitude of a hotspot or placement coordinate: a few grids' widths
/// ([`MAX_DIM`]), so that cell + hotspot + position never overflows `i32`.
pub const MAX_COORDINATE: i32 = 4 * MAX_DIM as i32;

/// Most attributes on one element (BurrTools writes at most eight); more is not its format, and
/// checking them for duplicates would be quadratic.
const MAX_ATTRIBUTES: usize = 64;

/// Reads an `.xmpuzzle` file's bytes: gzip-compressed or plain XML.
///
/// # Errors
/// [`XmError::Malformed`] for anything that is not BurrTools' structure, [`XmError::Unsupported`]
/// for grids other than cubes.
pub fn read_xmpuzzle(bytes: &[u8]) -> Result<XmPuzzle, XmError> {
    let xml = if bytes.starts_with(&[0x1f, 0x8b]) {
        interlock_model::bounded::read_within(flate2::read::GzDecoder::new(bytes), MAX_XML_BYTES).map_err(|e| {
            if e.kind() == std::io::ErrorKind::FileTooLarge {
                bad(format!("more than {} MB of XML", MAX_XML_BYTES >> 20))
            } else {
                bad(format!("gzip: {e}"))
            }
        })?
    } else {
        bytes.to_vec()
    };
    // BurrTools writes its files in the system's 8-bit encoding, so a comment with an accent
    // is often Latin-1: text that is not UTF-8 is read as ISO-8859-1 (every byte a character).
    let text = match std::str::from_utf8(&xml) {
        Ok(t) => std::borrow::Cow::Borrowed(t),
        Err(_) => std::borrow::Cow::Owned(xml.iter().map(|&b| char::from(b)).collect::<String>()),
    };
    Parser::default().parse(&text)
}

fn bad(what: impl Into<String>) -> XmError {
    XmError::malformed(what)
}

/// The attributes of an element as (name, value) pairs.
fn attributes(e: &BytesStart<'_>) -> Result<Vec<(String, String)>, XmError> {
    let element = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    if e.attributes().with_checks(false).take(MAX_ATTRIBUTES + 1).count() > MAX_ATTRIBUTES {
        return Err(bad(format!("<{element}> has more than {MAX_ATTRIBUTES} attributes")));
    }
    e.attributes()
        .map(|a| {
            let a = a.map_err(|e| bad(format!("attribute: {e}")))?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a.unescape_value().map_err(|e| bad(format!("attribute {key}: {e}")))?.into_owned();
            Ok((key, value))
        })
        .collect()
}

/// A hotspot coordinate (0 when absent), within ±[`MAX_COORDINATE`].
fn coordinate(attrs: &[(String, String)], key: &str, element: &str) -> Result<i32, XmError> {
    let v: i32 = number(attrs, key, element)?.unwrap_or(0);
    if v.unsigned_abs() > MAX_COORDINATE.unsigned_abs() {
        return Err(XmError::Unsupported(format!("<{element} {key}=\"{v}\">: beyond ±{MAX_COORDINATE}")));
    }
    Ok(v)
}

fn get<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn number<T: std::str::FromStr>(attrs: &[(String, String)], key: &str, element: &str) -> Result<Option<T>, XmError> {
    get(attrs, key)
        .map(|v| v.trim().parse::<T>().map_err(|_| bad(format!("<{element} {key}=\"{v}\">: not a number in range"))))
        .transpose()
}

/// What the element being read is, for its text.
#[derive(Default)]
enum TextTarget {
    #[default]
    None,
    Voxel,
    Assembly,
    Comment,
}

#[derive(Default)]
struct Parser {
    out: XmPuzzle,
    stack: Vec<String>,
    text: String,
    target: TextTarget,
    pending_shape: Option<Shape>,
    problem: Option<Problem>,
}

impl Parser {
    fn parse(mut self, text: &str) -> Result<XmPuzzle, XmError> {
        let mut reader = Reader::from_str(text);
        let mut saw_root = false;
        loop {
            // Where the event starts, so that an error in it can say where it is.
            let position = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
            let located = |e: XmError| e.located(Location::of(text, position));
            let event = reader.read_event().map_err(|e| located(bad(format!("XML: {e}"))))?;
            if matches!(event, Event::Eof) {
                break;
            }
            self.event(event, &mut saw_root).map_err(located)?;
        }
        if !saw_root {
            return Err(bad("no <puzzle> element"));
        }
        if !self.stack.is_empty() {
            return Err(bad(format!("<{}> is never closed", self.stack.last().map_or("", String::as_str))));
        }
        self.validate()?;
        Ok(self.out)
    }

    /// Takes one XML event; `saw_root` becomes true at the `<puzzle>` root.
    fn event(&mut self, event: Event<'_>, saw_root: &mut bool) -> Result<(), XmError> {
        match event {
            Event::Start(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                *saw_root |= name == "puzzle" && self.stack.is_empty();
                self.start(&name, &attributes(&e)?)?;
                self.stack.push(name);
            }
            Event::Empty(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                *saw_root |= name == "puzzle" && self.stack.is_empty();
                self.start(&name, &attributes(&e)?)?;
                self.stack.push(name);
                self.end()?;
            }
            Event::Text(t) if !matches!(self.target, TextTarget::None) => {
                let s = t.decode().map_err(|e| bad(format!("text: {e}")))?;
                self.text.push_str(&s);
            }
            Event::GeneralRef(r) if !matches!(self.target, TextTarget::None) => {
                let name = r.decode().map_err(|e| bad(format!("entity: {e}")))?;
                let c = match name.as_ref() {
                    "amp" => '&',
                    "lt" => '<',
                    "gt" => '>',
                    "quot" => '"',
                    "apos" => '\'',
                    other => return Err(bad(format!("unknown entity &{other};"))),
                };
                self.text.push(c);
            }
            Event::End(_) => self.end()?,
            _ => {}
        }
        Ok(())
    }

    fn parent(&self) -> Option<&str> {
        self.stack.last().map(String::as_str)
    }

    fn start(&mut self, name: &str, attrs: &[(String, String)]) -> Result<(), XmError> {
        match (self.parent(), name) {
            (None, "puzzle") => {}
            (None, other) => return Err(bad(format!("the root element is <{other}>, not <puzzle>"))),
            (Some("puzzle"), "gridType") => {
                let t: u32 = number(attrs, "type", name)?.unwrap_or(0);
                if t != 0 {
                    return Err(XmError::Unsupported(format!(
                        "grid type {t} (only cubes, type 0, have voxels like the puzzles here)"
                    )));
                }
            }
            (Some("shapes"), "voxel") if self.stack.len() == 2 => {
                let dims = [
                    number::<usize>(attrs, "x", name)?.ok_or_else(|| bad("<voxel> without x"))?,
                    number::<usize>(attrs, "y", name)?.ok_or_else(|| bad("<voxel> without y"))?,
                    number::<usize>(attrs, "z", name)?.ok_or_else(|| bad("<voxel> without z"))?,
                ];
                let hotspot =
                    [coordinate(attrs, "hx", name)?, coordinate(attrs, "hy", name)?, coordinate(attrs, "hz", name)?];
                let t: u32 = number(attrs, "type", name)?.unwrap_or(0);
                if t != 0 {
                    return Err(XmError::Unsupported(format!("voxel type {t} (only cubes)")));
                }
                self.pending_shape = Some(Shape {
                    name: get(attrs, "name").map(str::to_string),
                    dims,
                    hotspot,
                    cells: Vec::new(),
                    colours: Vec::new(),
                });
                self.begin_text(TextTarget::Voxel);
            }
            (Some("problems"), "problem") => {
                self.problem = Some(Problem {
                    name: get(attrs, "name").map(str::to_string),
                    parts: Vec::new(),
                    result: usize::MAX,
                    assemblies: Vec::new(),
                    colour_pairs: Vec::new(),
                    max_holes: number(attrs, "maxHoles", name)?,
                });
            }
            (Some("shapes"), "shape") if self.in_problem() => {
                let shape = number::<usize>(attrs, "id", name)?.ok_or_else(|| bad("<shape> without id"))?;
                let count: Option<usize> = number(attrs, "count", name)?;
                let min = number(attrs, "min", name)?.or(count).unwrap_or(1);
                let max = number(attrs, "max", name)?.or(count).unwrap_or(min);
                if min > max {
                    return Err(bad(format!("<shape id=\"{shape}\">: min {min} > max {max}")));
                }
                if let Some(p) = self.problem.as_mut() {
                    let copies = p.parts.iter().map(|part| part.max).sum::<usize>().saturating_add(max);
                    if copies > MAX_PIECE_COPIES {
                        return Err(XmError::Unsupported(format!(
                            "a problem with {copies} or more pieces (<shape id=\"{shape}\"> asks for {max}; at most {MAX_PIECE_COPIES} in all)"
                        )));
                    }
                    let groups = match number::<u32>(attrs, "group", name)? {
                        Some(g) => vec![(g, max)],
                        None => Vec::new(),
                    };
                    p.parts.push(Part { shape, min, max, groups });
                }
            }
            (Some("shape"), "group") if self.in_problem() => {
                let group: u32 = number(attrs, "group", name)?.unwrap_or(0);
                let count: usize = number(attrs, "count", name)?.unwrap_or(1);
                if let Some(part) = self.problem.as_mut().and_then(|p| p.parts.last_mut()) {
                    let named = part.groups.iter().map(|g| g.1).sum::<usize>().saturating_add(count);
                    if named > part.max {
                        return Err(bad(format!(
                            "<group group=\"{group}\">: more copies in groups than the shape has"
                        )));
                    }
                    part.groups.push((group, count));
                }
            }
            (Some("bitmap"), "pair") if self.in_problem() => {
                // BurrTools numbers a pair's colours from 0 (its first custom colour, the one
                // voxels call #1), where voxels number them from 1 (0 there is the default
                // colour, which needs no pair): colour c is written c − 1.
                let colour = |key: &str| -> Result<u8, XmError> {
                    number::<u8>(attrs, key, name)?.filter(|&c| c < MAX_COLOUR).map(|c| c + 1).ok_or_else(|| {
                        bad(format!(
                            "<pair> needs a {key} colour from 0 to {} (BurrTools writes colour c as c − 1)",
                            MAX_COLOUR - 1
                        ))
                    })
                };
                let pair = (colour("piece")?, colour("result")?);
                if let Some(p) = self.problem.as_mut()
                    && !p.colour_pairs.contains(&pair)
                {
                    p.colour_pairs.push(pair);
                }
            }
            (Some("problem"), "result") => {
                let id: u64 = number(attrs, "id", name)?.ok_or_else(|| bad("<result> without id"))?;
                if let Some(p) = self.problem.as_mut() {
                    p.result = usize::try_from(id).unwrap_or(usize::MAX);
                }
            }
            (Some("solution"), "assembly") => self.begin_text(TextTarget::Assembly),
            (Some("puzzle"), "comment") => self.begin_text(TextTarget::Comment),
            _ => {}
        }
        Ok(())
    }

    fn in_problem(&self) -> bool {
        self.stack.iter().any(|s| s == "problem")
    }

    fn begin_text(&mut self, target: TextTarget) {
        self.target = target;
        self.text.clear();
    }

    fn end(&mut self) -> Result<(), XmError> {
        let name = self.stack.pop().unwrap_or_default();
        let text = std::mem::take(&mut self.text);
        match (name.as_str(), std::mem::take(&mut self.target)) {
            ("voxel", TextTarget::Voxel) => {
                let mut shape = self.pending_shape.take().ok_or_else(|| bad("stray </voxel>"))?;
                (shape.cells, shape.colours) = voxel_cells(&text, shape.dims)?;
                self.out.shapes.push(shape);
            }
            ("assembly", TextTarget::Assembly) => {
                let a = assembly(&text)?;
                if let Some(p) = self.problem.as_mut() {
                    p.assemblies.push(a);
                }
            }
            ("comment", TextTarget::Comment) => self.out.comment = Some(text),
            ("problem", _) => {
                if let Some(p) = self.problem.take() {
                    self.out.problems.push(p);
                }
            }
            (_, target) => self.target = target,
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), XmError> {
        let n = self.out.shapes.len();
        for (i, p) in self.out.problems.iter().enumerate() {
            if p.result >= n {
                return Err(bad(format!("problem {} has no result shape among the {n} shapes", i + 1)));
            }
            if let Some(part) = p.parts.iter().find(|part| part.shape >= n) {
                return Err(bad(format!("problem {} uses shape {} of {n}", i + 1, part.shape)));
            }
        }
        Ok(())
    }
}

/// Largest custom colour number (BurrTools allows 63).
const MAX_COLOUR: u8 = 63;

/// The cells of a `<voxel>` string: `_`, `#`, `+`, each maybe followed by a colour number; the
/// colours come back per cell (empty when none is given).
fn voxel_cells(text: &str, dims: [usize; 3]) -> Result<(Vec<CellState>, Vec<u8>), XmError> {
    let expected = dims[0]
        .checked_mul(dims[1])
        .and_then(|v| v.checked_mul(dims[2]))
        .filter(|&n| n <= MAX_CELLS && dims.iter().all(|&d| d <= MAX_DIM))
        .ok_or_else(|| {
            XmError::Unsupported(format!(
                "a {}x{}x{} shape (at most {MAX_DIM} cells per axis and {MAX_CELLS} in all)",
                dims[0], dims[1], dims[2]
            ))
        })?;
    let mut cells = Vec::with_capacity(expected.min(text.len()));
    let mut colours: Vec<u8> = Vec::new();
    for c in text.chars() {
        match c {
            '_' => cells.push(CellState::Empty),
            '#' => cells.push(CellState::Filled),
            '+' => cells.push(CellState::Variable),
            '0'..='9' if !cells.is_empty() => {
                // A colour of the cell before it, in decimal.
                colours.resize(cells.len(), 0);
                let last = colours.len() - 1;
                let value = u32::from(colours[last]) * 10 + c.to_digit(10).unwrap_or(0);
                colours[last] = u8::try_from(value)
                    .ok()
                    .filter(|&v| v <= MAX_COLOUR)
                    .ok_or_else(|| bad(format!("voxel string: colour {value}... beyond {MAX_COLOUR}")))?;
                continue;
            }
            c if c.is_whitespace() => {}
            c => return Err(bad(format!("voxel string: unexpected {c:?}"))),
        }
    }
    if cells.len() != expected {
        return Err(bad(format!(
            "a {}x{}x{} shape needs {expected} cells, its string has {}",
            dims[0],
            dims[1],
            dims[2],
            cells.len()
        )));
    }
    // Colours mean nothing on empty cells, and a string of default colours is no colouring:
    // what is kept is what the writer writes back.
    colours.resize(cells.len(), 0);
    for (k, cell) in colours.iter_mut().zip(&cells) {
        if *cell == CellState::Empty {
            *k = 0;
        }
    }
    if colours.iter().all(|&k| k == 0) {
        colours.clear();
    }
    Ok((cells, colours))
}

/// `x y z t` per piece, or `x` for a piece not placed.
fn assembly(text: &str) -> Result<Vec<Option<Placement>>, XmError> {
    let mut tokens = text.split_whitespace();
    let mut out = Vec::new();
    while let Some(first) = tokens.next() {
        if first == "x" {
            out.push(None);
            continue;
        }
        let mut next = |what: &str| -> Result<i32, XmError> {
            tokens
                .next()
                .ok_or_else(|| bad(format!("assembly: missing {what}")))?
                .parse()
                .map_err(|_| bad(format!("assembly: bad {what}")))
        };
        let x: i32 = first.parse().map_err(|_| bad(format!("assembly: bad x {first:?}")))?;
        let (y, z, t) = (next("y")?, next("z")?, next("transformation")?);
        if [x, y, z].iter().any(|v| v.unsigned_abs() > MAX_COORDINATE.unsigned_abs()) {
            return Err(XmError::Unsupported(format!("assembly: position {x} {y} {z} beyond ±{MAX_COORDINATE}")));
        }
        let transform = u8::try_from(t).ok().filter(|&t| t < 24).ok_or_else(|| {
            if (24..48).contains(&t) {
                XmError::Unsupported(format!("transformation {t} mirrors a piece"))
            } else {
                bad(format!("assembly: transformation {t} out of range"))
            }
        })?;
        out.push(Some(Placement { position: [x, y, z], transform }));
    }
    Ok(out)
}
