//! What the site takes from the repository's `docs/`: the figures (the
//! reproduction of Section 5, the spatial model's, the frontier, the
//! sweeps' heat maps), the histories across releases and the findings
//! for the engines' developers, copied beside the pages so that the site
//! stands alone; and the figures page.

use std::path::{Path, PathBuf};

use crate::ReportError;
use crate::html::{Page, esc};

/// What was found under `docs/`.
#[derive(Debug, Default)]
pub struct Docs {
    /// Figures, as paths under `docs/figures/` (`frontier.svg`,
    /// `sweeps/x.svg`), sorted.
    pub figures: Vec<String>,
    /// The findings: file stem and its title (the first heading), sorted.
    pub upstream: Vec<(String, String)>,
    /// The subjects with a history (`docs/history/<subject>.svg`).
    pub histories: Vec<String>,
    /// The Markdown pages shown as text (`docs/<stem>.md`), sorted.
    pub pages: Vec<String>,
    /// The frontier's rows (`docs/frontier.md`, as `caster frontier`
    /// writes its table).
    pub frontier: Vec<FrontierRow>,
}

/// One row of the frontier: a subject at one time step.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontierRow {
    /// The subject.
    pub subject: String,
    /// The time step (s).
    pub dt_s: f64,
    /// Median |impulse error| (%).
    pub median_pct: f64,
    /// Worst |impulse error| (%).
    pub worst_pct: f64,
    /// Cost per scene from rest (µs).
    pub per_scene_us: f64,
}

/// The rows of the frontier's table: `| subject | dt (s) | passed |
/// median (%) | worst (%) | worst twist (%) | no error | per scene (µs) |
/// coming to rest (ms) |`; a row that does not read is left out.
fn frontier_rows(md: &str) -> Vec<FrontierRow> {
    md.lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line
                .trim()
                .trim_matches('|')
                .split('|')
                .map(str::trim)
                .collect();
            if cells.len() != 9 {
                return None;
            }
            let n = |k: usize| cells[k].parse::<f64>().ok();
            Some(FrontierRow {
                subject: cells[0].to_owned(),
                dt_s: n(1)?,
                median_pct: n(3)?,
                worst_pct: n(4)?,
                per_scene_us: n(7)?,
            })
        })
        .collect()
}

impl Docs {
    /// Whether `docs/figures/<name>` was found.
    #[must_use]
    pub fn has_figure(&self, name: &str) -> bool {
        self.figures.iter().any(|f| f == name)
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_owned(),
        source,
    }
}

/// The files of `dir` whose names end in `ext`, sorted (none when `dir`
/// does not exist).
fn files(dir: &Path, ext: &str) -> Result<Vec<PathBuf>, ReportError> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let path = entry.map_err(io(dir))?.path();
        if path.is_file() && path.extension().is_some_and(|e| e == ext) {
            out.push(path);
        }
    }
    out.sort();
    Ok(out)
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn copy(from: &Path, to: &Path) -> Result<(), ReportError> {
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    std::fs::copy(from, to).map_err(io(from))?;
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<(), ReportError> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    std::fs::write(path, text).map_err(io(path))
}

/// A Markdown file as a page of its text (its first heading the title).
fn text_page(md: &str, fallback_title: &str) -> String {
    let title = md
        .lines()
        .find_map(|l| l.strip_prefix("# "))
        .unwrap_or(fallback_title);
    let mut page = Page::new(title, 1);
    page.push(&format!("<pre class=\"doc\">{}</pre>\n", esc(md)));
    page.finish()
}

