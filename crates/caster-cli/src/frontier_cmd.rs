//! `caster frontier [DIR]`: the speed–accuracy frontier of
//! `docs/engines.md` (`caster_sweep::frontier`), printed as a table and
//! written as Markdown, CSV and an SVG figure.

use std::io::Write;
use std::path::PathBuf;

use caster_sweep::frontier::{
    FRONTIER_DT_S, figure, frontier, frontier_scenes, to_csv, to_markdown,
};
use clap::Args;

use crate::{CliError, create_dir, write_file};

/// The most timed repeats of each scene (the work is 120 points × repeats).
const MAX_REPEATS: usize = 1000;

/// Arguments of `caster frontier`.
#[derive(Debug, Args)]
pub struct FrontierArgs {
    /// The folder of scene files (it must hold the twelve scenes of Figs. 8–11).
    #[arg(default_value = "scenes")]
    dir: PathBuf,
    /// Where to write `frontier.md`, `frontier.csv` and `frontier.svg`.
    #[arg(long, value_name = "DIR", default_value = "target/frontier")]
    out: PathBuf,
    /// Also write the Markdown table to this file.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Also write the figure to this file.
    #[arg(long, value_name = "FILE")]
    figure: Option<PathBuf>,
    /// Timed runs of each scene from rest (1–1000).
    #[arg(long, default_value_t = 5)]
    repeats: usize,
}

/// Run `caster frontier`.
pub fn run(args: &FrontierArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(1..=MAX_REPEATS).contains(&args.repeats) {
        return Err(CliError::usage(format!(
            "--repeats {}: expected an integer in 1..={MAX_REPEATS}",
            args.repeats
        )));
    }
    let all = caster_registry::load_scenes(&args.dir).map_err(CliError::from_scene)?;
    let scenes = frontier_scenes(&all).map_err(|e| CliError::usage(e.to_string()))?;
    let points = frontier(&scenes, &FRONTIER_DT_S, args.repeats)
        .map_err(|e| CliError::usage(e.to_string()))?;
    let md = to_markdown(&points);
    write!(out, "{md}")?;
    create_dir(&args.out)?;
    write_file(&args.out.join("frontier.md"), &md)?;
    write_file(&args.out.join("frontier.csv"), &to_csv(&points))?;
    let svg = figure(&points);
    write_file(&args.out.join("frontier.svg"), &svg)?;
    if let Some(path) = &args.markdown {
        write_file(path, &md)?;
    }
    if let Some(path) = &args.figure {
        write_file(path, &svg)?;
    }
    writeln!(out, "Frontier: {}", args.out.join("frontier.md").display())?;
    Ok(())
}
