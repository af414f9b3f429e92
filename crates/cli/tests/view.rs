//! `interlock view`: prints its loopback URL, serves the page and the API, refuses bad input.

use std::io::{Read, Write};
use std::net::TcpStream;

use crate::util::{arg, interlock, serve};

/// Starts `interlock view PATH --no-open` in `dir`, reads the URL it prints, asks it for
/// `/api/puzzle` and stops it; the URL and the raw HTTP reply.
fn view_and_get_puzzle(dir: &std::path::Path, path: &str) -> (String, String) {
    let (mut child, url) = serve(dir, &["view", path, "--no-open"], &[]);
    let host = url.trim_start_matches("http://").trim_end_matches('/');
    let mut s = TcpStream::connect(host).expect("connects");
    let request = format!("GET /api/puzzle HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n");
    s.write_all(request.as_bytes()).expect("write");
    let mut reply = String::new();
    s.read_to_string(&mut reply).expect("read");
    let _ = child.kill();
    let _ = child.wait();
    (url, reply)
}

#[test]
fn view_prints_a_loopback_url_and_serves_the_api() {
    let row = &interlock_testkit::expected_rows()[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let (url, reply) = view_and_get_puzzle(dir.path(), &arg(&row.path()));
    assert!(url.starts_with("http://127.0.0.1:"), "{url}");
    assert!(reply.starts_with("HTTP/1.1 200"), "{reply}");
    assert!(reply.contains(&format!("\"level\":{}", row.level)), "{reply}");
}

#[test]
fn view_refuses_bad_input_with_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(dir.path(), &["view", "missing.puz", "--no-open"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("missing.puz"), "{}", run.stderr);
    std::fs::write(dir.path().join("bad.puz"), "1 1 1\n1 1 1\n7 ").expect("write");
    let run = interlock(dir.path(), &["view", "bad.puz", "--no-open"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(!run.stderr.contains("panicked"));
}

#[test]
fn view_reads_a_burrtools_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let row = &interlock_testkit::expected_rows()[0];
    let run = interlock(dir.path(), &["convert", &arg(&row.path()), "p.xmpuzzle"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (_, reply) = view_and_get_puzzle(dir.path(), "p.xmpuzzle");
    assert!(reply.contains(&format!("\"level\":{}", row.level)), "{reply}");
}