/// Copy what the site shows from `docs` into `out`; a missing `docs`
/// gives a site without them.
///
/// # Errors
/// A file that cannot be read or written.
pub fn gather(docs: &Path, out: &Path) -> Result<Docs, ReportError> {
    let mut found = Docs::default();
    let figures = docs.join("figures");
    for sub in ["", "sweeps"] {
        for f in files(&figures.join(sub), "svg")? {
            let name = if sub.is_empty() {
                format!("{}.svg", stem(&f))
            } else {
                format!("{sub}/{}.svg", stem(&f))
            };
            copy(&f, &out.join("figures").join(&name))?;
            found.figures.push(name);
        }
    }
    for f in files(&docs.join("history"), "svg")? {
        let subject = stem(&f);
        copy(&f, &out.join("history").join(format!("{subject}.svg")))?;
        let md = docs.join("history").join(format!("{subject}.md"));
        let text = std::fs::read_to_string(&md).map_err(io(&md))?;
        write(
            &out.join("history").join(format!("{subject}.html")),
            &text_page(&text, &subject),
        )?;
        found.histories.push(subject);
    }
    for f in files(&docs.join("upstream"), "md")? {
        let text = std::fs::read_to_string(&f).map_err(io(&f))?;
        let name = stem(&f);
        let title = text
            .lines()
            .find_map(|l| l.strip_prefix("# "))
            .unwrap_or(&name)
            .to_owned();
        write(
            &out.join("upstream").join(format!("{name}.html")),
            &text_page(&text, &name),
        )?;
        found.upstream.push((name, title));
    }
    if let Ok(md) = std::fs::read_to_string(docs.join("frontier.md")) {
        found.frontier = frontier_rows(&md);
    }
    for f in files(docs, "md")? {
        let text = std::fs::read_to_string(&f).map_err(io(&f))?;
        let name = stem(&f);
        write(
            &out.join("docs").join(format!("{name}.html")),
            &text_page(&text, &name),
        )?;
        found.pages.push(name);
    }
    Ok(found)
}

/// The sections of the figures page: a title, the document that explains
/// them, and which figures (by their path's start).
const SECTIONS: [(&str, &str, &[&str]); 5] = [
    (
        "The paper's Section 5, reproduced",
        "reproduction",
        &["fig0", "fig1", "tracking", "singularity"],
    ),
    ("The spatial impact model", "spatial", &["spatial-"]),
    ("Speed against accuracy", "frontier", &["frontier"]),
    (
        "Sweeps over the configuration space",
        "sweeps",
        &["sweeps/"],
    ),
    ("Every engine across its releases", "", &[]),
];

/// `figures.html`.
#[must_use]
pub fn figures_page(docs: &Docs) -> String {
    let mut page = Page::new("Figures", 0);
    for (title, doc, starts) in SECTIONS {
        page.push(&format!("<h2>{}</h2>\n", esc(title)));
        if docs.pages.iter().any(|p| p == doc) {
            page.push(&format!(
                "<p>Explained in <a href=\"docs/{doc}.html\">docs/{doc}.md</a>.</p>\n"
            ));
        }
        let shown: Vec<String> = if starts.is_empty() {
            docs.histories
                .iter()
                .map(|h| format!("history/{h}.svg"))
                .collect()
        } else {
            docs.figures
                .iter()
                .filter(|f| starts.iter().any(|s| f.starts_with(s)))
                .map(|f| format!("figures/{f}"))
                .collect()
        };
        if shown.is_empty() {
            page.push("<p class=\"empty\">none in this checkout's docs/</p>\n");
        }
        for f in shown {
            page.push(&format!(
                "<figure><img src=\"{0}\" alt=\"{0}\"><figcaption><code>{0}</code></figcaption></figure>\n",
                esc(&f)
            ));
        }
    }
    page.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frontier_table_reads_row_by_row() {
        let md = "| subject | dt (s) | passed | median impulse error (%) | worst impulse error (%) | worst twist error (%) | no error (scenes) | per scene from rest (µs) | coming to rest (ms) |\n\
                  |---|---|---|---|---|---|---|---|---|\n\
                  | dart | 0.0005 | 10/12 | 0.046 | 0.442 | 1.159 | 0 | 7529 | 236.4 |\n- a note\n";
        let rows = frontier_rows(md);
        assert_eq!(rows.len(), 1, "the heading and the rule are not rows");
        assert_eq!(rows[0].subject, "dart");
        assert_eq!(
            (rows[0].dt_s, rows[0].worst_pct, rows[0].per_scene_us),
            (0.0005, 0.442, 7529.0)
        );
    }
}
