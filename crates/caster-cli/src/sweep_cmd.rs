//! `caster sweep`: run a sweep file (or one shard of it), merge shards, or
//! print the scene of one point. Format and outputs: `docs/sweeps.md`.

use std::io::{IsTerminal as _, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use caster_sweep::{
    JOURNAL_FILE, RunOptions, Shard, SweepPlan, merge_outputs, run_sweep, summarize, summary_line,
    write_outputs,
};
use clap::{Args, Subcommand};

use crate::CliError;

/// Exit code of a sweep stopped by Ctrl-C or SIGTERM (128 + SIGINT, the
/// shell's convention); its finished points are kept for a resume.
pub const EXIT_INTERRUPTED: i32 = 130;
/// How often the progress line is redrawn on a terminal.
const PROGRESS_EVERY: Duration = Duration::from_millis(200);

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
    #[arg(long)]
    threads: Option<usize>,
    /// Run only part K of N (whole groups of points that share a settled robot, dealt out in turn); merge the parts with `caster sweep merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Discard the journal of an earlier, interrupted run instead of resuming it.
    #[arg(long)]
    fresh: bool,
    /// Do not write the Rerun recording `sweep.rrd`.
    #[arg(long)]
    no_rrd: bool,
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

fn hms(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    } else {
        format!("{}:{:02}", s / 60, s % 60)
    }
}

fn record(
    plan: &SweepPlan,
    rows: &[caster_sweep::Row],
    dir: &Path,
    summary: &str,
) -> Result<PathBuf, CliError> {
    let path = dir.join("sweep.rrd");
    caster_viewer::record_sweep(
        plan,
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

fn run_one(args: &RunSweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let Some(path) = &args.sweep else {
        return Err(CliError::usage("no sweep file given"));
    };
    let plan = load(path)?;
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let dir = args.out.clone().unwrap_or_else(|| {
        let base = PathBuf::from("target/sweeps").join(&plan.name);
        if shard == Shard::WHOLE {
            base
        } else {
            base.join(format!("shard-{}-of-{}", shard.number, shard.count))
        }
    });
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if threads == 0 {
        return Err(CliError::usage("--threads 0: expected at least 1"));
    }
    HANDLER.call_once(|| {
        // A second Ctrl-C while stopping ends the process at once.
        let _ = ctrlc::set_handler(|| {
            if CANCEL.swap(true, Ordering::SeqCst) {
                std::process::exit(EXIT_INTERRUPTED);
            }
        });
    });
    CANCEL.store(false, Ordering::SeqCst);
    let tty = std::io::stderr().is_terminal();
    let start = Instant::now();
    let mut last_draw: Option<Instant> = None;
    let mut progress = |done: u64, of: u64, now: u64| {
        if !tty || last_draw.is_some_and(|t| t.elapsed() < PROGRESS_EVERY) && done < of {
            return;
        }
        last_draw = Some(Instant::now());
        let elapsed = start.elapsed();
        let rate = now as f64 / elapsed.as_secs_f64().max(1e-9);
        let eta = if rate > 0.0 {
            hms(Duration::from_secs_f64((of - done) as f64 / rate))
        } else {
            "?".to_owned()
        };
        let pct = 100.0 * done as f64 / of.max(1) as f64;
        eprint!(
            "\r\x1b[2K{} {shard}: {done}/{of} points ({pct:.1} %), {rate:.0}/s, elapsed {}, ETA {eta}",
            plan.name,
            hms(elapsed)
        );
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
    if tty {
        eprintln!();
    }
    let elapsed = start.elapsed();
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
    let files = write_outputs(&dir, &plan, shard, &outcome.rows).map_err(CliError::from_sweep)?;
    let summary = summarize(&plan, shard, &outcome.rows).map_err(CliError::from_sweep)?;
    let line = summary_line(&summary);
    writeln!(
        out,
        "sweep {} shard {shard}: {} ({} resumed, {} evaluated in {:.2} s on {threads} threads{})",
        plan.name,
        line,
        outcome.resumed,
        outcome.evaluated,
        elapsed.as_secs_f64(),
        if outcome.settle_misses + outcome.settle_hits > 0 {
            format!(
                "; {} settled robots reused, {} settled",
                outcome.settle_hits, outcome.settle_misses
            )
        } else {
            String::new()
        }
    )?;
    for f in &files {
        writeln!(out, "  {}", f.display())?;
    }
    if !args.no_rrd {
        let rrd = record(&plan, &outcome.rows, &dir, &line)?;
        writeln!(out, "  {}", rrd.display())?;
    }
    Ok(())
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
        let rrd = record(&plan, &rows, &args.out, &line)?;
        writeln!(out, "  {}", rrd.display())?;
    }
    Ok(())
}
