//! `caster validate`: every validation check, with a summary.
//!
//! First the analytic model checked against itself
//! ([`caster_model::crosscheck`]: the paper's formulation against the
//! independent constrained Lagrangian model, the natural orthogonal
//! complement against Eq. 53) over a fixed grid of steering configurations;
//! then every wall-collision scene in the scene folder, the analytic model
//! and Rapier side by side. This module only formats.

use std::io::Write;
use std::path::PathBuf;

use caster_model::RobotParams;
use caster_model::crosscheck::{Check, GRID_STEP_DEG, configurations, model_checks_on};
use caster_registry::trace::Trace;
use caster_registry::{
    ProfileChoice, SceneReport, Selection, SubjectFilter, ValidationReport, load_scenes,
    run_subjects_with,
};
use clap::Args;

use crate::{CliError, create_dir, write_file};

/// Arguments of `caster validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The folder of scene files.
    #[arg(default_value = "scenes")]
    dir: PathBuf,
    /// Robot parameters for the model cross-checks (TOML; scenes carry their own).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Where to write `report.json` and `report.md`.
    #[arg(long, value_name = "DIR", default_value = "target/validation")]
    out: PathBuf,
    /// Also write the Markdown results table to this file (not with
    /// `--model-only`, which runs no scenes).
    #[arg(long, value_name = "FILE", conflicts_with = "model_only")]
    markdown: Option<PathBuf>,
    /// Also write the engines table (every subject that ran side by side,
    /// median and worst errors per group of scenes) to this file: the table
    /// of `docs/engines.md` (not with `--model-only`).
    #[arg(long, value_name = "FILE", conflicts_with = "model_only")]
    engines_table: Option<PathBuf>,
    /// Worker threads for the model checks and the scenes (default: all cores).
    #[arg(long, value_parser = crate::args::thread_count)]
    threads: Option<usize>,
    /// Run only the analytic model cross-checks, no scenes.
    #[arg(long)]
    model_only: bool,
    /// Also write a Rerun recording of every scene, `<out>/<scene>.rrd`
    /// (not with `--model-only`).
    #[arg(long, conflicts_with = "model_only")]
    rrd: bool,
    /// Also write the results as JUnit XML to this file (one test case per
    /// model check and per scene), for CI systems to show.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// How every robot comes to rest, overriding each scene's `run.start`:
    /// `place` or `settle` (the reference placement is checked against;
    /// not with `--model-only`).
    #[arg(long, value_enum, conflicts_with = "model_only")]
    start: Option<crate::run_cmd::StartArg>,
    /// The subject under test: `all` (every subject that is built and
    /// available, each on the scenes whose `[engine] subject` selects it),
    /// one name (`rapier-multibody`, `rapier-impulse-joints`,
    /// `rapier-urdf-f32`; `mujoco` when built with `--features mujoco`;
    /// `bullet` after `scripts/install-pybullet.sh`, `dart` after
    /// `scripts/install-dart.sh`, `drake` after `scripts/install-drake.sh`, `avian` after
    /// `scripts/install-avian.sh`),
    /// or `list` to print
    /// every subject and whether it is available here.
    #[arg(long, value_name = "NAME", default_value = "all")]
    subject: String,
    /// Also print the full per-scene table (every scene on every subject
    /// and profile) and each measured subject's summary; without it the
    /// terminal gets one screen and `report.md` the rest.
    #[arg(long)]
    verbose: bool,
    /// The measured subjects' settings profiles: `both` (the engine as it
    /// comes and at its best, the engines table's two columns), `best`
    /// (what `caster tune` chose, `settings/<subject>.best.toml`) or
    /// `defaults`. The judged subject runs as the scenes state.
    #[arg(long, value_name = "PROFILE", default_value = "both", value_parser = profile_choice)]
    settings: ProfileChoice,
    /// The regression gate: compare every scene run (scene, subject,
    /// profile) with a saved `report.json` and exit 1 if a verdict went
    /// from pass to fail or an error from the reference grew beyond
    /// `--baseline-threshold` (every change is listed, and written to
    /// `<out>/baseline.md`; docs/regression-gate.md). Not with
    /// `--model-only`.
    #[arg(long, value_name = "REPORT.json", conflicts_with = "model_only")]
    baseline: Option<PathBuf>,
    /// How far the magnitude of a scene's impulse error from its reference
    /// may grow against the baseline before it is a regression, in
    /// percentage points.
    #[arg(long, value_name = "PERCENT", requires = "baseline", value_parser = threshold_percent)]
    baseline_threshold: Option<f64>,
    /// Judge the measured subjects too: a measured subject's scene outside
    /// its own targets fails the run (exit 1), as the judged subject's
    /// does. For an engine's CI that runs only its engine.
    #[arg(long)]
    judge_measured: bool,
}

