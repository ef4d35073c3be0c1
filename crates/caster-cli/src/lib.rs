//! The `caster` command line, as a library so that tests can drive it in
//! process: [`run`] takes the arguments and two writers and returns the exit
//! code.
//!
//! Exit codes: `0` success; `1` a check failed or the model refused the
//! question (a singular configuration, a contact that does not approach the
//! wall); `2` bad usage or bad input (unknown flag, malformed value, invalid
//! parameter file).
#![warn(missing_docs)]

mod args;
mod model_cmd;
mod reproduce_cmd;
mod run_cmd;
mod sensitivity_cmd;
mod sweep_cmd;
mod validate_cmd;

use std::ffi::OsString;
use std::io::Write;

use clap::{Parser, Subcommand};

/// Exit code for a failed check or a refused computation.
pub const EXIT_FAILED: i32 = 1;
/// Exit code for bad usage or bad input.
pub const EXIT_USAGE: i32 = 2;

/// An error with the exit code it should end the process with.
#[derive(Debug)]
pub struct CliError {
    /// [`EXIT_FAILED`] or [`EXIT_USAGE`].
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
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        Self::failed(format!("cannot write output: {e}"))
    }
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
    /// Run every validation check and scene (default `scenes/`), in parallel; exit 0 only if all pass.
    Validate(validate_cmd::ValidateArgs),
    /// Run a sweep over the configuration space (`scenes/sweeps/*.toml`), a shard of one, or merge shards.
    Sweep(sweep_cmd::SweepArgs),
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
        Command::Sensitivity(s) => sensitivity_cmd::run(&s, out),
        Command::Reproduce(r) => reproduce_cmd::run(&r, out),
        Command::Sweep(s) => sweep_cmd::run(&s, out),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            let _ = writeln!(err, "error: {}", e.message);
            e.code
        }
    }
}
