//! `interlock`: analyse, design and fabricate high-level interlocking puzzles.
//!
//! The binary is glue: [`args`] defines the flags, each `cmd/` module turns them into library
//! calls, and `main` maps the outcome to an exit code: 0 done, 1 the task failed (for example a
//! graph over budget), 2 bad input or usage, 3 an output could not be written.

/// `eprintln!` that hands the whole line to the OS in one `write`: the processes of
/// `interlock cluster` share one stderr pipe, and `eprintln!` writes a line in pieces that another
/// process's line can land between (a pipe keeps one write of up to 4 KiB whole).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let mut line = format!($($arg)*);
        line.push('\n');
        // Nothing sensible to do when stderr itself is gone.
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    }};
}

mod args;
mod cmd;
mod hint;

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
    /// A process of `interlock cluster` ended with this status, passed on.
    Status(u8),
}

fn main() -> ExitCode {
    keep_writes_from_killing();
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
        args::Command::Studio(a) => cmd::studio::run(a),
        args::Command::Cluster(a) => cmd::cluster::launch(&a),
        args::Command::Completions(a) => cmd::docs::completions(&a),
        args::Command::Man(a) => cmd::docs::man(&a),
        args::Command::Schema(a) => cmd::schema::run(&a),
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::TaskFailed) => ExitCode::from(1),
        Ok(Outcome::BadInput) => ExitCode::from(2),
        Ok(Outcome::Status(code)) => ExitCode::from(code),
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            say!("interlock: {}", hint::with(one_line(&err), hint::of(&err)));
            if is_write_failure(&err) {
                ExitCode::from(WRITE_FAILED)
            } else if hint::is_time_limit(&err) || hint::is_lost_peer(&err) {
                ExitCode::from(1)
            } else {
                ExitCode::from(2)
            }
        }
    }
}

/// A file-size quota (`ulimit -f`) sends SIGXFSZ, whose default action kills the process with no
/// message and exit 153. With a handler installed instead, the write fails with `EFBIG` ("File
/// too large"), which is an output that could not be written: exit 3, with the path.
fn keep_writes_from_killing() {
    #[cfg(unix)]
    {
        let ignored = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        if let Err(e) = signal_hook::flag::register(signal_hook::consts::SIGXFSZ, ignored) {
            say!("interlock: warning: a file-size limit may end the program without a message ({e})");
        }
    }
}

/// `err` and its causes on one line, each cause once: many errors include their source in their
/// own message (`cannot write F: No space left on device`), and anyhow's `{:#}` then printed the
/// source again after it.
fn one_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if text.is_empty() || line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

/// The exit status when an output could not be written (read-only folder, full disk): not the
/// input's fault, so not 2.
const WRITE_FAILED: u8 = 3;

fn is_write_failure(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        matches!(e.downcast_ref::<interlock_output::OutputError>(), Some(interlock_output::OutputError::Write { .. }))
    })
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain()
        .any(|e| e.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}
