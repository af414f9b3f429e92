//! Writing one file so that a crash never leaves half a file or destroys the old one.
//!
//! The temporary file is created exclusively (`O_EXCL` through `tempfile`) under a random
//! name, so a symlink planted at a guessable name cannot redirect the write; the rename then
//! replaces the target itself, never what a symlink there points to. Temporary files that a
//! killed run left behind are removed by the next write into the same folder.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The end of every temporary name Interlock makes, so that leftovers are recognisable.
pub(crate) const TEMP_SUFFIX: &str = ".interlock-tmp";

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The file system refused the write (read-only, full, no permission). The message names
    /// the file as the user will find it: a staging folder or temporary file of this module is
    /// shown as what it becomes ([`shown`]), and the system's reason once (so it is no
    /// `source()`: a chain printed cause by cause would say it twice).
    #[error("cannot write {}: {}", shown(path).display(), reason(error))]
    Write {
        /// What was being written.
        path: PathBuf,
        /// The operating system's reason.
        error: std::io::Error,
    },
    /// The output path is something other than a folder.
    #[error("{} exists and is not a folder", path.display())]
    NotAFolder {
        /// The path given.
        path: PathBuf,
    },
    /// The output folder holds files Interlock did not write there; replacing it would lose them.
    #[error(
        "{} holds {} that interlock did not write; give a new or empty folder (each run replaces its output folder as a whole)",
        path.display(), example.display()
    )]
    Foreign {
        /// The folder.
        path: PathBuf,
        /// One of the files found there.
        example: PathBuf,
    },
    /// The output folder holds another command's outputs.
    #[error("{} holds the outputs of `interlock {found}`; give another folder for `interlock {wanted}`", path.display())]
    OtherCommand {
        /// The folder.
        path: PathBuf,
        /// The command whose outputs are there.
        found: String,
        /// The command writing now.
        wanted: String,
    },
}

impl OutputError {
    /// The failure to write `path`.
    pub fn write(path: &Path, error: std::io::Error) -> OutputError {
        OutputError::Write { path: path.to_path_buf(), error }
    }
}

/// `path` as the user will find it once written: every component that is one of this module's
/// temporary names (`.{name}.{pid}.{random}.interlock-tmp`, a staging folder or file) becomes
/// the `{name}` it stands for.
pub fn shown(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| !matches!(c, std::path::Component::CurDir))
        .map(|c| {
            let part = c.as_os_str().to_string_lossy();
            let stands_for = part.strip_prefix('.').and_then(|p| p.strip_suffix(TEMP_SUFFIX)).and_then(|p| {
                let mut fields = p.rsplitn(3, '.');
                let (_random, pid, name) = (fields.next()?, fields.next()?, fields.next()?);
                pid.parse::<u32>().ok().map(|_| name.to_string())
            });
            stands_for.map_or_else(|| c.as_os_str().to_os_string(), std::ffi::OsString::from)
        })
        .collect()
}

/// The system's reason for a failed write, without the temporary path `tempfile` adds to it
/// (`No space left on device (os error 28) at path "/…/.x.123.Ab3dEf.interlock-tmp"`).
fn reason(source: &std::io::Error) -> String {
    // tempfile keeps the system's error private inside its own, so its text is all there is.
    let text = source.to_string();
    match text.split_once(" at path \"") {
        Some((reason, path)) if path.contains(TEMP_SUFFIX) => reason.to_string(),
        _ => text,
    }
}

/// The folder a path lives in (`.` for a bare name).
pub(crate) fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Writes `bytes` to `path` through an exclusively created temporary file in the same folder
/// and a rename, so the file is either the old one or the complete new one.
///
/// # Errors
/// [`OutputError::Write`]; the temporary file is removed on failure.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let dir = parent_of(path);
    let name = path
        .file_name()
        .ok_or_else(|| OutputError::write(path, std::io::Error::other("not a file name")))?
        .to_string_lossy()
        .into_owned();
    let prefix = format!(".{name}.{}.", std::process::id());
    remove_leftovers(dir, &format!(".{name}."));
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(TEMP_SUFFIX);
    // A file the user reads in other tools: the permissions of any new file (0666 less the
    // umask), not tempfile's private 0600.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir).map_err(|e| OutputError::write(path, e))?;
    tmp.write_all(bytes).and_then(|()| tmp.as_file().sync_all()).map_err(|e| OutputError::write(path, e))?;
    // On failure the temporary file is dropped, which removes it.
    tmp.persist(path).map_err(|e| OutputError::write(path, e.error))?;
    Ok(())
}

/// Removes the temporary files and folders named `{start}{pid}.…` + [`TEMP_SUFFIX`] in `dir`
/// whose process is gone (a killed run's leftovers). Best effort: what cannot be removed stays.
pub(crate) fn remove_leftovers(dir: &Path, start: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = name
            .strip_prefix(start)
            .filter(|_| name.ends_with(TEMP_SUFFIX))
            .and_then(|rest| rest.split('.').next())
            .and_then(|pid| pid.parse::<u32>().ok())
        else {
            continue;
        };
        if process_is_gone(pid, &entry.path()) {
            let path = entry.path();
            let _ = if path.is_dir() { std::fs::remove_dir_all(&path) } else { std::fs::remove_file(&path) };
        }
    }
}

