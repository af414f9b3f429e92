//! `interlock assemble`: how many ways each puzzle's pieces go together, and which come apart.

use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use interlock_assembler::{
    AssembleError, AssembleOptions, AssemblyProblem, Disassembly, RotationRule, Stopped, assemble, check_disassembly,
};
use interlock_solver::SolverOptions;
use rayon::prelude::*;
use serde_json::{Value, json};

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

/// One file's JSON object and outcome.
fn count(path: &Path, args: &AssembleArgs) -> (Value, Outcome) {
    let file = path.display().to_string();
    let start = Instant::now();
    let problem = match problem_of(path, args.problem) {
        Ok(p) => p,
        Err(e) => return (json!({ "file": file, "error": e }), Outcome::BadInput),
    };
    let deadline = start + Duration::from_secs_f64(args.time_limit);
    let rule = rotation_rule(args);
    let options = AssembleOptions {
        max: args.max,
        deadline: Some(deadline),
        keep_mirrors: args.keep_mirrors,
        rotations: rule,
        ..AssembleOptions::default()
    };
    let found = match assemble(&problem, &options) {
        Ok(f) => f,
        Err(e @ (AssembleError::TooManyPlacements(_) | AssembleError::TooManyPlacementCells(..))) => {
            return (json!({ "file": file, "error": e.to_string() }), Outcome::TaskFailed);
        }
        Err(e) => return (json!({ "file": file, "error": e.to_string() }), Outcome::BadInput),
    };
    let solver = SolverOptions { deadline: Some(deadline), ..SolverOptions::with_budget(args.max_configs) };
    let checks: Vec<Disassembly> =
        found.assemblies.par_iter().map(|a| check_disassembly(&problem, a, &solver)).collect();
    let solutions = checks.iter().filter(|c| matches!(c, Disassembly::Yes { .. })).count();
    let per_assembly: Vec<Value> = checks
        .iter()
        .map(|c| match c {
            Disassembly::Yes { level } => json!({ "disassemblable": true, "level": level }),
            Disassembly::No => json!({ "disassemblable": false, "level": null }),
            Disassembly::TooLarge => json!({ "disassemblable": null, "level": null }),
        })
        .collect();
    let timed_out = found.stopped == Some(Stopped::TimeLimit) || Instant::now() >= deadline;
    let over_memory = found.stopped == Some(Stopped::MemoryBudget);
    let outcome = if checks.contains(&Disassembly::TooLarge) || timed_out || over_memory {
        Outcome::TaskFailed
    } else {
        Outcome::Success
    };
    let report = json!({
        "file": file,
        "assemblies": found.assemblies.len(),
        // Proven unique only by a search that ran to the end ("complete" says whether it did).
        "unique": found.is_unique(),
        "complete": found.is_complete(),
        "stopped_at_time_limit": timed_out,
        // The assemblies found fill the memory budget (AssembleOptions::max_kept_bytes).
        "stopped_at_memory_budget": over_memory,
        "solutions": solutions,
        "per_assembly": per_assembly,
        "symmetries": found.symmetries,
        // "merged": an assembly and its mirror image counted once (BurrTools' default);
        // "kept": --keep-mirrors (or --keep-rotations, which skips the mirror check too, as in
        // BurrTools); "none": no assembly's mirror image is one of the problem.
        "mirror_rule": if found.mirrors_merged {
            "merged"
        } else if args.keep_mirrors || args.keep_rotations {
            "kept"
        } else {
            "none"
        },
        // "merged": one assembly per orbit under the target's rotations (BurrTools' default);
        // "kept": --keep-rotations; "complete": --complete-rotations.
        "rotation_rule": rule.name(),
        "placements": found.placements,
        "placements_pruned": found.pruned,
        "seconds": start.elapsed().as_secs_f64(),
    });
    (report, outcome)
}

pub fn run(args: AssembleArgs) -> anyhow::Result<Outcome> {
    let results: Vec<(Value, Outcome)> = args.files.par_iter().map(|f| count(f, &args)).collect();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if !args.json {
        writeln!(out, "{:<44} {:>10} {:>7} {:>9} {:>8}", "file", "assemblies", "unique", "solutions", "seconds")?;
    }
    let mut outcome = Outcome::Success;
    for (r, o) in &results {
        outcome = outcome.max(*o);
        if r["stopped_at_time_limit"] == true {
            say!(
                "interlock: {}: stopped at the time limit ({} s); the counts are what was found by then",
                r["file"].as_str().unwrap_or(""),
                args.time_limit
            );
        }
        if r["stopped_at_memory_budget"] == true {
            say!(
                "interlock: {}: stopped: the assemblies found fill the memory budget ({} MiB of labels); the counts are what was found by then (give --max to stop sooner)",
                r["file"].as_str().unwrap_or(""),
                interlock_assembler::DEFAULT_MAX_KEPT_BYTES >> 20
            );
        }
        if args.json {
            writeln!(out, "{r}")?;
        } else if let Some(e) = r["error"].as_str() {
            say!("interlock: {e}");
        } else {
            let more = if r["complete"] == true { "" } else { "+" };
            let count = format!("{}{more}", r["assemblies"].as_u64().unwrap_or(0));
            let unique = match (r["unique"].as_bool(), r["complete"].as_bool()) {
                (Some(true), _) => "yes",
                (_, Some(false)) if r["assemblies"].as_u64() == Some(1) => "?",
                _ => "no",
            };
            writeln!(
                out,
                "{:<44} {count:>10} {unique:>7} {:>9} {:>8.3}",
                r["file"].as_str().unwrap_or(""),
                r["solutions"].as_u64().unwrap_or(0),
                r["seconds"].as_f64().unwrap_or(0.0)
            )?;
        }
    }
    out.flush()?;
    Ok(outcome)
}
