//! The design targets, with a fixed seed, one row per case (shape, K, target, level reached,
//! seconds, evaluations, verified from scratch):
//!
//! `cargo bench -p interlock-design -- [GROUP...]`, groups:
//! * `table3`: the paper's Table 3 grid on the 5×5×5 E1 cube (60 s each);
//! * `spider`: Spider 12×13×6 K4 L8 (60 s);
//! * `table2`: the paper's Table 2 "Our" levels (600 s each);
//! * `table2max`: level 99 on the Table 2 cubes, the best level found within the cap;
//! * `table2plus`: the Table 2 levels + 50 % (rounded up), seeds of `INTERLOCK_BENCH_SEEDS`
//!   (`1-3` unless given: `A-B` or one seed), 600 s each, with the reached/median/worst table;
//! * `figures`: every figure model of the paper at its K and 1.25× its level (60 s each);
//! * `shapes`: K4 L8 and K6 L12 on 20 shapes of `interlock_testkit::generated_shape` (60 s each);
//! * `records`: a hunt (`--level max`) on every Table 2 size and K and every figure model; prints
//!   the README's records table (best level in the cap, the paper's level, the time to reach it);
//! * `wide4`, `wide6`, `wide8`: K4 L8, K6 L12, K8 L16 on the 60 shapes of
//!   `interlock_testkit::wide_shape` (thin walls, arms, holes and tunnels, open rings, stairs
//!   with overhangs, caves; up to 12 per axis, 300–900 voxels) and the five reference meshes
//!   voxelised at 8 and 10 cells along their longest side (60 s each);
//! * `graph`: the 5×5×5 E1 cube, K4 L8, with a kernel graph of ≥ 300 nodes (`--graph big
//!   --graph-nodes 300`) and ≤ 15 (`small`), seeds 1 to 3 (60 s each); the row gives the nodes;
//! * `cube20`: the 5×5×5 E1 cube, K4 L20 (the paper's 16 + 25 %), seeds 1 to 3 (120 s each).
//!
//! Cases run over several seeds end with a table of how many reached the target, the median
//! and the worst seconds.
//!
//! All but `table2max`, `table2plus` and `records` run by default. `INTERLOCK_BENCH_SECONDS` caps every case
//! (records: 600 s for Table 2, 60 s for the figures); `INTERLOCK_BENCH_FILTER` keeps the cases
//! whose label, after `K<pieces> `, contains it (`K5 tbl_2_cubes_compare/Cube_4x4x4` is one
//! Table 2 cell); `INTERLOCK_BENCH_PARALLEL=N` runs N cases at once, one thread each.

use std::time::Duration;

use interlock_design::{
    DesignError, DesignOptions, DesignOutcome, GraphGoal, HUNT, NoProgress, design, verify_design, without_voxel,
};
use interlock_model::{Puzzle, read_volume};
use interlock_testkit::{generated_shape, reference_dir};

/// The seeds of `INTERLOCK_BENCH_SEEDS` (`A-B` or one seed; 1 to 3 unless given).
fn seeds() -> std::ops::RangeInclusive<u64> {
    let text = std::env::var("INTERLOCK_BENCH_SEEDS").unwrap_or_else(|_| "1-3".into());
    let (a, b) = text.split_once('-').unwrap_or((&text, &text));
    let parse = |s: &str| s.trim().parse::<u64>().expect("INTERLOCK_BENCH_SEEDS: A-B or one seed");
    parse(a)..=parse(b)
}

/// The wide set: 60 drawn shapes and the reference meshes voxelised at two resolutions.
fn wide_shapes() -> Vec<(String, Puzzle)> {
    let mut shapes: Vec<(String, Puzzle)> = (0..60)
        .map(|i| {
            let (family, shape) = interlock_testkit::wide_shape(1, i);
            let d = shape.dims();
            (format!("wide {i:2} {family} {}x{}x{} ({} voxels)", d.w, d.h, d.d, shape.filled_voxels()), shape)
        })
        .collect();
    for name in [
        "AngryBird_after_optimization",
        "Cow_after_optimization",
        "Moai",
        "Pumpkin_after_optimization",
        "Squirrel_after_optimization",
    ] {
        let mesh = interlock_mesh::read_mesh(&interlock_testkit::reference_mesh(name)).expect("a shipped mesh");
        for n in [8, 10] {
            let size = interlock_deform::GridSize::Resolution(n);
            let Ok(v) = interlock_deform::voxelize_mesh(&mesh, name, size, false, 1, &|_| {}, None) else { continue };
            let d = v.shape.dims();
            let label = format!("mesh {name} {}x{}x{} ({} voxels)", d.w, d.h, d.d, v.shape.filled_voxels());
            shapes.push((label, v.shape));
        }
    }
    shapes
}

