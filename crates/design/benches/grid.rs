//! The design targets of the paper's Tables 2 and 3 and Spider, with a fixed seed:
//! `cargo bench -p interlock-design -- [table3] [spider] [table2] [table2max]` (all but
//! `table2max` by default; `table2max` asks for level 99 on the Table 2 cubes and reports the best
//! level found within the time cap, to compare with the paper's "Our" column).
//! Prints one row per case: shape, K, target level, level reached, seconds, evaluations.
//! `INTERLOCK_BENCH_SECONDS` caps each case (default 60 for Table 3 and Spider, 600 for Table 2).

use std::time::Duration;

use interlock_design::{DesignOptions, NoProgress, design, verify_design};
use interlock_model::read_volume;
use interlock_testkit::reference_dir;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let want = |name: &str| (args.is_empty() && name != "table2max") || args.iter().any(|a| a == name);
    let cap = std::env::var("INTERLOCK_BENCH_SECONDS").ok().and_then(|s| s.parse::<f64>().ok());
    let volumes = reference_dir().join("volumes");
    let mut cases: Vec<(String, usize, usize, f64)> = Vec::new();
    if want("table3") {
        let cube = "tbl_3_cubes_performance/Cube_5x5x5_E1.vol".to_string();
        for (k, l) in [(4, 4), (4, 8), (4, 12), (4, 16), (6, 4), (6, 8), (6, 12), (8, 4), (8, 8), (8, 12)] {
            cases.push((cube.clone(), k, l, cap.unwrap_or(60.0)));
        }
    }
    if want("spider") {
        cases.push(("fig_13_results_voxelized/Spider/Spider_12x13x6.vol".into(), 4, 8, cap.unwrap_or(60.0)));
    }
    if want("table2") {
        for (n, levels) in [(4, [8, 6, 8, 5]), (5, [11, 16, 14, 13]), (6, [15, 20, 27, 17])] {
            for (i, l) in levels.into_iter().enumerate() {
                cases.push((format!("tbl_2_cubes_compare/Cube_{n}x{n}x{n}_E1.vol"), i + 3, l, cap.unwrap_or(600.0)));
            }
        }
    }
    if want("table2max") {
        for n in [4, 5, 6] {
            for k in 3..=6 {
                cases.push((format!("tbl_2_cubes_compare/Cube_{n}x{n}x{n}_E1.vol"), k, 99, cap.unwrap_or(600.0)));
            }
        }
    }
    if args.iter().any(|a| a == "--test") || std::env::args().any(|a| a == "--test") {
        // `cargo test --benches`: just prove the cases load.
        for (path, ..) in &cases {
            read_volume(&volumes.join(path)).expect("reference volume");
        }
        return;
    }
    println!(
        "{:<48} {:>2} {:>6} {:>7} {:>9} {:>12}  verified",
        "shape", "K", "target", "reached", "seconds", "evaluations"
    );
    for (path, k, l, seconds) in cases {
        let (shape, _) = read_volume(&volumes.join(&path)).expect("reference volume");
        let mut o = DesignOptions::new(k, l);
        o.seed = 1;
        o.time_limit = Some(Duration::from_secs_f64(seconds));
        let out = design(&shape, &o, &NoProgress).expect("valid request");
        let verified = match &out.puzzle {
            Some(p) => match verify_design(&shape, p, k, l) {
                Ok(v) => format!("ok (level {})", v.level),
                Err(e) => e,
            },
            None => "no puzzle".into(),
        };
        println!("{path:<48} {k:>2} {l:>6} {:>7} {:>9.2} {:>12}  {verified}", out.level, out.seconds, out.evaluations);
    }
}
