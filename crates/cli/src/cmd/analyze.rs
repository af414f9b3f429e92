//! `interlock analyze`: read puzzles, run the solver on each (in parallel), print a table or
//! JSON lines in input order, and write the requested graph and motion files.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use interlock_formats::{
    FileReport, KernelGraphStatus, RotationReport, RotationStatus, State, complete_graph_dot, kernel_graph_dot,
    motion_xml,
};
use interlock_output::write_atomic;
use interlock_solver::{Solver, SolverOptions};
use rayon::prelude::*;

use crate::Outcome;
use crate::args::AnalyzeArgs;

/// The progress of a long analysis on stderr (a terminal only): configurations created, their
/// rate, and files done.
struct ProgressBar {
    bar: Option<indicatif::ProgressBar>,
    files: usize,
    done: AtomicUsize,
    /// Stops the thread that refreshes the bar.
    stop: Arc<AtomicBool>,
}

impl ProgressBar {
    fn new(configs: &Arc<AtomicUsize>, files: usize) -> ProgressBar {
        use std::io::IsTerminal;
        let stop = Arc::new(AtomicBool::new(false));
        if !std::io::stderr().is_terminal() {
            return ProgressBar { bar: None, files, done: AtomicUsize::new(0), stop };
        }
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} {spinner} {pos} configurations ({per_sec}) {msg}",
            )
            .expect("invariant: valid template"),
        );
        let (shown, counter, halt) = (bar.clone(), configs.clone(), stop.clone());
        std::thread::spawn(move || {
            while !halt.load(Ordering::Relaxed) {
                shown.set_position(counter.load(Ordering::Relaxed) as u64);
                std::thread::sleep(Duration::from_millis(200));
            }
        });
        ProgressBar { bar: Some(bar), files, done: AtomicUsize::new(0), stop }
    }

    fn file_done(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.set_message(format!("files {done}/{}", self.files));
        }
    }

    fn finish(&self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The files one input produces.
struct Outputs {
    report: FileReport,
    files: Vec<(PathBuf, String)>,
}

pub fn run(args: AnalyzeArgs) -> anyhow::Result<Outcome> {
    if args.cluster.hostfile.is_some() {
        anyhow::ensure!(!args.turns.rotations, "--rotations runs on one machine: leave out --cluster");
        return super::cluster::analyze(&args);
    }
    for dir in [&args.dot, &args.motion].into_iter().flatten() {
        std::fs::create_dir_all(dir).map_err(|e| interlock_output::OutputError::write(dir, e))?;
    }
    if args.turns.rotations {
        args.turns.options(args.max_configs, None).check()?;
    }
    let names = output_names(&args.files);
    let progress = Arc::new(AtomicUsize::new(0));
    let (kernel_budget, kernel_growth) = args.kernel_budget.solver(args.dot.is_some());
    let options = SolverOptions {
        progress: Some(progress.clone()),
        kernel_budget,
        kernel_growth,
        ..SolverOptions::with_budget(usize::try_from(args.max_configs).unwrap_or(usize::MAX))
    };
    let bar = ProgressBar::new(&progress, args.files.len());
    let work = || -> Vec<Outputs> {
        args.files
            .par_iter()
            .zip(&names)
            .map(|(file, name)| {
                let mut options = options.clone();
                options.deadline = args.time_limit.map(|t| Instant::now() + Duration::from_secs_f64(t));
                let out = analyze_file(file, name, &args, options);
                bar.file_done();
                out
            })
            .collect()
    };
    let results = match args.jobs {
        Some(jobs) => {
            rayon::ThreadPoolBuilder::new().num_threads(jobs).build().context("starting worker threads")?.install(work)
        }
        None => work(),
    };
    bar.finish();

    let mut outcome = Outcome::Success;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if !args.json {
        write_header(&mut out)?;
    }
    let shown = shown_names(&args.files);
    for (r, shown) in results.iter().zip(&shown) {
        for (path, text) in &r.files {
            write_atomic(path, text.as_bytes())?;
        }
        let rep = &r.report;
        outcome = outcome.max(match rep.state {
            Some(State::Error) => Outcome::BadInput,
            Some(State::TooLarge | State::Stopped) => Outcome::TaskFailed,
            _ => Outcome::Success,
        });
        if rep.rotations.as_ref().is_some_and(|r| r.status != RotationStatus::Done) {
            outcome = outcome.max(Outcome::TaskFailed);
        }
        for w in &rep.warnings {
            say!("interlock: {}: warning: {w}", rep.file);
        }
        if let Some(e) = &rep.error {
            say!("interlock: {}", if e.starts_with(&rep.file) { e.clone() } else { format!("{}: {e}", rep.file) });
        }
        if args.json {
            writeln!(out, "{}", rep.to_json_line())?;
        } else {
            write_row(&mut out, shown, rep, args.plan)?;
        }
    }
    out.flush()?;
    Ok(outcome)
}

fn analyze_file(file: &Path, name: &str, args: &AnalyzeArgs, mut options: SolverOptions) -> Outputs {
    let shown = file.display().to_string();
    let puzzle = match interlock_xmpuzzle::load_puzzle_with_groups(file, args.problem) {
        Ok((p, groups)) => {
            // A BurrTools problem's piece groups may stay together, as BurrTools accepts them.
            options.groups = groups;
            p
        }
        Err(e) => {
            return Outputs {
                report: FileReport::failed(&shown, None, e.to_string(), State::Error),
                files: Vec::new(),
            };
        }
    };
    if puzzle.num_pieces() < 2 {
        let msg = format!("{shown}: one piece only: nothing to take apart (a volume is input for `interlock design`)");
        return Outputs { report: FileReport::failed(&shown, Some(&puzzle), msg, State::Error), files: Vec::new() };
    }
    let deadline = options.deadline;
    let analysis = match Solver::new(&puzzle, options).and_then(|mut s| s.analyze()) {
        Ok(a) => a,
        Err(e) => {
            let mut report = FileReport::solver_failed(&shown, &puzzle, &e);
            report.error = report.error.map(|m| crate::hint::with(m, crate::hint::solver(&e)));
            return Outputs { report, files: Vec::new() };
        }
    };
    let mut files = Vec::new();
    let mut report = FileReport::analysed(&shown, &puzzle, &analysis);
    if args.dot.is_some() && !analysis.kernel.is_complete() {
        report.warnings.push(format!(
            "no graph files: the kernel graph has more than {} configurations (raise --kernel-budget)",
            args.kernel_budget.solver(true).0.unwrap_or(0)
        ));
    } else if let Some(dir) = &args.dot {
        files.push((dir.join(format!("{name}_kernel_graph.dot")), kernel_graph_dot(&analysis)));
        files.push((dir.join(format!("{name}_complete_graph.dot")), complete_graph_dot(&analysis)));
    }
    if let (Some(dir), Some(d)) = (&args.motion, &analysis.disassembly) {
        let file_name =
            if args.files.len() == 1 { "animation.motion.xml".to_string() } else { format!("{name}.motion.xml") };
        files.push((dir.join(file_name), motion_xml(&puzzle, &d.plan)));
    }
    if let Some(interlock_solver::Completion::TooLarge(e)) = analysis.disassembly.as_ref().map(|d| &d.completion) {
        report.error = report.error.map(|m| crate::hint::with(m, crate::hint::solver(e)));
    }
    if args.turns.rotations
        && let Err(e) = report.add_rotations(&puzzle, &args.turns.options(args.max_configs, deadline))
    {
        report.state = Some(State::Error);
        report.error = Some(format!("{}: --rotations: {e}", report.file));
    }
    Outputs { report, files }
}

/// File stems, made unique by a `_2`, `_3`, … suffix where several inputs share one.
fn output_names(files: &[PathBuf]) -> Vec<String> {
    let mut seen: HashMap<String, usize> = HashMap::new();
    files
        .iter()
        .map(|f| {
            let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "puzzle".into());
            let n = seen.entry(stem.clone()).or_insert(0);
            *n += 1;
            if *n == 1 { stem } else { format!("{stem}_{n}") }
        })
        .collect()
}

