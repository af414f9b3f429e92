//! `interlock analyze --cluster`: the kernel graph counted over the processes of a hostfile
//! (`interlock_cluster`), the level and plan from the single solver's search to the first
//! removal on process 0; and `interlock cluster`, the launcher of local processes.

use std::io::Write;
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use anyhow::{Context, bail};
use interlock_cluster::{ClusterSpec, KernelOutcome, hostfile, kernel_counts, settings_hash};
use interlock_formats::{CompleteSizes, FileReport, KernelSizes, State};
use interlock_solver::{Completion, Solver, SolverOptions};

use crate::Outcome;
use crate::args::{AnalyzeArgs, ClusterArgs, ClusterFlags};

/// The checked place of this process in the cluster the flags name.
pub fn cluster_spec(flags: &ClusterFlags) -> anyhow::Result<ClusterSpec> {
    let (Some(hostfile), Some(process)) = (&flags.hostfile, flags.process) else {
        bail!("--cluster needs --process I");
    };
    let spec = ClusterSpec {
        addresses: hostfile::read_hostfile(hostfile)?,
        process,
        workers: flags.workers,
        timeout: Duration::from_secs_f64(flags.connect_timeout),
    };
    spec.check()?;
    Ok(spec)
}

pub fn analyze(args: &AnalyzeArgs) -> anyhow::Result<Outcome> {
    let spec = cluster_spec(&args.cluster)?;
    let process = spec.process;
    let [file] = args.files.as_slice() else {
        bail!("--cluster analyses one FILE at a time ({} given)", args.files.len());
    };
    if args.dot.is_some() {
        bail!("--dot needs the whole kernel graph on one machine; leave it out with --cluster");
    }
    // The processes count in lock-step rounds: one stopping at its own clock would leave the
    // others waiting on it. Refused rather than ignored, so no limit seems to hold that does not.
    if args.time_limit.is_some() {
        bail!(
            "--time-limit is not supported with --cluster yet (the processes count in lock-step rounds); bound the count with --max-configs, or stop it with Ctrl-C"
        );
    }
    let shown = file.display().to_string();
    let (puzzle, groups) = interlock_xmpuzzle::load_puzzle_with_groups(file, args.problem)?;
    if puzzle.num_pieces() < 2 {
        bail!("{shown}: one piece only: nothing to take apart");
    }
    // What the processes must share: the puzzle as read (a hash of its text) and the settings.
    let groups_bytes: Vec<u8> = groups.iter().flat_map(|g| g.to_le_bytes()).collect();
    let text = interlock_model::puzzle_to_string(&puzzle);
    let settings = settings_hash(&[text.as_bytes(), &groups_bytes, &args.max_configs.to_le_bytes()]);
    let start = std::time::Instant::now();
    let counts = kernel_counts(&spec, &puzzle, args.max_configs, settings)?;
    let seconds = start.elapsed().as_secs_f64();
    let processes = spec.addresses.len();
    let held: u64 = counts.held.iter().sum();
    let counted = match counts.outcome {
        KernelOutcome::Counted(c) => c,
        KernelOutcome::OverBudget { held } => {
            say!(
                "interlock: {shown}: disassembly graph too large: {held} configurations on {processes} process(es) when one went over its budget of {} (raise --max-configs, a per-process budget, or add processes)",
                args.max_configs
            );
            if process == 0 {
                let report = FileReport::failed(
                    &shown,
                    Some(&puzzle),
                    "kernel graph over --max-configs".into(),
                    State::TooLarge,
                );
                print(args, &shown, &report)?;
            }
            return Ok(Outcome::TaskFailed);
        }
        KernelOutcome::Mismatch => bail!("{}", interlock_cluster::ClusterError::Mismatch),
    };
    say!(
        "interlock: process {process}: kernel graph of {} configurations counted over {processes} process(es) x {} worker(s) in {} rounds, {seconds:.2} s; this process held {held} ({:.0} configurations/s overall)",
        counted.nodes - counted.targets,
        spec.workers,
        counted.rounds,
        (counted.nodes - counted.targets) as f64 / seconds.max(1e-9)
    );
    if process != 0 {
        return Ok(Outcome::Success);
    }
    // The level and the plan: the single solver's target and path from a search to the first
    // removal that holds three fronts and 8 bytes a configuration, not the graph; then the
    // complete disassembly from it.
    let options =
        SolverOptions { groups, ..SolverOptions::with_budget(usize::try_from(args.max_configs).unwrap_or(usize::MAX)) };
    let analysis = Solver::new(&puzzle, options)?.analyze_path()?;
    let mut report = FileReport::analysed(&shown, &puzzle, &analysis);
    let (configurations, links) =
        ((counted.nodes - counted.targets) as usize, (counted.edges - counted.targets) as usize);
    report.kernel_graph = Some(KernelSizes {
        nodes: counted.nodes as usize,
        edges: counted.edges as usize,
        targets: counted.targets as usize,
    });
    report.kernel_graph_status = None;
    report.complete_graph = analysis
        .disassembly
        .as_ref()
        .filter(|d| d.completion == Completion::Complete)
        .map(|d| d.stats_given(configurations, links))
        .map(|s| CompleteSizes { nodes: s.nodes, edges: s.edges });
    if let (Some(dir), Some(d)) = (&args.motion, &analysis.disassembly) {
        std::fs::create_dir_all(dir).map_err(|e| interlock_output::OutputError::write(dir, e))?;
        let path = dir.join("animation.motion.xml");
        interlock_output::write_atomic(&path, interlock_formats::motion_xml(&puzzle, &d.plan).as_bytes())?;
    }
    print(args, &shown, &report)?;
    Ok(match report.state {
        Some(State::TooLarge | State::Stopped) => Outcome::TaskFailed,
        _ => Outcome::Success,
    })
}

