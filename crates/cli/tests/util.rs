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

/// Starts `interlock ARGS` (a server: `view` or `studio` with `--no-open`) in `dir` with the
/// environment `env`, and reads the URL it prints first; the child and the URL.
pub fn serve(dir: &Path, args: &[&str], env: &[(&str, &Path)]) -> (std::process::Child, String) {
    use std::io::BufRead;
    let mut child = Command::new(env!("CARGO_BIN_EXE_interlock"))
        .args(args)
        .envs(env.iter().map(|&(k, v)| (k, v)))
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("starts");
    let mut line = String::new();
    std::io::BufReader::new(child.stdout.take().expect("stdout")).read_line(&mut line).expect("a line");
    let url = line.split_whitespace().find(|w| w.starts_with("http://")).expect("a URL").to_string();
    (child, url)
}
