//! The JSON Schemas in docs/schema: up to date with the types that write the documents (as
//! `interlock schema` generates them), and every kind of document, made for real by the
//! binary, the viewer and the studio, validates against its schema (checked by python-jsonschema
//! through `scripts/check_schemas.py`).

use std::collections::BTreeSet;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::util::{arg, file, interlock, serve};

fn committed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/schema")
}

fn names(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir).expect("lists").flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect()
}

#[test]
fn the_committed_schemas_are_the_generated_ones() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = interlock(dir.path(), &["schema", "--out", "s"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let generated = dir.path().join("s");
    let fix = "run `interlock schema --out docs/schema` and commit the result";
    assert_eq!(names(&generated), names(&committed()), "docs/schema has other files than generated: {fix}");
    for name in names(&generated) {
        let new = std::fs::read_to_string(generated.join(&name)).expect("generated");
        let old = std::fs::read_to_string(committed().join(&name)).expect("committed");
        assert!(new == old, "docs/schema/{name} is out of date: {fix}");
    }
}

/// Collects the documents to validate against the committed schemas, remembering which schemas
/// were used; `validate` checks them all at once with python-jsonschema
/// (`scripts/check_schemas.py`), a validator written apart from the code that makes the schemas.
/// (A Rust validator, the `jsonschema` crate, brought 53 crates and about a minute of CI's cold
/// build for this one test.)
struct Checker {
    used: BTreeSet<String>,
    documents: tempfile::TempDir,
    written: usize,
}

impl Checker {
    fn new() -> Checker {
        Checker { used: BTreeSet::new(), documents: tempfile::tempdir().expect("tempdir"), written: 0 }
    }

    fn check(&mut self, schema: &str, document: &Value) {
        assert!(committed().join(schema).is_file(), "no schema {schema} for {document}");
        let name = format!("{:03}--{schema}", self.written);
        std::fs::write(self.documents.path().join(name), document.to_string()).expect("written");
        self.written += 1;
        self.used.insert(schema.to_string());
    }

    fn check_text(&mut self, schema: &str, text: &str) {
        let value: Value = serde_json::from_str(text).unwrap_or_else(|e| panic!("{schema}: not JSON ({e}): {text}"));
        self.check(schema, &value);
    }

    /// Runs the validator on every document collected. Without python3 and its jsonschema (the
    /// script exits 3) the validation is skipped and said so, unless
    /// `INTERLOCK_REQUIRE_SCHEMA_CHECK` is set (CI sets it, so that there it cannot be skipped).
    fn validate(self) {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check_schemas.py");
        let run =
            std::process::Command::new("python3").arg(&script).arg(committed()).arg(self.documents.path()).output();
        let required = std::env::var_os("INTERLOCK_REQUIRE_SCHEMA_CHECK").is_some();
        let run = match run {
            Ok(run) if run.status.code() != Some(3) => run,
            _ => {
                assert!(!required, "INTERLOCK_REQUIRE_SCHEMA_CHECK is set, but python3 cannot import jsonschema");
                eprintln!("skipped: the documents are not validated (python3 -m pip install jsonschema)");
                return;
            }
        };
        let (stdout, stderr) = (String::from_utf8_lossy(&run.stdout), String::from_utf8_lossy(&run.stderr));
        assert!(run.status.success(), "the documents do not follow their schemas:\n{stdout}{stderr}");
        let summary = format!("{} documents against {} schemas", self.written, self.used.len());
        assert!(stderr.contains(&summary), "{stderr}");
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .expect("JSON")
}

/// `method target` on a local server at `host` (`127.0.0.1:port`) with a JSON body; the status
/// and the body.
fn call(host: &str, method: &str, target: &str, media: &str, body: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(host).expect("connects");
    s.set_read_timeout(Some(std::time::Duration::from_secs(300))).expect("timeout");
    let head = format!(
        "{method} {target} HTTP/1.1\r\nHost: {host}\r\nOrigin: http://{host}\r\nContent-Type: {media}\r\n\
         Content-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).and_then(|()| s.write_all(body)).expect("sends");
    let mut out = Vec::new();
    s.read_to_end(&mut out).expect("answer");
    let out = String::from_utf8_lossy(&out).into_owned();
    let status = out.split(' ').nth(1).and_then(|c| c.parse().ok()).expect("a status line");
    (status, out.split_once("\r\n\r\n").map_or(String::new(), |(_, b)| b.to_string()))
}

fn json_call(host: &str, method: &str, target: &str, body: &Value) -> (u16, String) {
    call(host, method, target, "application/json", body.to_string().as_bytes())
}

/// The events of a studio job, followed to its end: (kind, data).
fn events(host: &str, id: u64) -> Vec<(String, String)> {
    let (status, text) = call(host, "GET", &format!("/api/job/events?id={id}"), "application/json", b"");
    assert_eq!(status, 200, "{text}");
    let mut out = Vec::new();
    let mut kind = String::new();
    for line in text.lines() {
        if let Some(k) = line.strip_prefix("event: ") {
            kind = k.to_string();
        } else if let Some(d) = line.strip_prefix("data: ") {
            out.push((kind.clone(), d.to_string()));
        }
    }
    out
}

fn host_of(url: &str) -> String {
    url.trim_start_matches("http://").trim_end_matches('/').split('/').next().expect("host").to_string()
}

/// A closed cube of side 2 as OBJ text, quick to voxelise.
const CUBE_OBJ: &str = "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n\
    f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

#[test]
fn every_document_validates_against_its_schema() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let mut checker = Checker::new();
    let reference = interlock_testkit::reference_dir();
    let row = &interlock_testkit::expected_rows()[0];
    let puz = arg(&row.path());

    // analyze --json: an analysed puzzle, one over its budget, and a file that cannot be read.
    let broken = file(d, "broken.puz", b"2 2 x");
    for args in [
        vec!["analyze", "--json", &puz],
        vec!["analyze", "--json", "--max-configs", "3", &puz],
        vec!["analyze", "--json", "--rotations", "--bevel", "0.06", &puz],
    ] {
        let run = interlock(d, &args);
        checker.check_text("analyze.schema.json", run.stdout.lines().next().expect("a line"));
    }
    let run = interlock(d, &["analyze", "--json", &arg(&broken)]);
    if let Some(line) = run.stdout.lines().next() {
        checker.check_text("analyze.schema.json", line);
    }

    // design: a puzzle found, a hunt's report, a search that found none; modify.
    let cube = arg(&reference.join("volumes/tbl_2_cubes_compare/Cube_4x4x4_E1.vol"));
    let run = interlock(d, &["design", &cube, "--pieces", "3", "--level", "4", "--quiet", "--out", "a"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    checker.check("design-report.schema.json", &read_json(&d.join("a/report.json")));
    let ring = file(d, "ring.vol", b"3 3 1\n1 1 1\n1 1 1 1 0 1 1 1 1 ");
    let args = ["design", &arg(&ring), "--pieces", "2", "--level", "max", "--time-limit", "1", "--quiet", "--out", "r"];
    let _ = interlock(d, &args);
    checker.check("design-report.schema.json", &read_json(&d.join("r/report.json")));
    let run = interlock(d, &["modify", "a/puzzle.puz", "--level", "5", "--time-limit", "60", "--quiet", "--out", "m"]);
    assert!(run.code <= 1, "{}", run.stderr);
    checker.check("design-report.schema.json", &read_json(&d.join("m/report.json")));

    // assemble --json: a count, and a file that cannot be counted.
    let run = interlock(d, &["assemble", "--json", &puz, &arg(&broken)]);
    for line in run.stdout.lines() {
        checker.check_text("assemble.schema.json", line);
    }
    assert_eq!(run.stdout.lines().count(), 2, "{}", run.stdout);

    // voxelize, and the mechanical check of smooth pieces.
    let mesh = file(d, "cube.obj", CUBE_OBJ.as_bytes());
    let run = interlock(d, &["voxelize", &arg(&mesh), "--dims", "3x3x3", "--out", "v"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    checker.check("voxelize-report.schema.json", &read_json(&d.join("v/report.json")));
    let cow = arg(&reference.join("puzzles/fig_1_teaser/Cow_4x7x8_E1_K4_L6/Cow_4x7x8_E1_K4_L6.puz"));
    let cow_mesh = arg(&interlock_testkit::reference_mesh("Cow_after_optimization"));
    let run = interlock(d, &["export", &cow, "--mesh", &cow_mesh, "--format", "stl", "--out", "e"]);
    assert!(run.code <= 1, "{}", run.stderr);
    checker.check("print-check.schema.json", &read_json(&d.join("e/check.json")));

    // The viewer, on a reference folder with smooth pieces, with the plan with turns.
    let folder = arg(&reference.join("puzzles/fig_1_teaser/Cow_4x7x8_E1_K4_L6"));
    let (mut child, url) = serve(d, &["view", &folder, "--no-open", "--port", "0", "--rotations"], &[]);
    let host = host_of(&url);
    for (target, schema) in [
        ("/api/puzzle", "viewer-puzzle.schema.json"),
        ("/api/plan", "viewer-plan.schema.json"),
        ("/api/graph", "viewer-graph.schema.json"),
        ("/api/smooth", "viewer-smooth.schema.json"),
        ("/api/rotation-plan", "viewer-rotation-plan.schema.json"),
    ] {
        let (status, body) = call(&host, "GET", target, "application/json", b"");
        assert_eq!(status, 200, "{target}: {body}");
        checker.check_text(schema, &body);
    }
    let plan: Value = serde_json::from_str(&call(&host, "GET", "/api/plan", "application/json", b"").1).expect("plan");
    let step = &plan["steps"][0];
    let pieces: Vec<usize> =
        step["pieces"].as_array().expect("pieces").iter().map(|p| p.as_u64().unwrap_or(1) as usize - 1).collect();
    let n = plan["steps"][0]["offsets"].as_array().expect("offsets").len();
    let start = vec![[0, 0, 0]; n];
    let mv = json!({ "offsets": start, "pieces": pieces, "direction": step["direction"], "distance": step["distance"].as_u64().unwrap_or(1) });
    let (status, body) = json_call(&host, "POST", "/api/move", &mv);
    assert_eq!(status, 200, "{body}");
    checker.check_text("viewer-move.schema.json", &body);
    let illegal = json!({ "offsets": start, "pieces": [0], "direction": "+x", "distance": 100 });
    let (status, body) = json_call(&host, "POST", "/api/move", &illegal);
    assert_eq!(status, 422, "{body}");
    checker.check_text("error.schema.json", &body);
    let _ = child.kill();
    let _ = child.wait();

    // The studio: empty, a verdict, a design job to its end, a voxelisation job, the report.
    let (mut child, url) = serve(d, &["studio", "--no-open", "--port", "0"], &[("TMPDIR", d)]);
    let host = host_of(&url);
    let (_, body) = call(&host, "GET", "/api/state", "application/json", b"");
    checker.check_text("studio-state.schema.json", &body);
    let grid = json!({ "dims": [4, 4, 4], "labels": vec![1; 64], "name": "cube" });
    let (status, body) = json_call(&host, "POST", "/api/verdict", &grid);
    assert_eq!(status, 200, "{body}");
    checker.check_text("studio-verdict.schema.json", &body);
    let (_, body) = call(&host, "GET", "/api/state", "application/json", b"");
    checker.check_text("studio-state.schema.json", &body);
    let request = json!({ "shape": grid, "pieces": 3, "level": 3, "seconds": 60 });
    let (status, body) = json_call(&host, "POST", "/api/design", &request);
    assert_eq!(status, 202, "{body}");
    checker.check_text("studio-job-started.schema.json", &body);
    let id = serde_json::from_str::<Value>(&body).expect("JSON")["job"].as_u64().expect("id");
    for (kind, data) in events(&host, id) {
        checker
            .check_text(&format!("studio-{}.schema.json", if kind == "done" { "design-done" } else { &kind }), &data);
    }
    let (_, body) = call(&host, "GET", "/api/export/report", "application/json", b"");
    checker.check_text("studio-report.schema.json", &body);
    let (status, body) =
        call(&host, "POST", "/api/open?name=cube.obj&resolution=3", "application/octet-stream", CUBE_OBJ.as_bytes());
    assert_eq!(status, 200, "{body}");
    checker.check_text("studio-verdict.schema.json", &body);
    let (status, body) = json_call(&host, "POST", "/api/voxelize", &json!({ "resolution": 3, "optimize": true }));
    assert_eq!(status, 202, "{body}");
    let id = serde_json::from_str::<Value>(&body).expect("JSON")["job"].as_u64().expect("id");
    for (kind, data) in events(&host, id) {
        checker
            .check_text(&format!("studio-{}.schema.json", if kind == "done" { "voxelize-done" } else { &kind }), &data);
    }
    // A job that fails: more pieces than a hunt can cut in the time.
    let request = json!({ "shape": { "dims": [2, 2, 1], "labels": [1, 1, 1, 1] }, "pieces": 2, "seconds": 1 });
    let (status, body) = json_call(&host, "POST", "/api/design", &request);
    assert_eq!(status, 202, "{body}");
    let id = serde_json::from_str::<Value>(&body).expect("JSON")["job"].as_u64().expect("id");
    for (kind, data) in events(&host, id) {
        checker.check_text(&format!("studio-{kind}.schema.json"), &data);
    }
    let (_, body) = call(&host, "POST", "/api/job/cancel", "application/json", b"");
    checker.check_text("studio-cancelled.schema.json", &body);
    let (status, body) = call(&host, "GET", "/api/job/events?id=nine", "application/json", b"");
    assert_eq!(status, 400, "{body}");
    checker.check_text("error.schema.json", &body);
    let _ = child.kill();
    let _ = child.wait();

    let unused: Vec<String> = names(&committed()).difference(&checker.used).cloned().collect();
    assert!(unused.is_empty(), "no document of these was checked: {unused:?}");
    checker.validate();
}
