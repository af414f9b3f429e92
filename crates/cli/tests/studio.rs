//! `interlock studio` as a service under load, and its work folder: 16 simultaneous uploads of a
//! 7.6 MiB mesh and 200 clients at once, a page that keeps answering within a second and a
//! process under its memory ceiling (README, "Limits"); a private work folder, removed on exit
//! and, after a kill, by the next start.

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The studio's documented memory ceiling under the load below (README, "Limits").
const CEILING_KIB: u64 = 1 << 20;

/// A studio started with its temporary folder in `tmp`; the child and its port.
fn studio(tmp: &Path) -> (Child, u16) {
    let (child, url) = crate::util::serve(tmp, &["studio", "--no-open", "--port", "0"], &[("TMPDIR", tmp)]);
    let port = url
        .split("127.0.0.1:")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no port in {url:?}"));
    (child, port)
}

/// One request; the status (0 when the connection failed).
fn request(port: u16, method: &str, target: &str, media: &str, body: &[u8]) -> u16 {
    let Ok(mut s) = TcpStream::connect(("127.0.0.1", port)) else { return 0 };
    let _ = s.set_read_timeout(Some(Duration::from_secs(120)));
    let head = format!(
        "{method} {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\n\
         Content-Type: {media}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    if s.write_all(head.as_bytes()).and_then(|()| s.write_all(body)).is_err() {
        return 0;
    }
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    String::from_utf8_lossy(&out).split(' ').nth(1).and_then(|c| c.parse().ok()).unwrap_or(0)
}

/// A closed UV sphere as OBJ text of about `bytes` bytes.
fn sphere_obj(bytes: usize) -> Vec<u8> {
    // About 30 bytes a vertex and 2 × 22 bytes of faces a vertex.
    let n = ((bytes / 74) as f64).sqrt().ceil() as usize;
    let mut s = String::with_capacity(bytes + bytes / 8);
    for i in 1..n {
        let t = std::f64::consts::PI * i as f64 / n as f64;
        for j in 0..n {
            let p = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            let _ = writeln!(s, "v {:.6} {:.6} {:.6}", t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
        }
    }
    s.push_str("v 0 0 1\nv 0 0 -1\n");
    let at = |i: usize, j: usize| (i - 1) * n + j % n + 1;
    let (top, bottom) = ((n - 1) * n + 1, (n - 1) * n + 2);
    for j in 0..n {
        let _ = writeln!(s, "f {top} {} {}", at(1, j), at(1, j + 1));
        let _ = writeln!(s, "f {bottom} {} {}", at(n - 1, j + 1), at(n - 1, j));
    }
    for i in 1..n - 1 {
        for j in 0..n {
            let (a, b, c, d) = (at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
            let _ = writeln!(s, "f {a} {d} {c}\nf {a} {c} {b}");
        }
    }
    s.into_bytes()
}

/// The largest resident size the process `pid` has had, in KiB.
fn peak_kib(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(0)
}

/// The studio's work folders in `tmp`.
fn work_folders(tmp: &Path) -> Vec<std::path::PathBuf> {
    let mut found: Vec<_> = std::fs::read_dir(tmp)
        .map(|d| d.flatten().map(|e| e.path()).filter(|p| p.to_string_lossy().contains("interlock-studio-")).collect())
        .unwrap_or_default();
    found.sort();
    found
}

#[test]
fn the_studio_keeps_answering_under_load_within_its_memory_ceiling() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (mut child, port) = studio(tmp.path());
    let mesh = Arc::new(sphere_obj(7_600 << 10));
    assert!(mesh.len() > 7 << 20, "{} bytes", mesh.len());
    let stop = Arc::new(AtomicBool::new(false));
    let statuses = Arc::new(Mutex::new(Vec::new()));
    // 200 clients asking for the page again and again.
    let clients: Vec<_> = (0..200)
        .map(|_| {
            let (stop, statuses) = (stop.clone(), statuses.clone());
            std::thread::spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let status = request(port, "GET", "/", "text/html", b"");
                    statuses.lock().expect("lock").push(status);
                    std::thread::sleep(Duration::from_millis(100));
                }
            })
        })
        .collect();
    // A person using the page: how long the page takes, every 200 ms.
    let probe = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            let mut slowest = Duration::ZERO;
            while !stop.load(Ordering::Relaxed) {
                let start = Instant::now();
                assert_eq!(request(port, "GET", "/", "text/html", b""), 200);
                slowest = slowest.max(start.elapsed());
                std::thread::sleep(Duration::from_millis(200));
            }
            slowest
        })
    };
    let uploads: Vec<_> = (0..16)
        .map(|_| {
            let mesh = mesh.clone();
            std::thread::spawn(move || {
                request(port, "POST", "/api/open?name=sphere.obj&resolution=2", "application/octet-stream", &mesh)
            })
        })
        .collect();
    let upload_statuses: Vec<u16> = uploads.into_iter().map(|u| u.join().expect("upload thread")).collect();
    std::thread::sleep(Duration::from_secs(1));
    stop.store(true, Ordering::Relaxed);
    let slowest = probe.join().expect("probe");
    for c in clients {
        c.join().expect("client");
    }
    let peak = peak_kib(child.id());
    let _ = child.kill();
    let _ = child.wait();
    let page_statuses = statuses.lock().expect("lock").clone();
    assert!(upload_statuses.iter().all(|&s| s == 200 || s == 503), "uploads answered {upload_statuses:?}");
    let taken = upload_statuses.iter().filter(|&&s| s == 200).count();
    assert!(taken >= 1, "some upload is taken: {upload_statuses:?}");
    assert!(
        page_statuses.len() > 1000 && page_statuses.iter().all(|&s| s == 200),
        "{} page requests",
        page_statuses.len()
    );
    assert!(slowest < Duration::from_secs(1), "the page took {slowest:?} under load");
    assert!(peak > 0 && peak < CEILING_KIB, "peak resident {peak} KiB (ceiling {CEILING_KIB})");
    eprintln!(
        "uploads {upload_statuses:?}; {} page requests, slowest probe {slowest:?}; peak {peak} KiB",
        page_statuses.len()
    );
}

