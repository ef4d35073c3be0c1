//! `caster sensitivity [DIR]`: every scene re-run with one engine setting
//! changed at a time (the study in `docs/validation.md`).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use crate::CliError;

/// Arguments of `caster sensitivity`.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// The folder of scene files.
    #[arg(default_value = "scenes")]
    dir: PathBuf,
    /// Also write the Markdown table to this file.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = crate::args::thread_count)]
    threads: Option<usize>,
}

/// Run `caster sensitivity`.
pub fn run(args: &SensitivityArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let scenes = caster_harness::load_scenes(&args.dir).map_err(CliError::from_scene)?;
    let threads = crate::args::threads_or_all(args.threads);
    let rows = caster_sweep::sensitivity::study(
        &scenes,
        &caster_sweep::sensitivity::default_variations(),
        threads,
    );
    let md = caster_sweep::sensitivity::to_markdown(&rows);
    write!(out, "{md}")?;
    if let Some(path) = &args.markdown {
        crate::write_file(path, &md)?;
    }
    Ok(())
}
