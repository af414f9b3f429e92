//! Every `--time-limit` holds: each command on inputs built to be slow in each of its phases
//! ends within the limit and [`GRACE`] (the bar: 2 s), measured by this harness from
//! outside with a generous [`MARGIN`] for a loaded machine, never by a timed assertion on fast
//! code. Each run must also end as a time limit does: exit 1 and a message that says so (or,
//! for `design`, the best valid puzzle so far or none).

use std::path::Path;
use std::time::Duration;

use crate::crafted::{puz, run_capped};
use crate::util::arg;

/// How long past its limit a command may take to finish: the bar.
const GRACE: Duration = Duration::from_secs(2);
/// Room for a machine busy with other tests, on top of the grace.
const MARGIN: Duration = Duration::from_secs(3);

/// A case: its name, the arguments (the limit among them), the limit, and what its message
/// must say.
struct Timed {
    name: &'static str,
    args: Vec<String>,
    limit: f64,
    says: &'static str,
}

fn timed(name: &'static str, args: &[&str], limit: f64, says: &'static str) -> Timed {
    Timed { name, args: args.iter().map(|s| s.to_string()).collect(), limit, says }
}

/// Runs every case in `dir`; the failures.
fn run_all(dir: &Path, cases: Vec<Timed>) -> Vec<String> {
    let mut failures = Vec::new();
    for c in cases {
        let hard = (c.limit + 60.0) as u64;
        let (code, stderr, took) = run_capped(dir, &c.args, hard);
        let bound = Duration::from_secs_f64(c.limit) + GRACE + MARGIN;
        let last = stderr.lines().last().unwrap_or("").chars().take(150).collect::<String>();
        eprintln!("{:<44} limit {:>4.1} s  took {:>5.2} s  exit {code}  {last}", c.name, c.limit, took.as_secs_f64());
        if took > bound || code != 1 || !stderr.contains(c.says) || stderr.contains("panicked") {
            failures.push(format!(
                "{}: took {:.2} s (bound {:.1}), exit {code}, wanted {:?} in: {stderr}",
                c.name,
                took.as_secs_f64(),
                bound.as_secs_f64(),
                c.says
            ));
        }
    }
    failures
}

/// `loose` unit cubes at cells drawn from `seed` in a closed 12³ box (a 10³ hollow), with an
/// opening in the lid over the first cube when `opening`: 20 pieces, most of them apart, so
/// every configuration has hundreds of moves.
fn cubes_in_box(loose: usize, seed: u64, opening: bool) -> Vec<u8> {
    let n = 12usize;
    let at = |x: usize, y: usize, z: usize| x + n * (y + n * z);
    let frame = (loose + 1) as u8;
    let mut labels = vec![frame; n * n * n];
    for z in 1..n - 1 {
        for y in 1..n - 1 {
            for x in 1..n - 1 {
                labels[at(x, y, z)] = 0;
            }
        }
    }
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut draw = |m: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % m as u64) as usize
    };
    let mut placed = 0;
    if opening {
        labels[at(5, 5, n - 1)] = 0;
        labels[at(5, 5, n - 2)] = 1;
        placed = 1;
    }
    while placed < loose {
        let c = at(1 + draw(n - 2), 1 + draw(n - 2), 1 + draw(n - 3));
        if labels[c] == 0 {
            placed += 1;
            labels[c] = placed as u8;
        }
    }
    puz([n, n, n], "1", labels.into_iter())
}