/// `--baseline-threshold`: a finite, non-negative percentage.
pub(crate) fn threshold_percent(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(p) if p.is_finite() && p >= 0.0 => Ok(p),
        _ => Err(format!(
            "expected a non-negative number of percentage points, got `{text}`"
        )),
    }
}

/// `--settings`: `both`, `best` or `defaults`.
pub(crate) fn profile_choice(name: &str) -> Result<ProfileChoice, String> {
    match ProfileChoice::from_name(name)? {
        ProfileChoice::Preconfigured => Err(format!("unknown settings profile `{name}`")),
        c => Ok(c),
    }
}

/// Worker threads: `--threads`, or all cores.
fn threads(args: &ValidateArgs) -> usize {
    crate::args::threads_or_all(args.threads)
}

/// Run `caster validate`.
pub fn run(args: &ValidateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if args.subject == "list" {
        return crate::subject_cmd::list(out);
    }
    let params = match &args.params {
        None => RobotParams::default(),
        Some(p) => RobotParams::from_toml_file(p).map_err(|e| CliError::usage(e.to_string()))?,
    };
    let checks = model_checks_on(&params, threads(args))
        .map_err(|e| CliError::failed(format!("model check could not run: {e}")))?;
    print_checks(&checks, out)?;
    let model_passed = checks.iter().all(|c| c.passed);
    // The baseline is read before anything runs (a bad one is bad input,
    // and `--out` may be the folder it came from).
    let baseline = args
        .baseline
        .as_deref()
        .map(caster_registry::Baseline::read)
        .transpose()
        .map_err(|e| CliError::usage(e.to_string()))?;
    let (report, traces) = if args.model_only {
        (None, Vec::new())
    } else {
        let (reports, traces) = scene_reports(args)?;
        (Some(caster_registry::validation_report(reports)), traces)
    };
    if let Some(r) = &report {
        writeln!(
            out,
            "\nWall-collision scenes in {} (analytic model vs Rapier {}):\n",
            args.dir.display(),
            caster_sim::RAPIER_VERSION
        )?;
        if args.verbose {
            write!(out, "{}", r.to_markdown())?;
        } else {
            write!(out, "{}", crate::validate_summary::screen(r))?;
        }
        write_reports(args, &checks, model_passed, r, out)?;
        write_traces(args, r, &traces)?;
    }
    let comparison = match (&baseline, &report) {
        (Some(b), Some(r)) => Some(crate::validate_verdict::gate(
            &args.out,
            args.baseline_threshold,
            args.verbose,
            b,
            r,
            out,
        )?),
        _ => None,
    };
    if let Some(path) = &args.junit {
        write_file(path, &crate::junit::junit(&checks, report.as_ref()))?;
        writeln!(out, "JUnit: {}", path.display())?;
    }
    let judged = crate::validate_verdict::Judged {
        checks: &checks,
        report: report.as_ref(),
        comparison: comparison.as_ref(),
        measured_too: args.judge_measured,
    };
    crate::validate_verdict::verdict(&judged, out)
}

