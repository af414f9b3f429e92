//! Reading and writing the authors' `.vol` and `.puz` files (docs/notes/formats.md §1).
//!
//! Both are whitespace-separated text read with `fscanf` in the original, so line breaks carry
//! no meaning: an optional `# <minutes>` header (only when the very first byte is `#`), the dims
//! `W H D`, the voxel size `sx sy sz`, then `W·H·D` labels, x fastest. The writer reproduces the
//! authors' layout byte for byte (`%d %d %d`, `%.6f`, each label followed by one space, no final
//! newline), so every `.puz` they shipped round-trips unchanged; hand-laid `.vol` files (one line
//! per row) are read the same and written in that canonical layout.

use std::path::Path;

use crate::{Dims, FileError, FileErrorKind, MAX_PIECES, ParseError, Puzzle};

/// Largest grid size per axis accepted from a file.
pub const MAX_DIM: usize = 1024;
/// Largest number of cells accepted from a file.
pub const MAX_CELLS: usize = 1 << 24;
/// Largest `.vol`/`.puz` file read: [`MAX_CELLS`] labels of up to three digits and a space,
/// with room for line breaks and a header; a larger file is refused by its size, unread.
pub const MAX_PUZZLE_BYTES: u64 = 256 << 20;

/// Reads a `.vol` or `.puz` file.
///
/// # Errors
/// A [`FileError`] naming the path: I/O failures, or any [`ParseError`].
pub fn read_puzzle(path: &Path) -> Result<Puzzle, FileError> {
    let bytes = crate::bounded::read_file_within(path, MAX_PUZZLE_BYTES)
        .map_err(|e| FileError { path: path.to_owned(), kind: FileErrorKind::Io(e) })?;
    parse_puzzle(&bytes).map_err(|e| FileError { path: path.to_owned(), kind: FileErrorKind::Parse(e) })
}

/// Parses the text of a `.vol` or `.puz` file.
///
/// # Errors
/// [`ParseError`] for empty or binary input, a non-numeric token, dims out of range, a wrong
/// label count, or labels that are not 1..K with every piece non-empty.
pub fn parse_puzzle(bytes: &[u8]) -> Result<Puzzle, ParseError> {
    parse(bytes, false).map(|(p, _)| p)
}

/// Reads a `.vol` shape, tolerating numbers after the last label as the authors' `fscanf`
/// reader does (their `Cube_5x5x5_E1.vol` files carry one extra `0`); returns how many were
/// ignored so the caller can warn.
///
/// # Errors
/// As [`read_puzzle`], except for trailing numbers.
pub fn read_volume(path: &Path) -> Result<(Puzzle, usize), FileError> {
    let bytes = crate::bounded::read_file_within(path, MAX_PUZZLE_BYTES)
        .map_err(|e| FileError { path: path.to_owned(), kind: FileErrorKind::Io(e) })?;
    parse(&bytes, true).map_err(|e| FileError { path: path.to_owned(), kind: FileErrorKind::Parse(e) })
}

