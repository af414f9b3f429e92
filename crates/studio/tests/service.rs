//! The studio as a service (issue "hardening round 3"): headers on every answer, JSON for every
//! refusal, names that are safe in headers, event ids that cannot wrap, the header deadline and
//! the bound on blocking work.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use interlock_studio::StudioOptions;
use serde_json::{Value, json};

use crate::{cube, get, own, post, raw, raw_with_head, start};

#[test]
fn every_answer_refuses_framing_and_sets_a_policy() {
    let addr = start(StudioOptions::default());
    let port = addr.port();
    let host = format!("Host: 127.0.0.1:{port}\r\n");
    for (target, headers) in [
        ("/", host.clone()),
        ("/view", host.clone()),
        ("/api/state", host.clone()),
        ("/nothing", host.clone()),
        ("/", "Host: evil.example\r\n".to_string()),
    ] {
        let (_, head, _) = raw_with_head(addr, "GET", target, &headers, b"");
        let head = head.to_ascii_lowercase();
        assert!(head.contains("content-security-policy: default-src 'self'"), "{target}: {head}");
        assert!(head.contains("frame-ancestors 'self'"), "{target}: {head}");
        assert!(head.contains("x-frame-options: sameorigin"), "{target}: {head}");
        assert!(head.contains("x-content-type-options: nosniff"), "{target}: {head}");
    }
}

/// A request's status and JSON body, from a head written out in full.
fn exchange(addr: std::net::SocketAddr, request: &[u8]) -> (u16, Value) {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(30))).expect("timeout");
    s.write_all(request).expect("write");
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    let split = out.windows(4).position(|w| w == b"\r\n\r\n").map_or(out.len(), |i| i + 4);
    let head = String::from_utf8_lossy(&out[..split]);
    let status = head.split(' ').nth(1).and_then(|c| c.parse().ok()).expect("status line");
    (status, serde_json::from_slice(&out[split..]).unwrap_or(Value::Null))
}

#[test]
fn refusals_are_json_whatever_refuses() {
    let addr = start(StudioOptions { max_upload: 4096, ..StudioOptions::default() });
    let port = addr.port();
    let says = |v: &Value| v["error"].as_str().is_some_and(|e| !e.is_empty());
    // Query strings that do not parse.
    for target in ["/api/open?resolution=8", "/api/open?name=a.puz&resolution=x"] {
        let (status, body) = own(addr, "POST", target, "application/octet-stream", b"2 2 2\n");
        assert_eq!(status, 400, "{target}: {body}");
        assert!(says(&body) && body["error"].as_str().unwrap_or("").contains("query"), "{target}: {body}");
    }
    let (status, body) = get(addr, "/api/job/events?id=minus-one");
    assert!(status == 400 && says(&body), "{status} {body}");
    let (status, body) = get(addr, "/api/export/3mf?gap=wide");
    assert!(status == 400 && says(&body), "{status} {body}");
    // A chunked body over the limit (no Content-Length to refuse it by), on every route that
    // takes a body.
    let chunked = |target: &str, media: &str| {
        let mut request = format!(
            "POST {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\n\
             Content-Type: {media}\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n"
        )
        .into_bytes();
        for _ in 0..3 {
            request.extend_from_slice(b"bb8\r\n");
            request.extend_from_slice(&[b'1'; 3000]);
            request.extend_from_slice(b"\r\n");
        }
        request.extend_from_slice(b"0\r\n\r\n");
        exchange(addr, &request)
    };
    for (target, media) in [
        ("/api/open?name=a.puz", "application/octet-stream"),
        ("/api/verdict", "application/json"),
        ("/api/design", "application/json"),
        ("/api/voxelize", "application/json"),
    ] {
        let (status, body) = chunked(target, media);
        assert!(status == 413 && says(&body), "{target}: {status} {body}");
    }
    // A method the route does not take.
    let (status, body) = get(addr, "/api/verdict");
    assert!(status == 405 && says(&body), "{status} {body}");
    assert_eq!(get(addr, "/api/state").0, 200, "the server still answers");
}

