//! `caster subject`: the subjects this harness knows (`list`), and the
//! conformance suite of the subject protocol run on any adapter (`check`).

use std::io::Write;
use std::time::Duration;

use caster_process::AdapterCommand;
use clap::{Args, Subcommand};

use crate::CliError;

/// `caster subject` arguments.
#[derive(Debug, Args)]
pub struct SubjectArgs {
    #[command(subcommand)]
    what: SubjectCommand,
}

#[derive(Debug, Subcommand)]
enum SubjectCommand {
    /// Every subject: name, engine and version, judged or measured, available here or why not.
    List,
    /// Run the subject protocol's conformance suite on an adapter (`CMD ARGS…`,
    /// e.g. `target/pybullet-3.2.7/bin/python -u adapters/bullet/caster_bullet.py`);
    /// exit 0 only if every check passes.
    Check(CheckArgs),
}

/// `caster subject check` arguments.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Deadline of every reply (s); the handshake and a build get the longer of this and 60 s.
    #[arg(long, value_name = "S", default_value_t = caster_process::REPLY_TIMEOUT_S)]
    timeout_s: f64,
    /// Build every robot of the suite with this subject's settings profile
    /// (`--settings`, `best` by default): the engine options of
    /// `settings/<subject>.best.toml`. Without it, the engine's defaults.
    #[arg(long = "profile-of", value_name = "SUBJECT")]
    profile_of: Option<String>,
    /// The profile `--profile-of` takes: `best` or `defaults`.
    #[arg(long, value_enum, default_value = "best", requires = "profile_of")]
    settings: crate::settings_args::ProfileArg,
    /// The adapter's command line.
    #[arg(required = true, num_args = 1.., trailing_var_arg = true, allow_hyphen_values = true)]
    command: Vec<String>,
}

/// Run `caster subject`.
pub fn run(args: &SubjectArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match &args.what {
        SubjectCommand::List => list(out),
        SubjectCommand::Check(c) => check(c, out),
    }
}

/// The subject list as a table.
pub fn list(out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(
        out,
        "  {:<22} {:<36} {:<9} available",
        "subject", "engine", "status"
    )?;
    for s in caster_registry::subject_list() {
        let status = if s.judged { "judged" } else { "measured" };
        let available = match &s.available {
            Ok(how) => format!("yes: {how}"),
            Err(why) => format!("no: {why}"),
        };
        writeln!(
            out,
            "  {:<22} {:<36} {:<9} {available}",
            s.name, s.engine, status
        )?;
    }
    Ok(())
}

fn check(args: &CheckArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(args.timeout_s.is_finite() && args.timeout_s > 0.0) {
        return Err(CliError::usage(format!(
            "--timeout-s {}: expected a number of seconds > 0",
            args.timeout_s
        )));
    }
    let (program, rest) = args
        .command
        .split_first()
        .ok_or_else(|| CliError::usage("no adapter command given".to_owned()))?;
    let rest: Vec<&str> = rest.iter().map(String::as_str).collect();
    let mut command = AdapterCommand::new(program, &rest);
    command.reply_timeout = Duration::from_secs_f64(args.timeout_s);
    command.start_timeout = command.start_timeout.max(command.reply_timeout);
    writeln!(
        out,
        "Subject protocol {} conformance: {}\n",
        caster_process::PROTOCOL_VERSION,
        command.display()
    )?;
    let options = match &args.profile_of {
        None => caster_registry::EngineOptions::none(),
        Some(subject) => {
            let profiles =
                caster_registry::Profiles::shipped().map_err(|e| CliError::usage(e.to_string()))?;
            let files = profiles.of(subject).ok_or_else(|| {
                CliError::usage(format!(
                    "--profile-of {subject}: not a measured subject with settings profiles"
                ))
            })?;
            files.options(args.settings.into())
        }
    };
    if !options.is_empty() {
        writeln!(out, "Engine options: {}\n", options.summary())?;
    }
    let checks = caster_process::check::check_adapter(&command, &options);
    caster_process::pool::drain();
    for c in &checks {
        let mark = if c.passed { "pass" } else { "FAIL" };
        writeln!(out, "  {mark}  {:<22} {}", c.name, c.detail)?;
    }
    let failed: Vec<&str> = checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| c.name)
        .collect();
    if failed.is_empty() {
        writeln!(out, "\nall {} checks passed", checks.len())?;
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "the adapter failed {} of {} checks: {}",
            failed.len(),
            checks.len(),
            failed.join(", ")
        )))
    }
}