fn parse(bytes: &[u8], allow_trailing: bool) -> Result<(Puzzle, usize), ParseError> {
    if let Some(pos) = bytes.iter().position(|&b| b == 0) {
        return Err(ParseError::Binary { line: line_of(bytes, pos), byte: 0 });
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let pos = e.valid_up_to();
        ParseError::Binary { line: line_of(bytes, pos), byte: bytes[pos] }
    })?;
    if text.trim().is_empty() {
        return Err(ParseError::Empty);
    }
    let mut tokens = Tokens::new(text);
    let generation_minutes = if text.starts_with('#') {
        tokens.skip_hash();
        Some(tokens.float("a generation time after '#'")?)
    } else {
        None
    };
    let mut dims_read = [0i64; 3];
    for v in &mut dims_read {
        *v = tokens.int("three integer dims W H D")?;
    }
    let [w, h, d] = dims_read;
    let ok = |v: i64| v >= 1 && v as u64 <= MAX_DIM as u64;
    if !(ok(w) && ok(h) && ok(d)) || (w * h * d) as u64 > MAX_CELLS as u64 {
        return Err(ParseError::BadDims { w, h, d, max: MAX_DIM, max_cells: MAX_CELLS });
    }
    let dims = Dims::new(w as usize, h as usize, d as usize);
    let mut voxel_size = [0.0; 3];
    for v in &mut voxel_size {
        *v = tokens.float("three voxel sizes sx sy sz")?;
    }
    let cells = dims.cells();
    let mut labels = Vec::with_capacity(cells);
    for _ in 0..cells {
        let (line, token) = match tokens.next() {
            Some(t) => t,
            None => {
                return Err(ParseError::MissingLabels {
                    found: labels.len(),
                    wanted: cells,
                    dims: format!("{w}x{h}x{d}"),
                });
            }
        };
        let value = parse_int(token).ok_or_else(|| ParseError::Syntax {
            line,
            expected: "an integer label",
            found: shorten(token),
        })?;
        if value < 0 {
            return Err(ParseError::NegativeLabel { line, value });
        }
        if value > MAX_PIECES as i64 {
            return Err(ParseError::TooManyPieces { value, max: MAX_PIECES });
        }
        labels.push(value as u8);
    }
    let mut trailing = 0;
    while let Some((line, token)) = tokens.next() {
        if !allow_trailing || parse_int(token).is_none() {
            return Err(ParseError::ExtraData { line, found: shorten(token), cells, dims: format!("{w}x{h}x{d}") });
        }
        trailing += 1;
    }
    let single_line = dims.h * dims.d == 1;
    let layout = if trailing == 0 && !single_line && text.ends_with(&rows_layout(&labels, dims)) {
        LabelLayout::Rows
    } else {
        LabelLayout::Flat
    };
    let puzzle = Puzzle::new(dims, voxel_size, labels)?.with_generation_minutes(generation_minutes).with_layout(layout);
    Ok((puzzle, trailing))
}

/// How the labels are laid out in the text: both occur in the authors' files.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LabelLayout {
    /// All labels on one line, each followed by a space (`Puzzle::WritePuzzleFile`).
    #[default]
    Flat,
    /// One line per x row, a blank line between z slices, each label followed by a space.
    Rows,
}

fn rows_layout(labels: &[u8], dims: Dims) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(labels.len() * 2 + dims.h * dims.d * 2);
    for (i, &l) in labels.iter().enumerate() {
        if i > 0 && i % dims.w == 0 {
            s.push('\n');
            if i % (dims.w * dims.h) == 0 {
                s.push('\n');
            }
        }
        let _ = write!(s, "{l} ");
    }
    s
}

/// A voxel size as the authors write it (`%f`: six decimals), or in full when six decimals
/// would round it to zero, which no reader could take back (found by fuzzing: 5e-7).
fn voxel_size_text(v: f64) -> String {
    let fixed = format!("{v:.6}");
    if fixed.parse::<f64>().is_ok_and(|x| x > 0.0) { fixed } else { format!("{v}") }
}

/// The file text of `puzzle` in the authors' layout.
pub fn puzzle_to_string(puzzle: &Puzzle) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(puzzle.labels().len() * 2 + 64);
    if let Some(m) = puzzle.generation_minutes().filter(|&m| m != 0.0) {
        let _ = writeln!(s, "# {m:.3}");
    }
    let d = puzzle.dims();
    let [sx, sy, sz] = puzzle.voxel_size().map(voxel_size_text);
    let _ = write!(s, "{} {} {}\n{sx} {sy} {sz}\n", d.w, d.h, d.d);
    match puzzle.layout() {
        LabelLayout::Flat => {
            for &l in puzzle.labels() {
                let _ = write!(s, "{l} ");
            }
        }
        LabelLayout::Rows => s.push_str(&rows_layout(puzzle.labels(), d)),
    }
    s
}

