//! `caster tune --subject NAME [DIR]`: the search for a measured subject's
//! best configuration over its engine's own settings
//! (`settings/<subject>.space.toml`), tuned on half the scenes and reported
//! on the other half (`caster_sweep::tune`); `--write` commits the choice
//! (`settings/<subject>.best.toml`) and the search's record
//! (`docs/tuning/<subject>.md`).

use std::io::Write;
use std::path::PathBuf;

use caster_registry::profiles::{BestFile, Space, settings_dir, target_of};
use caster_sweep::tune::{Score, Trial, to_markdown, tune};
use clap::Args;

use crate::CliError;

/// Arguments of `caster tune`.
#[derive(Debug, Args)]
pub struct TuneArgs {
    /// The folder of scene files.
    #[arg(default_value = "scenes")]
    dir: PathBuf,
    /// The measured subject to tune (`caster subject list`).
    #[arg(long, value_name = "NAME")]
    subject: String,
    /// The space to search (default `settings/<subject>.space.toml`).
    #[arg(long, value_name = "FILE")]
    space: Option<PathBuf>,
    /// Write the best configuration to `settings/<subject>.best.toml` and
    /// the search to `docs/tuning/<subject>.md`.
    #[arg(long)]
    write: bool,
    /// Where `--write` puts the search's Markdown record.
    #[arg(long, value_name = "DIR", default_value = "docs/tuning")]
    docs: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = crate::args::thread_count)]
    threads: Option<usize>,
}

/// One trial as a line.
fn line(t: &Trial) -> String {
    format!(
        "  round {} {:<64} {}{}",
        t.round,
        t.changes_text(),
        score(&t.score),
        if t.kept { "  kept" } else { "" }
    )
}

fn score(s: &Score) -> String {
    format!(
        "{:>3} of {:<3} within the targets, median {}, badness {:.3}",
        s.passed,
        s.scenes,
        s.median_abs
            .map_or_else(|| "—".to_owned(), |m| format!("{:.3} %", m * 100.0)),
        s.badness
    )
}

/// Run `caster tune`.
pub fn run(args: &TuneArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let subject = match caster_registry::SubjectFilter::from_name(&args.subject) {
        Ok(caster_registry::SubjectFilter::Only(name)) => name,
        Ok(caster_registry::SubjectFilter::All) => {
            return Err(CliError::usage(
                "--subject all: tune one subject; name it".to_owned(),
            ));
        }
        Err(e) => return Err(CliError::usage(format!("--subject: {e}"))),
    };
    if target_of(subject).is_none() {
        return Err(CliError::usage(format!(
            "--subject {subject}: the judged subject has no settings profiles (it runs as the scenes state); tune a measured one"
        )));
    }
    let files = caster_registry::profiles::files_of(subject);
    if files != subject && args.space.is_none() {
        return Err(CliError::usage(format!(
            "--subject {subject}: it runs the `{files}` subject's settings profiles (settings/{files}.space.toml and .best.toml); tune `{files}`"
        )));
    }
    let space_path = args
        .space
        .clone()
        .unwrap_or_else(|| settings_dir().join(format!("{subject}.space.toml")));
    let space = Space::load(&space_path, subject).map_err(|e| CliError::usage(e.to_string()))?;
    let scenes = caster_registry::load_scenes(&args.dir).map_err(CliError::from_scene)?;
    let threads = crate::args::threads_or_all(args.threads);
    writeln!(
        out,
        "Tuning {subject} over {} ({} options, at most {} rounds):",
        space_path.display(),
        space.options.len(),
        space.rounds
    )?;
    // Each trial as it ends: a search takes minutes.
    let tuned = tune(&scenes, subject, &space, threads, &mut |t| {
        let _ = writeln!(out, "{}", line(t));
        let _ = out.flush();
    })
    .map_err(CliError::usage)?;
    writeln!(out, "\nbest: {}", tuned.best.summary())?;
    writeln!(
        out,
        "  tuning half:   defaults {}; best {}",
        score(&tuned.defaults.0),
        score(&tuned.chosen.0)
    )?;
    writeln!(
        out,
        "  held-out half: defaults {}; best {}",
        score(&tuned.defaults.1),
        score(&tuned.chosen.1)
    )?;
    if args.write {
        let best = BestFile {
            subject: subject.to_owned(),
            options: tuned.best.clone(),
            search: tuned.record(),
        };
        let best_path = settings_dir().join(format!("{subject}.best.toml"));
        crate::write_file(&best_path, &best.to_toml())?;
        crate::create_dir(&args.docs)?;
        let md_path = args.docs.join(format!("{subject}.md"));
        let space_name = format!("settings/{subject}.space.toml");
        crate::write_file(&md_path, &to_markdown(&tuned, &space_name))?;
        writeln!(
            out,
            "Wrote {} and {}",
            best_path.display(),
            md_path.display()
        )?;
    }
    Ok(())
}
