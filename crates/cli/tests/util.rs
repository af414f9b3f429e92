//! Running the built binary in a scratch folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The result of one run.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `interlock` with `args` in `dir`.
pub fn interlock(dir: &Path, args: &[&str]) -> Run {
    let out: Output =
        Command::new(env!("CARGO_BIN_EXE_interlock")).args(args).current_dir(dir).output().expect("the binary runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A path as a string argument.
pub fn arg(p: &Path) -> String {
    p.display().to_string()
}

/// Writes `content` to `dir/name` and returns its path.
pub fn file(dir: &Path, name: &str, content: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, content).expect("write fixture");
    p
}
