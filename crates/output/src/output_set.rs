//! A run's output folder as one set: all its files are written into a fresh staging folder
//! beside the target, which then replaces the target in a single rename.
//!
//! So a reader sees either the old run's files or the new run's, never a new `puzzle.puz`
//! beside an old `report.json`, and what the new run does not produce (a puzzle when none was
//! found, the `step_012.png` of a longer plan) is gone with the old folder. On Linux the swap
//! is `renameat2(RENAME_EXCHANGE)`, atomic even when the target exists; elsewhere, or on a file
//! system without it, the old folder is renamed aside first (a kill between the two renames
//! leaves no target but both folders, which the next run cleans up).
//!
//! A folder is only replaced when Interlock made it for the same command (a marker file says
//! which) or it is empty, so `--out .` or a typo cannot wipe a user's files.

use std::path::{Path, PathBuf};

use crate::atomic::{OutputError, TEMP_SUFFIX, parent_of, remove_leftovers};

/// The file in every output folder naming the command that wrote it.
pub const MARKER: &str = ".interlock-output";

/// An output folder being written.
#[derive(Debug)]
pub struct OutputSet {
    target: PathBuf,
    staging: PathBuf,
    command: String,
    done: bool,
}

impl OutputSet {
    /// Starts a set for `target` written by `command` (checked now, before any work: a target
    /// that cannot be replaced is refused at once). Leftovers of killed runs beside it go.
    ///
    /// # Errors
    /// [`OutputError::NotAFolder`], [`OutputError::Foreign`], [`OutputError::OtherCommand`]
    /// when the target may not be replaced; [`OutputError::Write`] when the staging folder
    /// cannot be made.
    pub fn begin(target: &Path, command: &str) -> Result<OutputSet, OutputError> {
        let target = match std::fs::canonicalize(target) {
            Ok(real) if target.exists() => real,
            _ => target.to_path_buf(),
        };
        check_replaceable(&target, command)?;
        let parent = parent_of(&target).to_path_buf();
        std::fs::create_dir_all(&parent).map_err(|e| OutputError::write(&parent, e))?;
        let start = staging_start(&target);
        remove_leftovers(&parent, &start);
        let staging = new_staging(&target, command)?;
        Ok(OutputSet { target, staging, command: command.to_string(), done: false })
    }

    /// Where this run's files go until [`OutputSet::commit`].
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// The folder the set will replace.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes `bytes` to `relative` in the staging folder (its folders made as needed).
    ///
    /// # Errors
    /// [`OutputError::Write`].
    pub fn write(&self, relative: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.staging.join(relative);
        let dir = parent_of(&path);
        std::fs::create_dir_all(dir).map_err(|e| OutputError::write(dir, e))?;
        // Synced, so that the swap never publishes a file the disk does not hold yet.
        let written = std::fs::File::create(&path).and_then(|mut f| {
            std::io::Write::write_all(&mut f, bytes)?;
            f.sync_all()
        });
        written.map_err(|e| OutputError::write(&self.target.join(relative), e))
    }

    /// Makes what is written so far the target's content, and keeps writing into a copy of it
    /// (a hunt's every new best).
    ///
    /// # Errors
    /// [`OutputError::Write`]; the target then keeps its former content.
    pub fn publish(&mut self) -> Result<(), OutputError> {
        let next = new_staging(&self.target, &self.command)?;
        if let Err(e) = copy_tree(&self.staging, &next) {
            let _ = std::fs::remove_dir_all(&next);
            return Err(OutputError::write(&self.target, e));
        }
        let published = std::mem::replace(&mut self.staging, next);
        swap_in(&published, &self.target)
    }

    /// Replaces the target with the set written.
    ///
    /// # Errors
    /// [`OutputError::Write`]; the target then keeps its former content.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        self.done = true;
        swap_in(&self.staging, &self.target)?;
        Ok(self.target.clone())
    }
}

impl Drop for OutputSet {
    /// An abandoned set (an error, a panic) leaves nothing behind.
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// `.{name}.` : how the staging folders of `target` start.
fn staging_start(target: &Path) -> String {
    let name = target.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    format!(".{name}.")
}

/// A new, empty staging folder beside `target` holding the marker.
fn new_staging(target: &Path, command: &str) -> Result<PathBuf, OutputError> {
    let parent = parent_of(target);
    let dir = tempfile::Builder::new()
        .prefix(&format!("{}{}.", staging_start(target), std::process::id()))
        .suffix(TEMP_SUFFIX)
        .tempdir_in(parent)
        .map_err(|e| OutputError::write(target, e))?
        .keep();
    // A full disk can refuse the marker after the folder was made: then the folder goes too.
    if let Err(e) = std::fs::write(dir.join(MARKER), format!("{command}\n")) {
        let _ = std::fs::remove_dir_all(&dir);
        return Err(OutputError::write(target, e));
    }
    Ok(dir)
}

/// Refuses a target that is a file, holds files Interlock did not write, or another command's.
fn check_replaceable(target: &Path, command: &str) -> Result<(), OutputError> {
    let meta = match std::fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(OutputError::write(target, e)),
    };
    if !meta.is_dir() {
        return Err(OutputError::NotAFolder { path: target.to_path_buf() });
    }
    // A marker is one short line: anything longer is not Interlock's.
    let marker = interlock_model::bounded::read_file_within(&target.join(MARKER), 4096)
        .and_then(|b| String::from_utf8(b).map_err(|_| std::io::Error::other("not a marker")));
    match marker {
        Ok(found) if found.trim() == command => Ok(()),
        Ok(found) => Err(OutputError::OtherCommand {
            path: target.to_path_buf(),
            found: found.trim().to_string(),
            wanted: command.to_string(),
        }),
        Err(_) => {
            let first = std::fs::read_dir(target).map_err(|e| OutputError::write(target, e))?.flatten().next();
            match first {
                None => Ok(()),
                Some(entry) => Err(OutputError::Foreign { path: target.to_path_buf(), example: entry.path() }),
            }
        }
    }
}

