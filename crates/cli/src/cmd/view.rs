//! `interlock view`: the local web page.

use std::io::Write;

use interlock_viewer::{PuzzleView, ViewOptions, serve};

use crate::Outcome;
use crate::args::ViewArgs;

pub fn run(args: ViewArgs) -> anyhow::Result<Outcome> {
    let rotations = args.turns.rotations.then(|| args.turns.options(args.max_configs as u64, None));
    if let Some(r) = &rotations {
        r.check()?;
    }
    let options = ViewOptions { max_configs: args.max_configs, rotations, ..ViewOptions::default() };
    let view = if interlock_xmpuzzle::is_xmpuzzle(&args.path) {
        let puzzle = interlock_xmpuzzle::load_puzzle(&args.path, args.problem)?;
        PuzzleView::for_file(&args.path, &puzzle, options)?
    } else {
        PuzzleView::load(&args.path, options)?
    };
    serve(view, args.port, |addr| {
        let url = format!("http://{addr}/");
        println!("interlock: viewing {} at {url} (Ctrl-C to stop)", args.path.display());
        // Scripts read the URL from the first line, so it must not wait in a buffer.
        let _ = std::io::stdout().flush();
        if !args.no_open && open::that_detached(&url).is_err() {
            say!("interlock: could not open a browser; open {url} yourself");
        }
    })?;
    Ok(Outcome::Success)
}
