//! `interlock design --cluster` and `interlock modify --cluster`: one search whose lines run on
//! every process of a hostfile (`interlock_cluster::hunt`); process 0 shows the progress, writes
//! every new best into --out as it is agreed, and the outputs and report at the end.

use std::time::Instant;

use anyhow::{Context, bail};
use interlock_cluster::{design_on_cluster, settings_hash};
use interlock_design::{HUNT, HiddenHole, Job, Request, SearchRecord, TargetLevel};
use interlock_model::{puzzle_to_string, read_puzzle};

use super::cluster::cluster_spec;
use super::design::{Bar, Writer, job, job_error, read_shape, request_from};
use crate::Outcome;
use crate::args::{DesignArgs, ModifyArgs, SearchArgs};

pub fn design(args: &DesignArgs) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    let shown = args.volume.display();
    if interlock_mesh::mesh_format(&args.volume).is_some() {
        bail!(
            "{shown}: with --cluster, design a volume: voxelise the mesh first (interlock voxelize {shown} --dims WxHxD --out DIR), then design DIR/volume.vol"
        );
    }
    let mut request = Request::design(&shown.to_string(), read_shape(&args.volume)?, args.pieces, HUNT);
    request.hidden_hole = if args.e1 { HiddenHole::Always } else { HiddenHole::IfNoRoom };
    search(&args.search, job(request_from(request, &args.search, started), &args.volume)?)
}

pub fn modify(args: &ModifyArgs) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    let request = Request::modify(&args.puzzle.display().to_string(), read_puzzle(&args.puzzle)?, HUNT);
    search(&args.search, job(request_from(request, &args.search, started), &args.puzzle)?)
}

/// Runs the lines of `job` on the cluster of `search`'s flags, as the module says. Every process
/// must be started on the same shape (or puzzle) and settings.
fn search(search: &SearchArgs, job: Job) -> anyhow::Result<Outcome> {
    let spec = cluster_spec(&search.cluster)?;
    // The timely workers run their lines' candidates on rayon's global pool: --jobs sizes it,
    // as it sizes the pool of a run on one machine.
    if let Some(jobs) = search.jobs {
        rayon::ThreadPoolBuilder::new().num_threads(jobs).build_global().context("starting worker threads")?;
    }
    let cx = job.line_context()?;
    // What the processes must share: the shape or starting puzzle as read (a hash of its text,
    // the emptied voxel included) and the settings.
    let text = puzzle_to_string(cx.shape());
    let (request, opts) = (job.request(), &job.request().options);
    let graph = [opts.graph as u64, opts.graph_nodes.map_or(u64::MAX, |n| n as u64)];
    let turns = opts.rotation_safe.map_or([u64::MAX; 2], |r| [r.gap.to_bits(), r.bevel.to_bits()]);
    let numbers = [opts.pieces as u64, opts.target_level as u64, opts.seed, search.lines, u64::from(opts.unique)];
    let numbers = numbers.iter().chain(&graph).chain(&turns);
    let numbers: Vec<u8> = numbers.chain(&[request.time_limit.to_bits()]).flat_map(|n| n.to_le_bytes()).collect();
    let settings = settings_hash(&[request.command.name().as_bytes(), text.as_bytes(), &numbers]);
    // Only process 0 writes, and it checks --out before any work, like a run on one machine.
    let writer = if spec.process == 0 { Some(Writer::new(search)?) } else { None };
    let bar = Bar::new(search.quiet || spec.process != 0, &job, writer.as_ref());
    let hunt = design_on_cluster(&spec, cx, search.lines, settings, &bar);
    bar.finish()?;
    let hunt = hunt?;
    let mine = &hunt.record.per_process[spec.process];
    say!(
        "interlock: process {}: {} line(s) {:?}, {} trials, {} evaluations over {} rounds; {} process(es) x {} worker(s) found level {}",
        spec.process,
        mine.lines.len(),
        mine.lines,
        mine.trials,
        mine.evaluations,
        hunt.record.rounds,
        hunt.record.processes,
        hunt.record.workers_per_process,
        hunt.outcome.level
    );
    let Some(writer) = writer else {
        // Process 0 verifies and writes the agreed puzzle; the others only say how it went.
        let target = TargetLevel::of(&job.request().options);
        let reached = SearchRecord::of(&hunt.outcome, Some(hunt.outcome.level), target, None).reached;
        let found = hunt.outcome.puzzle.is_some() && reached;
        return Ok(if found { Outcome::Success } else { Outcome::TaskFailed });
    };
    writer.set_cluster(hunt.record);
    let designed = job.finish(hunt.outcome).map_err(job_error)?;
    let result = writer.finish(&job, &designed)?;
    writer.commit()?;
    Ok(result)
}
