//! `interlock`: analyse, design and fabricate high-level interlocking puzzles.
//!
//! The binary is glue: [`args`] defines the flags, each `cmd/` module turns them into library
//! calls, and `main` maps the outcome to an exit code: 0 done, 1 the task failed (for example a
//! graph over budget), 2 bad input or usage.

mod args;
mod cmd;

use std::process::ExitCode;

use clap::Parser;

/// What a command came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    /// Everything done.
    Success,
    /// The task could not be completed (exit 1).
    TaskFailed,
    /// Some input was bad (exit 2).
    BadInput,
}

fn main() -> ExitCode {
    let args = args::Args::parse();
    let result = match args.command {
        args::Command::Analyze(a) => cmd::analyze::run(a),
        args::Command::Design(a) => cmd::design::run_design(a),
        args::Command::Modify(a) => cmd::design::run_modify(a),
        args::Command::Export(a) => cmd::export::run(a),
        args::Command::Voxelize(a) => cmd::voxelize::run(a),
        args::Command::Render(a) => cmd::render::run(a),
        args::Command::View(a) => cmd::view::run(a),
        args::Command::Convert(a) => cmd::convert::run(a),
        args::Command::Assemble(a) => cmd::assemble::run(a),
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::TaskFailed) => ExitCode::from(1),
        Ok(Outcome::BadInput) => ExitCode::from(2),
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            eprintln!("interlock: {err:#}");
            ExitCode::from(2)
        }
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain()
        .any(|e| e.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}
