//! The level with rotations (`interlock_rotation`) of the 52 published puzzles and of our own
//! designs, for the README's finding: how many keep their level when printed pieces may also
//! be turned a quarter turn, which fall and by how much, and what a rotation-safe design costs.
//!
//! `cargo bench -p interlock-design --bench rotations -- [published] [designs]`:
//! * `published`: every puzzle of expected.tsv at gap 0.02, and at gap 0.02 with bevel 0.06;
//! * `designs`: the 5×5×5 E1 cube at K4 L12 and the 13 figure models at the paper's K and L,
//!   designed plainly (seed 1, 60 s) and then checked with turns at both prints, and designed
//!   with `rotation_safe` at gap 0.02 (60 s): reached or not, seconds.

use std::time::{Duration, Instant};

use interlock_design::{DesignOptions, NoProgress, RotationSafety, design};
use interlock_model::{Puzzle, read_puzzle, read_volume};
use interlock_testkit::{expected_rows, reference_dir};

const PRINTS: [RotationSafety; 2] =
    [RotationSafety { gap: 0.02, bevel: 0.0 }, RotationSafety { gap: 0.02, bevel: 0.06 }];

#[path = "figures.rs"]
mod figures;
use figures::FIGURES;

/// The level with turns at `print`, and the seconds it took.
fn with_turns(puzzle: &Puzzle, print: RotationSafety) -> (Option<usize>, f64) {
    let start = Instant::now();
    let level = print.level(puzzle, 10_000_000, None);
    (level, start.elapsed().as_secs_f64())
}

fn shown(level: Option<usize>) -> String {
    level.map_or("none".into(), |l| l.to_string())
}

/// Counts and the ones that fall, for one print.
fn summary(what: &str, rows: &[(String, usize, [Option<usize>; 2])], print: usize) {
    let fell: Vec<String> = rows
        .iter()
        .filter(|r| r.2[print].is_none_or(|t| t < r.1))
        .map(|r| format!("{} {} → {}", r.0, r.1, shown(r.2[print])))
        .collect();
    let p = PRINTS[print];
    println!(
        "{what}, gap {} bevel {}: {} of {} keep their level; fall: {}",
        p.gap,
        p.bevel,
        rows.len() - fell.len(),
        rows.len(),
        if fell.is_empty() { "none".to_string() } else { fell.join(", ") }
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let want = |name: &str| args.is_empty() || args.iter().any(|a| a == name);
    if want("published") {
        println!("| puzzle | K | level | gap 0.02 | s | gap 0.02, bevel 0.06 | s |\n|---|---|---|---|---|---|---|");
        let mut rows = Vec::new();
        let mut total = 0.0;
        for row in expected_rows() {
            let puzzle = read_puzzle(&row.path()).expect("a published puzzle");
            let [(a, sa), (b, sb)] = PRINTS.map(|p| with_turns(&puzzle, p));
            total += sa + sb;
            println!(
                "| {} | {} | {} | {} | {sa:.3} | {} | {sb:.3} |",
                row.name().trim_end_matches(".puz"),
                row.pieces,
                row.level,
                shown(a),
                shown(b)
            );
            rows.push((row.name().trim_end_matches(".puz").to_string(), row.level, [a, b]));
        }
        println!("\n{} published puzzles with turns in {total:.1} s (both prints)", rows.len());
        summary("published", &rows, 0);
        summary("published", &rows, 1);
    }
    if want("designs") {
        let volumes = reference_dir().join("volumes");
        let mut cases = vec![("tbl_3_cubes_performance/Cube_5x5x5_E1.vol", 4usize, 12usize)];
        cases.extend(FIGURES);
        println!(
            "\n| shape | K | L | plain: level (s) | with turns 0.02 | 0.02 + bevel 0.06 | rotation-safe at 0.02: level with turns (s) |"
        );
        println!("|---|---|---|---|---|---|---|");
        let mut rows = Vec::new();
        for (path, k, l) in cases {
            let shape = read_volume(&volumes.join(path)).expect("a reference volume").0;
            let name = path.rsplit('/').next().unwrap_or(path).trim_end_matches(".vol");
            let mut o = DesignOptions::new(k, l);
            o.time_limit = Some(Duration::from_secs(60));
            let plain = design(&shape, &o, &NoProgress).expect("designs");
            let turns = plain.puzzle.as_ref().map(|p| PRINTS.map(|print| print.level(p, 10_000_000, None)));
            o.rotation_safe = Some(PRINTS[0]);
            let safe = design(&shape, &o, &NoProgress).expect("designs");
            let safe_turns = safe.puzzle.as_ref().and_then(|p| PRINTS[0].level(p, 10_000_000, None));
            let [a, b] = turns.unwrap_or([None, None]);
            println!(
                "| {name} | {k} | {l} | {} ({:.2}) | {} | {} | {}{} ({:.2}) |",
                plain.level,
                plain.seconds,
                shown(a),
                shown(b),
                shown(safe_turns),
                if safe.reached { "" } else { ", not reached" },
                safe.seconds
            );
            rows.push((name.to_string(), plain.level, [a, b]));
        }
        summary("our designs", &rows, 0);
        summary("our designs", &rows, 1);
    }
}
