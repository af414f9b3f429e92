//! `cargo run --release -p interlock-design --example design_one -- VOLUME K L [SEED] [SECONDS]`
//!
//! VOLUME may be `gen:SEED:INDEX`, a shape of `interlock_testkit::generated_shape`.

use std::time::Duration;

use interlock_design::{DesignOptions, NoProgress, design, verify_design};
use interlock_model::read_volume;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let shape = match a[1].strip_prefix("gen:") {
        Some(g) => {
            let (seed, index) = g.split_once(':').expect("gen:SEED:INDEX");
            interlock_testkit::generated_shape(seed.parse().expect("seed"), index.parse().expect("index")).1
        }
        None => read_volume(a[1].as_ref()).expect("volume").0,
    };
    if std::env::var_os("PRINT").is_some() {
        print!("{}", interlock_model::puzzle_to_string(&shape));
    }
    let k: usize = a[2].parse().expect("K");
    let l: usize = a[3].parse().expect("L");
    let mut o = DesignOptions::new(k, l);
    o.seed = a.get(4).map_or(1, |s| s.parse().expect("seed"));
    o.time_limit = Some(Duration::from_secs_f64(a.get(5).map_or(60.0, |s| s.parse().expect("seconds"))));
    if let Ok(v) = std::env::var("PATIENCE") {
        o.patience = v.parse().expect("n");
    }
    if let Ok(v) = std::env::var("STEPS") {
        o.steps_per_round = v.parse().expect("n");
    }
    if let Ok(v) = std::env::var("CHAINS") {
        o.chains = v.parse().expect("n");
    }
    let out = design(&shape, &o, &NoProgress).expect("design");
    let shape = out.emptied.map_or(shape.clone(), |c| interlock_design::without_voxel(&shape, c));
    let verified = out.puzzle.as_ref().map(|p| verify_design(&shape, p, k, 1).map(|v| v.level));
    println!(
        "K{k} L{l}: level {} reached {} in {:.2}s, {} trials, {} evaluations, history {:?}, verified {:?}",
        out.level, out.reached, out.seconds, out.trials, out.evaluations, out.history, verified
    );
}
