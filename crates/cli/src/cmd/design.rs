//! `interlock design` and `interlock modify`: run the designer with a progress bar, verify the
//! result from the written file, and write the puzzle, its graphs, motion and a report.

use std::io::IsTerminal;
use std::path::Path;
use std::time::Duration;

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use interlock_design::{DesignOptions, DesignOutcome, Progress, ProgressReport, design, modify, verify_design};
use interlock_formats::{complete_graph_dot, kernel_graph_dot, motion_xml, write_atomic};
use interlock_model::{Puzzle, puzzle_to_string, read_puzzle, read_volume};
use serde_json::json;

use crate::Outcome;
use crate::args::{DesignArgs, ModifyArgs, SearchArgs};

/// The progress bar on stderr.
struct Bar(Option<ProgressBar>);

impl Bar {
    fn new(quiet: bool, target: usize) -> Bar {
        if quiet || !std::io::stderr().is_terminal() {
            return Bar(None);
        }
        let bar = ProgressBar::new(target as u64);
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] level {pos}/{len}  {msg}")
                .expect("invariant: valid template")
                .progress_chars("=> "),
        );
        Bar(Some(bar))
    }
}

impl Progress for Bar {
    fn report(&self, r: &ProgressReport) {
        if let Some(bar) = &self.0 {
            bar.set_position(r.best_level as u64);
            let rate = r.evaluations as f64 / r.seconds.max(1e-9);
            bar.set_message(format!("trials {}  evaluations {} ({rate:.0}/s)", r.trials, r.evaluations));
        }
    }
}

fn options(search: &SearchArgs, pieces: usize) -> anyhow::Result<DesignOptions> {
    if !(search.time_limit.is_finite() && search.time_limit > 0.0) {
        bail!("--time-limit {}: give a positive number of seconds", search.time_limit);
    }
    let mut o = DesignOptions::new(pieces, search.level);
    o.seed = search.seed;
    o.unique = search.unique;
    o.time_limit = Some(Duration::from_secs_f64(search.time_limit));
    Ok(o)
}

fn in_pool<T: Send>(jobs: Option<usize>, f: impl FnOnce() -> T + Send) -> anyhow::Result<T> {
    match jobs {
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .context("starting worker threads")?
            .install(f)),
        None => Ok(f()),
    }
}

pub fn run_design(args: DesignArgs) -> anyhow::Result<Outcome> {
    let ext = args.volume.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    let from_mesh = matches!(ext.as_str(), "obj" | "stl" | "ply" | "3mf");
    let opts = options(&args.search, args.pieces)?;
    let stage = |n: usize, what: &str| {
        if from_mesh && !args.search.quiet {
            eprintln!("interlock: [{n}/3] {what}");
        }
    };
    let shape = if from_mesh {
        let size = match (args.dims, args.resolution) {
            (Some(d), _) => interlock_deform::GridSize::Dims(d),
            (None, Some(n)) => interlock_deform::GridSize::Resolution(n),
            (None, None) => {
                bail!("{}: a mesh needs --dims WxHxD or --resolution N to be voxelised", args.volume.display())
            }
        };
        stage(1, "voxelising and deforming the mesh");
        let dir = args.search.out.join("voxelize");
        in_pool(args.search.jobs, || {
            super::voxelize::voxelize_into(&args.volume, size, false, args.search.seed, &dir)
        })??
    } else {
        let (shape, trailing) = read_volume(&args.volume)?;
        if trailing > 0 {
            eprintln!(
                "interlock: {}: warning: ignoring {trailing} number(s) after the last label, as the authors' reader does",
                args.volume.display()
            );
        }
        shape
    };
    // Shapes from meshes get a hidden hole whenever one fits, as all of the paper's smooth models
    // have: a bulky voxelised body often has no concavity a key can start from.
    let shape = if args.e1 || from_mesh {
        match interlock_design::with_hidden_hole(&shape) {
            Some((holed, cell)) => {
                eprintln!("interlock: emptied the enclosed voxel {cell:?} so a key piece can slide (an \"E1\" shape)");
                holed
            }
            None if !args.e1 && interlock_design::has_room_for_key(&shape) => shape,
            None => bail!(
                "{}: no voxel is enclosed on all six sides, so none can be emptied for a key; try a finer grid",
                args.volume.display()
            ),
        }
    } else {
        shape
    };
    stage(2, "designing the pieces");
    let bar = Bar::new(args.search.quiet, opts.target_level);
    let outcome = in_pool(args.search.jobs, || design(&shape, &opts, &bar))??;
    if let Some(b) = &bar.0 {
        b.finish_and_clear();
    }
    let result = finish(&args.search, &shape, &opts, &outcome, &args.volume, "design")?;
    if let Some(puzzle) = outcome.puzzle.as_ref().filter(|_| from_mesh) {
        stage(3, "exporting voxel and smooth pieces for printing");
        let smooth = args.search.out.join("voxelize/optimized.obj");
        let print = args.search.out.join("print");
        in_pool(args.search.jobs, || {
            super::export::export_into(puzzle, Some(&smooth), 0.02, crate::args::MeshFormat::ThreeMf, None, &print)
        })??;
    }
    Ok(result)
}