#[test]
fn any_name_downloads_and_the_move_api_names_pieces_as_asked() {
    let addr = start(StudioOptions::default());
    let port = addr.port();
    let vol = b"2 2 2\n1 1 1\n1 1 1 1 1 1 1 1\n";
    for (query, file) in [
        ("Kuh-%C3%A9.vol", "filename*=UTF-8''Kuh-%C3%A9.puz"),
        ("%E6%97%A5%E6%9C%AC.vol", "filename*=UTF-8''%E6%97%A5%E6%9C%AC.puz"),
        ("a%0D%0ASet-Cookie%3A%20x.vol", "filename=\"aSet-Cookie: x.puz\""),
        ("%3Cimg%20src%3Dx%20onerror%3Dalert(1)%3E.vol", "filename=\"<img src=x onerror=alert(1)>.puz\"\r\n"),
    ] {
        let (status, v) = own(addr, "POST", &format!("/api/open?name={query}"), "application/octet-stream", vol);
        assert_eq!(status, 200, "{query}: {v}");
        let (status, head, body) =
            raw_with_head(addr, "GET", "/api/export/puz", &format!("Host: 127.0.0.1:{port}\r\n"), b"");
        assert_eq!(status, 200, "{query}: {}", String::from_utf8_lossy(&body));
        assert!(head.contains(file), "{query}: {head}");
        assert!(!head.to_ascii_lowercase().contains("\nset-cookie:"), "no header smuggled in: {head}");
    }
    // A verdict's name with a line break is cleaned the same way.
    let grid = json!({ "dims": [2, 2, 2], "labels": vec![1; 8], "name": "日本\r\n<b>" });
    let (status, v) = post(addr, "/api/verdict", &grid);
    assert_eq!((status, v["name"].as_str()), (200, Some("日本<b>")), "{v}");
    assert_eq!(raw(addr, "GET", "/api/export/report", &format!("Host: 127.0.0.1:{port}\r\n"), b"").0, 200);
    // Two pieces, then a move of the largest index.
    let two = json!({ "dims": [2, 1, 1], "labels": [1, 2] });
    assert_eq!(post(addr, "/api/verdict", &two).0, 200);
    let request = json!({ "offsets": [[0, 0, 0], [0, 0, 0]], "pieces": [u64::MAX], "direction": "+x", "distance": 1 });
    let (status, body) = post(addr, "/api/move", &request);
    assert_eq!(status, 422, "{body}");
    assert!(body["error"].as_str().is_some_and(|e| e.contains("no piece 18446744073709551616")), "{body}");
}

#[test]
fn an_event_id_past_every_event_replays_nothing() {
    let addr = start(StudioOptions::default());
    let (status, started) =
        post(addr, "/api/design", &json!({ "shape": cube(4), "pieces": 3, "level": 3, "seconds": 60 }));
    assert_eq!(status, 202, "{started}");
    let port = addr.port();
    let events = |last: &str| {
        let headers = format!("Host: 127.0.0.1:{port}\r\nLast-Event-ID: {last}\r\n");
        String::from_utf8_lossy(&raw(addr, "GET", "/api/job/events", &headers, b"").1).into_owned()
    };
    let all = events("");
    assert!(all.contains("event: done") || all.contains("event: failed"), "{all}");
    for last in [u64::MAX.to_string(), (u64::MAX - 1).to_string(), "99999999999999999999999".to_string()] {
        let again = events(&last);
        if last.len() > 20 {
            // Not a number at all: read as no id, the whole stream again.
            assert!(again.contains("event:"), "{last}: {again}");
        } else {
            assert!(!again.contains("event:"), "Last-Event-ID {last} replayed: {again}");
        }
    }
}

#[test]
fn a_trickled_request_head_is_cut_off_at_the_deadline() {
    let addr = start(StudioOptions::default());
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_millis(200))).expect("timeout");
    let head = format!("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nX-Slow: ", addr.port());
    s.write_all(head.as_bytes()).expect("write");
    let start = Instant::now();
    let deadline = interlock_viewer::HEADER_DEADLINE;
    // One byte every 2 s (well inside the idle timeout) until the server hangs up.
    let closed = loop {
        assert!(start.elapsed() < deadline + Duration::from_secs(15), "still open after {:?}", start.elapsed());
        std::thread::sleep(Duration::from_secs(2));
        if s.write_all(b"a").is_err() {
            break start.elapsed();
        }
        let mut buf = [0u8; 512];
        match s.read(&mut buf) {
            Ok(0) => break start.elapsed(),
            Ok(_) => break start.elapsed(),
            Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {}
            Err(_) => break start.elapsed(),
        }
    };
    assert!(closed >= deadline - Duration::from_secs(1), "closed after {closed:?}, before the deadline");
    assert_eq!(get(addr, "/api/state").0, 200, "the server still answers");
}

