//! The studio's server over real sockets: every route, the loopback gate (Host, Origin, media
//! type), limits (oversize bodies, grids over the limits), malformed JSON and files, a design
//! job followed to its end through its event stream, and the server answering after each.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::Arc;
use std::time::Duration;

mod service;

use interlock_studio::{Studio, StudioOptions, router, serve_on};
use interlock_testkit::expected_rows;
use serde_json::{Value, json};

fn start(options: StudioOptions) -> SocketAddr {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("runtime");
        rt.block_on(async move {
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("bind");
            let addr = listener.local_addr().expect("addr");
            tx.send(addr).expect("send");
            let studio = Studio::new(options).expect("studio");
            serve_on(listener, router(Arc::new(studio), addr), std::future::pending()).await.expect("serve");
        });
    });
    rx.recv().expect("server started")
}

/// A raw HTTP/1.1 request with exactly `headers`; status and body.
fn raw(addr: SocketAddr, method: &str, target: &str, headers: &str, body: &[u8]) -> (u16, Vec<u8>) {
    let (status, _, body) = raw_with_head(addr, method, target, headers, body);
    (status, body)
}

/// [`raw`] with the response's head (status line and headers) as text.
fn raw_with_head(addr: SocketAddr, method: &str, target: &str, headers: &str, body: &[u8]) -> (u16, String, Vec<u8>) {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(60))).expect("timeout");
    let head =
        format!("{method} {target} HTTP/1.1\r\n{headers}Connection: close\r\nContent-Length: {}\r\n\r\n", body.len());
    s.write_all(head.as_bytes()).expect("write");
    let _ = s.write_all(body);
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    let split = out.windows(4).position(|w| w == b"\r\n\r\n").map_or(out.len(), |i| i + 4);
    let text = String::from_utf8_lossy(&out[..split]).into_owned();
    let status = text.split(' ').nth(1).and_then(|c| c.parse().ok()).expect("status line");
    (status, text, out[split..].to_vec())
}

/// A request as the studio's own page sends it.
fn own(addr: SocketAddr, method: &str, target: &str, media: &str, body: &[u8]) -> (u16, Value) {
    let port = addr.port();
    let headers = format!("Host: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\nContent-Type: {media}\r\n");
    let (status, body) = raw(addr, method, target, &headers, body);
    (status, serde_json::from_slice(&body).unwrap_or(Value::Null))
}

fn post(addr: SocketAddr, target: &str, body: &Value) -> (u16, Value) {
    own(addr, "POST", target, "application/json", body.to_string().as_bytes())
}

fn get(addr: SocketAddr, target: &str) -> (u16, Value) {
    own(addr, "GET", target, "application/json", b"")
}

fn cube(n: usize) -> Value {
    json!({ "dims": [n, n, n], "labels": vec![1; n * n * n] })
}

#[test]
fn the_gate_refuses_other_hosts_origins_and_media_types() {
    let addr = start(StudioOptions::default());
    let port = addr.port();
    let (status, _) = raw(addr, "GET", "/api/state", "Host: evil.example:80\r\n", b"");
    assert_eq!(status, 421, "DNS rebinding");
    let body = cube(2).to_string();
    let foreign =
        format!("Host: 127.0.0.1:{port}\r\nOrigin: http://evil.example\r\nContent-Type: application/json\r\n");
    assert_eq!(raw(addr, "POST", "/api/verdict", &foreign, body.as_bytes()).0, 403);
    let no_origin = format!("Host: 127.0.0.1:{port}\r\nContent-Type: application/json\r\n");
    assert_eq!(raw(addr, "POST", "/api/verdict", &no_origin, body.as_bytes()).0, 403);
    assert_eq!(own(addr, "POST", "/api/verdict", "text/plain", body.as_bytes()).0, 415);
    // Raw bytes are taken by the upload route only.
    assert_eq!(own(addr, "POST", "/api/verdict", "application/octet-stream", body.as_bytes()).0, 415);
    assert_eq!(get(addr, "/api/state").0, 200, "the server still answers");
}