#[test]
fn analyze_holds_its_limit_in_every_phase() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let write = |name: &str, bytes: Vec<u8>| {
        let p = d.join(name);
        std::fs::write(&p, bytes).expect("write");
        arg(&p)
    };
    let loose = write(
        "loose.puz",
        interlock_model::puzzle_to_string(&interlock_testkit::loose_cubes_in_box(6, 3)).into_bytes(),
    );
    let apart = write("apart.puz", cubes_in_box(19, 1, false));
    let opened = write("opened.puz", cubes_in_box(19, 2, true));
    let cases = vec![
        // The kernel graph of three cubes in a closed box: 10^7 configurations.
        timed(
            "analyze: kernel graph",
            &["analyze", &loose, "--kernel-budget", "max", "--time-limit", "2"],
            2.0,
            "time limit",
        ),
        // Past the kernel budget: the search to the first removal, which never comes.
        timed(
            "analyze: path search",
            &["analyze", &loose, "--kernel-budget", "0", "--time-limit", "2"],
            2.0,
            "time limit",
        ),
        // Nineteen cubes apart: every configuration hundreds of moves.
        timed("analyze: 19 cubes apart", &["analyze", &apart, "--time-limit", "2"], 2.0, "time limit"),
        // A cube under an opening comes out at once; taking the other 18 out is the work.
        timed("analyze: disassembly", &["analyze", &opened, "--time-limit", "0.5"], 0.5, "time limit"),
        timed("analyze: JSON", &["analyze", "--json", &apart, "--time-limit", "1"], 1.0, "time limit"),
    ];
    let failures = run_all(d, cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn assemble_and_export_hold_their_limits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // Twenty slabs of a 64³ box, four of them thicker: thousands of orderings, each a 262 k-cell
    // canonical form; the set-up alone turns the box 48 ways.
    let slabs = {
        let thickness: Vec<usize> = std::iter::repeat_n(3, 16).chain(std::iter::repeat_n(4, 4)).collect();
        let layer: Vec<u8> =
            thickness.iter().enumerate().flat_map(|(k, &t)| std::iter::repeat_n(k as u8 + 1, t)).collect();
        let labels = layer.iter().flat_map(|&l| std::iter::repeat_n(l, 64 * 64));
        let p = d.join("slabs.puz");
        std::fs::write(&p, puz([64, 64, 64], "1", labels)).expect("write");
        arg(&p)
    };
    // Thirty-two dominoes in a 4³ box: millions of covers.
    let dominoes = {
        let labels = (0..64u32).map(|i| (i / 2 + 1) as u8);
        let p = d.join("dominoes.puz");
        std::fs::write(&p, puz([4, 4, 4], "1", labels)).expect("write");
        arg(&p)
    };
    let reference = arg(&interlock_testkit::expected_rows()[0].path());
    let moai = arg(&interlock_testkit::reference_mesh("Moai"));
    let o = |name: &str| d.join(name).display().to_string();
    let cases = vec![
        timed("assemble: 64³ set-up", &["assemble", &slabs, "--time-limit", "0.2"], 0.2, "time limit"),
        timed("assemble: 64³ canonical forms", &["assemble", &slabs, "--time-limit", "3"], 3.0, "time limit"),
        timed("assemble: 32 dominoes", &["assemble", &dominoes, "--time-limit", "2"], 2.0, "time limit"),
        timed(
            "export: smooth pieces",
            &["export", &reference, "--mesh", &moai, "--time-limit", "0.3", "--out", &o("e")],
            0.3,
            "time limit",
        ),
    ];
    let failures = run_all(d, cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(!d.join("e").exists(), "a stopped export writes nothing");
}

#[test]
fn design_modify_and_voxelize_hold_their_limits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // A 64³ solid: a piece carved out of it grows by tens of thousands of voxels.
    let solid = {
        let p = d.join("solid64.vol");
        std::fs::write(&p, puz([64, 64, 64], "1", std::iter::repeat_n(1u8, 64 * 64 * 64))).expect("write");
        arg(&p)
    };
    let lock =
        arg(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/puzzles/slider_lock_l187.puz"));
    let moai = arg(&interlock_testkit::reference_mesh("Moai"));
    let cow = arg(&interlock_testkit::reference_mesh("Cow_after_optimization"));
    let o = |name: &str| d.join(name).display().to_string();
    let cases = vec![
        timed(
            "design: carving in 64³",
            &["design", &solid, "--pieces", "4", "--level", "200", "--time-limit", "3", "--quiet", "--out", &o("d1")],
            3.0,
            "no valid puzzle",
        ),
        timed(
            "design: a mesh (voxelising)",
            &[
                "design",
                &moai,
                "--dims",
                "8x6x9",
                "--pieces",
                "3",
                "--level",
                "4",
                "--time-limit",
                "2",
                "--quiet",
                "--out",
                &o("d2"),
            ],
            2.0,
            "time limit",
        ),
        timed(
            "modify: rounds past a level-187 lock",
            &["modify", &lock, "--level", "100000", "--time-limit", "2", "--quiet", "--out", &o("m1")],
            2.0,
            "below the target",
        ),
        timed(
            "voxelize: grid search",
            &["voxelize", &moai, "--dims", "8x6x9", "--time-limit", "1", "--out", &o("v1")],
            1.0,
            "time limit",
        ),
        // The Cow's grid is chosen in about 2.5 s here, then deformed for 3 s more.
        timed(
            "voxelize: deformation",
            &["voxelize", &cow, "--dims", "4x7x8", "--time-limit", "4", "--out", &o("v2")],
            4.0,
            "time limit",
        ),
    ];
    let failures = run_all(d, cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    for stopped in ["v1", "v2", "d2"] {
        assert!(!d.join(stopped).join("volume.vol").exists(), "{stopped}: a stopped voxelisation writes no volume");
    }
}
