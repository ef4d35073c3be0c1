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
    /// The subject whose settings are varied (`rapier-multibody`,
    /// `rapier-impulse-joints`, `rapier-urdf-f32`; `mujoco` when built with
    /// `--features mujoco`; `bullet` after `scripts/install-pybullet.sh`,
    /// `dart` after `scripts/install-dart.sh`, `drake` after
    /// `scripts/install-drake.sh`, `avian` after `scripts/install-avian.sh`).
    /// Only the settings that reach its engine are varied.
    #[arg(long, value_name = "NAME", default_value = "rapier-multibody")]
    subject: String,
}

/// Run `caster sensitivity`.
pub fn run(args: &SensitivityArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let subject = match caster_registry::SubjectFilter::from_name(&args.subject) {
        Ok(caster_registry::SubjectFilter::Only(name)) => name,
        Ok(caster_registry::SubjectFilter::All) => {
            return Err(CliError::usage(
                "--subject all: the study varies one subject's settings; name it".to_owned(),
            ));
        }
        Err(e) => return Err(CliError::usage(format!("--subject: {e}"))),
    };
    let scenes = caster_registry::load_scenes(&args.dir).map_err(CliError::from_scene)?;
    let threads = crate::args::threads_or_all(args.threads);
    let rows = caster_sweep::sensitivity::study(
        &scenes,
        &caster_sweep::sensitivity::variations_for(subject),
        threads,
        subject,
    )
    .map_err(|e| CliError::usage(e.to_string()))?;
    let md = caster_sweep::sensitivity::to_markdown(&rows);
    write!(out, "{md}")?;
    if let Some(path) = &args.markdown {
        crate::write_file(path, &md)?;
    }
    Ok(())
}