#[test]
fn every_route_answers_and_bad_requests_get_a_message() {
    let addr = start(StudioOptions { max_upload: 4096, ..StudioOptions::default() });
    let port = addr.port();
    // Pages and files.
    let page = format!("Host: 127.0.0.1:{port}\r\n");
    for target in ["/", "/studio/studio.js", "/studio/js/editor.js", "/view", "/assets/viewer.js", "/assets/js/api.js"]
    {
        assert_eq!(raw(addr, "GET", target, &page, b"").0, 200, "{target}");
    }
    for target in ["/studio/../Cargo.toml", "/assets/..%2fserver.rs", "/nothing"] {
        assert_eq!(raw(addr, "GET", target, &page, b"").0, 404, "{target}");
    }
    // Before anything is open.
    assert_eq!(get(addr, "/api/state").1["empty"], true);
    assert_eq!(get(addr, "/api/puzzle").0, 409);
    assert_eq!(get(addr, "/api/export/puz").0, 409);
    assert_eq!(get(addr, "/api/job/events").0, 404);
    assert_eq!(post(addr, "/api/job/cancel", &json!({})).1["cancelled"], false);
    // Malformed and over the limits.
    let (status, body) = own(addr, "POST", "/api/verdict", "application/json", b"{not json");
    assert_eq!(status, 400);
    assert!(body["error"].as_str().is_some_and(|e| e.contains("bad verdict request")), "{body}");
    assert_eq!(post(addr, "/api/verdict", &json!({ "dims": [2, 2], "labels": [] })).0, 400);
    let (status, body) = post(addr, "/api/verdict", &json!({ "dims": [65, 1, 1], "labels": vec![1; 65] }));
    assert_eq!(status, 422, "{body}");
    let big = vec![b'1'; 8192];
    assert_eq!(own(addr, "POST", "/api/open?name=a.puz", "application/octet-stream", &big).0, 413);
    let (status, body) = own(addr, "POST", "/api/open?name=evil.sh", "application/octet-stream", b"x");
    assert_eq!(status, 422);
    assert!(body["error"].as_str().is_some_and(|e| e.contains("evil.sh")), "{body}");
    let (status, body) = own(addr, "POST", "/api/open?name=../broken.puz", "application/octet-stream", b"2 2 x");
    assert_eq!(status, 422);
    let message = body["error"].as_str().unwrap_or_default();
    assert!(message.contains("broken.puz") && !message.contains("upload-") && !message.contains(".."), "{message}");
    let (status, body) =
        own(addr, "POST", "/api/open?name=bad.obj", "application/octet-stream", b"v 0 0 nan\nf 1 2 3\n");
    assert_eq!(status, 422, "{body}");
    assert_eq!(post(addr, "/api/voxelize", &json!({ "resolution": 4 })).0, 422, "no mesh yet");
    assert_eq!(post(addr, "/api/design", &json!({ "pieces": 3 })).0, 400, "no shape");
    assert_eq!(post(addr, "/api/design", &json!({ "shape": cube(2), "pieces": 30 })).0, 422);
    assert_eq!(post(addr, "/api/design", &json!({ "shape": cube(2), "pieces": 3, "seconds": 1e9 })).0, 422);
    assert_eq!(post(addr, "/api/design", &json!({ "modify": true })).0, 422, "nothing to modify");
    assert_eq!(get(addr, "/api/state").0, 200, "the server still answers");
}

#[test]
fn an_opened_puzzle_is_analysed_edited_and_exported() {
    let addr = start(StudioOptions::default());
    let row = &expected_rows()[0];
    let bytes = std::fs::read(row.path()).expect("reference puzzle");
    let (status, v) = own(addr, "POST", "/api/open?name=ref.puz", "application/octet-stream", &bytes);
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["level"].as_u64(), Some(row.level as u64));
    assert_eq!(v["disassemblable"], true);
    // The viewer's API now shows it.
    assert_eq!(get(addr, "/api/puzzle").1["level"].as_u64(), Some(row.level as u64));
    assert!(get(addr, "/api/plan").1["steps"].as_array().is_some_and(|s| !s.is_empty()));
    assert_eq!(get(addr, "/api/graph").0, 200);
    // An edit that splits a piece is refused and leaves the puzzle as it was.
    let dims = v["dims"].clone();
    let mut labels: Vec<u8> = serde_json::from_value(v["labels"].clone()).expect("labels");
    let first = labels.iter().position(|&l| l == 1).expect("piece 1");
    let far = labels.iter().rposition(|&l| l == 1).expect("piece 1");
    let mut split = vec![0u8; labels.len()];
    split[first] = 1;
    split[far] = 1;
    if first + 1 < far {
        let (status, body) = post(addr, "/api/verdict", &json!({ "dims": dims, "labels": split }));
        assert_eq!(status, 422, "{body}");
        assert_eq!(get(addr, "/api/puzzle").1["level"].as_u64(), Some(row.level as u64));
    }
    // Emptying a voxel is a valid edit with a new verdict.
    labels[first] = 0;
    if let (200, edited) = post(addr, "/api/verdict", &json!({ "dims": dims, "labels": labels, "name": "edited" })) {
        assert_eq!(edited["name"], "edited");
    }
    for (kind, magic) in
        [("puz", &b""[..]), ("xmpuzzle", b"\x1f\x8b"), ("png", b"\x89PNG"), ("3mf", b"PK"), ("stl", b"")]
    {
        let port = addr.port();
        let (status, body) = raw(
            addr,
            "GET",
            &format!("/api/export/{kind}?gap=0.1&voxel_mm=5"),
            &format!("Host: 127.0.0.1:{port}\r\n"),
            b"",
        );
        assert_eq!(status, 200, "{kind}");
        assert!(body.starts_with(magic) && !body.is_empty(), "{kind}");
    }
    assert_eq!(get(addr, "/api/export/stl?piece=99").0, 400);
    assert_eq!(get(addr, "/api/export/3mf?gap=0.7").0, 400);
    assert_eq!(get(addr, "/api/export/exe").0, 404);
    let (status, body) = get(addr, "/api/export/smooth3mf");
    assert_eq!(status, 409, "a .puz has no mesh to cut: {body}");
    assert!(body["error"].as_str().is_some_and(|e| e.contains("mesh")), "{body}");
}