/// What the table calls each file: its name, with as many parent folders as it takes to tell
/// it from the other files (`a/puzzle.puz`, `b/puzzle.puz`), the whole path at most.
fn shown_names(files: &[PathBuf]) -> Vec<String> {
    let parts: Vec<Vec<String>> = files
        .iter()
        .map(|f| f.components().rev().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect())
        .collect();
    let suffix = |i: usize, n: usize| -> String {
        let mut p: Vec<&str> = parts[i].iter().take(n).map(String::as_str).collect();
        p.reverse();
        p.join("/")
    };
    let mut depth = vec![1usize; files.len()];
    loop {
        let mut count: HashMap<String, usize> = HashMap::new();
        for (i, &d) in depth.iter().enumerate() {
            *count.entry(suffix(i, d)).or_insert(0) += 1;
        }
        let mut grew = false;
        for i in 0..files.len() {
            if count[&suffix(i, depth[i])] > 1 && depth[i] < parts[i].len() {
                depth[i] += 1;
                grew = true;
            }
        }
        if !grew {
            break;
        }
    }
    (0..files.len())
        .map(|i| if depth[i] >= parts[i].len() { files[i].display().to_string() } else { suffix(i, depth[i]) })
        .collect()
}

/// The table's first line.
pub(super) fn write_header(out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<44} {:>2} {:>8} {:>5}  {:>16}  {:>11}  state",
        "file", "K", "dims", "level", "kernel N/E/T", "complete N/E"
    )
}

