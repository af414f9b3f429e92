//! Which puzzle a path means: a file is itself; a folder means its `puzzle.puz` (what every
//! command that writes a puzzle names it), else its only `.puz` file. One rule for every
//! command and front end that opens "a puzzle or its folder" (view, studio, render).

use std::path::{Path, PathBuf};

/// Why a path names no puzzle.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FolderError {
    /// The path given does not exist.
    #[error("{}: no such file or folder", .0.display())]
    Missing(PathBuf),
    /// A folder that cannot be listed.
    #[error("{}: {source}", path.display())]
    Unlisted {
        /// The folder.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A folder without a puzzle.
    #[error("{}: no puzzle.puz or other .puz file in this folder", .0.display())]
    NoPuzzle(PathBuf),
    /// A folder with several puzzles and no `puzzle.puz`.
    #[error("{}: {count} .puz files in this folder; name one", path.display())]
    SeveralPuzzles {
        /// The folder.
        path: PathBuf,
        /// How many `.puz` files it holds.
        count: usize,
    },
}

/// The puzzle file `path` means (see the module).
///
/// # Errors
/// [`FolderError`]: nothing there, an unreadable folder, none or several `.puz` files.
pub fn puzzle_in(path: &Path) -> Result<PathBuf, FolderError> {
    if !path.is_dir() {
        return if path.exists() { Ok(path.to_path_buf()) } else { Err(FolderError::Missing(path.to_path_buf())) };
    }
    let own = path.join("puzzle.puz");
    if own.is_file() {
        return Ok(own);
    }
    let entries =
        std::fs::read_dir(path).map_err(|source| FolderError::Unlisted { path: path.to_path_buf(), source })?;
    let mut puz: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("puz")))
        .collect();
    puz.sort();
    match puz.len() {
        1 => Ok(puz.remove(0)),
        0 => Err(FolderError::NoPuzzle(path.to_path_buf())),
        count => Err(FolderError::SeveralPuzzles { path: path.to_path_buf(), count }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_means_its_puzzle_puz_else_its_only_puz_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let d = dir.path();
        assert!(matches!(puzzle_in(&d.join("none")), Err(FolderError::Missing(_))));
        assert!(matches!(puzzle_in(d), Err(FolderError::NoPuzzle(_))));
        std::fs::write(d.join("b.PUZ"), "x").expect("write");
        assert_eq!(puzzle_in(d).expect("the only one"), d.join("b.PUZ"));
        std::fs::write(d.join("a.puz"), "x").expect("write");
        assert!(matches!(puzzle_in(d), Err(FolderError::SeveralPuzzles { count: 2, .. })));
        std::fs::write(d.join("puzzle.puz"), "x").expect("write");
        assert_eq!(puzzle_in(d).expect("its own"), d.join("puzzle.puz"));
        assert_eq!(puzzle_in(&d.join("a.puz")).expect("a file is itself"), d.join("a.puz"));
    }
}
