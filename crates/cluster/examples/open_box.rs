//! Writes the `.puz` of an open box of loose cubes (`interlock_testkit::open_box_with_cubes`),
//! a puzzle whose kernel graph is nearly every placement of the cubes: the large case of the
//! README's "On a cluster" numbers. `cargo run --release -p interlock-cluster --example open_box -- 6 3 box.puz`
//! (10^7 configurations).

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(cavity), Some(loose), Some(out)) =
        (args.get(1).and_then(|a| a.parse().ok()), args.get(2).and_then(|a| a.parse().ok()), args.get(3))
    else {
        eprintln!("usage: open_box CAVITY LOOSE OUT.puz");
        std::process::exit(2);
    };
    let puzzle = interlock_testkit::open_box_with_cubes(cavity, loose);
    if let Err(e) = std::fs::write(out, interlock_model::puzzle_to_string(&puzzle)) {
        eprintln!("{out}: {e}");
        std::process::exit(3);
    }
}
