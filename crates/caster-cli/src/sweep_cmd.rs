//! `caster sweep`: run a sweep file (or one shard of it), merge shards, or
//! print the scene of one point. Format and outputs: `docs/sweeps.md`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use caster_sweep::{
    JOURNAL_FILE, RunOptions, Shard, SweepPlan, merge_outputs, run_sweep, summarize, summary_line,
    write_outputs,
};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::CliError;

/// Exit code of a sweep stopped by Ctrl-C or SIGTERM (128 + SIGINT, the
/// shell's convention); its finished points are kept for a resume.
pub const EXIT_INTERRUPTED: i32 = 130;
/// How often the progress line may be redrawn on a terminal (per second).
const PROGRESS_HZ: u8 = 5;

/// Set by Ctrl-C / SIGTERM: workers take no new points.
static CANCEL: AtomicBool = AtomicBool::new(false);
static HANDLER: std::sync::Once = std::sync::Once::new();

/// Arguments of `caster sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    action: Option<SweepAction>,
    #[command(flatten)]
    run: RunSweepArgs,
}

#[derive(Debug, Subcommand)]
enum SweepAction {
    /// Combine the output folders of a sweep's shards into the result one run gives, bit for bit.
    Merge(MergeArgs),
    /// Print the scene file of one point (to re-run it with `caster run`).
    Scene(SceneArgs),
}

/// Run a sweep.
#[derive(Debug, Args)]
pub struct RunSweepArgs {
    /// The sweep file (e.g. `scenes/sweeps/analytic-steering.toml`).
    #[arg(required = true)]
    sweep: Option<PathBuf>,
    /// Output folder (default `target/sweeps/<name>`, or `…/<name>/shard-K-of-N` with --shard).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = crate::args::thread_count)]
    threads: Option<usize>,
    /// Run only part K of N (whole groups of points that share a robot at rest, dealt out in turn); merge the parts with `caster sweep merge`. `auto`: the part a Slurm job array task or a Kubernetes indexed Job is (docs/sweeps.md).
    #[arg(long, value_name = "K/N|auto")]
    shard: Option<ShardArg>,
    /// Discard the journal of an earlier, interrupted run instead of resuming it.
    #[arg(long)]
    fresh: bool,
    /// Do not write the Rerun recording `sweep.rrd`.
    #[arg(long)]
    no_rrd: bool,
}

/// `--shard`: a part given as K/N, or `auto` (read from the scheduler's
/// environment when the sweep starts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardArg {
    /// Part K of N.
    Fixed(Shard),
    /// The part the scheduler's array task is ([`Shard::from_scheduler`]).
    Auto,
}

impl std::str::FromStr for ShardArg {
    type Err = caster_sweep::SweepError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s == "auto" {
            Ok(Self::Auto)
        } else {
            s.parse().map(Self::Fixed)
        }
    }
}

/// `caster sweep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Where to write the merged outputs.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The shards' output folders, in any order.
    #[arg(required = true, value_name = "SHARD_DIR")]
    shards: Vec<PathBuf>,
    /// Do not write the Rerun recording `sweep.rrd`.
    #[arg(long)]
    no_rrd: bool,
}

/// `caster sweep scene`.
#[derive(Debug, Args)]
pub struct SceneArgs {
    /// The sweep file.
    sweep: PathBuf,
    /// The point's number (the `point` column).
    #[arg(long)]
    point: u64,
}

fn load(path: &Path) -> Result<SweepPlan, CliError> {
    SweepPlan::from_file(path).map_err(CliError::from_scene)
}

fn record(
    plan: &SweepPlan,
    shard: Shard,
    rows: &[caster_sweep::Row],
    dir: &Path,
    summary: &str,
) -> Result<PathBuf, CliError> {
    let path = dir.join("sweep.rrd");
    caster_viewer::record_sweep(
        plan,
        shard,
        rows,
        summary,
        &caster_viewer::Sink::File(path.clone()),
    )
    .map_err(|e| CliError::io(format!("{}: {e}", path.display())))?;
    Ok(path)
}

/// Run `caster sweep`.
///
/// # Errors
/// Bad input (exit 2), a failure to write (exit 3), an interruption (exit 130).
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match &args.action {
        Some(SweepAction::Merge(m)) => merge(m, out),
        Some(SweepAction::Scene(s)) => {
            let plan = load(&s.sweep)?;
            if s.point >= plan.total {
                return Err(CliError::usage(format!(
                    "--point {}: the sweep {} has points 0 to {}",
                    s.point,
                    s.sweep.display(),
                    plan.total - 1
                )));
            }
            let toml = plan
                .scene_toml(&plan.point(s.point))
                .map_err(CliError::from_sweep)?;
            write!(out, "{toml}")?;
            Ok(())
        }
        None => run_one(&args.run, out),
    }
}

/// Where a sweep's outputs go: `--out`, or `target/sweeps/<name>` (with
/// `shard-K-of-N` below it for a shard).
fn output_dir(args: &RunSweepArgs, plan: &SweepPlan, shard: Shard) -> PathBuf {
    args.out.clone().unwrap_or_else(|| {
        let base = PathBuf::from("target/sweeps").join(&plan.name);
        if shard == Shard::WHOLE {
            base
        } else {
            base.join(format!("shard-{}-of-{}", shard.number, shard.count))
        }
    })
}

