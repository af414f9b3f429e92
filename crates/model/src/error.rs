//! What can be wrong with a `.vol` or `.puz` file, or with a labelling.

use std::path::PathBuf;

/// A problem in the text of a `.vol`/`.puz` file or in the labels it holds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParseError {
    /// The file has no content at all. Give a file with dims, voxel size and labels.
    #[error("the file is empty; expected dims, voxel size and labels")]
    Empty,
    /// The file contains bytes that are not text (a NUL or invalid UTF-8), e.g. a binary file.
    #[error("line {line}: not a text file (binary byte 0x{byte:02x}); expected whitespace-separated numbers")]
    Binary {
        /// 1-based line of the first bad byte.
        line: usize,
        /// The offending byte.
        byte: u8,
    },
    /// A token is not the number that belongs there.
    #[error("line {line}: expected {expected}, found {found:?}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// What belongs there.
        expected: &'static str,
        /// The token found (shortened).
        found: String,
    },
    /// The file ended before the header numbers were read.
    #[error("unexpected end of file: expected {expected}")]
    Truncated {
        /// What was still missing.
        expected: &'static str,
    },
    /// Fewer labels than the dims call for.
    #[error("found {found} labels, but dims {dims} call for {wanted}; the label count does not match the dims")]
    MissingLabels {
        /// How many labels were read.
        found: usize,
        /// How many the dims call for.
        wanted: usize,
        /// The dims, as `WxHxD`.
        dims: String,
    },
    /// Numbers follow the last label.
    #[error(
        "line {line}: {found:?} after the {cells} labels that dims {dims} call for; the label count does not match the dims"
    )]
    ExtraData {
        /// 1-based line of the first extra token.
        line: usize,
        /// The first extra token.
        found: String,
        /// The expected label count.
        cells: usize,
        /// The dims, as `WxHxD`.
        dims: String,
    },
    /// A dimension is zero, negative or too large.
    #[error(
        "dims {w}x{h}x{d} are not usable: each must be between 1 and {max}, and the grid at most {max_cells} cells"
    )]
    BadDims {
        /// X size as written.
        w: i64,
        /// Y size as written.
        h: i64,
        /// Z size as written.
        d: i64,
        /// Largest size per axis.
        max: usize,
        /// Largest number of cells.
        max_cells: usize,
    },
    /// The voxel size is not a number in [`crate::VOXEL_SIZE_RANGE`].
    #[error("voxel size {found} is out of range: give a number from 1e-9 to 1e9")]
    BadVoxelSize {
        /// The value read.
        found: f64,
    },
    /// A label is negative.
    #[error("line {line}: label {value} is negative; labels are 0 (empty) or 1..K (piece)")]
    NegativeLabel {
        /// 1-based line.
        line: usize,
        /// The label.
        value: i64,
    },
    /// A label is larger than the model supports.
    #[error("label {value}: at most {max} pieces are supported")]
    TooManyPieces {
        /// The largest label.
        value: i64,
        /// The limit.
        max: usize,
    },
    /// A label between 1 and the largest one is never used: that piece would be empty.
    #[error("piece {label} has no voxels (labels must be 1..{max} with every piece non-empty)")]
    EmptyPiece {
        /// The missing label.
        label: usize,
        /// The largest label.
        max: usize,
    },
    /// Every label is 0.
    #[error("no filled voxel: every label is 0")]
    NoVoxels,
}

/// A [`ParseError`] together with the file it came from; its message names the file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", path.display())]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong with it.
    pub kind: FileErrorKind,
}

/// Why a file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileErrorKind {
    /// The file could not be opened or read.
    #[error("{0}")]
    Io(std::io::Error),
    /// The content is malformed.
    #[error("{0}")]
    Parse(ParseError),
}