pub fn run_modify(args: ModifyArgs) -> anyhow::Result<Outcome> {
    let start = read_puzzle(&args.puzzle)?;
    let opts = options(&args.search, start.num_pieces())?;
    let bar = Bar::new(args.search.quiet, opts.target_level);
    let outcome = in_pool(args.search.jobs, || modify(&start, &opts, &bar))??;
    if let Some(b) = &bar.0 {
        b.finish_and_clear();
    }
    finish(&args.search, &start, &opts, &outcome, &args.puzzle, "modify")
}

/// Verifies the best puzzle from its written text, writes every output, and says how it went.
fn finish(
    search: &SearchArgs,
    shape: &Puzzle,
    opts: &DesignOptions,
    outcome: &DesignOutcome,
    input: &Path,
    command: &str,
) -> anyhow::Result<Outcome> {
    let dir = &search.out;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let history: Vec<_> = outcome.history.iter().map(|(s, l)| json!({ "seconds": s, "level": l })).collect();
    let mut report = json!({
        "command": command,
        "input": input.display().to_string(),
        "pieces": opts.pieces,
        "target_level": opts.target_level,
        "seed": opts.seed,
        "time_limit_seconds": search.time_limit,
        "trials": outcome.trials,
        "evaluations": outcome.evaluations,
        "seconds": outcome.seconds,
        "history": history,
    });
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        write_atomic(&path, text.as_bytes()).with_context(|| format!("writing {}", path.display()))
    };
    let Some(puzzle) = &outcome.puzzle else {
        report["reached"] = json!(false);
        report["level"] = json!(null);
        report["message"] = json!("no valid puzzle was found within the time limit");
        write("report.json", &serde_json::to_string_pretty(&report)?)?;
        eprintln!(
            "interlock: no valid puzzle was found within {} s; see {}",
            search.time_limit,
            dir.join("report.json").display()
        );
        return Ok(Outcome::TaskFailed);
    };
    let text = puzzle_to_string(puzzle);
    write("puzzle.puz", &text)?;
    let written = read_puzzle(&dir.join("puzzle.puz")).context("re-reading the designed puzzle")?;
    let verified = verify_design(shape, &written, opts.pieces, 1)
        .map_err(|e| anyhow::anyhow!("the designed puzzle failed verification: {e}"))?;
    let analysis = &verified.analysis;
    let reached = verified.level >= opts.target_level;
    let k = analysis.kernel.stats();
    report["reached"] = json!(reached);
    report["level"] = json!(verified.level);
    report["piece_sizes"] = json!(written.piece_sizes());
    // Whether the pieces go together only one way (BurrTools' assembler question).
    report["unique"] = json!(interlock_design::has_unique_assembly(&written));
    report["kernel_graph"] = json!({ "nodes": k.nodes, "edges": k.edges, "targets": k.targets });
    report["complete_graph"] = json!(analysis.complete_stats().map(|c| json!({ "nodes": c.nodes, "edges": c.edges })));
    if !reached {
        report["message"] =
            json!(format!("time limit reached; best level {} of {}", verified.level, opts.target_level));
    }
    write("kernel_graph.dot", &kernel_graph_dot(analysis))?;
    write("complete_graph.dot", &complete_graph_dot(analysis))?;
    if let Some(d) = &analysis.disassembly {
        write("animation.motion.xml", &motion_xml(&written, &d.plan))?;
    }
    write("report.json", &serde_json::to_string_pretty(&report)?)?;
    println!(
        "{}: level {} (target {}), {} pieces {:?}, kernel {}/{}/{}, {:.2} s, {} trials, {} evaluations -> {}",
        if reached { "reached" } else { "time limit" },
        verified.level,
        opts.target_level,
        opts.pieces,
        written.piece_sizes(),
        k.nodes,
        k.edges,
        k.targets,
        outcome.seconds,
        outcome.trials,
        outcome.evaluations,
        dir.display()
    );
    Ok(if reached { Outcome::Success } else { Outcome::TaskFailed })
}
