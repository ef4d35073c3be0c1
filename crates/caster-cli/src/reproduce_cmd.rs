//! `caster reproduce`: Section 5 of the paper regenerated (data, figures,
//! recordings and the numbers table of `docs/reproduction.md`), computed
//! by `caster-reproduce`, recorded by `caster-viewer`; this module writes
//! the files.

use std::io::Write;
use std::path::PathBuf;

use caster_model::RobotParams;
use caster_reproduce::{Options, ReproduceError, reproduce};
use clap::Args;

use crate::{CliError, write_file};

/// Arguments of `caster reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Circle radius (m); the paper does not give it.
    #[arg(long, default_value_t = 1.0)]
    radius: f64,
    /// Where the data go.
    #[arg(long, value_name = "DIR", default_value = "target/reproduce")]
    out: PathBuf,
    /// Where the figures go.
    #[arg(long, value_name = "DIR", default_value = "docs/figures")]
    figures: PathBuf,
    /// Also write the numbers table (Markdown) to this file.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Impulse-geometry direction step (degrees).
    #[arg(long, default_value_t = 15)]
    direction_step_deg: u32,
    /// Singularity-scan grid step (degrees).
    #[arg(long, default_value_t = 10)]
    scan_step_deg: u32,
    /// Skip the 60 s feed-forward runs in Rapier (the slowest part).
    #[arg(long)]
    no_tracking: bool,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = crate::args::thread_count)]
    threads: Option<usize>,
}

/// Run `caster reproduce`.
pub fn run(args: &ReproduceArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let opts = Options {
        radius_m: args.radius,
        direction_step_deg: args.direction_step_deg,
        scan_step_deg: args.scan_step_deg,
        tracking: !args.no_tracking,
        threads: crate::args::threads_or_all(args.threads),
    };
    let rp = reproduce(&RobotParams::default(), &opts).map_err(|e| match e {
        ReproduceError::Options(m) => CliError::usage(m),
        ReproduceError::Internal(m) => CliError::internal(m),
        other => CliError::failed(other.to_string()),
    })?;
    for (name, text) in &rp.outputs.data {
        write_file(&args.out.join(name), text)?;
    }
    for (name, svg) in &rp.outputs.figures {
        write_file(&args.figures.join(name), svg)?;
    }
    let rrd = args.out.join("reproduce.rrd");
    caster_viewer::record_reproduction(&rp, &caster_viewer::Sink::File(rrd.clone()))
        .map_err(|e| CliError::io(e.to_string()))?;
    let md = &rp.outputs.markdown;
    write!(out, "{md}")?;
    if let Some(path) = &args.markdown {
        write_file(path, md)?;
    }
    writeln!(
        out,
        "\nData in {}, figures in {}, recording {}.",
        args.out.display(),
        args.figures.display(),
        rrd.display()
    )?;
    Ok(())
}
