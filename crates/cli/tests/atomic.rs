//! Outputs are written atomically: a run killed in the middle of writing leaves every output
//! either as it was before or complete, never half written.

use std::process::{Command, Stdio};
use std::time::Duration;

use crate::util::arg;

const OLD: &[u8] = b"the previous file";

/// Whether `bytes` is the old content or a whole picture: a PNG ending with its IEND chunk, an
/// SVG ending with `</svg>`.
fn whole_or_old(bytes: &[u8]) -> bool {
    let png = bytes.starts_with(b"\x89PNG") && bytes.ends_with(&[0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82]);
    let svg = bytes.starts_with(b"<svg") && bytes.ends_with(b"</svg>\n");
    bytes == OLD || png || svg
}

/// Whether any file in `dir` differs from what was put there: the run has started writing.
fn writing_started(dir: &std::path::Path, names: &[&str]) -> bool {
    std::fs::read_dir(dir).map(|d| d.count()).unwrap_or(0) > names.len()
        || names.iter().any(|n| std::fs::metadata(dir.join(n)).map_or(true, |m| m.len() != OLD.len() as u64))
}

#[test]
fn killing_a_render_never_leaves_a_half_written_picture() {
    let row = &interlock_testkit::expected_rows()[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("pictures");
    let names = ["assembled.png", "exploded.png", "step_001.png", "step_002.png", "kernel_graph.png"];
    let mut interrupted = 0;
    // Kill the moment the first output (or its temporary) appears, then later and later.
    for extra_ms in [0u64, 0, 1, 2, 3, 5, 8, 12, 20, 40] {
        std::fs::create_dir_all(&out).expect("mkdir");
        for n in names {
            std::fs::write(out.join(n), OLD).expect("old file");
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_interlock"))
            .args(["render", &arg(&row.path()), "--size", "1600x1200", "--out", &arg(&out)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starts");
        let start = std::time::Instant::now();
        while !writing_started(&out, &names) && start.elapsed() < Duration::from_secs(60) {
            if child.try_wait().expect("status").is_some() {
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        std::thread::sleep(Duration::from_millis(extra_ms));
        if child.try_wait().expect("status").is_none() {
            interrupted += 1;
        }
        let _ = child.kill();
        let _ = child.wait();
        for entry in std::fs::read_dir(&out).expect("ls") {
            let path = entry.expect("entry").path();
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            if name.starts_with('.') && name.ends_with(".tmp") {
                continue; // a temporary the killed process could not remove; never the output
            }
            let bytes = std::fs::read(&path).expect("read");
            assert!(whole_or_old(&bytes), "{name} is half written after a kill ({} bytes)", bytes.len());
        }
        std::fs::remove_dir_all(&out).expect("clean");
    }
    assert!(interrupted > 0, "no run was interrupted; the test proved nothing");
}
