//! # caster-report
//!
//! The report site (`caster report`): one static site, written from a
//! validation run's `report.json`, that a person opens from the file
//! system or any static host, with nothing fetched from the internet:
//!
//! - `index.html`, every subject and settings profile against every group
//!   of scenes, coloured against the scenes' own tolerances, with the
//!   scenes within the targets (all and on the held-out half);
//! - `subjects/<name>.html`, each subject's settings, its runs group by
//!   group, its findings (`docs/upstream/`), its history across releases,
//!   the frontier;
//! - `scenes/<id>.html`, each scene: what it is, its reference (or why it
//!   is judged by its residuals), every subject's numbers side by side,
//!   the residuals law by law against their tolerances, the errors as a
//!   figure and the 3D replay in Rerun's own web viewer where the run made
//!   a recording;
//! - `figures.html`, the sweeps, the frontier, the histories and the
//!   reproduction of Section 5 (from `docs/`);
//! - `field.html`, which every number links to: the `report.json` field
//!   it came from (`data-ptr` on the number holds its JSON pointer).
//!
//! It reads the JSON, not the harness's types, as the regression gate
//! does, and names no engine: what each subject is comes from the
//! registry's facts, passed in. `docs/report.md` says how to build, open
//! and publish it; `tests/browser/` loads every page in Chromium.
#![warn(missing_docs)]

use std::path::{Path, PathBuf};

use caster_subject::SubjectFacts;

mod assets;
mod data;
mod docs;
mod html;
mod overview;
mod read;
mod replay;
mod scene_page;
mod subject_page;
mod traces;

pub use caster_harness::group::Group;
pub use read::{Report, Run};
pub use replay::{VIEWER_SCRIPT, VIEWER_VERSION_FILE};

/// The file that marks a folder as a site this crate wrote, so that
/// writing it again may clear it (and never a folder it did not write).
pub const SITE_MARKER: &str = ".caster-report";

/// What a site is made from.
#[derive(Debug, Clone)]
pub struct SiteInput {
    /// The validation run's `report.json`; its recordings are beside it.
    pub report: PathBuf,
    /// The repository's `docs/` (figures, histories, findings).
    pub docs: PathBuf,
    /// Where the site goes.
    pub out: PathBuf,
    /// Rerun's web viewer (the install script's folder) and the version it
    /// must be, if the replays are to play in the pages.
    pub viewer: Option<(PathBuf, String)>,
    /// What each subject is (the registry's facts).
    pub known: Vec<SubjectFacts>,
}

/// What was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SiteSummary {
    /// The overview page.
    pub index: PathBuf,
    /// Pages written.
    pub pages: usize,
    /// Scene pages.
    pub scenes: usize,
    /// Subject pages.
    pub subjects: usize,
    /// Recordings in the site.
    pub replays: usize,
    /// Whether Rerun's web viewer is in the site.
    pub viewer: bool,
}