/// The model cross-checks as a table.
fn print_checks(checks: &[Check], out: &mut dyn Write) -> Result<(), CliError> {
    writeln!(
        out,
        "Analytic model: the paper's formulation against an independent derivation"
    )?;
    writeln!(
        out,
        "({} steering configurations: Figs. 8–11 and a {GRID_STEP_DEG}° grid)\n",
        configurations().len()
    )?;
    writeln!(
        out,
        "  {:<30} {:<42} {:>6} {:>11} {:>9}  result",
        "check", "compared", "cases", "worst rel", "tol"
    )?;
    for c in checks {
        writeln!(
            out,
            "  {:<30} {:<42} {:>6} {:>11.3e} {:>9.1e}  {}",
            c.name,
            c.compared,
            c.cases,
            c.worst_rel_diff,
            c.tolerance,
            if c.passed { "pass" } else { "FAIL" }
        )?;
    }
    Ok(())
}

/// Every scene of the folder, recorded to `<out>/<scene>.rrd` if asked.
/// A scene whose `[engine] subject` selects only a subject this build
/// leaves out would run on nothing: say so, and how to build it.
fn refuse_unbuilt_subjects(
    args: &ValidateArgs,
    scenes: &[(String, caster_registry::Scene)],
    subjects: SubjectFilter,
) -> Result<(), CliError> {
    if subjects != SubjectFilter::All {
        // One subject named: the scenes that select it run on it, and no
        // other subject is started to find out whether it could run.
        return Ok(());
    }
    let here = subjects.here();
    let built =
        |scene: &caster_registry::Scene| here.iter().any(|s| scene.engine.subject.includes(s));
    match scenes.iter().find(|(_, scene)| !built(scene)) {
        None => Ok(()),
        Some((id, _)) => Err(CliError::usage(format!(
            "{}: `engine.subject` selects a subject this build does not have or cannot run: build with \
             `--features mujoco` after `scripts/install-mujoco.sh`, or run `scripts/install-pybullet.sh`, \
             `scripts/install-dart.sh`, `scripts/install-drake.sh` or `scripts/install-avian.sh` (docs/engines.md); available: {}",
            args.dir.join(format!("{id}.toml")).display(),
            here.join(", ")
        ))),
    }
}

/// Every scene run's report, and its trace (none when recording: the
/// recordings have every step).
fn scene_reports(args: &ValidateArgs) -> Result<(Vec<SceneReport>, Vec<Trace>), CliError> {
    let scenes: Vec<_> = load_scenes(&args.dir)
        .map_err(CliError::from_scene)?
        .into_iter()
        .map(|(id, s)| (id, crate::run_cmd::with_start(s, args.start)))
        .collect();
    if scenes.is_empty() {
        return Err(CliError::usage(format!(
            "no scene files (*.toml) in {}",
            args.dir.display()
        )));
    }
    let subjects = SubjectFilter::from_name(&args.subject)
        .map_err(|e| CliError::usage(format!("--subject: {e}")))?;
    refuse_unbuilt_subjects(args, &scenes, subjects)?;
    let threads = threads(args);
    // The settings files are read before any scene runs: a bad one is
    // bad input (exit 2), not a failed scene.
    caster_registry::Profiles::shipped().map_err(|e| CliError::usage(e.to_string()))?;
    let filter = Selection {
        subjects,
        profiles: args.settings,
    };
    if !args.rrd {
        let bar = progress_bar(filter.run_count(&scenes));
        let done = || bar.inc(1);
        let runs = caster_registry::run_subjects_traced(&scenes, threads, filter, &done);
        bar.finish_and_clear();
        return Ok(runs);
    }
    create_dir(&args.out)?;
    let failed = std::sync::Mutex::new(Vec::new());
    let reports = run_subjects_with(&scenes, threads, filter, |id, scene, subject| {
        // A measured subject's defaults get a recording of their own, named
        // as `record_scene_on` names it.
        let file = format!(
            "{}{}",
            caster_viewer::subject_recording_name(id, subject),
            scene.profile.profile.label_suffix()
        );
        let sink = caster_viewer::Sink::File(caster_viewer::rrd_path(&args.out, &file));
        let (report, recorded) = caster_viewer::record_scene_on(
            id,
            scene,
            subject,
            &sink,
            crate::run_cmd::RECORD_AFTER_IMPACT_S,
        );
        if let (Err(e), Ok(mut f)) = (recorded, failed.lock()) {
            f.push(format!("{id}: {e}"));
        }
        report
    });
    let failed = failed.into_inner().unwrap_or_default();
    if failed.is_empty() {
        Ok((reports, Vec::new()))
    } else {
        Err(CliError::io(format!(
            "recordings failed: {}",
            failed.join("; ")
        )))
    }
}

