//! The studio's private work folder: where uploads wait to be read.
//!
//! Only the user may enter it (0700) or read what is in it (files 0600, created exclusively
//! under names the server makes). It is removed when the studio ends, and, when a studio
//! crashed or was killed and could not remove its own, by the next studio that starts: every
//! folder holds a lock file its studio keeps locked while it runs (`flock`, released by the
//! kernel when the process dies however it dies), so a folder whose lock can be taken belongs
//! to no running studio. A process id in the name would not do: ids are reused.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How every work folder's name starts, in the system's temporary folder.
pub(crate) const PREFIX: &str = "interlock-studio-";

/// The lock file inside each work folder.
const LOCK: &str = ".lock";

/// A folder of the studio's without a lock file (a crash between making it and locking it, or
/// an older studio's) is taken for a leftover once it is this old.
const UNLOCKED_AGE: Duration = Duration::from_secs(3600);

/// A private folder, removed when dropped.
#[derive(Debug)]
pub(crate) struct WorkDir {
    path: PathBuf,
    /// Held locked while the studio runs.
    _lock: File,
}

impl WorkDir {
    /// A new private folder in the system's temporary folder; leftovers of dead studios there
    /// are removed first.
    ///
    /// # Errors
    /// When the folder or its lock file cannot be made.
    pub(crate) fn new() -> std::io::Result<WorkDir> {
        WorkDir::new_in(&std::env::temp_dir())
    }

    /// [`WorkDir::new`] in `parent`.
    pub(crate) fn new_in(parent: &Path) -> std::io::Result<WorkDir> {
        let mut builder = tempfile::Builder::new();
        builder.prefix(PREFIX);
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o700));
        let path = builder.tempdir_in(parent)?.keep();
        let lock = match private_file(&path.join(LOCK)).and_then(|f| f.try_lock().map(|()| f).map_err(Into::into)) {
            Ok(lock) => lock,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&path);
                return Err(e);
            }
        };
        remove_leftovers(parent, &path);
        Ok(WorkDir { path, _lock: lock })
    }

    /// The folder.
    #[cfg(test)]
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `bytes` to a new file `name` in the folder, readable by the user alone.
    ///
    /// # Errors
    /// When the file exists or cannot be written (it is removed then).
    pub(crate) fn write(&self, name: &str, bytes: &[u8]) -> std::io::Result<PathBuf> {
        let path = self.path.join(name);
        let written = private_file(&path).and_then(|mut f| f.write_all(bytes));
        if let Err(e) = written {
            let _ = std::fs::remove_file(&path);
            return Err(e);
        }
        Ok(path)
    }

    /// Removes the folder now (also done when dropped).
    pub(crate) fn remove(&self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

impl Drop for WorkDir {
    fn drop(&mut self) {
        self.remove();
    }
}

/// A new file at `path`, created exclusively, 0600.
fn private_file(path: &Path) -> std::io::Result<File> {
    let mut options = OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
    options.open(path)
}

/// Removes the work folders in `parent` that belong to the same user as `own` (the folder just
/// made) and to no running studio. Best effort: what cannot be removed stays.
fn remove_leftovers(parent: &Path, own: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    let owner = |m: &std::fs::Metadata| {
        #[cfg(unix)]
        return Some(std::os::unix::fs::MetadataExt::uid(m));
        #[cfg(not(unix))]
        {
            let _ = m;
            None::<u32>
        }
    };
    let Ok(own_meta) = std::fs::symlink_metadata(own) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path == own || !entry.file_name().to_string_lossy().starts_with(PREFIX) {
            continue;
        }
        // Never follow a link, never touch another user's folder.
        let Ok(meta) = std::fs::symlink_metadata(&path) else { continue };
        if !meta.is_dir() || owner(&meta) != owner(&own_meta) {
            continue;
        }
        let abandoned = match File::open(path.join(LOCK)) {
            Ok(lock) => lock.try_lock().is_ok(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                meta.modified().ok().and_then(|t| t.elapsed().ok()).is_some_and(|age| age >= UNLOCKED_AGE)
            }
            Err(_) => false,
        };
        if abandoned {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    fn mode(p: &Path) -> u32 {
        std::os::unix::fs::PermissionsExt::mode(&std::fs::metadata(p).expect("stat").permissions()) & 0o777
    }

    #[test]
    fn the_folder_and_its_files_are_private_and_go_when_dropped() {
        let parent = tempfile::tempdir().expect("tempdir");
        let work = WorkDir::new_in(parent.path()).expect("work folder");
        let file = work.write("upload-0.obj", b"v 0 0 0\n").expect("written");
        #[cfg(unix)]
        {
            assert_eq!(mode(work.path()), 0o700);
            assert_eq!(mode(&file), 0o600);
        }
        assert!(work.write("upload-0.obj", b"again").is_err(), "names are never reused");
        let path = work.path().to_path_buf();
        drop(work);
        assert!(!path.exists());
    }

    #[test]
    fn a_dead_studios_folder_is_removed_at_the_next_start_and_a_live_ones_stays() {
        let parent = tempfile::tempdir().expect("tempdir");
        let live = WorkDir::new_in(parent.path()).expect("live");
        // What a killed studio leaves: its folder, an upload, a lock file nobody holds.
        let dead = parent.path().join(format!("{PREFIX}dead"));
        std::fs::create_dir(&dead).expect("mkdir");
        std::fs::write(dead.join(LOCK), b"").expect("lock file");
        std::fs::write(dead.join("upload-0.obj"), b"secret").expect("upload");
        // A folder of the studio's just being made (no lock file yet), and a file with the prefix.
        let young = parent.path().join(format!("{PREFIX}young"));
        std::fs::create_dir(&young).expect("mkdir");
        let file = parent.path().join(format!("{PREFIX}file"));
        std::fs::write(&file, b"not a folder").expect("file");
        let next = WorkDir::new_in(parent.path()).expect("next");
        assert!(!dead.exists(), "a dead studio's folder goes");
        assert!(live.path().exists(), "a running studio's folder stays");
        assert!(young.exists() && file.exists() && next.path().exists());
    }
}
