//! `interlock design` and `interlock modify`: run the designer with a progress bar, verify the
//! result from the written file, and write the puzzle, its graphs, motion and a report.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use interlock_boolean::PrintCheck;
use interlock_design::{
    DesignOptions, DesignOutcome, DesignReport, HUNT, Progress, ProgressReport, PuzzleRecord, SearchRecord, design,
    modify, verify_design,
};
use interlock_formats::{OutputSet, complete_graph_dot, kernel_graph_dot, motion_xml, report_json};
use interlock_model::{Puzzle, puzzle_to_string, read_puzzle, read_volume};

use crate::Outcome;
use crate::args::{DesignArgs, ModifyArgs, SearchArgs};

/// The progress bar on stderr, and in a hunt the writer of every new best puzzle.
pub(super) struct Bar<'a> {
    bar: Option<ProgressBar>,
    /// In a hunt: writes each new best into the output folder.
    hunt: Option<Hunt<'a>>,
}

/// A hunt's outputs: the best puzzle so far is written whole whenever it improves.
struct Hunt<'a> {
    writer: &'a Writer<'a>,
    /// The first write error, reported when the hunt ends.
    error: Mutex<Option<anyhow::Error>>,
}

impl<'a> Bar<'a> {
    pub(super) fn new(quiet: bool, target: usize, hunt: Option<&'a Writer<'a>>) -> Bar<'a> {
        let hunt = hunt.map(|writer| Hunt { writer, error: Mutex::new(None) });
        if quiet || !std::io::stderr().is_terminal() {
            return Bar { bar: None, hunt };
        }
        let (bar, template) = if target == HUNT {
            (ProgressBar::new_spinner(), "{elapsed_precise} {spinner} hunting: best level {pos}  {msg}")
        } else {
            (ProgressBar::new(target as u64), "{elapsed_precise} [{bar:30}] level {pos}/{len}  {msg}")
        };
        bar.set_style(ProgressStyle::with_template(template).expect("invariant: valid template").progress_chars("=> "));
        bar.enable_steady_tick(Duration::from_millis(250));
        Bar { bar: Some(bar), hunt }
    }

    pub(super) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Progress for Bar<'_> {
    fn report(&self, r: &ProgressReport) {
        if let Some(bar) = &self.bar {
            bar.set_position(r.best_level as u64);
            let rate = r.evaluations as f64 / r.seconds.max(1e-9);
            let found = r.best_found_at.map_or(String::new(), |s| format!("found at {s:.1} s  "));
            bar.set_message(format!("{found}trials {}  evaluations {} ({rate:.0}/s)", r.trials, r.evaluations));
        }
    }

    fn improved(&self, best: &Puzzle, level: usize) {
        let Some(hunt) = &self.hunt else { return };
        let mut error = hunt.error.lock().unwrap_or_else(|e| e.into_inner());
        if error.is_none()
            && let Err(e) = hunt.writer.write_best(best, level)
        {
            *error = Some(e);
        }
    }
}

pub(super) fn options(search: &SearchArgs, pieces: usize) -> anyhow::Result<DesignOptions> {
    let mut o = DesignOptions::new(pieces, search.level);
    o.seed = search.seed;
    o.unique = search.unique;
    o.time_limit = Some(Duration::from_secs_f64(search.time_limit));
    o.cancel = Some(ctrl_c_flag());
    Ok(o)
}

/// A flag that the first Ctrl-C sets, so the search ends like at its time limit and the best
/// puzzle is still written; a second Ctrl-C ends the program at once.
fn ctrl_c_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let set = flag.clone();
    let installed = ctrlc::set_handler(move || {
        if set.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        say!("\ninterlock: interrupted; finishing with the best puzzle so far (Ctrl-C again to quit at once)");
    });
    if let Err(e) = installed {
        say!("interlock: warning: Ctrl-C will end the program without writing the best puzzle ({e})");
    }
    flag
}

fn in_pool<T: Send>(jobs: Option<usize>, f: impl FnOnce() -> T + Send) -> anyhow::Result<T> {
    match jobs {
        Some(n) => {
            Ok(rayon::ThreadPoolBuilder::new().num_threads(n).build().context("starting worker threads")?.install(f))
        }
        None => Ok(f()),
    }
}

