//! Reading a file or stream no further than its budget: a file (or what a small file unpacks
//! to) that is larger than any valid input of its format is refused by its size, before its
//! bytes are read, or as soon as the budget is passed, never after all of it is in memory.

use std::io::Read;
use std::path::Path;

/// The whole file at `path`, refused (an [`std::io::ErrorKind::FileTooLarge`] error saying so)
/// when it holds more than `max` bytes: by its size first, then while reading (a file that
/// grows, a pipe).
///
/// # Errors
/// The read's errors, or the refusal.
pub fn read_file_within(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    if let Ok(meta) = file.metadata()
        && meta.is_file()
        && meta.len() > max
    {
        return Err(too_large(meta.len(), max));
    }
    read_within(file, max)
}

/// What `source` yields, refused once it passes `max` bytes. The buffer grows by doubling up
/// to `max` and no further, so the refusal costs at most `max` bytes.
///
/// # Errors
/// The read's errors, or an [`std::io::ErrorKind::FileTooLarge`] refusal.
pub fn read_within(mut source: impl Read, max: u64) -> std::io::Result<Vec<u8>> {
    let max = usize::try_from(max).unwrap_or(usize::MAX);
    let mut out: Vec<u8> = Vec::new();
    let mut chunk = vec![0u8; 1 << 16];
    loop {
        let n = match source.read(&mut chunk) {
            Ok(0) => return Ok(out),
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if out.len().saturating_add(n) > max {
            return Err(std::io::Error::new(
                std::io::ErrorKind::FileTooLarge,
                format!("more than {} (the most this format takes)", bytes(max as u64)),
            ));
        }
        reserve_within(&mut out, n, max);
        out.extend_from_slice(&chunk[..n]);
    }
}

/// Makes room for `n` more bytes in `out`, doubling its capacity but never past `max`.
pub fn reserve_within(out: &mut Vec<u8>, n: usize, max: usize) {
    let needed = out.len() + n;
    if needed > out.capacity() {
        let want = out.capacity().saturating_mul(2).max(needed).max(1 << 16).min(max.max(needed));
        out.reserve_exact(want - out.len());
    }
}

fn too_large(size: u64, max: u64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::FileTooLarge,
        format!("the file is {} (at most {} in this format)", bytes(size), bytes(max)),
    )
}

/// A byte count for a person: `12 MiB`, `3 KiB`, `17 bytes`.
fn bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 20 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_up_to_the_budget_and_refuses_past_it() {
        let data = vec![7u8; 200_000];
        assert_eq!(read_within(&data[..], 200_000).expect("fits"), data);
        let e = read_within(&data[..], 199_999).expect_err("over");
        assert_eq!(e.kind(), std::io::ErrorKind::FileTooLarge);
        // An endless stream stops at the budget.
        let e = read_within(std::io::repeat(0), 1 << 20).expect_err("endless");
        assert_eq!(e.kind(), std::io::ErrorKind::FileTooLarge);
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("big");
        std::fs::write(&path, &data).expect("write");
        let e = read_file_within(&path, 1000).expect_err("by its size");
        assert!(e.to_string().contains("195 KiB (at most 1000 bytes"), "{e}");
    }

    #[test]
    fn the_buffer_never_grows_past_the_budget() {
        let mut out = Vec::new();
        for _ in 0..100 {
            reserve_within(&mut out, 1000, 70_000);
            out.extend_from_slice(&[0; 1000][..(70_000 - out.len()).min(1000)]);
            assert!(out.capacity() <= 70_000, "{}", out.capacity());
            if out.len() == 70_000 {
                break;
            }
        }
    }
}