#[test]
fn blocking_work_over_the_bound_is_refused_with_503_before_its_body_is_read() {
    let addr = start(StudioOptions { max_work: 1, ..StudioOptions::default() });
    let port = addr.port();
    // An upload that announces its body and sends it slowly holds the only slot.
    let mut slow = TcpStream::connect(addr).expect("connect");
    let body = b"2 2 2\n1 1 1\n1 1 1 1 1 1 1 1\n";
    let head = format!(
        "POST /api/open?name=slow.vol HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\n\
         Content-Type: application/octet-stream\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    slow.write_all(head.as_bytes()).expect("write");
    slow.write_all(&body[..4]).expect("write");
    std::thread::sleep(Duration::from_millis(500));
    let (status, head, refused) = raw_with_head(
        addr,
        "POST",
        "/api/verdict",
        &format!("Host: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\nContent-Type: application/json\r\n"),
        cube(2).to_string().as_bytes(),
    );
    assert_eq!(status, 503, "{}", String::from_utf8_lossy(&refused));
    assert!(head.to_ascii_lowercase().contains("retry-after: 1"), "{head}");
    let message: Value = serde_json::from_slice(&refused).expect("JSON");
    assert!(message["error"].as_str().is_some_and(|e| e.contains("busy")), "{message}");
    assert_eq!(get(addr, "/api/export/puz").0, 503, "downloads share the bound");
    // Pages and the state still answer, and the slow upload completes.
    assert_eq!(get(addr, "/api/state").0, 200);
    slow.write_all(&body[4..]).expect("write");
    let mut answer = Vec::new();
    let _ = slow.read_to_end(&mut answer);
    assert!(String::from_utf8_lossy(&answer).starts_with("HTTP/1.1 200"), "{}", String::from_utf8_lossy(&answer));
    // With the slot back, work is taken again.
    assert_eq!(post(addr, "/api/verdict", &cube(2)).0, 200);
}

#[test]
fn an_upload_that_unpacks_to_a_gigabyte_is_refused_and_the_server_stays_up() {
    let addr = start(StudioOptions::default());
    // 134 million `f 1 2 3` lines in 1.5 MB of gzip, and a PLY announcing 178 million vertices.
    let faces = interlock_testkit::gzip_repeated(&b"f 1 2 3\n".repeat(1 << 20), 134);
    assert!(faces.len() < 2 << 20, "{} bytes", faces.len());
    let (status, body) = own(addr, "POST", "/api/open?name=bomb.obj.gz", "application/octet-stream", &faces);
    assert_eq!(status, 422, "{body}");
    assert!(body["error"].as_str().is_some_and(|e| e.contains("bomb.obj.gz") && e.contains("triangles")), "{body}");
    let ply = b"ply\nformat ascii 1.0\nelement vertex 178000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
    let (status, body) = own(addr, "POST", "/api/open?name=bomb.ply", "application/octet-stream", ply);
    assert_eq!(status, 422, "{body}");
    assert!(body["error"].as_str().is_some_and(|e| e.contains("vertices")), "{body}");
    assert_eq!(get(addr, "/api/state").0, 200, "the server still answers");
}

#[test]
fn a_design_jobs_time_limit_holds_on_a_slow_shape() {
    let addr = start(StudioOptions::default());
    let port = addr.port();
    // The largest solid the studio takes (32³): carving a piece out of it and every evaluation
    // are slow, and no level-200 puzzle is there to find.
    let begun = Instant::now();
    let (status, started) =
        post(addr, "/api/design", &json!({ "shape": cube(32), "pieces": 4, "level": 200, "seconds": 2 }));
    assert_eq!(status, 202, "{started}");
    let (_, stream) = raw(addr, "GET", "/api/job/events", &format!("Host: 127.0.0.1:{port}\r\n"), b"");
    let took = begun.elapsed();
    let text = String::from_utf8_lossy(&stream);
    assert!(text.contains("event: done") || text.contains("event: failed"), "{text}");
    // The bar (2 s past the limit) and room for a busy machine.
    assert!(took < Duration::from_secs(2 + 2 + 3), "the 2 s job ended after {took:?}");
}

#[test]
fn design_requests_follow_the_librarys_rule_for_k() {
    let addr = start(StudioOptions::default());
    // Four voxels hold at most two pieces of two voxels or more (the studio once let three through).
    let grid = json!({ "dims": [2, 2, 1], "labels": [1, 1, 1, 1] });
    let (status, body) = post(addr, "/api/design", &json!({ "shape": grid, "pieces": 3, "level": 1 }));
    assert_eq!(status, 422, "{body}");
    assert!(body["error"].as_str().is_some_and(|e| e.contains("at most 2 pieces")), "{body}");
    let (status, body) = post(addr, "/api/design", &json!({ "shape": cube(2), "pieces": 21, "level": 1 }));
    assert_eq!(status, 422, "{body}");
}