fn line_of(bytes: &[u8], pos: usize) -> usize {
    1 + bytes[..pos].iter().filter(|&&b| b == b'\n').count()
}

fn shorten(token: &str) -> String {
    token.chars().take(24).collect()
}

fn parse_int(token: &str) -> Option<i64> {
    token.parse::<i64>().ok()
}

/// Whitespace-separated tokens with their 1-based line numbers.
struct Tokens<'a> {
    rest: &'a str,
    line: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Self {
        Tokens { rest: text, line: 1 }
    }

    fn skip_hash(&mut self) {
        self.rest = &self.rest[1..];
    }

    fn next(&mut self) -> Option<(usize, &'a str)> {
        let start = self.rest.find(|c: char| !c.is_whitespace())?;
        self.line += self.rest[..start].matches('\n').count();
        let rest = &self.rest[start..];
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        self.rest = &rest[end..];
        Some((self.line, &rest[..end]))
    }

    fn int(&mut self, expected: &'static str) -> Result<i64, ParseError> {
        let (line, t) = self.next().ok_or(ParseError::Truncated { expected })?;
        parse_int(t).ok_or_else(|| ParseError::Syntax { line, expected, found: shorten(t) })
    }

    fn float(&mut self, expected: &'static str) -> Result<f64, ParseError> {
        let (line, t) = self.next().ok_or(ParseError::Truncated { expected })?;
        t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| ParseError::Syntax {
            line,
            expected,
            found: shorten(t),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_header_dims_size_and_labels() {
        let p = parse_puzzle(b"# 2.052\n2 1 1\n0.250000 0.250000 0.250000\n1 2 ").expect("valid");
        assert_eq!(p.generation_minutes(), Some(2.052));
        assert_eq!(p.num_pieces(), 2);
        assert_eq!(puzzle_to_string(&p), "# 2.052\n2 1 1\n0.250000 0.250000 0.250000\n1 2 ");
    }

    #[test]
    fn line_breaks_carry_no_meaning() {
        let a = parse_puzzle(b"2 2 1\r\n0.1 0.1 0.1\r\n\r\n1 1\r\n2 2\r\n\r\n").expect("valid");
        let b = parse_puzzle(b"2 2 1 0.1 0.1 0.1 1 1 2 2").expect("valid");
        assert_eq!(a, b);
    }

    #[test]
    fn malformed_input_is_rejected_with_its_line() {
        let err = |s: &[u8]| parse_puzzle(s).expect_err("must fail").to_string();
        assert!(err(b"").contains("empty"));
        assert!(err(b"  \n ").contains("empty"));
        assert!(
            err(b"2 1 1\n0.1 0.1 0.1\n1\n").contains("found 1 labels, but dims 2x1x1 call for 2"),
            "{}",
            err(b"2 1 1\n0.1 0.1 0.1\n1\n")
        );
        assert!(err(b"2 1 1\n0.1 0.1 0.1\n1 1 1").contains("label count does not match"));
        assert!(err(b"2 1 1\n0.1 0.1 0.1\n1 x").starts_with("line 3: expected an integer label"));
        assert!(err(b"-2 1 1\n0.1 0.1 0.1\n1 1").contains("dims -2x1x1"));
        assert!(err(b"100000 100000 1\n0.1 0.1 0.1\n").contains("not usable"));
        assert!(err(b"2 1 1\n0.1 0.1 0.1\n1 -1").contains("negative"));
        assert!(err(b"\x7fELF\x02\x01\x01\0\0").contains("not a text file"));
        assert!(err(b"2 1 1\n0.1 zz 0.1\n1 1").contains("voxel sizes"));
        assert!(err(b"2 1 1\n0.1 0.1 0.1\n1 300").contains("at most 255 pieces"));
        assert!(err(b"2 1 1\n0.1 0.1 0.1\n1 3").contains("piece 2 has no voxels"));
        assert!(err(&[0xff, 0xfe, b'1']).contains("not a text file"));
    }
}