/// Whether the run that made `path` has ended: on Linux its process is not in `/proc`;
/// elsewhere the leftover is a day old.
fn process_is_gone(pid: u32, path: &Path) -> bool {
    if pid == std::process::id() {
        return false;
    }
    if cfg!(target_os = "linux") {
        return !Path::new("/proc").join(pid.to_string()).exists();
    }
    std::fs::symlink_metadata(path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .is_some_and(|age| age.as_secs() > 24 * 3600)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_file_the_user_will_find() {
        let staged = Path::new("/data/./.out.4242.Ab3dEf.interlock-tmp/print/.piece1.stl.4242.x9Yz0Q.interlock-tmp");
        assert_eq!(shown(staged), Path::new("/data/out/print/piece1.stl"));
        assert_eq!(shown(Path::new("out/.hidden")), Path::new("out/.hidden"), "a user's dot file stays");
        assert_eq!(shown(Path::new(".a.b.interlock-tmp")), Path::new(".a.b.interlock-tmp"), "no pid: not ours");
        // A full disk, as tempfile reports it: the reason once, with no temporary path.
        let dir = tempfile::tempdir().expect("tempdir");
        let full = std::io::Error::from_raw_os_error(28);
        let wrapped = tempfile::Builder::new()
            .prefix(".x.puz.1.")
            .suffix(TEMP_SUFFIX)
            .tempfile_in(dir.path().join("missing"))
            .expect_err("no folder");
        let e = OutputError::write(&dir.path().join(".out.1.aBcDeF.interlock-tmp/x.puz"), full);
        assert_eq!(
            e.to_string(),
            format!("cannot write {}: No space left on device (os error 28)", dir.path().join("out/x.puz").display())
        );
        let e = OutputError::write(Path::new("x.puz"), wrapped);
        assert!(!e.to_string().contains("at path"), "{e}");
    }

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").expect("write");
        write_atomic(&path, b"new").expect("atomic write");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "new");
        assert_eq!(std::fs::read_dir(dir.path()).expect("ls").count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn written_files_are_readable_by_others_like_any_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("piece.stl");
        write_atomic(&path, b"solid").expect("atomic write");
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"x").expect("write");
        let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode(&path), mode(&plain), "0666 less the umask, as std::fs::write makes it");
    }

    #[test]
    fn a_failed_write_keeps_the_old_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("missing-dir").join("out.txt");
        assert!(matches!(write_atomic(&path, b"new"), Err(OutputError::Write { .. })));
        let existing = dir.path().join("keep.txt");
        std::fs::write(&existing, "old").expect("write");
        // A directory in the way of the rename: the write fails, the old content stays.
        let blocked = dir.path().join("blocked");
        std::fs::create_dir(&blocked).expect("mkdir");
        std::fs::write(blocked.join("x"), "x").expect("write");
        assert!(write_atomic(&blocked, b"new").is_err());
        assert_eq!(std::fs::read_to_string(&existing).expect("read"), "old");
        assert_eq!(std::fs::read_dir(dir.path()).expect("ls").count(), 2, "no temporary left");
    }

    /// The old temporary name was `.out.txt.<pid>.tmp`: a symlink planted there sent the
    /// write to the file it points at.
    #[cfg(unix)]
    #[test]
    fn a_planted_symlink_is_never_followed() {
        let dir = tempfile::tempdir().expect("tempdir");
        let outside = dir.path().join("outside.txt");
        std::fs::write(&outside, "precious").expect("write");
        let work = dir.path().join("work");
        std::fs::create_dir(&work).expect("mkdir");
        for name in
            [format!(".out.txt.{}.tmp", std::process::id()), format!(".out.txt.{}.{TEMP_SUFFIX}", std::process::id())]
        {
            std::os::unix::fs::symlink(&outside, work.join(name)).expect("symlink");
        }
        std::os::unix::fs::symlink(&outside, work.join("out.txt")).expect("symlink");
        write_atomic(&work.join("out.txt"), b"new").expect("write");
        assert_eq!(std::fs::read_to_string(&outside).expect("read"), "precious");
        assert!(!work.join("out.txt").is_symlink(), "the target is replaced, not followed");
        assert_eq!(std::fs::read_to_string(work.join("out.txt")).expect("read"), "new");
    }

    #[test]
    fn leftovers_of_a_killed_run_are_removed_by_the_next_write() {
        let dir = tempfile::tempdir().expect("tempdir");
        // No process has this number on Linux (pid_max is at most 2^22).
        let dead = format!(".out.txt.4294967294.abc{TEMP_SUFFIX}");
        let alive = format!(".out.txt.{}.abc{TEMP_SUFFIX}", std::process::id());
        std::fs::write(dir.path().join(&dead), "half").expect("write");
        std::fs::write(dir.path().join(&alive), "mine").expect("write");
        write_atomic(&dir.path().join("out.txt"), b"new").expect("write");
        if cfg!(target_os = "linux") {
            assert!(!dir.path().join(&dead).exists());
        }
        assert!(dir.path().join(&alive).exists(), "a running process's temporary stays");
    }
}