/// Ctrl-C and SIGTERM stop taking points (a second one ends the process at once).
fn stop_on_interrupt() {
    HANDLER.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if CANCEL.swap(true, Ordering::SeqCst) {
                std::process::exit(EXIT_INTERRUPTED);
            }
        });
    });
    CANCEL.store(false, Ordering::SeqCst);
}

/// The progress line on standard error: drawn only on a terminal (indicatif
/// hides it otherwise, so logs and CI output stay clean), at most
/// [`PROGRESS_HZ`] times a second, with the rate and ETA of the points
/// evaluated in this run.
fn progress_bar(plan: &SweepPlan, shard: Shard) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr_with_hz(PROGRESS_HZ));
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix} {pos}/{len} points ({percent} %), {rate}, elapsed {elapsed}, ETA {eta}",
    ) {
        bar.set_style(style.with_key(
            "rate",
            |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.0}/s", s.per_sec());
            },
        ));
    }
    bar.set_prefix(format!("{} {shard}:", plan.name));
    bar
}

fn run_one(args: &RunSweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let Some(path) = &args.sweep else {
        return Err(CliError::usage("no sweep file given"));
    };
    let plan = load(path)?;
    let shard = match args.shard {
        None => Shard::WHOLE,
        Some(ShardArg::Fixed(s)) => s,
        Some(ShardArg::Auto) => Shard::from_scheduler(|name| std::env::var(name).ok())
            .map_err(|e| CliError::usage(e.to_string()))?,
    };
    let dir = output_dir(args, &plan, shard);
    let threads = crate::args::threads_or_all(args.threads);
    stop_on_interrupt();
    let start = Instant::now();
    let bar = progress_bar(&plan, shard);
    let mut progress = |done: u64, of: u64, now: u64| {
        bar.set_length(of);
        bar.set_position(done);
        if now == 0 {
            bar.reset_eta(); // resumed points are not this run's rate
        }
    };
    let outcome = run_sweep(
        &plan,
        &RunOptions {
            shard,
            threads,
            out_dir: &dir,
            fresh: args.fresh,
            cancel: &CANCEL,
        },
        &mut progress,
    )
    .map_err(CliError::from_sweep)?;
    bar.abandon();
    if !outcome.complete {
        return Err(CliError {
            code: EXIT_INTERRUPTED,
            message: format!(
                "interrupted: {} of {} points of {} shard {shard} are done and kept in {}; run the same command again to resume",
                outcome.rows.len(),
                outcome.shard_size,
                plan.name,
                dir.join(JOURNAL_FILE).display()
            ),
        });
    }
    let run = Finished {
        plan: &plan,
        shard,
        dir: &dir,
        threads,
        elapsed_s: start.elapsed().as_secs_f64(),
    };
    run.report(args, &outcome, out)
}

/// A sweep run to completion.
struct Finished<'a> {
    plan: &'a SweepPlan,
    shard: Shard,
    dir: &'a Path,
    threads: usize,
    elapsed_s: f64,
}

impl Finished<'_> {
    /// Write the outputs (and the recording) and say what was written.
    fn report(
        &self,
        args: &RunSweepArgs,
        outcome: &caster_sweep::SweepOutcome,
        out: &mut dyn Write,
    ) -> Result<(), CliError> {
        let (plan, shard) = (self.plan, self.shard);
        let files =
            write_outputs(self.dir, plan, shard, &outcome.rows).map_err(CliError::from_sweep)?;
        let summary = summarize(plan, shard, &outcome.rows).map_err(CliError::from_sweep)?;
        let line = summary_line(&summary);
        writeln!(
            out,
            "sweep {} shard {shard}: {} ({} resumed, {} evaluated in {:.2} s on {} threads{})",
            plan.name,
            line,
            outcome.resumed,
            outcome.evaluated,
            self.elapsed_s,
            self.threads,
            if outcome.rest_misses + outcome.rest_hits > 0 {
                format!(
                    "; {} robots at rest reused, {} brought to rest",
                    outcome.rest_hits, outcome.rest_misses
                )
            } else {
                String::new()
            }
        )?;
        for f in &files {
            writeln!(out, "  {}", f.display())?;
        }
        if !args.no_rrd {
            let rrd = record(plan, self.shard, &outcome.rows, self.dir, &line)?;
            writeln!(out, "  {}", rrd.display())?;
        }
        Ok(())
    }
}

fn merge(args: &MergeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (plan, rows, files) =
        merge_outputs(&args.out, &args.shards).map_err(CliError::from_sweep)?;
    let summary = summarize(&plan, Shard::WHOLE, &rows).map_err(CliError::from_sweep)?;
    let line = summary_line(&summary);
    writeln!(
        out,
        "merged {} shards of sweep {}: {line}",
        args.shards.len(),
        plan.name
    )?;
    for f in &files {
        writeln!(out, "  {}", f.display())?;
    }
    if !args.no_rrd {
        let rrd = record(&plan, Shard::WHOLE, &rows, &args.out, &line)?;
        writeln!(out, "  {}", rrd.display())?;
    }
    Ok(())
}
