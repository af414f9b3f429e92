//! `interlock completions` and `interlock man`: generated from the clap definitions, so they
//! always match the flags (clap_complete, clap_mangen).

use anyhow::Context;
use clap::CommandFactory;
use interlock_output::write_atomic;

use crate::Outcome;
use crate::args::{Args, CompletionsArgs, ManArgs};

pub fn completions(args: &CompletionsArgs) -> anyhow::Result<Outcome> {
    use std::io::Write;
    let mut command = Args::command();
    // Into memory first: clap_complete panics when its writer fails (a closed pipe).
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut command, "interlock", &mut script);
    std::io::stdout().write_all(&script)?;
    Ok(Outcome::Success)
}

/// The roff text of one page.
fn page(command: clap::Command) -> anyhow::Result<Vec<u8>> {
    let mut out = Vec::new();
    clap_mangen::Man::new(command).render(&mut out).context("rendering the manual page")?;
    Ok(out)
}

pub fn man(args: &ManArgs) -> anyhow::Result<Outcome> {
    let command = Args::command();
    let Some(dir) = &args.out else {
        use std::io::Write;
        std::io::stdout().write_all(&page(command)?)?;
        return Ok(Outcome::Success);
    };
    std::fs::create_dir_all(dir).map_err(|e| interlock_output::OutputError::write(dir, e))?;
    let mut pages = vec![("interlock.1".to_string(), page(command.clone())?)];
    for sub in command.get_subcommands().filter(|s| s.get_name() != "help") {
        let name = format!("interlock-{}", sub.get_name());
        pages.push((format!("{name}.1"), page(sub.clone().name(name))?));
    }
    for (name, text) in &pages {
        write_atomic(&dir.join(name), text)?;
    }
    let list: String = pages.iter().map(|(name, _)| format!("{}\n", dir.join(name).display())).collect();
    std::io::Write::write_all(&mut std::io::stdout(), list.as_bytes())?;
    Ok(Outcome::Success)
}
