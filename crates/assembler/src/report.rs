//! One assembly count as every front end runs and reports it: the assemblies of a problem, and
//! whether each comes apart (with its level), as the record `interlock assemble --json` prints
//! per file and Python's `assemble` returns.

use std::time::Instant;

use interlock_solver::SolverOptions;
use rayon::prelude::*;
use serde::Serialize;

use crate::{AssembleError, AssembleOptions, AssemblyProblem, Disassembly, RotationRule, Stopped};

/// Whether one assembly comes apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
pub struct AssemblyCheck {
    /// Into single pieces; `null` when the graphs went over the budget or the time first.
    pub disassemblable: Option<bool>,
    /// Its level of difficulty, when it comes apart.
    pub level: Option<usize>,
}

impl AssemblyCheck {
    /// The record of `check`.
    pub fn of(check: &Disassembly) -> AssemblyCheck {
        match check {
            Disassembly::Yes { level } => AssemblyCheck { disassemblable: Some(true), level: *level },
            Disassembly::No => AssemblyCheck { disassemblable: Some(false), level: None },
            Disassembly::TooLarge => AssemblyCheck { disassemblable: None, level: None },
        }
    }
}

/// How mirror images were counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MirrorRule {
    /// An assembly and its mirror image counted once (BurrTools' default).
    Merged,
    /// Both kept (`keep_mirrors`, or [`RotationRule::Kept`], which skips the mirror check too,
    /// as in BurrTools).
    Kept,
    /// No assembly's mirror image is one of the problem.
    None,
    /// Merged per assembly (a problem with ranges of copies where some piece has no mirror
    /// partner): an assembly and its mirror image count once when every piece it uses has
    /// its mirror image among the pieces, as BurrTools decides.
    PerAssembly,
}

/// The count of one problem.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AssembleReport {
    /// The file (or name) of the problem.
    pub file: String,
    /// Assemblies found.
    pub assemblies: usize,
    /// Proven unique: one assembly, by a search that ran to the end.
    pub unique: bool,
    /// Whether the search ran to the end.
    pub complete: bool,
    /// The time limit came first.
    pub stopped_at_time_limit: bool,
    /// The assemblies found filled the memory budget ([`AssembleOptions::max_kept_bytes`]).
    pub stopped_at_memory_budget: bool,
    /// Assemblies that come apart.
    pub solutions: usize,
    /// Each assembly's check, in the order found.
    pub per_assembly: Vec<AssemblyCheck>,
    /// Rotations of the target onto itself.
    pub symmetries: usize,
    /// How mirror images were counted.
    pub mirror_rule: MirrorRule,
    /// BurrTools' rule for rotated copies: `merged` (one assembly per orbit under the target's
    /// rotations, its default), `kept`, `complete`.
    pub rotation_rule: String,
    /// How pieces with the same solid were counted: `separate` (BurrTools' rule for a file that
    /// lists the same solid as several shapes: those pieces are different, and assemblies that
    /// swap them count apart) or `merged` (copies of one shape, or any `.puz`: interchangeable).
    pub identical_rule: &'static str,
    /// Under `separate`, when several shapes share a solid: the count with all pieces of one solid
    /// interchangeable, Interlock's own rule (`null` otherwise, or when that count did not end).
    pub assemblies_identical_merged: Option<usize>,
    /// Placements (options of the exact cover) built.
    pub placements: usize,
    /// Placements no assembly can use, dropped before the search.
    pub placements_pruned: usize,
    /// Seconds for the count and the checks.
    pub seconds: f64,
}

/// A problem that could not be counted, as `assemble --json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct AssembleFailure {
    /// The file.
    pub file: String,
    /// Why, in words.
    pub error: String,
}

impl AssembleReport {
    /// Whether the count can be trusted whole: the search and every check ran to the end.
    pub fn is_whole(&self) -> bool {
        !self.stopped_at_time_limit
            && !self.stopped_at_memory_budget
            && self.per_assembly.iter().all(|c| c.disassemblable.is_some())
    }
}

/// Counts the assemblies of `problem` (named `file`) within `options` and checks each with the
/// solver within `solver` (in parallel): the one count of `interlock assemble` and Python.
///
/// # Errors
/// [`AssembleError`] when the problem is over the placement budgets.
pub fn count_assemblies(
    file: &str,
    problem: &AssemblyProblem,
    options: &AssembleOptions,
    solver: &SolverOptions,
) -> Result<AssembleReport, AssembleError> {
    let start = Instant::now();
    let found = crate::assemble(problem, options)?;
    let checks: Vec<Disassembly> =
        found.assemblies.par_iter().map(|a| crate::check_disassembly(problem, a, solver)).collect();
    let timed_out = found.stopped == Some(Stopped::TimeLimit) || options.deadline.is_some_and(|d| Instant::now() >= d);
    let mirror_rule = if found.mirrors_per_assembly {
        MirrorRule::PerAssembly
    } else if found.mirrors_merged {
        MirrorRule::Merged
    } else if options.keep_mirrors || options.rotations == RotationRule::Kept {
        MirrorRule::Kept
    } else {
        MirrorRule::None
    };
    // Several shapes with the same solid: also the count with them interchangeable.
    let shares = found.shapes_share_solids;
    let merged = if shares {
        let plain = AssemblyProblem { shape_entries: Vec::new(), ..problem.clone() };
        crate::assemble(&plain, options).ok().filter(|f| f.is_complete()).map(|f| f.assemblies.len())
    } else {
        None
    };
    Ok(AssembleReport {
        identical_rule: if shares { "separate" } else { "merged" },
        assemblies_identical_merged: merged,
        file: file.to_string(),
        assemblies: found.assemblies.len(),
        unique: found.is_unique(),
        complete: found.is_complete(),
        stopped_at_time_limit: timed_out,
        stopped_at_memory_budget: found.stopped == Some(Stopped::MemoryBudget),
        solutions: checks.iter().filter(|c| matches!(c, Disassembly::Yes { .. })).count(),
        per_assembly: checks.iter().map(AssemblyCheck::of).collect(),
        symmetries: found.symmetries,
        mirror_rule,
        rotation_rule: options.rotations.name().to_string(),
        placements: found.placements,
        placements_pruned: found.pruned,
        seconds: start.elapsed().as_secs_f64(),
    })
}
