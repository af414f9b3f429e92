//! `interlock voxelize`: outputs that the other commands read, the search, bad input.

use interlock_testkit::reference_mesh;
use serde_json::Value;

use crate::util::{arg, file, interlock};

fn cow() -> String {
    arg(&reference_mesh("Cow_after_optimization"))
}

/// Voxelises the Cow at `size` (`--dims …` or `--resolution …`) into `dir/out`: the run, which
/// must succeed, and the volume it wrote.
fn voxelize_cow(dir: &std::path::Path, size: [&str; 2], out: &str) -> (crate::util::Run, interlock_model::Puzzle) {
    let run = interlock(dir, &["voxelize", &cow(), size[0], size[1], "--out", out]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let shape = interlock_model::read_puzzle(&dir.join(out).join("volume.vol")).expect("volume reads");
    (run, shape)
}

#[test]
fn voxelize_writes_a_volume_a_placed_mesh_and_a_report() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (run, shape) = voxelize_cow(dir.path(), ["--dims", "4x7x8"], "v");
    assert_eq!(shape.dims().as_array(), [4, 7, 8]);
    let r: Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("v/report.json")).expect("report"))
        .expect("JSON");
    assert_eq!(r["dims"], serde_json::json!([4, 7, 8]));
    // The naive grid spans the Cow too, so it competed, and lost or tied.
    let e = &r["energy_scale_free"];
    assert!(e["chosen_grid"].as_f64() <= e["naive_grid"].as_f64(), "{e}");
    assert_eq!(r["filled_voxels"], shape.filled_voxels());
    // The model spans the grid: every outer layer holds a filled voxel.
    assert_eq!(r["empty_outer_layers"], serde_json::json!([]));
    assert!(interlock_deform::empty_outer_layers([4, 7, 8], shape.labels()).is_empty());
    assert!(r["grids_spanning"].as_u64().is_some_and(|n| n > 0));
    assert!(run.stdout.contains("every outer layer used"), "{}", run.stdout);
    assert_eq!(r["deformed"], true);
    assert!(r["occupancy_after"]["max_empty"].as_f64() <= r["occupancy_before"]["max_empty"].as_f64());
    assert!(r["iterations"].as_array().is_some_and(|i| i.len() > 2));
    assert!(r["arap_energy_normalized"].as_f64().is_some_and(|e| e >= 0.0));
    // The placed mesh sits in the grid centred at the origin.
    let m = interlock_mesh::read_mesh(&dir.path().join("v/optimized.obj")).expect("mesh");
    let (lo, hi) = m.bounds();
    let w = r["voxel_size"].as_f64().expect("size");
    for a in 0..3 {
        let half = shape.dims().as_array()[a] as f64 * w / 2.0;
        assert!(lo[a] >= -half - 1e-9 && hi[a] <= half + 1e-9, "axis {a}: {lo:?} {hi:?} in ±{half}");
    }
    let naive = interlock(dir.path(), &["voxelize", &cow(), "--dims", "4x7x8", "--no-optimize", "--out", "n"]);
    assert_eq!(naive.code, 0);
    let rn: Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("n/report.json")).expect("report"))
        .expect("JSON");
    assert_eq!(rn["grids_tried"], 1);
    assert_eq!(rn["deformed"], false);
}

#[test]
fn bad_voxelize_input_exits_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let nan = file(d, "nan.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let empty = file(d, "empty.stl", b"");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec![arg(&nan), "--dims".into(), "2x2x2".into()], "not a finite number"),
        (vec![arg(&empty), "--dims".into(), "2x2x2".into()], "empty.stl"),
        (vec![cow(), "--dims".into(), "4x7".into()], "W x H x D"),
        (vec![cow()], "required"),
        (vec![cow(), "--resolution".into(), "5000".into()], "between 1 and"),
        (vec!["missing.obj".into(), "--resolution".into(), "4".into()], "missing.obj"),
        // The Cow cannot span 12 layers along x and one along z: refused, with dims that fit.
        (vec![cow(), "--dims".into(), "12x4x1".into()], "proportions suit"),
    ];
    for (args, message) in cases {
        let mut all = vec!["voxelize".to_string(), "--out".into(), "o".into()];
        all.extend(args);
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        let run = interlock(d, &refs);
        assert_eq!(run.code, 2, "{all:?}: {}", run.stderr);
        assert!(run.stderr.contains(message), "{all:?}: {}", run.stderr);
    }
}

#[test]
fn a_resolution_puts_that_many_voxels_along_the_longest_side_all_used() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, shape) = voxelize_cow(dir.path(), ["--resolution", "6"], "r");
    let dims = shape.dims().as_array();
    // The Cow is longest along z.
    assert_eq!(dims[2], 6, "{dims:?}");
    assert!(dims[0] < 6 && dims[1] <= 6, "{dims:?}");
    assert!(interlock_deform::empty_outer_layers(dims, shape.labels()).is_empty(), "{dims:?}");
}
