//! Command-line flags.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Design, analyse and fabricate high-level interlocking puzzles.
#[derive(Parser, Debug)]
#[command(name = "interlock", version, about, long_about = None)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Level of difficulty, kernel and complete disassembly graphs and a disassembly plan of
    /// `.puz` files.
    ///
    /// Exit status: 0 when every file was analysed, 1 when a graph went over --max-configs,
    /// 2 when a file could not be read or is not a valid puzzle.
    Analyze(AnalyzeArgs),
}

/// Flags of `interlock analyze`.
#[derive(clap::Args, Debug)]
pub struct AnalyzeArgs {
    /// Puzzle files (`.puz`, or any file in that format).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// One JSON object per file and line instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Print the disassembly plan of every file under the table.
    #[arg(long, conflicts_with = "json")]
    pub plan: bool,
    /// Write `<name>_kernel_graph.dot` and `<name>_complete_graph.dot` into this folder.
    #[arg(long, value_name = "DIR")]
    pub dot: Option<PathBuf>,
    /// Write the authors' `animation.motion.xml` into this folder (`<name>.motion.xml` for each
    /// file when several are given).
    #[arg(long, value_name = "DIR")]
    pub motion: Option<PathBuf>,
    /// Most configurations the searches of one file may create.
    #[arg(long, value_name = "N", default_value_t = 10_000_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_configs: u64,
    /// Worker threads (default: all cores). The output does not depend on it.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
}