#[test]
fn a_mesh_is_voxelised_and_its_smooth_pieces_download_with_their_check() {
    let addr = start(StudioOptions::default());
    let bytes = std::fs::read(interlock_testkit::reference_mesh("Moai")).expect("the shipped Moai");
    let (status, v) = own(addr, "POST", "/api/open?name=Moai.obj.gz&resolution=4", "application/octet-stream", &bytes);
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["from_mesh"], true);
    // A hand edit on the same grid keeps the mesh; two pieces when the shape splits cleanly.
    let labels: Vec<u8> = serde_json::from_value(v["labels"].clone()).expect("labels");
    let (status, edited) = post(addr, "/api/verdict", &json!({ "dims": v["dims"], "labels": labels, "name": "Moai" }));
    assert_eq!(status, 200, "{edited}");
    assert_eq!(edited["from_mesh"], true);
    let port = addr.port();
    let (status, head, body) = raw_with_head(
        addr,
        "GET",
        "/api/export/smooth3mf?gap=0.05&voxel_mm=8",
        &format!("Host: 127.0.0.1:{port}\r\n"),
        b"",
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    assert!(body.starts_with(b"PK"), "a 3MF (zip)");
    let check = head
        .lines()
        .find_map(|l| l.strip_prefix("x-mechanical-check: "))
        .expect("the mechanical check travels with the file");
    assert!(check == "ok" || check.starts_with("smooth piece"), "{check}");
    assert!(head.contains("Moai-smooth.3mf"), "{head}");
    // The smooth pieces are the mesh: the 3MF holds more triangles than the 4-voxel-wide boxes.
    let (_, _, voxel) =
        raw_with_head(addr, "GET", "/api/export/3mf?gap=0.05&voxel_mm=8", &format!("Host: 127.0.0.1:{port}\r\n"), b"");
    assert!(body.len() > voxel.len(), "smooth {} bytes vs voxel {} bytes", body.len(), voxel.len());
    assert_eq!(get(addr, "/api/export/smooth3mf?gap=0.6").0, 400, "the gap is checked as for voxel pieces");
}

#[test]
fn a_design_job_streams_progress_and_its_result() {
    let addr = start(StudioOptions::default());
    let (status, started) =
        post(addr, "/api/design", &json!({ "shape": cube(4), "pieces": 3, "level": 3, "seconds": 60 }));
    assert_eq!(status, 202, "{started}");
    let id = started["job"].as_u64().expect("job id");
    let port = addr.port();
    let (status, stream) =
        raw(addr, "GET", &format!("/api/job/events?id={id}"), &format!("Host: 127.0.0.1:{port}\r\n"), b"");
    assert_eq!(status, 200);
    let text = String::from_utf8_lossy(&stream);
    assert!(text.contains("event: progress"), "{text}");
    let done = text.split("event: done").nth(1).expect("a done event");
    let data = done.lines().find_map(|l| l.strip_prefix("data: ")).expect("its data");
    let result: Value = serde_json::from_str(data).expect("JSON");
    assert_eq!(result["reached"], true);
    assert!(result["verdict"]["level"].as_u64().is_some_and(|l| l >= 3));
    assert_eq!(result["verdict"]["pieces"], 3);
    // The result is the current puzzle, and a reconnect after the last event gets nothing new.
    assert_eq!(get(addr, "/api/state").1["verdict"]["pieces"], 3);
    let last: usize = text.matches("\nid: ").count() - 1;
    let (_, again) = raw(
        addr,
        "GET",
        &format!("/api/job/events?id={id}"),
        &format!("Host: 127.0.0.1:{port}\r\nLast-Event-ID: {last}\r\n"),
        b"",
    );
    assert!(!String::from_utf8_lossy(&again).contains("event:"), "resumed after the last event");
}

