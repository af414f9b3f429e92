//! Crafted inputs that look valid (extreme counts, extreme coordinates, huge but legal grids,
//! many identical pieces, deep or wide XML, degenerate meshes) for every reader and command,
//! each run under a memory cap and a time bound: every case must end with exit 0, 1, 2 or 3
//! and a clear message, never a panic, an abort or a runaway (README, "Limits").
//!
//! Memory is capped with `ulimit -v` (address space) through `sh`; a case over its time bound
//! is killed and fails the test.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::arg;

/// Address space every run may use (3 GiB): far above what a refused input needs, far below
/// what the old count bomb took (11 GB).
const MEMORY_KIB: u64 = 3 << 20;

/// One crafted run: arguments, the exit codes allowed, what the message must say, and the
/// time bound.
struct Case {
    name: &'static str,
    args: Vec<String>,
    codes: &'static [i32],
    says: &'static str,
    seconds: u64,
}

fn case(name: &'static str, args: &[&str], codes: &'static [i32], says: &'static str) -> Case {
    Case { name, args: args.iter().map(|s| s.to_string()).collect(), codes, says, seconds: 60 }
}

/// Runs `interlock` under the memory cap, killed after `seconds`; exit code (-1 for a
/// signal), stderr, time taken.
pub(crate) fn run_capped(dir: &Path, args: &[String], seconds: u64) -> (i32, String, Duration) {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_interlock"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sh runs");
    let start = Instant::now();
    let mut stderr = child.stderr.take().expect("stderr");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut stderr, &mut s);
        s
    });
    loop {
        if let Some(status) = child.try_wait().expect("status") {
            let text = reader.join().unwrap_or_default();
            return (status.code().unwrap_or(-1), text, start.elapsed());
        }
        if start.elapsed() > Duration::from_secs(seconds) {
            let _ = child.kill();
            let _ = child.wait();
            return (-2, format!("killed after {seconds} s"), start.elapsed());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).expect("write case");
    p
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    e.write_all(bytes).expect("gzip");
    e.finish().expect("gzip")
}

/// A `.puz`/`.vol` text.
pub(crate) fn puz(dims: [usize; 3], size: &str, labels: impl Iterator<Item = u8>) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut s = format!("{} {} {}\n{size} {size} {size}\n", dims[0], dims[1], dims[2]);
    for l in labels {
        let _ = write!(s, "{l} ");
    }
    s.into_bytes()
}

/// A BurrTools file: `shapes` voxel elements, then one problem with `parts`.
fn xmpuzzle(shapes: &str, parts: &str) -> Vec<u8> {
    format!(
        "<?xml version=\"1.0\"?><puzzle version=\"2\"><gridType type=\"0\"/><colors/><shapes>{shapes}</shapes><problems><problem><shapes>{parts}</shapes><result id=\"0\"/><bitmap/></problem></problems></puzzle>"
    )
    .into_bytes()
}