/// The progress line on standard error while the scenes run: drawn only
/// on a terminal (indicatif hides it otherwise, so logs and CI output stay
/// as they were), a few times a second.
fn progress_bar(runs: usize) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(runs as u64),
        indicatif::ProgressDrawTarget::stderr_with_hz(4),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "scene runs {pos}/{len} ({percent} %), elapsed {elapsed}, ETA {eta}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// `report.json`, `report.md` and the optional extra Markdown file.
fn write_reports(
    args: &ValidateArgs,
    checks: &[Check],
    model_passed: bool,
    r: &ValidationReport,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    create_dir(&args.out)?;
    let value = serde_json::json!({
        "passed": model_passed && r.passed(),
        "model_checks": checks,
        "summary": r.summary,
        "measured": r.measured,
        "scenes": r.scenes,
    });
    let json_path = args.out.join("report.json");
    let md_path = args.out.join("report.md");
    let json = serde_json::to_string_pretty(&value)
        .map_err(|e| CliError::internal(format!("cannot serialize the report: {e}")))?;
    write_file(&json_path, &(json + "\n"))?;
    write_file(&md_path, &r.to_markdown())?;
    if let Some(md) = &args.markdown {
        write_file(md, &r.to_markdown())?;
    }
    if let Some(path) = &args.engines_table {
        write_file(path, &engines_table_file(args, r))?;
        writeln!(out, "Engines table: {}", path.display())?;
    }
    writeln!(
        out,
        "\nReports: {} and {}",
        json_path.display(),
        md_path.display()
    )?;
    writeln!(
        out,
        "Site: `caster report --from {}` writes it, every subject, scene and replay (docs/report.md)",
        args.out.display()
    )?;
    Ok(())
}

/// `traces.json`: each scene run's time series (`caster_harness::trace`),
/// in `report.json`'s order, each named by its scene, subject and profile;
/// the report site plots them. Written only when the run kept them.
fn write_traces(
    args: &ValidateArgs,
    r: &ValidationReport,
    traces: &[Trace],
) -> Result<(), CliError> {
    let path = args.out.join("traces.json");
    if traces.len() != r.scenes.len() {
        // A recorded run keeps none: an older file would not belong to it.
        return match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(CliError::io(format!("{}: {e}", path.display())))
            }
            _ => Ok(()),
        };
    }
    let runs: Vec<serde_json::Value> = r
        .scenes
        .iter()
        .zip(traces)
        .map(|(s, t)| {
            serde_json::json!({
                "scene": s.scene,
                "subject": s.subject,
                "profile": s.profile.profile,
                "trace": t,
            })
        })
        .collect();
    let text = serde_json::to_string(&serde_json::json!({ "runs": runs }))
        .map_err(|e| CliError::internal(format!("cannot serialize the traces: {e}")))?;
    write_file(&path, &(text + "\n"))
}

/// The engines table with a header saying how it was made.
fn engines_table_file(args: &ValidateArgs, r: &ValidationReport) -> String {
    let known = caster_registry::known_facts();
    format!(
        "<!-- Written by `caster validate {} --engines-table FILE` (Rapier {}); do not edit by hand. -->\n\n\
         Scenes within their targets, each measured subject as the engine comes (`defaults`) and at the\n\
         best of its own settings that `caster tune` found on half the scenes (`best`; the held-out half\n\
         it never saw in parentheses): `docs/engines.md`, \"Defaults and best\".\n\n{}\n\
         Median and worst |error| per group of scenes, each measured subject under each profile.\n\
         A cell in parentheses is not that subject's reference for its own bounce\n\
         (Rapier's bounce is judged against the two-mass explanation, MuJoCo's against the exact\n\
         or spatial model: `docs/engines.md`); \"k of n\": the error exists for k of the group's n scenes.\n\n{}",
        args.dir.display(),
        caster_sim::RAPIER_VERSION,
        caster_registry::headline_table(&r.scenes, &known),
        caster_registry::engines_table(&r.scenes, &known)
    )
}