/// The studio refuses the time limits every front end refuses (none above 0, past the library's
/// cap of 10^9 s) even when its own bound on a job is set higher, and takes the cap itself.
#[test]
fn a_design_jobs_time_limit_is_refused_as_everywhere() {
    let options = StudioOptions { max_seconds: 2.0 * interlock_design::MAX_TIME_LIMIT, ..StudioOptions::default() };
    let addr = start(options);
    let max = interlock_design::MAX_TIME_LIMIT;
    for bad in [0.0, -1.0, max * 1.1] {
        let (status, body) = post(addr, "/api/design", &json!({ "shape": cube(4), "pieces": 3, "seconds": bad }));
        assert_eq!(status, 422, "{bad}: {body}");
        assert!(body["error"].as_str().is_some_and(|e| e.contains("time limit")), "{body}");
    }
    let (status, started) = post(addr, "/api/design", &json!({ "shape": cube(4), "pieces": 3, "seconds": max }));
    assert_eq!(status, 202, "the cap itself is taken: {started}");
    assert_eq!(post(addr, "/api/job/cancel", &json!({})).1["cancelled"], true);
    let port = addr.port();
    let (_, stream) = raw(addr, "GET", "/api/job/events", &format!("Host: 127.0.0.1:{port}\r\n"), b"");
    let text = String::from_utf8_lossy(&stream);
    assert!(text.contains("event: done") || text.contains("event: failed"), "{text}");
    assert!(!text.contains("time limit 1000000000"), "the library took the studio's limit: {text}");
}

/// The page's "big maze / clean path" choice: a design job with a graph goal reports it, and a
/// bad goal (or one on a hunt) is refused before the job starts.
#[test]
fn a_design_job_can_aim_at_a_small_kernel_graph() {
    let addr = start(StudioOptions::default());
    for bad in [json!({ "graph": "sideways", "level": 3 }), json!({ "graph": "big" })] {
        let mut request = json!({ "shape": cube(4), "pieces": 3, "seconds": 30 });
        request.as_object_mut().expect("object").extend(bad.as_object().expect("object").clone());
        let (status, body) = post(addr, "/api/design", &request);
        assert_eq!(status, 422, "{request}: {body}");
    }
    let request =
        json!({ "shape": cube(4), "pieces": 3, "level": 3, "graph": "small", "graph_nodes": 8, "seconds": 60 });
    let (status, started) = post(addr, "/api/design", &request);
    assert_eq!(status, 202, "{started}");
    let port = addr.port();
    let (_, stream) = raw(addr, "GET", "/api/job/events", &format!("Host: 127.0.0.1:{port}\r\n"), b"");
    let text = String::from_utf8_lossy(&stream);
    let done = text.split("event: done").nth(1).unwrap_or_else(|| panic!("no done event: {text}"));
    let data = done.lines().find_map(|l| l.strip_prefix("data: ")).expect("its data");
    let result: Value = serde_json::from_str(data).expect("JSON");
    assert_eq!(result["report"]["graph"], "small", "{result}");
    assert!(result["verdict"]["kernel"]["nodes"].as_u64().is_some_and(|n| n <= 8), "{result}");
    assert!(result["verdict"]["level"].as_u64().is_some_and(|l| l >= 3), "{result}");
}

#[test]
fn cancel_stops_a_hunt() {
    let addr = start(StudioOptions::default());
    let (status, started) = post(addr, "/api/design", &json!({ "shape": cube(4), "pieces": 4, "seconds": 300 }));
    assert_eq!(status, 202, "{started}");
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(post(addr, "/api/job/cancel", &json!({})).1["cancelled"], true);
    let port = addr.port();
    let start = std::time::Instant::now();
    let (_, stream) = raw(addr, "GET", "/api/job/events", &format!("Host: 127.0.0.1:{port}\r\n"), b"");
    let text = String::from_utf8_lossy(&stream);
    assert!(text.contains("event: done") || text.contains("event: failed"), "{text}");
    assert!(start.elapsed() < Duration::from_secs(30), "the job ended soon after the cancel");
}