#[cfg(unix)]
fn signal(child: &Child, name: &str) {
    let _ = Command::new("kill").args([&format!("-{name}"), &child.id().to_string()]).status();
}

#[cfg(unix)]
#[test]
fn the_work_folder_is_private_removed_on_exit_and_after_a_kill() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().expect("tempdir");
    let vol = b"2 2 2\n1 1 1\n1 1 1 1 1 1 1 1\n";
    // Stopped by SIGTERM: nothing stays.
    let (mut child, port) = studio(tmp.path());
    let folders = work_folders(tmp.path());
    assert_eq!(folders.len(), 1, "{folders:?}");
    let mode = std::fs::metadata(&folders[0]).expect("stat").permissions().mode() & 0o777;
    assert_eq!(mode, 0o700, "the work folder is the user's alone");
    assert_eq!(request(port, "POST", "/api/open?name=a.vol", "application/octet-stream", vol), 200);
    signal(&child, "TERM");
    let status = child.wait().expect("exits");
    assert!(status.success(), "{status}");
    assert!(work_folders(tmp.path()).is_empty(), "removed on exit");
    // Killed: the folder stays until the next studio starts.
    let (mut killed, _) = studio(tmp.path());
    let left = work_folders(tmp.path());
    signal(&killed, "KILL");
    let _ = killed.wait();
    assert_eq!(work_folders(tmp.path()), left, "a killed studio cannot clean up");
    let (mut next, _) = studio(tmp.path());
    let now = work_folders(tmp.path());
    assert_eq!(now.len(), 1, "{now:?}");
    assert_ne!(now, left, "the dead studio's folder went at the next start");
    let _ = next.kill();
    let _ = next.wait();
}
