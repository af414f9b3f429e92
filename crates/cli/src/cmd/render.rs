//! `interlock render`: PNG pictures of a puzzle and its disassembly.

use anyhow::Context;
use interlock_formats::{OutputSet, write_atomic};
use interlock_model::read_puzzle;
use interlock_render::{Frame, GraphLayout, Scene, disassembly_gif, plan_frames, render_png};
use interlock_solver::{Solver, SolverOptions};
use rayon::prelude::*;

use crate::Outcome;
use crate::args::RenderArgs;

/// Most pixels over all frames of `disassembly.gif` (GIF encoding quantises every frame: about
/// a minute on this machine at this size); checked before anything is drawn.
const MAX_GIF_PIXELS: u64 = 100_000_000;

pub fn run(args: RenderArgs) -> anyhow::Result<Outcome> {
    let set = OutputSet::begin(&args.out, "render")?;
    let path = if args.path.is_dir() { args.path.join("puzzle.puz") } else { args.path.clone() };
    let puzzle = read_puzzle(&path)?;
    let analysis = Solver::new(&puzzle, SolverOptions::default())?.analyze()?;
    let [w, h] = args.size;
    let mut pictures: Vec<(String, Frame)> = vec![
        ("assembled.png".into(), Frame::fitted(&puzzle, Scene::assembled(&puzzle))),
        ("exploded.png".into(), Frame::fitted(&puzzle, Scene::exploded(&puzzle, 2.2))),
    ];
    if let Some(d) = &analysis.disassembly {
        for (i, f) in plan_frames(&puzzle, &d.plan).into_iter().enumerate() {
            pictures.push((format!("step_{:03}.png", i + 1), f));
        }
    }
    if args.gif {
        let frames_wanted = pictures.iter().filter(|(n, _)| n.starts_with("step_")).count() + 1;
        let pixels = frames_wanted as u64 * u64::from(w) * u64::from(h);
        if pixels > MAX_GIF_PIXELS {
            anyhow::bail!(
                "--gif at {w}x{h}: {frames_wanted} frames would be {} million pixels to encode (at most {}); give a smaller --size",
                pixels / 1_000_000,
                MAX_GIF_PIXELS / 1_000_000
            );
        }
    }
    let dir = set.dir();
    let encoded: Vec<(String, Option<Vec<u8>>)> =
        pictures.par_iter().map(|(name, f)| (name.clone(), render_png(&puzzle, f, w, h))).collect();
    for (name, png) in &encoded {
        let png = png.as_ref().with_context(|| format!("rendering {name}"))?;
        let out = dir.join(name);
        write_atomic(&out, png).with_context(|| format!("writing {}", out.display()))?;
    }
    let layout = GraphLayout::new(&analysis.kernel);
    let graph_svg = dir.join("kernel_graph.svg");
    write_atomic(&graph_svg, layout.svg(w, h).as_bytes())
        .with_context(|| format!("writing {}", graph_svg.display()))?;
    let graph_png = dir.join("kernel_graph.png");
    let png = layout.png(w, h).context("rendering the kernel graph")?;
    write_atomic(&graph_png, &png).with_context(|| format!("writing {}", graph_png.display()))?;
    if args.gif {
        let mut frames: Vec<Frame> =
            pictures.iter().filter(|(n, _)| n.starts_with("step_")).map(|(_, f)| f.clone()).collect();
        if let Some(first) = frames.first() {
            let start = Frame { scene: Scene::assembled(&puzzle), bounds: first.bounds };
            frames.insert(0, start);
        }
        let gif = disassembly_gif(&puzzle, &frames, w.min(u16::MAX as u32) as u16, h.min(u16::MAX as u32) as u16, 700)
            .context("encoding disassembly.gif")?;
        let out = dir.join("disassembly.gif");
        write_atomic(&out, &gif).with_context(|| format!("writing {}", out.display()))?;
    }
    set.commit()?;
    println!("{} pictures ({}x{}) -> {}", encoded.len(), w, h, args.out.display());
    Ok(Outcome::Success)
}