pub(super) fn write_row(out: &mut impl Write, name: &str, r: &FileReport, plan: bool) -> std::io::Result<()> {
    let dims = r.dims.map(|[w, h, d]| format!("{w}x{h}x{d}")).unwrap_or_else(|| "-".into());
    let level = r.level.map(|l| l.to_string()).unwrap_or_else(|| "-".into());
    let kernel = match (r.kernel_graph, r.kernel_graph_status) {
        (Some(k), _) => format!("{}/{}/{}", k.nodes, k.edges, k.targets),
        (None, Some(KernelGraphStatus::BeyondLevel)) => "beyond level".into(),
        (None, Some(_)) => "not built".into(),
        (None, None) => "-".into(),
    };
    let complete = r.complete_graph.map(|c| format!("{}/{}", c.nodes, c.edges)).unwrap_or_else(|| "-".into());
    let state = match r.state {
        Some(State::Interlocking) => "interlocking",
        Some(State::NotInterlocking) => "not interlocking",
        Some(State::NoRemoval) => "no removal",
        Some(State::TooLarge) => "too large",
        Some(State::Stopped) => "stopped",
        Some(State::Error) | None => "error",
    };
    let k = r.pieces.map(|k| k.to_string()).unwrap_or_else(|| "-".into());
    writeln!(out, "{name:<44} {k:>2} {dims:>8} {level:>5}  {kernel:>16}  {complete:>11}  {state}")?;
    if let Some(m) = r.kernel_maze.as_ref().filter(|_| plan) {
        writeln!(
            out,
            "    kernel graph: {} configurations on shortest paths to a nearest target, {} dead ends; {:.2} moves to choose from on average along the plan's path",
            m.on_shortest_paths, m.dead_ends, m.mean_branching
        )?;
    }
    if plan && !r.plan.is_empty() {
        for (i, s) in r.plan.iter().enumerate() {
            let pieces: Vec<String> = s.pieces.iter().map(|p| format!("P{p}")).collect();
            let what = match s.distance {
                Some(d) => format!("move {} {} by {d}", pieces.join("+"), s.direction),
                None => format!("remove {} along {}", pieces.join("+"), s.direction),
            };
            writeln!(out, "    {:>3}. {what}", i + 1)?;
        }
    }
    if let Some(rot) = &r.rotations {
        write_rotations(out, rot, r.level, r.level_with_rotations.flatten(), plan)?;
    }
    Ok(())
}

/// The line under a row for `--rotations`, and with `plan` its moves.
fn write_rotations(
    out: &mut impl Write,
    rot: &RotationReport,
    slides: Option<usize>,
    turns: Option<usize>,
    plan: bool,
) -> std::io::Result<()> {
    let print =
        if rot.bevel > 0.0 { format!("gap {}, bevel {}", rot.gap, rot.bevel) } else { format!("gap {}", rot.gap) };
    let verdict = match (rot.status, turns, slides) {
        (RotationStatus::Done, Some(t), Some(s)) if t < s => {
            format!("level {t}: turns take {} move{} off", s - t, if s - t == 1 { "" } else { "s" })
        }
        (RotationStatus::Done, Some(t), Some(_)) => format!("level {t}: turns do not shorten it"),
        (RotationStatus::Done, Some(t), None) => format!("level {t}: only turns get a piece out"),
        (RotationStatus::Done, None, _) => "nothing comes out, with turns either".to_string(),
        (_, _, _) => rot.error.clone().unwrap_or_else(|| "stopped".into()),
    };
    writeln!(out, "    with turns ({print}): {verdict} ({} turns swept, {} free)", rot.turns_tested, rot.turns_free)?;
    if plan && rot.plan.iter().any(|s| s.kind == "turn") {
        for (i, s) in rot.plan.iter().enumerate() {
            writeln!(out, "      {:>3}. {}", i + 1, s.text)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shown_names_tell_files_apart_with_the_fewest_folders() {
        let files: Vec<PathBuf> =
            ["runs/a/puzzle.puz", "runs/b/puzzle.puz", "x/y/other.puz", "puzzle.puz", "deep/b/puzzle.puz"]
                .iter()
                .map(PathBuf::from)
                .collect();
        let want = ["a/puzzle.puz", "runs/b/puzzle.puz", "other.puz", "puzzle.puz", "deep/b/puzzle.puz"];
        assert_eq!(shown_names(&files), want);
    }
}
