//! `caster history`: one measured subject's engine across its releases.
//!
//! Each release runs `caster validate` in a process of its own (this
//! binary, the release's environment named by the subject's interpreter
//! variable), with the same scenes and settings profiles; then each
//! release's `report.json` is compared with the one before it by the
//! regression gate (`caster_registry::baseline`), and the table, the plot
//! and every change go to `docs/history/<subject>.md` (`history_doc`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use caster_registry::{Baseline, ProfileChoice, ReleaseEnvironment};
use clap::Args;

use crate::CliError;

/// Arguments of `caster history`.
#[derive(Debug, Args)]
pub struct HistoryArgs {
    /// The folder of scene files.
    #[arg(default_value = "scenes")]
    dir: PathBuf,
    /// The measured subject (`bullet`, `dart`, `drake`, `mujoco-python`,
    /// `rapier-release-multibody` or `rapier-release-impulse-joints`: the
    /// subjects that run any release of their engine).
    #[arg(long, value_name = "NAME")]
    subject: String,
    /// The releases, oldest first, separated by commas (`1.50.0,1.51.1`).
    #[arg(long, value_name = "LIST", value_delimiter = ',', required = true)]
    versions: Vec<String>,
    /// Install a release that is not installed yet (its install script
    /// with the version set: PyPI wheels, under `target/`).
    #[arg(long)]
    install: bool,
    /// The settings profiles each release runs (`both`, `best`, `defaults`).
    #[arg(long, value_name = "PROFILE", default_value = "both", value_parser = crate::validate_cmd::profile_choice)]
    settings: ProfileChoice,
    /// Where each release's reports go (`<out>/<subject>-<version>/`).
    #[arg(long, value_name = "DIR", default_value = "target/history")]
    out: PathBuf,
    /// Where the generated table and plot go (`<doc>/<subject>.md`, `.svg`).
    #[arg(long, value_name = "DIR", default_value = "docs/history")]
    doc: PathBuf,
    /// As `caster validate --baseline-threshold` (percentage points).
    #[arg(long, value_name = "PERCENT", value_parser = crate::validate_cmd::threshold_percent)]
    baseline_threshold: Option<f64>,
    /// Worker threads of each release's run (default: all cores).
    #[arg(long, value_parser = crate::args::thread_count)]
    threads: Option<usize>,
}

/// Run `caster history`.
pub fn run(args: &HistoryArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let env = ReleaseEnvironment::of(&args.subject)
        .map_err(|e| CliError::usage(format!("--subject: {e}")))?;
    let repo = repo_root()?;
    let mut releases = Vec::new();
    for version in &args.versions {
        let program = environment(args, env, &repo, version)?;
        let dir = run_release(args, env, &program, version)?;
        let r =
            Baseline::read(&dir.join("report.json")).map_err(|e| CliError::io(e.to_string()))?;
        let table = dir.join("engines-table.md");
        let groups = std::fs::read_to_string(&table)
            .map_err(|e| CliError::io(format!("{}: {e}", table.display())))?
            .lines()
            .skip_while(|l| l.starts_with("<!--") || l.is_empty())
            .collect::<Vec<_>>()
            .join("\n");
        writeln!(
            out,
            "{} {version}: {}",
            args.subject,
            crate::history_doc::counts(&r)
        )?;
        releases.push(crate::history_doc::Release {
            version: version.clone(),
            report: r,
            groups,
        });
    }
    let thresholds = crate::validate_verdict::thresholds_of(args.baseline_threshold);
    let doc = crate::history_doc::History {
        command: command_line(args),
        subject: &args.subject,
        releases: &releases,
        thresholds,
    };
    let md = args.doc.join(format!("{}.md", args.subject));
    let svg = args.doc.join(format!("{}.svg", args.subject));
    crate::write_file(&md, &doc.markdown(&format!("{}.svg", args.subject)))?;
    crate::write_file(&svg, &doc.svg())?;
    writeln!(out, "History: {} and {}", md.display(), svg.display())?;
    Ok(())
}

/// The repository: the install scripts and the environments under
/// `target/` are found from the working directory, as every script's.
fn repo_root() -> Result<PathBuf, CliError> {
    let here =
        std::env::current_dir().map_err(|e| CliError::io(format!("no working directory: {e}")))?;
    if here.join("scripts").is_dir() {
        Ok(here)
    } else {
        Err(CliError::usage(format!(
            "`caster history` runs from the repository's root (it installs releases with scripts/ under target/); {} has no scripts/",
            here.display()
        )))
    }
}

/// The release's program (an interpreter, an adapter), installed first if asked.
fn environment(
    args: &HistoryArgs,
    env: &ReleaseEnvironment,
    repo: &Path,
    version: &str,
) -> Result<PathBuf, CliError> {
    let program = env.program(repo, version);
    if program.exists() {
        return Ok(program);
    }
    let install = format!("{}={version} {}", env.version_var, env.install);
    if !args.install {
        return Err(CliError::usage(format!(
            "{} {version} is not installed ({} missing): run `{install}`, or pass --install",
            args.subject,
            program.display()
        )));
    }
    let status = Command::new("bash")
        .arg(repo.join(env.install))
        .env(env.version_var, version)
        .status()
        .map_err(|e| CliError::io(format!("cannot run `{install}`: {e}")))?;
    if status.success() && program.exists() {
        Ok(program)
    } else {
        Err(CliError::failed(format!(
            "`{install}` did not install {} {version} ({status})",
            args.subject
        )))
    }
}

/// `caster validate` on one release, in a process of its own; the folder
/// of its `report.json` and engines table.
fn run_release(
    args: &HistoryArgs,
    env: &ReleaseEnvironment,
    program: &Path,
    version: &str,
) -> Result<PathBuf, CliError> {
    let exe = std::env::current_exe()
        .map_err(|e| CliError::io(format!("cannot find this program: {e}")))?;
    let dir = args.out.join(format!("{}-{version}", args.subject));
    let mut cmd = Command::new(exe);
    cmd.arg("validate")
        .arg(&args.dir)
        .args([
            "--subject",
            &args.subject,
            "--settings",
            args.settings.name(),
        ])
        .arg("--out")
        .arg(&dir)
        .arg("--engines-table")
        .arg(dir.join("engines-table.md"))
        .env(env.program_var, program);
    if let Some(n) = args.threads {
        cmd.args(["--threads", &n.to_string()]);
    }
    let o = cmd
        .output()
        .map_err(|e| CliError::io(format!("cannot run `caster validate`: {e}")))?;
    // Exit 1 is a failed model check or scene: the report is still the
    // release's record; anything else is the run's own failure.
    if !matches!(o.status.code(), Some(0 | 1)) {
        return Err(CliError::failed(format!(
            "`caster validate` on {} {version} failed ({}): {}",
            args.subject,
            o.status,
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    Ok(dir)
}

/// The command as written into the generated files (no absolute paths:
/// the same history from any checkout is the same text).
fn command_line(args: &HistoryArgs) -> String {
    format!(
        "caster history {} --subject {} --versions {} --settings {}",
        args.dir.display(),
        args.subject,
        args.versions.join(","),
        args.settings.name()
    )
}