pub fn run_design(args: DesignArgs) -> anyhow::Result<Outcome> {
    if args.search.cluster.hostfile.is_some() {
        return super::cluster_search::design(&args);
    }
    let from_mesh = interlock_mesh::mesh_format(&args.volume).is_some();
    let opts = options(&args.search, args.pieces)?;
    // --time-limit bounds the voxelisation of a mesh and the search together.
    let deadline = Instant::now() + Duration::from_secs_f64(args.search.time_limit);
    // The output folder is checked before any work, so a bad --out costs nothing.
    let writer = Writer::new(&args.search, &opts, &args.volume, "design")?;
    let stage = |n: usize, what: &str| {
        if from_mesh && !args.search.quiet {
            say!("interlock: [{n}/3] {what}");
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
        let dir = writer.dir().join("voxelize");
        let shown = args.search.out.join("voxelize");
        in_pool(args.search.jobs, || {
            super::voxelize::voxelize_into(&args.volume, size, false, args.search.seed, Some(deadline), &dir, &shown)
        })??
    } else {
        let (shape, trailing) = read_volume(&args.volume)?;
        if trailing > 0 {
            say!(
                "interlock: {}: warning: ignoring {trailing} number(s) after the last label, as the authors' reader does",
                args.volume.display()
            );
        }
        shape
    };
    // Shapes from meshes get a hidden hole whenever one fits, as all of the paper's smooth models
    // have: a bulky voxelised body often has no concavity a key can start from. (`design` itself
    // empties one only when there is no room for a key at all.)
    let mut emptied = None;
    let shape = if args.e1 || from_mesh {
        match interlock_design::with_hidden_hole(&shape) {
            Some((holed, cell)) => {
                say!("interlock: emptied the enclosed voxel {cell:?} so a key piece can slide (an \"E1\" shape)");
                emptied = Some(cell);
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
    let bar = Bar::new(args.search.quiet, opts.target_level, writer.hunting().then_some(&writer));
    let search = DesignOptions { time_limit: Some(deadline.saturating_duration_since(Instant::now())), ..opts.clone() };
    let outcome = in_pool(args.search.jobs, || design(&shape, &search, &bar))??;
    bar.finish();
    hunt_error(&bar)?;
    let shape = match outcome.emptied {
        Some(cell) => {
            say!(
                "interlock: the shape has no hole or concavity for a key piece, so the enclosed voxel {cell:?} was emptied (an \"E1\" shape, as in the paper)"
            );
            emptied = Some(cell);
            interlock_design::without_voxel(&shape, cell)
        }
        None => shape,
    };
    let result = writer.finish(&shape, &outcome, emptied)?;
    if let Some(puzzle) = outcome.puzzle.as_ref().filter(|_| from_mesh) {
        stage(3, "exporting voxel and smooth pieces for printing");
        let smooth = writer.dir().join("voxelize/optimized.obj");
        let smooth_shown = args.search.out.join("voxelize/optimized.obj").display().to_string();
        let print = writer.dir().join("print");
        let (exported, check) = in_pool(args.search.jobs, || {
            super::export::export_into(
                puzzle,
                Some((&smooth, &smooth_shown)),
                &interlock_print::PrintOptions::default(),
                &print,
            )
        })??;
        if let Some(check) = check {
            writer.record_check(check)?;
        }
        if exported != Outcome::Success {
            writer.commit()?;
            say!(
                "interlock: the puzzle is designed, but its printed pieces fail the checks above (see {}); try another --dims or --seed",
                args.search.out.join("print/check.json").display()
            );
            return Ok(Outcome::TaskFailed);
        }
    }
    writer.commit()?;
    Ok(result)
}

pub fn run_modify(args: ModifyArgs) -> anyhow::Result<Outcome> {
    if args.search.cluster.hostfile.is_some() {
        return super::cluster_search::modify(&args);
    }
    let start = read_puzzle(&args.puzzle)?;
    let opts = options(&args.search, start.num_pieces())?;
    let writer = Writer::new(&args.search, &opts, &args.puzzle, "modify")?;
    let bar = Bar::new(args.search.quiet, opts.target_level, writer.hunting().then_some(&writer));
    let outcome = in_pool(args.search.jobs, || modify(&start, &opts, &bar))??;
    bar.finish();
    hunt_error(&bar)?;
    let result = writer.finish(&start, &outcome, None)?;
    writer.commit()?;
    Ok(result)
}

/// Time the report's uniqueness check may take past the run's time limit.
const UNIQUENESS_GRACE: Duration = Duration::from_secs(2);

/// Writes the outputs of one design or modify run into `--out`, as one set: nothing there
/// changes until [`Writer::commit`] (or a hunt's every new best) replaces the folder whole.
pub(super) struct Writer<'a> {
    set: Mutex<OutputSet>,
    /// The report last written, so later records amend it without reading it back.
    report: Mutex<Option<ReportFile>>,
    search: &'a SearchArgs,
    opts: &'a DesignOptions,
    input: &'a Path,
    command: &'static str,
    start: std::time::Instant,
    /// A --cluster run's record (process 0), added to report.json.
    cluster: Mutex<Option<interlock_cluster::HuntRecord>>,
}

impl<'a> Writer<'a> {
    /// Checks that the output folder can be replaced before any search time is spent.
    pub(super) fn new(
        search: &'a SearchArgs,
        opts: &'a DesignOptions,
        input: &'a Path,
        command: &'static str,
    ) -> anyhow::Result<Self> {
        // `design` and `modify` write the same set, so either may replace the other's folder.
        let set = OutputSet::begin(&search.out, "design")?;
        Ok(Writer {
            set: Mutex::new(set),
            report: Mutex::new(None),
            search,
            opts,
            input,
            command,
            start: std::time::Instant::now(),
            cluster: Mutex::new(None),
        })
    }

    /// The folder the files go to until the set is published.
    fn dir(&self) -> std::path::PathBuf {
        self.set.lock().unwrap_or_else(|e| e.into_inner()).dir().to_path_buf()
    }

    /// Replaces `--out` with everything written.
    pub(super) fn commit(self) -> anyhow::Result<()> {
        self.set.into_inner().unwrap_or_else(|e| e.into_inner()).commit()?;
        Ok(())
    }

    /// Records how a --cluster run went, for the report.
    pub(super) fn set_cluster(&self, record: interlock_cluster::HuntRecord) {
        *self.cluster.lock().unwrap_or_else(|e| e.into_inner()) = Some(record);
    }

    /// report.json's contents for `report`, before any mechanical check.
    fn report_file(&self, report: DesignReport) -> ReportFile {
        let cluster = self.cluster.lock().unwrap_or_else(|e| e.into_inner()).clone();
        ReportFile { report, mechanical_check: None, cluster }
    }

    fn hunting(&self) -> bool {
        self.opts.target_level == HUNT
    }

    fn write(&self, name: &str, text: &str) -> anyhow::Result<()> {
        Ok(self.set.lock().unwrap_or_else(|e| e.into_inner()).write(name, text.as_bytes())?)
    }

    fn report(&self) -> DesignReport {
        DesignReport::new(self.command, &self.input.display().to_string(), self.opts, self.search.time_limit)
    }

    /// Writes `puzzle.puz`, re-reads it and verifies it against `shape`, then writes its graphs
    /// and motion and records the puzzle in `report` (found at `found_at` seconds); returns its
    /// level.
    fn write_puzzle(
        &self,
        shape: &Puzzle,
        puzzle: &Puzzle,
        found_at: Option<f64>,
        report: &mut DesignReport,
    ) -> anyhow::Result<usize> {
        self.write("puzzle.puz", &puzzle_to_string(puzzle))?;
        let written = read_puzzle(&self.dir().join("puzzle.puz")).context("re-reading the designed puzzle")?;
        let verified = verify_design(shape, &written, self.opts.pieces, 1)
            .map_err(|e| anyhow::anyhow!("the designed puzzle failed verification: {e}"))?;
        let analysis = &verified.analysis;
        // Whether the pieces go together only one way (BurrTools' assembler question).
        // Decided within the run's time limit (at least a few seconds more): null when unknown.
        let limit = Duration::from_secs_f64(self.search.time_limit);
        let deadline = (self.start + limit).max(std::time::Instant::now() + UNIQUENESS_GRACE);
        let unique = interlock_design::assembly_is_unique(&written, Some(deadline));
        report.level = Some(verified.level);
        report.puzzle = Some(PuzzleRecord::of(&written, analysis, unique, found_at));
        self.write("kernel_graph.dot", &kernel_graph_dot(analysis))?;
        self.write("complete_graph.dot", &complete_graph_dot(analysis))?;
        if let Some(d) = &analysis.disassembly {
            self.write("animation.motion.xml", &motion_xml(&written, &d.plan))?;
        }
        Ok(verified.level)
    }

    /// A hunt's new best: written whole (puzzle first, then graphs and a report marked as in
    /// progress), so a kill at any moment leaves a valid puzzle. It is checked against its own
    /// filled cells here; the final write checks it against the shape.
    fn write_best(&self, puzzle: &Puzzle, level: usize) -> anyhow::Result<()> {
        let shape = puzzle.shape();
        let mut report = self.report();
        report.in_progress = Some(true);
        let found_at = Some(self.start.elapsed().as_secs_f64());
        let written = self.write_puzzle(&shape, puzzle, found_at, &mut report)?;
        anyhow::ensure!(written == level, "the hunt's best has level {written} on file, not {level}");
        self.write_report(&self.report_file(report))?;
        Ok(self.set.lock().unwrap_or_else(|e| e.into_inner()).publish()?)
    }

    /// Writes `report` as report.json and keeps it for [`Writer::record_check`].
    fn write_report(&self, report: &ReportFile) -> anyhow::Result<()> {
        self.write("report.json", &report_json(report))?;
        *self.report.lock().unwrap_or_else(|e| e.into_inner()) = Some(report.clone());
        Ok(())
    }

    /// Adds the mechanical check of the printed pieces to the written report.json.
    fn record_check(&self, check: PrintCheck) -> anyhow::Result<()> {
        let report = self.report.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let mut report = report.context("invariant: the report is written before the pieces are exported")?;
        report.mechanical_check = Some(check);
        self.write_report(&report)
    }

    /// Verifies the best puzzle from its written text, writes every output, and says how it went.
    pub(super) fn finish(
        &self,
        shape: &Puzzle,
        outcome: &DesignOutcome,
        emptied: Option<interlock_model::Cell>,
    ) -> anyhow::Result<Outcome> {
        let mut report = self.report();
        let target = report.target_level;
        let Some(puzzle) = &outcome.puzzle else {
            report.search = Some(SearchRecord::of(outcome, None, target, emptied));
            self.write_report(&self.report_file(report))?;
            say!(
                "interlock: no valid puzzle was found within {} s; see {}",
                self.search.time_limit,
                self.search.out.join("report.json").display()
            );
            return Ok(Outcome::TaskFailed);
        };
        let found_at = outcome.history.last().map(|h| h.0);
        let level = self.write_puzzle(shape, puzzle, found_at, &mut report)?;
        let search = SearchRecord::of(outcome, Some(level), target, emptied);
        let reached = search.reached;
        report.search = Some(search);
        let written = report.puzzle.clone().context("invariant: write_puzzle records the puzzle")?;
        self.write_report(&self.report_file(report))?;
        let sizes: Vec<String> = written.piece_sizes.iter().map(|s| s.to_string()).collect();
        let kernel =
            written.kernel_graph.map_or("not built".to_string(), |k| format!("{}/{}/{}", k.nodes, k.edges, k.targets));
        println!(
            "{}: level {level} (target {target}), {} pieces [{}], kernel {kernel}, {:.2} s, {} trials, {} evaluations -> {}",
            if self.hunting() {
                "hunt ended"
            } else if reached {
                "reached"
            } else {
                "time limit"
            },
            self.opts.pieces,
            sizes.join(","),
            outcome.seconds,
            outcome.trials,
            outcome.evaluations,
            self.search.out.display()
        );
        if !reached {
            say!(
                "interlock: level {level} is below the target {target}: give it more --time-limit, try another --seed, or lower --level"
            );
        }
        Ok(if reached { Outcome::Success } else { Outcome::TaskFailed })
    }
}

/// report.json: the design report, and the mechanical check of the printed pieces once they
/// are exported (a design from a mesh).
#[derive(Clone, Debug, serde::Serialize)]
struct ReportFile {
    #[serde(flatten)]
    report: DesignReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    mechanical_check: Option<PrintCheck>,
    /// A --cluster run: processes, workers, lines, rounds and each process's share.
    #[serde(skip_serializing_if = "Option::is_none")]
    cluster: Option<interlock_cluster::HuntRecord>,
}

/// A hunt's write error (a full disk, say) ends the command with it.
pub(super) fn hunt_error(bar: &Bar) -> anyhow::Result<()> {
    match bar.hunt.as_ref().and_then(|h| h.error.lock().unwrap_or_else(|e| e.into_inner()).take()) {
        Some(e) => Err(e.context("writing the best puzzle of the hunt")),
        None => Ok(()),
    }
}
