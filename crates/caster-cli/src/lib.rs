//! The `caster` command line, as a library so that tests can drive it in
//! process: [`run`] takes the arguments and two writers and returns the exit
//! code.
//!
//! Exit codes: `0` success; `1` a check failed or the model refused the
//! question (a singular configuration, a contact that does not approach the
//! wall); `2` bad usage or bad input (unknown flag, malformed value, invalid
//! parameter, scene or sweep file, shards that do not belong together); `3`
//! an I/O or internal failure (an output that cannot be written, a folder
//! that cannot be created, a recording that fails); `130` a sweep
//! interrupted (its finished points are kept).
#![warn(missing_docs)]

mod args;
mod export_cmd;
mod frontier_cmd;
mod history_cmd;
mod history_doc;
mod junit;
mod model_cmd;
mod model_output;
mod model_spatial;
mod report_cmd;
mod reproduce_cmd;
mod run_cmd;
mod run_impacts;
mod sensitivity_cmd;
mod settings_args;
mod subject_cmd;
mod sweep_cmd;
mod tune_cmd;
mod validate_cmd;
mod validate_summary;
mod validate_verdict;

use std::ffi::OsString;
use std::io::Write;

use clap::{Parser, Subcommand};

/// Exit code for a failed check or a refused computation.
pub const EXIT_FAILED: i32 = 1;
/// Exit code for bad usage or bad input.
pub const EXIT_USAGE: i32 = 2;
/// Exit code for an I/O or internal failure (not the user's input, not a check).
pub const EXIT_IO: i32 = 3;

/// An error with the exit code it should end the process with.
#[derive(Debug)]
pub struct CliError {
    /// [`EXIT_FAILED`], [`EXIT_USAGE`] or [`EXIT_IO`].
    pub code: i32,
    /// What to tell the user.
    pub message: String,
}

impl CliError {
    /// Bad input: exit code 2.
    #[must_use]
    pub fn usage(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_USAGE,
            message: message.into(),
        }
    }

    /// A refused computation or failed check: exit code 1.
    #[must_use]
    pub fn failed(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_FAILED,
            message: message.into(),
        }
    }

    /// An I/O failure: exit code 3.
    #[must_use]
    pub fn io(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_IO,
            message: message.into(),
        }
    }

    /// A failure of our own (a value that cannot be serialized): exit code 3.
    #[must_use]
    pub fn internal(message: impl Into<String>) -> Self {
        Self::io(message)
    }

    /// A scene or sweep file that cannot be read or used: bad input.
    #[must_use]
    pub fn from_scene(e: caster_registry::SceneError) -> Self {
        Self::usage(e.to_string())
    }

    /// A sweep error, by its kind: the file or the shards given (2), or
    /// the disk or ourselves (3).
    #[must_use]
    pub fn from_sweep(e: caster_sweep::SweepError) -> Self {
        if e.is_input() {
            Self::usage(e.to_string())
        } else {
            Self::io(e.to_string())
        }
    }
}

impl From<std::io::Error> for CliError {
    /// Writing to standard output or error failed.
    fn from(e: std::io::Error) -> Self {
        Self::io(format!("cannot write output: {e}"))
    }
}

/// Create `dir` and its parents (exit code 3 if that fails).
pub(crate) fn create_dir(dir: &std::path::Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::io(format!("cannot create {}: {e}", dir.display())))
}

/// Write `text` to `path`, creating its folder (exit code 3 if that fails).
pub(crate) fn write_file(path: &std::path::Path, text: &str) -> Result<(), CliError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    std::fs::write(path, text)
        .map_err(|e| CliError::io(format!("cannot write {}: {e}", path.display())))
}

/// Pretty JSON with a final newline.
pub(crate) fn to_json<T: serde::Serialize>(value: &T) -> Result<String, CliError> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| CliError::internal(format!("cannot serialize: {e}")))
}

#[derive(Debug, Parser)]
#[command(
    name = "caster",
    version,
    about = "Validate a physics engine against the exact dynamics of a three-caster omnidirectional robot (Chung, Yi, Kim, Lee)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Query the analytic model (angles in degrees, SI units, twist = (v_x, v_y, ω) at C in the body frame).
    Model(model_cmd::ModelArgs),
    /// Run one validation scene and print its report; exit 0 only if it passes.
    Run(run_cmd::RunArgs),
    /// Regenerate Section 5 of the paper: circle, operational forces, impulse geometry, singularity, tracking.
    Reproduce(reproduce_cmd::ReproduceArgs),
    /// Re-run every scene with one engine setting changed at a time; print the error statistics.
    Sensitivity(sensitivity_cmd::SensitivityArgs),
    /// Search a measured subject's own engine settings for its best configuration, on half the scenes.
    Tune(tune_cmd::TuneArgs),
    /// The speed–accuracy frontier: Figs. 8–11 on every subject at several time steps, error against cost.
    Frontier(frontier_cmd::FrontierArgs),
    /// Run every validation check and scene (default `scenes/`), in parallel; exit 0 only if all pass.
    Validate(validate_cmd::ValidateArgs),
    /// One measured subject's engine across its releases: each validated, each against the one before.
    History(history_cmd::HistoryArgs),
    /// Write the report site of a validation run: overview, a page per subject and scene, replays (docs/report.md).
    Report(report_cmd::ReportArgs),
    /// Write the robot as URDF or MJCF (from Table 1, `--params FILE` or `--scene FILE`).
    Export(export_cmd::ExportArgs),
    /// Run a sweep over the configuration space (`scenes/sweeps/*.toml`), a shard of one, or merge shards.
    Sweep(sweep_cmd::SweepArgs),
    /// The subjects (`list`), and the subject protocol's conformance suite on an adapter (`check CMD…`).
    Subject(subject_cmd::SubjectArgs),
}

/// Run the command line with `args` (the first is the program name).
/// Writes results to `out`, diagnostics to `err`, and returns the exit code.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_USAGE } else { 0 };
            let text = e.render().to_string();
            let _ = if e.use_stderr() {
                err.write_all(text.as_bytes())
            } else {
                out.write_all(text.as_bytes())
            };
            return code;
        }
    };
    let result = match cli.command {
        Command::Model(m) => model_cmd::run(&m, out),
        Command::Run(r) => run_cmd::run(&r, out),
        Command::Validate(v) => validate_cmd::run(&v, out),
        Command::History(h) => history_cmd::run(&h, out),
        Command::Report(r) => report_cmd::run(&r, out),
        Command::Sensitivity(s) => sensitivity_cmd::run(&s, out),
        Command::Tune(t) => tune_cmd::run(&t, out),
        Command::Frontier(f) => frontier_cmd::run(&f, out),
        Command::Reproduce(r) => reproduce_cmd::run(&r, out),
        Command::Sweep(s) => sweep_cmd::run(&s, out),
        Command::Export(e) => export_cmd::run(&e, out),
        Command::Subject(s) => subject_cmd::run(&s, out),
    };
    // Idle child-process subjects are told `bye` and reaped before exiting.
    caster_process::pool::drain();
    match result {
        Ok(()) => 0,
        Err(e) => {
            let _ = writeln!(err, "error: {}", e.message);
            e.code
        }
    }
}
