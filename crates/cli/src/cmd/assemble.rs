//! `interlock assemble`: how many ways each puzzle's pieces go together, and which come apart.

use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use interlock_assembler::{
    AssembleError, AssembleFailure, AssembleOptions, AssembleReport, AssemblyProblem, RotationRule, count_assemblies,
};
use interlock_solver::SolverOptions;
use rayon::prelude::*;

use crate::Outcome;
use crate::args::AssembleArgs;
use interlock_xmpuzzle::{is_xmpuzzle, load_puzzle, read_problem};

/// The assembly problem of a file: an `.xmpuzzle` problem as BurrTools states it (variable cells
/// optional), or a puzzle's pieces into its own shape.
fn problem_of(path: &Path, problem: usize) -> Result<AssemblyProblem, String> {
    if !is_xmpuzzle(path) {
        return load_puzzle(path, problem).map(|p| AssemblyProblem::from_puzzle(&p)).map_err(|e| e.to_string());
    }
    let (xm, index) = read_problem(path, problem).map_err(|e| e.to_string())?;
    xm.assembly_problem(index).map_err(|e| format!("{}: {e}", path.display()))
}

/// The rotation rule the flags ask for.
fn rotation_rule(args: &AssembleArgs) -> RotationRule {
    if args.keep_rotations {
        RotationRule::Kept
    } else if args.complete_rotations {
        RotationRule::Complete
    } else {
        RotationRule::Merged
    }
}

/// One file's record, and its outcome.
fn count(path: &Path, args: &AssembleArgs) -> (AssembleLine, Outcome) {
    let file = path.display().to_string();
    let failure = |error: String| AssembleLine::Failed(AssembleFailure { file: file.clone(), error });
    let start = Instant::now();
    let problem = match problem_of(path, args.problem) {
        Ok(p) => p,
        Err(e) => return (failure(e), Outcome::BadInput),
    };
    let deadline = start + Duration::from_secs_f64(args.time_limit);
    let options = AssembleOptions {
        max: args.max,
        deadline: Some(deadline),
        keep_mirrors: args.keep_mirrors,
        rotations: rotation_rule(args),
        ..AssembleOptions::default()
    };
    let solver = SolverOptions { deadline: Some(deadline), ..SolverOptions::with_budget(args.max_configs) };
    match count_assemblies(&file, &problem, &options, &solver) {
        Ok(report) => {
            let outcome = if report.is_whole() { Outcome::Success } else { Outcome::TaskFailed };
            (AssembleLine::Counted(report), outcome)
        }
        Err(e @ (AssembleError::TooManyPlacements(_) | AssembleError::TooManyPlacementCells(..))) => {
            (failure(e.to_string()), Outcome::TaskFailed)
        }
        Err(e) => (failure(e.to_string()), Outcome::BadInput),
    }
}

/// One line of `assemble --json`: a file's count, or why it has none.
#[derive(serde::Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub(crate) enum AssembleLine {
    /// The count.
    Counted(AssembleReport),
    /// Why there is none.
    Failed(AssembleFailure),
}

pub fn run(args: AssembleArgs) -> anyhow::Result<Outcome> {
    let results: Vec<_> = args.files.par_iter().map(|f| count(f, &args)).collect();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if !args.json {
        writeln!(out, "{:<44} {:>10} {:>7} {:>9} {:>8}", "file", "assemblies", "unique", "solutions", "seconds")?;
    }
    let mut outcome = Outcome::Success;
    for (r, o) in &results {
        outcome = outcome.max(*o);
        let r = match r {
            AssembleLine::Counted(r) => r,
            AssembleLine::Failed(e) if args.json => {
                writeln!(out, "{}", interlock_output::json_line(e))?;
                continue;
            }
            AssembleLine::Failed(e) => {
                say!("interlock: {}", e.error);
                continue;
            }
        };
        if r.stopped_at_time_limit {
            say!(
                "interlock: {}: stopped at the time limit ({} s); the counts are what was found by then",
                r.file,
                args.time_limit
            );
        }
        if r.stopped_at_memory_budget {
            say!(
                "interlock: {}: stopped: the assemblies found fill the memory budget ({} MiB of labels); the counts are what was found by then (give --max to stop sooner)",
                r.file,
                interlock_assembler::DEFAULT_MAX_KEPT_BYTES >> 20
            );
        }
        if args.json {
            writeln!(out, "{}", interlock_output::json_line(r))?;
        } else {
            let more = if r.complete { "" } else { "+" };
            let count = format!("{}{more}", r.assemblies);
            let unique = match (r.unique, r.complete) {
                (true, _) => "yes",
                (_, false) if r.assemblies == 1 => "?",
                _ => "no",
            };
            writeln!(out, "{:<44} {count:>10} {unique:>7} {:>9} {:>8.3}", r.file, r.solutions, r.seconds)?;
        }
    }
    out.flush()?;
    Ok(outcome)
}
