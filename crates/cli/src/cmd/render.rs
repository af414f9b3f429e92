//! `interlock render`: PNG pictures of a puzzle and its disassembly.

use anyhow::Context;
use interlock_model::read_puzzle;
use interlock_output::OutputSet;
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
    let path = interlock_model::puzzle_in(&args.path)?;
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
    let steps: Vec<&Frame> = pictures.iter().filter(|(n, _)| n.starts_with("step_")).map(|(_, f)| f).collect();
    if args.gif {
        let frames_wanted = steps.len() + 1;
        let pixels = frames_wanted as u64 * u64::from(w) * u64::from(h);
        if pixels > MAX_GIF_PIXELS {
            anyhow::bail!(
                "--gif at {w}x{h}: {frames_wanted} frames would be {} million pixels to encode (at most {}); give a smaller --size",
                pixels / 1_000_000,
                MAX_GIF_PIXELS / 1_000_000
            );
        }
    }
    let encoded: Vec<(String, Option<Vec<u8>>)> =
        pictures.par_iter().map(|(name, f)| (name.clone(), render_png(&puzzle, f, w, h))).collect();
    for (name, png) in &encoded {
        let png = png.as_ref().with_context(|| format!("rendering {name}"))?;
        set.write(name, png)?;
    }
    let layout = GraphLayout::new(&analysis.kernel);
    set.write("kernel_graph.svg", layout.svg(w, h).as_bytes())?;
    set.write("kernel_graph.png", &layout.png(w, h).context("rendering the kernel graph")?)?;
    if args.gif {
        let mut frames: Vec<Frame> = steps.into_iter().cloned().collect();
        if let Some(first) = frames.first() {
            let start = Frame { scene: Scene::assembled(&puzzle), bounds: first.bounds };
            frames.insert(0, start);
        }
        let gif = disassembly_gif(&puzzle, &frames, w.min(u16::MAX as u32) as u16, h.min(u16::MAX as u32) as u16, 700)
            .context("encoding disassembly.gif")?;
        set.write("disassembly.gif", &gif)?;
    }
    if args.sheet {
        let title = path.file_stem().map_or_else(|| "puzzle".to_string(), |s| s.to_string_lossy().into_owned());
        let plan = analysis.disassembly.as_ref().map(|d| d.plan.clone()).unwrap_or_default();
        let text = interlock_render::SheetText { title, level: analysis.level };
        let pdf = interlock_render::instruction_sheet(&puzzle, &plan, &text).context("drawing sheet.pdf")?;
        set.write("sheet.pdf", &pdf)?;
    }
    set.commit()?;
    println!("{} pictures ({}x{}) -> {}", encoded.len(), w, h, args.out.display());
    Ok(Outcome::Success)
}