/// One design run of the bench.
struct Case {
    label: String,
    shape: Puzzle,
    pieces: usize,
    /// `None`: a hunt for the highest level within the cap.
    target: Option<usize>,
    seconds: f64,
    /// The paper's level for this shape and K, for the records table.
    paper: Option<usize>,
    /// A graph goal and its node bound.
    graph: Option<(GraphGoal, usize)>,
    seed: u64,
}

#[path = "figures.rs"]
mod figures;
use figures::FIGURES;

/// The paper's Table 2 "Our" levels: cube size and the levels for K = 3..6.
const TABLE2: [(usize, [usize; 4]); 3] = [(4, [8, 6, 8, 5]), (5, [11, 16, 14, 13]), (6, [15, 20, 27, 17])];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let want = |name: &str| {
        (args.is_empty() && !matches!(name, "table2max" | "table2plus" | "records")) || args.iter().any(|a| a == name)
    };
    let cap = std::env::var("INTERLOCK_BENCH_SECONDS").ok().and_then(|s| s.parse::<f64>().ok());
    let volumes = reference_dir().join("volumes");
    let load = |path: &str| read_volume(&volumes.join(path)).expect("reference volume").0;
    let cube = |n: usize| format!("tbl_2_cubes_compare/Cube_{n}x{n}x{n}_E1.vol");
    let mut cases: Vec<Case> = Vec::new();
    let mut add = |label: String, shape: Puzzle, pieces, target, seconds: f64, paper| {
        cases.push(Case { label, shape, pieces, target, seconds: cap.unwrap_or(seconds), paper, graph: None, seed: 1 })
    };
    if want("table3") {
        let path = "tbl_3_cubes_performance/Cube_5x5x5_E1.vol";
        for (k, l) in [(4, 4), (4, 8), (4, 12), (4, 16), (6, 4), (6, 8), (6, 12), (8, 4), (8, 8), (8, 12)] {
            add(path.into(), load(path), k, Some(l), 60.0, None);
        }
    }
    if want("spider") {
        let path = "fig_13_results_voxelized/Spider/Spider_12x13x6.vol";
        add(path.into(), load(path), 4, Some(8), 60.0, None);
    }
    if want("table2") || want("table2max") {
        for (n, levels) in TABLE2 {
            for (i, l) in levels.into_iter().enumerate() {
                let target = if want("table2") { Some(l) } else { Some(99) };
                add(cube(n), load(&cube(n)), i + 3, target, 600.0, Some(l));
            }
        }
    }
    if want("figures") {
        for (path, k, l) in FIGURES {
            add(path.into(), load(path), k, Some((l * 5).div_ceil(4)), 60.0, Some(l));
        }
    }
    if want("shapes") {
        for (k, l) in [(4, 8), (6, 12)] {
            for i in 0..20 {
                let (family, shape) = generated_shape(1, i);
                let d = shape.dims();
                add(format!("shape {i:2} {family} {}x{}x{}", d.w, d.h, d.d), shape, k, Some(l), 60.0, None);
            }
        }
    }
    for (group, k, l) in [("wide4", 4, 8), ("wide6", 6, 12), ("wide8", 8, 16)] {
        if want(group) {
            for (label, shape) in wide_shapes() {
                add(label, shape, k, Some(l), 60.0, None);
            }
        }
    }
    let mut graph_cases = Vec::new();
    if want("cube20") {
        // The record the issue asks of 5×5×5 K4: level 20 (the paper's 16 + 25 %) within 120 s.
        let path = cube(5);
        for seed in 1..=3 {
            let (shape, seconds) = (load(&path), cap.unwrap_or(120.0));
            let label = format!("{path} seed {seed}");
            graph_cases.push(Case {
                label,
                shape,
                pieces: 4,
                target: Some(20),
                seconds,
                paper: None,
                graph: None,
                seed,
            });
        }
    }
    if want("table2plus") {
        // The record: Table 2 + 50 % within 10 minutes, over several seeds.
        for seed in seeds() {
            for (n, levels) in TABLE2 {
                for (i, l) in levels.into_iter().enumerate() {
                    let (label, shape, seconds) =
                        (format!("{} seed {seed}", cube(n)), load(&cube(n)), cap.unwrap_or(600.0));
                    let target = Some((l * 3).div_ceil(2));
                    graph_cases.push(Case {
                        label,
                        shape,
                        pieces: i + 3,
                        target,
                        seconds,
                        paper: Some(l),
                        graph: None,
                        seed,
                    });
                }
            }
        }
    }
    if want("graph") {
        let path = "tbl_3_cubes_performance/Cube_5x5x5_E1.vol";
        for (goal, bound) in [(GraphGoal::Big, 300), (GraphGoal::Small, 15)] {
            for seed in 1..=3 {
                let label = format!("{path} graph {} {bound} seed {seed}", goal.name());
                let (shape, seconds, graph) = (load(path), cap.unwrap_or(60.0), Some((goal, bound)));
                graph_cases.push(Case { label, shape, pieces: 4, target: Some(8), seconds, paper: None, graph, seed });
            }
        }
    }
    if want("records") {
        for (n, levels) in TABLE2 {
            for (i, l) in levels.into_iter().enumerate() {
                add(cube(n), load(&cube(n)), i + 3, None, 600.0, Some(l));
            }
        }
        for (path, k, l) in FIGURES {
            add(path.into(), load(path), k, None, 60.0, Some(l));
        }
    }
    cases.extend(graph_cases);
    if let Ok(filter) = std::env::var("INTERLOCK_BENCH_FILTER") {
        cases.retain(|c| format!("K{} {}", c.pieces, c.label).contains(&filter));
    }
    if std::env::args().any(|a| a == "--test") {
        // `cargo test --benches`: the cases load; nothing is run.
        return;
    }
    println!(
        "{:<52} {:>2} {:>6} {:>7} {:>9} {:>12}  verified",
        "shape", "K", "target", "reached", "seconds", "evaluations"
    );
    // INTERLOCK_BENCH_PARALLEL=N runs N cases at once, each on a one-thread pool (rows still
    // print in case order, each as soon as it and the ones before it are done).
    let parallel: usize = std::env::var("INTERLOCK_BENCH_PARALLEL").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    let (tx, rx) = std::sync::mpsc::channel();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut records = Vec::new();
    let mut outcomes = Vec::new();
    std::thread::scope(|scope| {
        for _ in 0..parallel.max(1) {
            let (tx, cases, next) = (tx.clone(), &cases, &next);
            scope.spawn(move || {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some(case) = cases.get(i) else { break };
                    let out = if parallel > 1 {
                        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
                        pool.install(|| run(case))
                    } else {
                        run(case)
                    };
                    if tx.send((i, out)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut done = std::collections::BTreeMap::new();
        let mut printed = 0;
        for (i, out) in rx {
            done.insert(i, out);
            while let Some(out) = done.remove(&printed) {
                let case = &cases[printed];
                match &out {
                    Ok(out) => {
                        report(case, out, &mut records);
                        outcomes.push((out.reached, out.seconds));
                    }
                    Err(e) => {
                        // Counted apart: a proof that no puzzle exists is not a run out of time.
                        let why = if matches!(e, DesignError::Impossible(_)) { "proved impossible" } else { "refused" };
                        println!("{:<52} {:>2}  {why}: {e}", case.label, case.pieces);
                        outcomes.push((false, 0.0));
                    }
                }
                printed += 1;
            }
        }
    });
    print_seed_summary(&cases, &outcomes);
    if !records.is_empty() {
        println!("\n| model | K | best level (s to find it) | paper | s to paper | s to +25 % | s to +50 % | cap s |");
        println!("|---|---|---|---|---|---|---|---|");
        for (label, k, level, found, to, cap) in records {
            let name = label.rsplit('/').next().unwrap_or(&label).trim_end_matches(".vol");
            let cell = |t: Option<(usize, Option<f64>)>| match t {
                None => "-".to_string(),
                Some((l, Some(s))) => format!("{l}: {s:.1}"),
                Some((l, None)) => format!("{l}: not reached"),
            };
            let paper = to[0].map_or("-".into(), |t| t.0.to_string());
            let [a, b, c] = to.map(cell);
            println!("| {name} | {k} | {level} ({found:.1}) | {paper} | {a} | {b} | {c} | {cap:.0} |");
        }
    }
}

/// For cases run over several seeds (the same label but for its seed): how many reached the
/// target, the median and the worst seconds (a run that did not reach it counts as its cap).
fn print_seed_summary(cases: &[Case], outcomes: &[(bool, f64)]) {
    let mut groups: std::collections::BTreeMap<String, Vec<(bool, f64)>> = Default::default();
    for (case, &out) in cases.iter().zip(outcomes).filter(|(c, _)| c.label.contains(" seed ")) {
        let name = case.label.split(" seed ").next().unwrap_or(&case.label);
        let target = case.target.map_or("max".into(), |t| t.to_string());
        groups.entry(format!("{name} K{} L{target}", case.pieces)).or_default().push(out);
    }
    if groups.is_empty() {
        return;
    }
    println!("\n| case | reached | median s | worst s |\n|---|---|---|---|");
    for (name, mut runs) in groups {
        // By seconds, a run that did not reach the target after one that did in the same time.
        runs.sort_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        let reached = runs.iter().filter(|r| r.0).count();
        let cell = |&(ok, s): &(bool, f64)| if ok { format!("{s:.1}") } else { format!("not reached ({s:.0})") };
        let (median, worst) = (cell(&runs[runs.len() / 2]), cell(&runs[runs.len() - 1]));
        println!("| {name} | {reached} of {} | {median} | {worst} |", runs.len());
    }
}

/// One design run of the bench.
fn run(case: &Case) -> Result<DesignOutcome, DesignError> {
    let mut o = DesignOptions::new(case.pieces, case.target.unwrap_or(HUNT));
    o.seed = case.seed;
    if let Some((goal, bound)) = case.graph {
        (o.graph, o.graph_nodes) = (goal, Some(bound));
    }
    o.time_limit = Some(Duration::from_secs_f64(case.seconds));
    design(&case.shape, &o, &NoProgress)
}

/// A record: label, K, best level, seconds to it, (level, seconds to it) at the paper's level,
/// 1.25× and 1.5× it, and the cap.
type Record = (String, usize, usize, f64, [Option<(usize, Option<f64>)>; 3], f64);

/// Prints the row of `case`, verified from scratch, and keeps hunts for the records table.
fn report(case: &Case, out: &DesignOutcome, records: &mut Vec<Record>) {
    let shape = out.emptied.map_or(case.shape.clone(), |c| without_voxel(&case.shape, c));
    let verified = match &out.puzzle {
        Some(p) => match verify_design(&shape, p, case.pieces, case.target.unwrap_or(1)) {
            Ok(v) => match (case.graph, v.analysis.kernel_stats()) {
                (Some(_), Some(k)) => format!("ok (level {}, kernel graph {} nodes)", v.level, k.nodes),
                _ => format!("ok (level {})", v.level),
            },
            Err(e) => e.to_string(),
        },
        None => "no puzzle".into(),
    };
    let target = case.target.map_or("max".into(), |t| t.to_string());
    let seconds = out.history.last().map_or(out.seconds, |h| if case.target.is_some() { out.seconds } else { h.0 });
    println!(
        "{:<52} {:>2} {target:>6} {:>7} {seconds:>9.2} {:>12}  {verified}",
        case.label, case.pieces, out.level, out.evaluations
    );
    if case.target.is_none() {
        // Seconds until the level reached the paper's, 1.25× and 1.5× it.
        let to = |f: f64| {
            let p = (case.paper? as f64 * f).ceil() as usize;
            Some((p, out.history.iter().find(|h| h.1 >= p).map(|h| h.0)))
        };
        records.push((case.label.clone(), case.pieces, out.level, seconds, [to(1.0), to(1.25), to(1.5)], case.seconds));
    }
}
