//! `interlock convert`: `.puz`/`.vol` ↔ BurrTools `.xmpuzzle`.

use anyhow::bail;
use interlock_model::{puzzle_to_string, read_puzzle, read_volume};
use interlock_output::write_atomic;
use interlock_xmpuzzle::{XmPuzzle, write_xmpuzzle};

use crate::Outcome;
use crate::args::ConvertArgs;
use interlock_xmpuzzle::load_puzzle;

fn extension(path: &std::path::Path) -> String {
    path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default()
}

pub fn run(args: ConvertArgs) -> anyhow::Result<Outcome> {
    let (from, to) = (extension(&args.input), extension(&args.output));
    let bytes = match (from.as_str(), to.as_str()) {
        ("xmpuzzle", "puz" | "vol") => {
            let puzzle = load_puzzle(&args.input, args.problem)?;
            let puzzle = if to == "vol" { puzzle.shape() } else { puzzle };
            puzzle_to_string(&puzzle).into_bytes()
        }
        ("puz" | "vol", "xmpuzzle") => {
            let puzzle = if from == "vol" { read_volume(&args.input)?.0 } else { read_puzzle(&args.input)? };
            let name = args.input.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            write_xmpuzzle(&XmPuzzle::from_puzzle(&puzzle, &name))
        }
        ("puz" | "vol", "puz" | "vol") | ("xmpuzzle", "xmpuzzle") => {
            bail!("{} → {}: convert goes between .puz/.vol and .xmpuzzle", args.input.display(), args.output.display())
        }
        _ => bail!(
            "{} → {}: the extensions must be .puz, .vol or .xmpuzzle",
            args.input.display(),
            args.output.display()
        ),
    };
    write_atomic(&args.output, &bytes)?;
    println!("{} -> {}", args.input.display(), args.output.display());
    Ok(Outcome::Success)
}