/// Puts `staging` at `target` and removes what was there.
fn swap_in(staging: &Path, target: &Path) -> Result<(), OutputError> {
    if !target.exists() {
        return std::fs::rename(staging, target).map_err(|e| OutputError::write(target, e));
    }
    if exchange(staging, target).is_err() {
        // No atomic exchange here: move the old folder aside, then the new one in.
        let aside =
            parent_of(target).join(format!("{}{}.aside{TEMP_SUFFIX}", staging_start(target), std::process::id()));
        std::fs::rename(target, &aside).map_err(|e| OutputError::write(target, e))?;
        if let Err(e) = std::fs::rename(staging, target) {
            let _ = std::fs::rename(&aside, target);
            return Err(OutputError::write(target, e));
        }
        let _ = std::fs::remove_dir_all(&aside);
        return Ok(());
    }
    // `staging` now holds the old set.
    let _ = std::fs::remove_dir_all(staging);
    Ok(())
}

#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(std::io::Error::from)
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

/// Copies the files and folders under `from` into the existing folder `to`.
fn copy_tree(from: &Path, to: &Path) -> std::io::Result<()> {
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let dest = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            std::fs::create_dir_all(&dest)?;
            copy_tree(&entry.path(), &dest)?;
        } else {
            std::fs::copy(entry.path(), &dest)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("ls")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_run_replaces_the_whole_set_and_drops_what_it_does_not_write() {
        let root = tempfile::tempdir().expect("tempdir");
        let out = root.path().join("out");
        let set = OutputSet::begin(&out, "render").expect("begin");
        for f in ["a.png", "step_001.png", "step_002.png"] {
            set.write(f, b"old").expect("write");
        }
        set.commit().expect("commit");
        let set = OutputSet::begin(&out, "render").expect("begin again");
        set.write("a.png", b"new").expect("write");
        set.write("step_001.png", b"new").expect("write");
        assert_eq!(names(&out), [MARKER, "a.png", "step_001.png", "step_002.png"], "nothing visible before commit");
        set.commit().expect("commit");
        assert_eq!(names(&out), [MARKER, "a.png", "step_001.png"]);
        assert_eq!(std::fs::read(out.join("a.png")).expect("read"), b"new");
        assert_eq!(names(root.path()), ["out"], "no staging folder left");
    }

    #[test]
    fn an_abandoned_set_changes_nothing() {
        let root = tempfile::tempdir().expect("tempdir");
        let out = root.path().join("out");
        let set = OutputSet::begin(&out, "design").expect("begin");
        set.write("puzzle.puz", b"1").expect("write");
        set.commit().expect("commit");
        {
            let set = OutputSet::begin(&out, "design").expect("begin");
            set.write("report.json", b"none").expect("write");
        }
        assert_eq!(names(&out), [MARKER, "puzzle.puz"]);
        assert_eq!(names(root.path()), ["out"]);
    }

    #[test]
    fn publish_shows_the_set_so_far_and_writing_goes_on() {
        let root = tempfile::tempdir().expect("tempdir");
        let out = root.path().join("out");
        let mut set = OutputSet::begin(&out, "design").expect("begin");
        set.write("sub/puzzle.puz", b"1").expect("write");
        set.publish().expect("publish");
        assert_eq!(std::fs::read(out.join("sub/puzzle.puz")).expect("read"), b"1");
        set.write("report.json", b"final").expect("write");
        set.commit().expect("commit");
        assert_eq!(names(&out), [MARKER, "report.json", "sub"]);
        assert_eq!(names(root.path()), ["out"]);
    }

    #[test]
    fn folders_that_are_not_ours_are_refused_before_any_work() {
        let root = tempfile::tempdir().expect("tempdir");
        let mine = root.path().join("mine");
        std::fs::create_dir(&mine).expect("mkdir");
        std::fs::write(mine.join("thesis.tex"), "x").expect("write");
        assert!(matches!(OutputSet::begin(&mine, "design"), Err(OutputError::Foreign { .. })));
        let file = root.path().join("file");
        std::fs::write(&file, "x").expect("write");
        assert!(matches!(OutputSet::begin(&file, "design"), Err(OutputError::NotAFolder { .. })));
        let rendered = root.path().join("pictures");
        OutputSet::begin(&rendered, "render").expect("begin").commit().expect("commit");
        assert!(matches!(OutputSet::begin(&rendered, "design"), Err(OutputError::OtherCommand { .. })));
        // An empty folder is fine.
        let empty = root.path().join("empty");
        std::fs::create_dir(&empty).expect("mkdir");
        OutputSet::begin(&empty, "design").expect("empty folder").commit().expect("commit");
        assert_eq!(std::fs::read_to_string(mine.join("thesis.tex")).expect("untouched"), "x");
    }

    #[test]
    fn staging_left_by_a_killed_run_is_removed_at_the_next_run() {
        let root = tempfile::tempdir().expect("tempdir");
        let stale = root.path().join(format!(".out.4294967294.xyz{TEMP_SUFFIX}"));
        std::fs::create_dir(&stale).expect("mkdir");
        std::fs::write(stale.join("puzzle.puz"), "half").expect("write");
        let set = OutputSet::begin(&root.path().join("out"), "design").expect("begin");
        if cfg!(target_os = "linux") {
            assert!(!stale.exists());
        }
        drop(set);
    }
}
