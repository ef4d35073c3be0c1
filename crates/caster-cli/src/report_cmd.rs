//! `caster report`: the static site of a validation run (`caster-report`).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use crate::CliError;

/// The environment variable naming Rerun's web viewer's folder, as
/// `scripts/install-rerun-web-viewer.sh --env` prints it.
pub const WEB_VIEWER_ENV: &str = "CASTER_RERUN_WEB_VIEWER";

/// Arguments of `caster report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The validation run's folder: its `report.json`, and its recordings
    /// (`<scene>.rrd`, `<scene>@<subject>.rrd`) for the replays.
    #[arg(long, value_name = "DIR", default_value = "target/validation")]
    from: PathBuf,
    /// Where the site goes (cleared first if it is an earlier site).
    #[arg(long, value_name = "DIR", default_value = "target/report")]
    out: PathBuf,
    /// The repository's docs (figures, histories, findings).
    #[arg(long, value_name = "DIR", default_value = "docs")]
    docs: PathBuf,
    /// Rerun's web viewer (`scripts/install-rerun-web-viewer.sh`); by
    /// default `$CASTER_RERUN_WEB_VIEWER`, else the script's own folder
    /// (`target/rerun-web-viewer-<version>`) if it is there. Without it the
    /// replays are listed for the native viewer.
    #[arg(long, value_name = "DIR")]
    web_viewer: Option<PathBuf>,
}

/// Run `caster report`.
pub fn run(args: &ReportArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let version = caster_viewer::sdk_version();
    // The flag, the environment, or where the install script puts it by
    // default (run from the repository's root).
    let installed = PathBuf::from(format!("target/rerun-web-viewer-{version}"));
    let viewer = args
        .web_viewer
        .clone()
        .or_else(|| std::env::var_os(WEB_VIEWER_ENV).map(PathBuf::from))
        .or_else(|| {
            installed
                .join(caster_report::VIEWER_SCRIPT)
                .is_file()
                .then_some(installed)
        })
        .map(|dir| (dir, version));
    let input = caster_report::SiteInput {
        report: args.from.join("report.json"),
        docs: args.docs.clone(),
        out: args.out.clone(),
        viewer,
        known: caster_registry::known_facts(),
    };
    let site = caster_report::write_site(&input).map_err(|e| match e {
        caster_report::ReportError::Io { .. } => CliError::io(e.to_string()),
        _ => CliError::usage(e.to_string()),
    })?;
    let w = |e: std::io::Error| CliError::io(format!("cannot write the output: {e}"));
    writeln!(
        out,
        "Site: {} ({} pages: {} scenes, {} subjects; {} replays{})",
        site.index.display(),
        site.pages,
        site.scenes,
        site.subjects,
        site.replays,
        if site.viewer {
            ", in Rerun's web viewer"
        } else if site.replays > 0 {
            "; no web viewer: scripts/install-rerun-web-viewer.sh"
        } else {
            ""
        }
    )
    .map_err(w)?;
    writeln!(
        out,
        "Open it in a browser, or publish the folder on any static host (docs/report.md)."
    )
    .map_err(w)?;
    Ok(())
}