/// Every crafted file, written into `d`, with the runs over it.
fn cases(d: &Path) -> Vec<Case> {
    let s = |p: PathBuf| arg(&p);
    let bar = "<voxel x=\"3\" y=\"1\" z=\"1\">###</voxel>";
    let unit = "<voxel x=\"1\" y=\"1\" z=\"1\">#</voxel>";
    let count_bomb = s(write(d, "count.xmpuzzle", &xmpuzzle(bar, "<shape id=\"0\" count=\"100000000000\"/>")));
    let hot = s(write(
        d,
        "hotspot.xmpuzzle",
        &xmpuzzle(
            &format!("{bar}<voxel x=\"2\" y=\"1\" z=\"1\" hx=\"-2147483647\">##</voxel>"),
            "<shape id=\"1\" count=\"1\"/>",
        ),
    ));
    let many_parts =
        s(write(d, "parts.xmpuzzle", &gzip(&xmpuzzle(bar, &"<shape id=\"0\" count=\"1\"/>".repeat(50_000)))));
    let many_shapes = s(write(
        d,
        "shapes.xmpuzzle",
        &gzip(&xmpuzzle(&format!("{bar}{}", unit.repeat(100_000)), "<shape id=\"1\" count=\"3\"/>")),
    ));
    let deep = s(write(d, "deep.xmpuzzle", &gzip(format!("<puzzle>{}", "<a>".repeat(200_000)).as_bytes())));
    let wide = {
        let attrs: String = (0..50_000).map(|i| format!(" a{i}=\"{i}\"")).collect();
        s(write(
            d,
            "wide.xmpuzzle",
            format!("<puzzle><shapes><voxel x=\"1\" y=\"1\" z=\"1\"{attrs}>#</voxel></shapes></puzzle>").as_bytes(),
        ))
    };
    let zip_bomb = s(write(d, "bomb.xmpuzzle", &gzip(&vec![b' '; 300 << 20])));
    // Eleven identical unit cubes in a line: every order of the copies is an assembly.
    let line = s(write(d, "line.puz", &puz([11, 1, 1], "1", 1..=11)));
    // Nine 1x1x3 bars in a 3x3x3 box.
    let bars = s(write(d, "bars.puz", &puz([3, 3, 3], "1", (0..27).map(|i| (i / 3 + 1) as u8))));
    // A huge legal grid with two pieces.
    let huge = s(write(
        d,
        "huge.puz",
        &puz([128, 128, 128], "1", (0..128 * 128 * 128).map(|i| 1 + u8::from(i >= 128 * 128 * 64))),
    ));
    let wide_grid = s(write(
        d,
        "widegrid.puz",
        &puz([1024, 1024, 16], "1", (0..1024 * 1024 * 16).map(|i| 1 + u8::from(i % 2 == 0))),
    ));
    let giant_size = s(write(d, "giant.puz", &puz([2, 1, 1], "1e39", [1u8, 2].into_iter())));
    let many_pieces = s(write(d, "pieces.puz", &puz([16, 16, 1], "1", (0..=255).map(|l: u32| l as u8))));
    let dims_overflow = s(write(d, "dims.vol", b"999999999999 999999999 9\n1 1 1\n1\n"));
    let cube = s(write(d, "cube20.vol", &puz([20, 20, 20], "1", std::iter::repeat_n(1, 8000))));
    let loose = {
        let p = interlock_testkit::loose_cubes_in_box(6, 3);
        s(write(d, "loose.puz", interlock_model::puzzle_to_string(&p).as_bytes()))
    };
    let reference = s(interlock_testkit::expected_rows().iter().max_by_key(|r| r.level).expect("rows").path());
    // Meshes: one triangle (open), all-degenerate, a NaN, an index far out, an STL that claims a
    // billion triangles, a PLY with a negative index.
    let open = s(write(d, "open.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    let flat = s(write(d, "flat.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\nf 1 3 4\nf 1 2 4\n"));
    let nan = s(write(d, "nan.obj", b"v 0 0 nan\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n"));
    let far = s(write(d, "far.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483647\n"));
    let stl = {
        let mut b = vec![0u8; 80];
        b.extend_from_slice(&1_000_000_000u32.to_le_bytes());
        b.extend_from_slice(&[0u8; 50]);
        s(write(d, "claims.stl", &b))
    };
    let ply = s(write(
        d,
        "negative.ply",
        b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 -5\n3 0 2 3\n3 0 3 1\n3 1 3 2\n",
    ));
    let tetra = s(write(d, "tetra.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"));
    // Decompression bombs, one per format, each far smaller than what it claims or unpacks to.
    let bomb = |name: &str, bytes: Vec<u8>| s(write(d, name, &bytes));
    // 134 million `f 1 2 3` lines (1 GiB unpacked) from 134 gzip members of a million each.
    let faces = bomb("faces.obj.gz", interlock_testkit::gzip_repeated(&b"f 1 2 3\n".repeat(1 << 20), 134));
    let spaces = bomb("spaces.obj.gz", interlock_testkit::gzip_repeated(&vec![b' '; 16 << 20], 65));
    let ply_header = "ply\nformat ascii 1.0\nelement vertex 178000000\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n";
    let vertices = bomb("vertices.ply.gz", {
        let mut b = interlock_testkit::gzip_repeated(ply_header.as_bytes(), 1);
        b.extend(interlock_testkit::gzip_repeated(&b"0 0 0\n".repeat(1 << 20), 170));
        b
    });
    let facets = bomb("facets.stl.gz", interlock_testkit::gzip_repeated(&b"facet normal 0 0 1\n".repeat(1 << 20), 6));
    let triangle_xml = {
        let mut m = String::from(
            "<model><resources><object id=\"1\"><mesh><vertices><vertex x=\"0\" y=\"0\" z=\"0\"/></vertices><triangles>",
        );
        m.push_str(&"<triangle v1=\"0\" v2=\"0\" v3=\"0\"/>".repeat(5_100_000));
        m.push_str("</triangles></mesh></object></resources></model>");
        m
    };
    let triangles = bomb("triangles.3mf", interlock_testkit::zip_deflated("3D/3dmodel.model", triangle_xml.as_bytes()));
    let zip_bomb_3mf = bomb("claims.3mf", interlock_testkit::zip_claiming(u32::MAX));
    // Puzzle files beyond any valid one, refused by their size before a byte is read (sparse).
    let sparse = |name: &str, len: u64| {
        let p = d.join(name);
        std::fs::File::create(&p).and_then(|f| f.set_len(len)).expect("sparse file");
        s(p)
    };
    let big_puz = sparse("big.puz", 300 << 20);
    let big_vol = sparse("big.vol", 300 << 20);
    let big_xm = sparse("big.xmpuzzle", 300 << 20);
    // A .xmpuzzle of several gzip members: only the first is BurrTools' file.
    let members = bomb("members.xmpuzzle", interlock_testkit::gzip_repeated(&vec![b' '; 16 << 20], 20));
    let o = |name: &str| d.join(name).display().to_string();
    let mut all = vec![
        case("xmpuzzle count bomb: analyze", &["analyze", &count_bomb], &[2], "at most 4096"),
        case("xmpuzzle count bomb: assemble", &["assemble", &count_bomb], &[2], "at most 4096"),
        case("xmpuzzle count bomb: convert", &["convert", &count_bomb, &o("c.puz")], &[2], "at most 4096"),
        case("xmpuzzle count bomb: view", &["view", &count_bomb, "--no-open"], &[2], "at most 4096"),
        case("hotspot near i32::MIN", &["assemble", &hot], &[2], "beyond"),
        case("50,000 parts", &["analyze", &many_parts], &[2], "at most 4096"),
        case("100,000 shapes", &["assemble", &many_shapes], &[0, 1], ""),
        case("200,000 nested elements", &["analyze", &deep], &[2], "xmpuzzle"),
        case("50,000 attributes", &["analyze", &wide], &[2], "attributes"),
        case("gzip bomb", &["analyze", &zip_bomb], &[2], "MB of XML"),
        case("11 identical cubes", &["assemble", &line, "--time-limit", "3"], &[0, 1], ""),
        case("nine identical bars", &["assemble", &bars, "--time-limit", "3"], &[0, 1], ""),
        case("128³ two pieces: assemble", &["assemble", &huge], &[1], "too large for the budget"),
        case("128³ two pieces: analyze", &["analyze", &huge], &[2], "at most 64"),
        case("16 M cells", &["analyze", &wide_grid], &[2], ""),
        case("voxel size 1e39: analyze", &["analyze", &giant_size], &[2], "out of range"),
        case(
            "voxel size 1e39: design",
            &["design", &giant_size, "--pieces", "2", "--level", "1", "--out", &o("g")],
            &[2],
            "out of range",
        ),
        case("255 pieces", &["analyze", &many_pieces], &[2], "at most 20"),
        case("dims beyond every limit", &["analyze", &dims_overflow], &[2], ""),
        case(
            "time limit 1e20",
            &["design", &cube, "--pieces", "3", "--level", "2", "--time-limit", "1e20", "--out", &o("t")],
            &[2],
            "at most",
        ),
        case("time limit 1.8e19", &["assemble", &line, "--time-limit", "1.8e19"], &[2], "at most"),
        case(
            "jobs 100000",
            &["design", &cube, "--pieces", "3", "--level", "2", "--jobs", "100000", "--out", &o("j")],
            &[2],
            "1 to 256",
        ),
        case(
            "design 20³ K8 within its limit",
            &["design", &cube, "--pieces", "8", "--level", "40", "--time-limit", "3", "--quiet", "--out", &o("k8")],
            &[0, 1],
            "",
        ),
        case("analyze 10^7 loose cubes: budget", &["analyze", &loose, "--max-configs", "200000"], &[1], "too large"),
        case("analyze 10^7 loose cubes: time", &["analyze", &loose, "--time-limit", "2"], &[1], ""),
        case("render 8192²", &["render", &reference, "--size", "8192x8192", "--out", &o("r1")], &[2], "4096"),
        case(
            "render 4096² gif",
            &["render", &reference, "--size", "4096x4096", "--gif", "--out", &o("r2")],
            &[2],
            "million pixels",
        ),
        case(
            "export 1e39 mm",
            &["export", &reference, "--voxel-mm", "1e39", "--out", &o("e1")],
            &[2],
            "voxel size from",
        ),
        case(
            "export tolerance 0.7",
            &["export", &reference, "--tolerance", "0.7", "--out", &o("e2")],
            &[2],
            "tolerance",
        ),
        case("open mesh", &["voxelize", &open, "--dims", "4x4x4", "--out", &o("v1")], &[2], ""),
        case("degenerate mesh", &["voxelize", &flat, "--dims", "4x4x4", "--out", &o("v2")], &[2], "degenerate"),
        case("NaN vertex", &["voxelize", &nan, "--dims", "4x4x4", "--out", &o("v3")], &[2], "finite"),
        case("index 2^31", &["voxelize", &far, "--dims", "4x4x4", "--out", &o("v4")], &[2], ""),
        case("STL claiming 10^9 triangles", &["voxelize", &stl, "--dims", "4x4x4", "--out", &o("v5")], &[2], ""),
        case("PLY negative index", &["voxelize", &ply, "--dims", "4x4x4", "--out", &o("v6")], &[2], "negative"),
        case("grid of 10^9 voxels", &["voxelize", &tetra, "--dims", "1000x1000x1000", "--out", &o("v7")], &[2], ""),
        case(
            "OBJ.gz of 134 M faces",
            &["voxelize", &faces, "--dims", "4x4x4", "--out", &o("b1")],
            &[2],
            "more than 5000000 triangles",
        ),
        case(
            "OBJ.gz of 134 M faces: design",
            &["design", &faces, "--dims", "4x4x4", "--pieces", "2", "--level", "1", "--out", &o("b2")],
            &[2],
            "more than 5000000 triangles",
        ),
        case(
            "OBJ.gz of 134 M faces: export",
            &["export", &reference, "--mesh", &faces, "--out", &o("b3")],
            &[2],
            "more than 5000000 triangles",
        ),
        case(
            "OBJ.gz of 1 GiB of spaces",
            &["voxelize", &spaces, "--dims", "4x4x4", "--out", &o("b4")],
            &[2],
            "MiB of mesh data",
        ),
        case(
            "PLY.gz claiming 178 M vertices",
            &["voxelize", &vertices, "--dims", "4x4x4", "--out", &o("b5")],
            &[2],
            "vertices",
        ),
        case(
            "STL.gz of 6 M facets",
            &["voxelize", &facets, "--dims", "4x4x4", "--out", &o("b6")],
            &[2],
            "more than 5000000 triangles",
        ),
        case(
            "3MF of 5.1 M triangles",
            &["voxelize", &triangles, "--dims", "4x4x4", "--out", &o("b7")],
            &[2],
            "more than 5000000 triangles",
        ),
        case(
            "3MF claiming 4 GiB",
            &["voxelize", &zip_bomb_3mf, "--dims", "4x4x4", "--out", &o("b8")],
            &[2],
            "MiB of mesh data",
        ),
        case("300 MiB .puz", &["analyze", &big_puz], &[2], "at most 256 MiB"),
        case(
            "300 MiB .vol",
            &["design", &big_vol, "--pieces", "2", "--level", "1", "--out", &o("b9")],
            &[2],
            "at most 256 MiB",
        ),
        case("300 MiB .xmpuzzle", &["assemble", &big_xm], &[2], "at most 256 MiB"),
        case("gzip members .xmpuzzle", &["analyze", &members], &[2], "xmpuzzle"),
    ];
    // The design case gets a tighter bound: its time limit must hold within a few seconds.
    for c in &mut all {
        if c.name.starts_with("design 20³") || c.name.starts_with("analyze 10^7 loose cubes: time") {
            c.seconds = 20;
        }
    }
    all
}

#[test]
fn crafted_inputs_end_cleanly_within_their_limits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut failures = Vec::new();
    for c in cases(dir.path()) {
        let (code, stderr, took) = run_capped(dir.path(), &c.args, c.seconds);
        let said = stderr.lines().last().unwrap_or("").chars().take(160).collect::<String>();
        let ok = c.codes.contains(&code)
            && !stderr.contains("panicked")
            && (code == 0 || !stderr.trim().is_empty())
            && stderr.contains(c.says);
        eprintln!("{:<40} exit {code:>3} {:>6.2} s  {said}", c.name, took.as_secs_f64());
        if !ok {
            failures.push(format!("{}: exit {code} (allowed {:?}), wanted {:?} in: {stderr}", c.name, c.codes, c.says));
        }
    }
    assert!(failures.is_empty(), "{} crafted case(s) failed:\n{}", failures.len(), failures.join("\n"));
}