fn print(args: &AnalyzeArgs, shown: &str, report: &FileReport) -> anyhow::Result<()> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for w in &report.warnings {
        say!("interlock: {shown}: warning: {w}");
    }
    if args.json {
        writeln!(out, "{}", report.to_json_line())?;
    } else {
        super::analyze::write_header(&mut out)?;
        super::analyze::write_row(&mut out, shown, report, args.plan)?;
    }
    out.flush()?;
    Ok(())
}

/// The commands `interlock cluster` runs.
const CLUSTER_COMMANDS: [&str; 3] = ["analyze", "design", "modify"];

/// How long the launcher waits, after Ctrl-C, for the processes to finish their round and write
/// the best puzzle before it kills them.
const GRACE: Duration = Duration::from_secs(20);

/// `interlock cluster --processes N -- COMMAND...`: N local processes on a loopback hostfile;
/// process 0's standard output is this one's. A process that fails (exit 2 or worse, or a
/// signal) ends all the others; exit 1 (the task failed, e.g. the target level was not
/// reached) is everyone's verdict and lets the others finish. Ctrl-C is passed on as an
/// interrupt: a design ends its round and writes its best, then all stop.
pub fn launch(args: &ClusterArgs) -> anyhow::Result<Outcome> {
    let Some(first) = args.command.first() else { bail!("give the command after --, e.g. -- analyze FILE") };
    if !CLUSTER_COMMANDS.contains(&first.as_str()) {
        bail!("interlock cluster runs {} (the command after -- was {first:?})", CLUSTER_COMMANDS.join(", "));
    }
    if args.command.iter().any(|a| a == "--cluster" || a == "--process" || a.starts_with("--cluster=")) {
        bail!("leave --cluster and --process out: interlock cluster sets them");
    }
    let n = usize::from(args.processes);
    let addresses = hostfile::loopback_hostfile(n)?;
    let dir = tempfile::tempdir().context("making a folder for the hostfile")?;
    let hostfile = dir.path().join("hostfile");
    std::fs::write(&hostfile, addresses.join("\n") + "\n").context("writing the hostfile")?;
    let exe = std::env::current_exe().context("finding the interlock binary")?;
    let interrupted = Arc::new(AtomicBool::new(false));
    let flag = interrupted.clone();
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    let mut children: Vec<Child> = Vec::new();
    for i in 0..n {
        let child = Command::new(&exe)
            .args(&args.command)
            .arg("--cluster")
            .arg(&hostfile)
            .args(["--process", &i.to_string(), "--workers", &args.workers.to_string()])
            .stdin(Stdio::null())
            .stdout(if i == 0 { Stdio::inherit() } else { Stdio::null() })
            .spawn();
        match child {
            Ok(c) => children.push(c),
            Err(e) => {
                stop(&mut children);
                bail!("starting process {i}: {e}");
            }
        }
    }
    let mut codes: Vec<Option<i32>> = vec![None; n];
    let mut interrupted_at: Option<std::time::Instant> = None;
    loop {
        for (i, c) in children.iter_mut().enumerate() {
            if codes[i].is_none()
                && let Some(status) = c.try_wait().context("waiting for a process")?
            {
                codes[i] = Some(status.code().unwrap_or(130));
            }
        }
        if let Some((i, code)) = codes.iter().enumerate().find_map(|(i, c)| c.filter(|&c| c > 1).map(|c| (i, c))) {
            stop(&mut children);
            if interrupted_at.is_some() {
                bail!("interrupted: every process of the cluster was stopped");
            }
            say!("interlock: cluster: process {i} exited with status {code}; the others were stopped");
            return Ok(Outcome::Status(u8::try_from(code).unwrap_or(2)));
        }
        if codes.iter().all(Option::is_some) {
            if interrupted_at.is_some() {
                say!("interlock: cluster: interrupted; every process finished its round and stopped");
            }
            return Ok(if codes[0] == Some(0) { Outcome::Success } else { Outcome::TaskFailed });
        }
        if interrupted.load(Ordering::SeqCst) && interrupted_at.is_none() {
            interrupted_at = Some(std::time::Instant::now());
            interrupt(&children, &codes);
        }
        if interrupted_at.is_some_and(|t| t.elapsed() > GRACE) {
            stop(&mut children);
            bail!("interrupted: the processes did not stop within {} s and were killed", GRACE.as_secs());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Passes an interrupt on to the processes still running (a Ctrl-C on the terminal reaches
/// them anyway; a signal to the launcher alone does not).
fn interrupt(children: &[Child], codes: &[Option<i32>]) {
    for (c, code) in children.iter().zip(codes) {
        if code.is_none()
            && let Some(pid) = rustix::process::Pid::from_raw(c.id() as i32)
        {
            let _ = rustix::process::kill_process(pid, rustix::process::Signal::INT);
        }
    }
}

fn stop(children: &mut [Child]) {
    for c in children.iter_mut() {
        let _ = c.kill();
        let _ = c.wait();
    }
}