/// Why a site could not be written, naming the file and, for a report
/// that does not read, the key.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file that cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The report is not JSON.
    #[error("{}: not a report.json (line {line}, column {column}): {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Where.
        line: usize,
        /// Where.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// A field the site reads is missing or of the wrong type.
    #[error("{}: `{key}`: expected {expected}", path.display())]
    Field {
        /// The file.
        path: PathBuf,
        /// The key, as a path into the JSON (`scenes[3].passed`).
        key: String,
        /// What was expected there.
        expected: &'static str,
    },
    /// The output folder has files this crate did not write.
    #[error("{}: not empty and not a report site (no {SITE_MARKER}): choose another --out or remove it", path.display())]
    NotASite {
        /// The folder.
        path: PathBuf,
    },
    /// The web viewer is of another version than the recordings'.
    #[error("{}: Rerun's web viewer is {found}, the recordings are written by the SDK {expected}: run scripts/install-rerun-web-viewer.sh", path.display())]
    ViewerVersion {
        /// Its version file.
        path: PathBuf,
        /// The version found.
        found: String,
        /// The version needed.
        expected: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Clear `out` if it is an earlier site (or create it).
fn prepare(out: &Path) -> Result<(), ReportError> {
    if out.exists() {
        let empty = std::fs::read_dir(out).map_err(io(out))?.next().is_none();
        if !empty && !out.join(SITE_MARKER).is_file() {
            return Err(ReportError::NotASite {
                path: out.to_owned(),
            });
        }
        std::fs::remove_dir_all(out).map_err(io(out))?;
    }
    std::fs::create_dir_all(out).map_err(io(out))?;
    std::fs::write(out.join(SITE_MARKER), "written by caster report\n").map_err(io(out))
}

fn write(out: &Path, rel: &str, text: &str, pages: &mut usize) -> Result<(), ReportError> {
    let path = out.join(rel);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    std::fs::write(&path, text).map_err(io(&path))?;
    if rel.ends_with(".html") {
        *pages += 1;
    }
    Ok(())
}

/// The site's own style and scripts, the data the field page reads, and
/// the field page.
fn write_static(out: &Path, report: &Report, pages: &mut usize) -> Result<(), ReportError> {
    write(out, "assets/site.css", assets::SITE_CSS, pages)?;
    write(out, "assets/site.js", assets::SITE_JS, pages)?;
    let field_js = assets::FIELD_JS.replace("__CHUNK__", &data::RUNS_PER_FILE.to_string());
    write(out, "assets/field.js", &field_js, pages)?;
    write(out, "assets/replay.js", assets::REPLAY_JS, pages)?;
    data::write_data(&report.raw_runs, out)?;
    write(out, "field.html", &data::field_page(), pages)
}

/// A page per subject (its columns are adjacent); how many.
fn write_subject_pages(
    out: &Path,
    columns: &[overview::Column<'_>],
    docs: &docs::Docs,
    pages: &mut usize,
) -> Result<usize, ReportError> {
    let mut subjects: Vec<&str> = columns.iter().map(|c| c.facts.name.as_str()).collect();
    subjects.dedup();
    for name in &subjects {
        let mine: Vec<&overview::Column<'_>> =
            columns.iter().filter(|c| c.facts.name == *name).collect();
        let page = subject_page::subject_page(&mine, docs);
        let rel = format!("subjects/{}.html", html::file_name(name));
        write(out, &rel, &page, pages)?;
    }
    Ok(subjects.len())
}

/// One scene's plots against time, written beside its page; their names.
fn write_scene_plots(
    out: &Path,
    s: &scene_page::SceneRuns<'_>,
    traces: &[caster_harness::trace::Trace],
    pages: &mut usize,
) -> Result<Vec<String>, ReportError> {
    let named: Vec<(String, &Run)> = s
        .runs
        .iter()
        .map(|(title, _, run)| (title.clone(), *run))
        .collect();
    let mut plots = Vec::new();
    for (k, svg) in traces::scene_plots(&named, traces).iter().enumerate() {
        let name = format!("{}.{}.svg", html::file_name(s.scene), traces::PLOT_NAMES[k]);
        write(out, &format!("scenes/{name}"), svg, pages)?;
        plots.push(name);
    }
    Ok(plots)
}

/// A page per scene, with its plots and replays, and the list of scenes;
/// how many replays.
fn write_scene_pages(
    input: &SiteInput,
    report: &Report,
    columns: &[overview::Column<'_>],
    viewer: bool,
    pages: &mut usize,
) -> Result<usize, ReportError> {
    let out = &input.out;
    let reportdir = input.report.parent().unwrap_or(Path::new("."));
    let ids = report.scenes();
    let scenes: Vec<scene_page::SceneRuns<'_>> = ids
        .iter()
        .map(|id| scene_page::SceneRuns::of(id, columns))
        .collect();
    let traces = traces::read_traces(&reportdir.join("traces.json"), report)?;
    let mut replays = 0;
    for s in &scenes {
        let plots = match &traces {
            Some(traces) => write_scene_plots(out, s, traces, pages)?,
            None => Vec::new(),
        };
        let mut labels = Vec::new();
        for (_, judged, run) in &s.runs {
            let label = run.label(*judged);
            if replay::write_replay(reportdir, &label, out)? {
                labels.push(label);
            }
        }
        replays += labels.len();
        let page = scene_page::scene_page(s, &plots, &labels, viewer);
        let rel = format!("scenes/{}.html", html::file_name(s.scene));
        write(out, &rel, &page, pages)?;
    }
    write(out, "scenes.html", &scene_page::scenes_page(&scenes), pages)?;
    Ok(replays)
}

/// Write the site.
///
/// # Errors
/// The report does not read (the file and key named), a file cannot be
/// read or written, the output folder is not a site, or the viewer is of
/// the wrong version.
pub fn write_site(input: &SiteInput) -> Result<SiteSummary, ReportError> {
    let report = Report::read(&input.report)?;
    let out = &input.out;
    prepare(out)?;
    let mut pages = 0;
    write_static(out, &report, &mut pages)?;
    let docs = docs::gather(&input.docs, out)?;
    pages += docs.histories.len() + docs.upstream.len() + docs.pages.len();
    write(out, "figures.html", &docs::figures_page(&docs), &mut pages)?;
    let viewer = match &input.viewer {
        Some((dir, version)) => {
            replay::install_viewer(dir, version, out)?;
            true
        }
        None => false,
    };
    let columns = overview::columns(&report, &input.known);
    let index = overview::index_page(&report, &columns);
    write(out, "index.html", &index, &mut pages)?;
    let list = overview::subjects_page(&columns);
    write(out, "subjects.html", &list, &mut pages)?;
    let subjects = write_subject_pages(out, &columns, &docs, &mut pages)?;
    let replays = write_scene_pages(input, &report, &columns, viewer, &mut pages)?;
    Ok(SiteSummary {
        index: out.join("index.html"),
        pages,
        scenes: report.scenes().len(),
        subjects,
        replays,
        viewer,
    })
}
