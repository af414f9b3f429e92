//! One request through every front end gives one report: `interlock design` on one machine, the
//! studio's design job and `interlock design --cluster` all run `interlock_design::Job`, so
//! their reports agree field by field, times and the input's name aside (the Python package's
//! test compares its report with this binary's the same way).

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

use serde_json::{Value, json};

use crate::util::{arg, interlock, serve};

/// What differs between two runs of one request: the clock, and how each front end names its
/// input. Everything else must be equal.
fn without_times(report: &Value) -> Value {
    let mut r = report.clone();
    let o = r.as_object_mut().expect("a report is an object");
    for key in ["input", "seconds", "found_at_seconds", "cluster"] {
        o.remove(key);
    }
    if let Some(history) = o.get_mut("history").and_then(Value::as_array_mut) {
        for rise in history {
            rise.as_object_mut().expect("a rise is an object").remove("seconds");
        }
    }
    r
}

/// `method target` with a JSON body on the studio at `port`; the status and the body.
fn studio_call(port: u16, method: &str, target: &str, body: &str) -> (u16, String) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).expect("connects");
    s.set_read_timeout(Some(Duration::from_secs(300))).expect("timeout");
    let head = format!(
        "{method} {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nOrigin: http://127.0.0.1:{port}\r\n\
         Content-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).and_then(|()| s.write_all(body.as_bytes())).expect("sends");
    let mut out = String::new();
    s.read_to_string(&mut out).expect("answer");
    let status = out.split(' ').nth(1).and_then(|c| c.parse().ok()).expect("a status line");
    let body = out.split_once("\r\n\r\n").map_or(String::new(), |(_, b)| b.to_string());
    (status, body)
}

/// The studio's design job for `request`, followed to its end; its result.
fn studio_design(dir: &std::path::Path, request: &Value) -> Value {
    let (mut child, url) = serve(dir, &["studio", "--no-open", "--port", "0"], &[("TMPDIR", dir)]);
    let port: u16 = url
        .split("127.0.0.1:")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .and_then(|p| p.parse().ok())
        .expect("a port");
    let (status, started) = studio_call(port, "POST", "/api/design", &request.to_string());
    assert_eq!(status, 202, "{started}");
    let id = serde_json::from_str::<Value>(&started).expect("JSON")["job"].as_u64().expect("a job id");
    let (status, events) = studio_call(port, "GET", &format!("/api/job/events?id={id}"), "");
    let _ = child.kill();
    let _ = child.wait();
    assert_eq!(status, 200);
    let done = events.split("event: done").nth(1).unwrap_or_else(|| panic!("no done event in {events}"));
    let data = done.lines().find_map(|l| l.strip_prefix("data: ")).expect("its data");
    serde_json::from_str(data).expect("JSON")
}

#[test]
fn one_request_gives_one_report_from_the_cli_the_studio_and_the_cluster() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A solid cube: the designer empties an enclosed voxel for the key, which every report names.
    let volume = crate::util::file(dir.path(), "solid.vol", format!("5 5 5\n1 1 1\n{}", "1 ".repeat(125)).as_bytes());
    let flags = ["--pieces", "4", "--level", "6", "--seed", "3", "--time-limit", "300", "--quiet"];
    let mut cli = vec!["design".to_string(), arg(&volume)];
    cli.extend(flags.iter().map(|s| s.to_string()));
    cli.extend(["--out".into(), "cli".into()]);
    let run = interlock(dir.path(), &cli.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(run.code, 0, "{}", run.stderr);
    let read = |out: &str| -> Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(out).join("report.json")).expect("report"))
            .expect("JSON")
    };
    let from_cli = read("cli");
    assert_eq!(from_cli["level"].as_u64().map(|l| l >= 6), Some(true), "{from_cli}");
    assert!(from_cli["emptied_voxel"].is_array(), "the solid cube had a voxel emptied: {from_cli}");

    let (shape, _) = interlock_model::read_volume(&volume).expect("the volume");
    let d = shape.dims();
    let grid = json!({ "dims": [d.w, d.h, d.d], "labels": shape.labels(), "name": "cube" });
    let request = json!({ "shape": grid, "pieces": 4, "level": 6, "seed": 3, "seconds": 300 });
    let job = studio_design(dir.path(), &request);
    let from_studio = &job["report"];
    assert_eq!(from_studio["input"], "cube");
    assert_eq!(without_times(from_studio), without_times(&from_cli), "studio against CLI");
    assert_eq!(job["verdict"]["level"], from_cli["level"], "the page shows the reported puzzle");

    // The cluster runs the search as lines dealt out to processes (another search than one
    // machine's), then the same verification and report: the same fields, the request's the same.
    let mut clustered = vec!["cluster".to_string(), "--processes".into(), "1".into(), "--".into()];
    clustered.extend(cli.iter().take(cli.len() - 1).cloned());
    clustered.push("cluster".into());
    let run = interlock(dir.path(), &clustered.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(run.code, 0, "{}", run.stderr);
    let from_cluster = read("cluster");
    let keys = |r: &Value| r.as_object().expect("object").keys().cloned().collect::<Vec<_>>();
    let mut cluster_keys = keys(&from_cluster);
    cluster_keys.retain(|k| k != "cluster");
    assert_eq!(cluster_keys, keys(&from_cli), "the cluster's report has the CLI's fields");
    for field in
        ["command", "input", "pieces", "target_level", "seed", "time_limit_seconds", "reached", "emptied_voxel"]
    {
        assert_eq!(from_cluster[field], from_cli[field], "{field}");
    }
    assert!(from_cluster["cluster"]["processes"] == 1, "{from_cluster}");
}
