//! `interlock design` and `interlock modify`: the flags become an `interlock_design::Job`, which
//! runs the search, verifies the result from its text and reports; here a progress bar, and
//! the puzzle, its graphs, motion and report written into --out as one set.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use interlock_boolean::PrintCheck;
use interlock_design::{
    DesignReport, Designed, Emptied, HUNT, HiddenHole, Job, JobError, Progress, ProgressReport, Request, VerifiedPuzzle,
};
use interlock_formats::{complete_graph_dot, kernel_graph_dot, motion_xml};
use interlock_model::{Puzzle, read_puzzle, read_volume};
use interlock_output::{OutputSet, report_json};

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
    job: &'a Job,
    /// The first write error, reported when the hunt ends.
    error: Mutex<Option<anyhow::Error>>,
}

impl<'a> Bar<'a> {
    /// The bar of `job`; in a hunt, `writer` writes every new best.
    pub(super) fn new(quiet: bool, job: &'a Job, writer: Option<&'a Writer<'a>>) -> Bar<'a> {
        let target = job.request().options.target_level;
        let hunt = writer.filter(|_| target == HUNT).map(|writer| Hunt { writer, job, error: Mutex::new(None) });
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

    /// Clears the bar, and ends the command with a hunt's write error (a full disk, say).
    pub(super) fn finish(&self) -> anyhow::Result<()> {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
        match self.hunt.as_ref().and_then(|h| h.error.lock().unwrap_or_else(|e| e.into_inner()).take()) {
            Some(e) => Err(e.context("writing the best puzzle of the hunt")),
            None => Ok(()),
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
            && let Err(e) = hunt.writer.write_best(hunt.job, best, level)
        {
            *error = Some(e);
        }
    }
}

/// The library's request for `input` (shown as given) and the search flags: the flags are
/// translated, nothing is decided here.
pub(super) fn request_from(mut request: Request, search: &SearchArgs, started: Instant) -> Request {
    request.options.target_level = search.level;
    request.options.graph = search.graph.unwrap_or_default();
    request.options.graph_nodes = search.graph_nodes;
    request.options.rotation_safe =
        search.rotation_safe.then_some(interlock_design::RotationSafety { gap: search.tolerance, bevel: search.bevel });
    request = request.with(search.seed, search.unique, Some(ctrl_c_flag()));
    request.time_limit = search.time_limit;
    request.started = started;
    request.threads = search.jobs;
    request
}

/// The job of `request`; a shape with no voxel to empty is named with its path.
pub(super) fn job(request: Request, input: &Path) -> anyhow::Result<Job> {
    Job::new(request).map_err(|e| match e {
        JobError::NoEnclosedVoxel => anyhow::anyhow!("{}: {e}; try a finer grid", input.display()),
        e => job_error(e),
    })
}

/// A job's error, the designer's own unwrapped so that [`crate::hint`] finds the flag to change.
pub(super) fn job_error(e: JobError) -> anyhow::Error {
    match e {
        JobError::Design(d) => d.into(),
        e => e.into(),
    }
}

/// The shape in the volume at `path`, warning of numbers after its last label.
pub(super) fn read_shape(path: &Path) -> anyhow::Result<Puzzle> {
    let (shape, trailing) = read_volume(path)?;
    if trailing > 0 {
        say!(
            "interlock: {}: warning: ignoring {trailing} number(s) after the last label, as the authors' reader does",
            path.display()
        );
    }
    Ok(shape)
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
    // --time-limit bounds the voxelisation of a mesh and the search together.
    let started = Instant::now();
    let deadline = started + Duration::from_secs_f64(args.search.time_limit);
    // The output folder is checked before any work, so a bad --out costs nothing.
    let writer = Writer::new(&args.search)?;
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
        read_shape(&args.volume)?
    };
    let mut request = Request::design(&args.volume.display().to_string(), shape, args.pieces, HUNT);
    // Shapes from meshes get a hidden hole whenever one fits, as all of the paper's smooth models
    // have: a bulky voxelised body often has no concavity a key can start from.
    request.hidden_hole = match (args.e1, from_mesh) {
        (true, _) => HiddenHole::Always,
        (false, true) => HiddenHole::WhenItFits,
        (false, false) => HiddenHole::IfNoRoom,
    };
    let job = job(request_from(request, &args.search, started), &args.volume)?;
    if let Some(cell) = job.emptied_first() {
        say!("interlock: emptied the enclosed voxel {cell:?} so a key piece can slide (an \"E1\" shape)");
    }
    stage(2, "designing the pieces");
    let bar = Bar::new(args.search.quiet, &job, Some(&writer));
    let designed = job.run(&bar);
    bar.finish()?;
    let designed = designed.map_err(job_error)?;
    if let Some(Emptied::NoRoomForKey(cell)) = designed.emptied {
        say!(
            "interlock: the shape has no hole or concavity for a key piece, so the enclosed voxel {cell:?} was emptied (an \"E1\" shape, as in the paper)"
        );
    }
    let result = writer.finish(&job, &designed)?;
    if let Some(puzzle) = designed.puzzle.as_ref().filter(|_| from_mesh) {
        stage(3, "exporting voxel and smooth pieces for printing");
        let smooth = writer.dir().join("voxelize/optimized.obj");
        let smooth_shown = args.search.out.join("voxelize/optimized.obj").display().to_string();
        let print = writer.dir().join("print");
        let (exported, check) = in_pool(args.search.jobs, || {
            super::export::export_into(
                &puzzle.puzzle,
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
    let started = Instant::now();
    let start = read_puzzle(&args.puzzle)?;
    let writer = Writer::new(&args.search)?;
    let request = Request::modify(&args.puzzle.display().to_string(), start, HUNT);
    let job = job(request_from(request, &args.search, started), &args.puzzle)?;
    let bar = Bar::new(args.search.quiet, &job, Some(&writer));
    let designed = job.run(&bar);
    bar.finish()?;
    let result = writer.finish(&job, &designed.map_err(job_error)?)?;
    writer.commit()?;
    Ok(result)
}

/// Writes the outputs of one design or modify run into `--out`, as one set: nothing there
/// changes until [`Writer::commit`] (or a hunt's every new best) replaces the folder whole.
pub(super) struct Writer<'a> {
    set: Mutex<OutputSet>,
    /// The report last written, so later records amend it without reading it back.
    report: Mutex<Option<ReportFile>>,
    search: &'a SearchArgs,
    /// A --cluster run's record (process 0), added to report.json.
    cluster: Mutex<Option<interlock_cluster::HuntRecord>>,
}

impl<'a> Writer<'a> {
    /// Checks that the output folder can be replaced before any search time is spent.
    pub(super) fn new(search: &'a SearchArgs) -> anyhow::Result<Self> {
        // `design` and `modify` write the same set, so either may replace the other's folder.
        let set = OutputSet::begin(&search.out, "design")?;
        Ok(Writer { set: Mutex::new(set), report: Mutex::new(None), search, cluster: Mutex::new(None) })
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

    fn write(&self, name: &str, text: &str) -> anyhow::Result<()> {
        Ok(self.set.lock().unwrap_or_else(|e| e.into_inner()).write(name, text.as_bytes())?)
    }

    /// Writes the verified puzzle's text, its graphs and its motion.
    fn write_puzzle(&self, checked: &VerifiedPuzzle) -> anyhow::Result<()> {
        self.write("puzzle.puz", &checked.text)?;
        let analysis = &checked.verified.analysis;
        self.write("kernel_graph.dot", &kernel_graph_dot(analysis))?;
        self.write("complete_graph.dot", &complete_graph_dot(analysis))?;
        if let Some(d) = &analysis.disassembly {
            self.write("animation.motion.xml", &motion_xml(&checked.puzzle, &d.plan))?;
        }
        Ok(())
    }

    /// A hunt's new best: written whole (puzzle first, then graphs and a report marked as in
    /// progress), so a kill at any moment leaves a valid puzzle.
    fn write_best(&self, job: &Job, puzzle: &Puzzle, level: usize) -> anyhow::Result<()> {
        let (checked, report) = job.check_best(puzzle, job.request().started.elapsed().as_secs_f64())?;
        let written = checked.verified.level;
        anyhow::ensure!(written == level, "the hunt's best has level {written} on file, not {level}");
        self.write_puzzle(&checked)?;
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

    /// Writes every output of the run `designed` of `job`, and says how it went.
    pub(super) fn finish(&self, job: &Job, designed: &Designed) -> anyhow::Result<Outcome> {
        let report = &designed.report;
        self.write_report(&self.report_file(report.clone()))?;
        let (Some(checked), Some(written)) = (&designed.puzzle, &report.puzzle) else {
            say!(
                "interlock: no valid puzzle was found within {} s; see {}",
                self.search.time_limit,
                self.search.out.join("report.json").display()
            );
            return Ok(Outcome::TaskFailed);
        };
        self.write_puzzle(checked)?;
        let (level, target, reached) = (checked.verified.level, report.target_level, designed.reached());
        let outcome = &designed.outcome;
        let sizes: Vec<String> = written.piece_sizes.iter().map(|s| s.to_string()).collect();
        let kernel =
            written.kernel_graph.map_or("not built".to_string(), |k| format!("{}/{}/{}", k.nodes, k.edges, k.targets));
        println!(
            "{}: level {level} (target {target}), {} pieces [{}], kernel {kernel}, {:.2} s, {} trials, {} evaluations -> {}",
            if job.request().options.target_level == HUNT {
                "hunt ended"
            } else if reached {
                "reached"
            } else {
                "time limit"
            },
            report.pieces,
            sizes.join(","),
            outcome.seconds,
            outcome.trials,
            outcome.evaluations,
            self.search.out.display()
        );
        if let Some(r) = &written.rotations {
            let turns =
                r.level_with_rotations.map_or("unknown (the search did not end)".to_string(), |l| l.to_string());
            say!(
                "interlock: with turns (gap {}, bevel {}): level {turns}{}",
                r.gap,
                r.bevel,
                if r.safe { ": rotation-safe" } else { ": turns shorten it" }
            );
        }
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
#[derive(Clone, Debug, serde::Serialize, schemars::JsonSchema)]
pub(crate) struct ReportFile {
    #[serde(flatten)]
    report: DesignReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    mechanical_check: Option<PrintCheck>,
    /// A --cluster run: processes, workers, lines, rounds and each process's share.
    #[serde(skip_serializing_if = "Option::is_none")]
    cluster: Option<interlock_cluster::HuntRecord>,
}
