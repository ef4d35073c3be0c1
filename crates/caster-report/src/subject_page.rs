//! A page per subject (`subjects/<name>.html`): what it is, each settings
//! profile's options and its runs group by group, its findings for the
//! engine's developers, its history across releases and the frontier.

use caster_plot::{Plot, Series};

use crate::docs::{Docs, FrontierRow};
use crate::html::{Page, RUN_HEADINGS, Table, esc, file_name, run_cells};
use crate::overview::Column;
use crate::read::Run;
use caster_harness::group::Group;

/// The page of the subject whose columns (one per profile) are given.
#[must_use]
pub fn subject_page(columns: &[&Column<'_>], docs: &Docs) -> String {
    let Some(first) = columns.first() else {
        return String::new();
    };
    let name = &first.facts.name;
    let mut page = Page::new(name, 1);
    let engine = first.runs.first().map_or("—", |r| r.engine.as_str());
    page.push(&format!(
        "<p>Engine: <strong>{}</strong>. {}</p>\n",
        esc(engine),
        if first.facts.judged {
            "Judged: its failures fail the run; it runs as the scenes state.".to_owned()
        } else {
            format!(
                "Measured: {}",
                esc(first.facts.measured_because.as_deref().unwrap_or(""))
            )
        }
    ));
    for c in columns {
        profile_section(&mut page, c);
    }
    findings(&mut page, name, docs);
    history(&mut page, name, docs);
    frontier(&mut page, name, docs);
    page.finish()
}

/// The subject's own frontier curve (its rows of `docs/frontier.md`:
/// median and worst error against the time step), beside every
/// subject's figure.
fn frontier(page: &mut Page, subject: &str, docs: &Docs) {
    let rows: Vec<&FrontierRow> = docs
        .frontier
        .iter()
        .filter(|r| r.subject == subject)
        .collect();
    if rows.is_empty() && !docs.has_figure("frontier.svg") {
        return;
    }
    page.push("<h2>Speed against accuracy</h2>\n");
    if !rows.is_empty() {
        let series = |name: &str, color: &'static str, f: fn(&FrontierRow) -> f64| Series {
            name: name.to_owned(),
            points: rows.iter().map(|r| (r.dt_s * 1e6, f(r))).collect(),
            color,
            markers: false,
        };
        let plot = Plot {
            title: format!("{subject}: impulse error against the time step"),
            x_label: "dt (µs)".to_owned(),
            y_label: "|impulse error| (%)".to_owned(),
            series: vec![
                series("median", "#1f77b4", |r| r.median_pct),
                series("worst", "#d62728", |r| r.worst_pct),
            ],
            equal_aspect: false,
        };
        let costs: Vec<String> = rows
            .iter()
            .map(|r| {
                format!(
                    "{:.0} µs a scene at dt = {} µs",
                    r.per_scene_us,
                    r.dt_s * 1e6
                )
            })
            .collect();
        page.push(&format!(
            "<figure>{}<figcaption>Figs. 8–11 at five time steps (docs/frontier.md): {}.</figcaption></figure>\n",
            plot.to_svg(),
            esc(&costs.join("; "))
        ));
    }
    if docs.has_figure("frontier.svg") {
        page.push(
            "<figure><img src=\"../figures/frontier.svg\" alt=\"the frontier: error against cost, every subject\">\
             <figcaption>Every subject's frontier: error against measured cost at several time steps.</figcaption></figure>\n",
        );
    }
}

fn profile_section(page: &mut Page, c: &Column<'_>) {
    let (p, n) = c.passed();
    page.push(&format!(
        "<h2 id=\"{}\">{}: {p} of {n} scene runs within the targets</h2>\n",
        c.profile,
        esc(&c.title())
    ));
    let options = c
        .runs
        .first()
        .map(|r| r.options.clone())
        .unwrap_or_default();
    if options.is_empty() {
        page.push(&format!(
            "<p>Options set: none ({}).</p>\n",
            if c.facts.judged {
                "it runs as the scenes state"
            } else {
                "the engine as it comes, only the scene's physics set"
            }
        ));
    } else {
        let mut t = Table::new(&["option", "value"]);
        for (k, v) in &options {
            t.row(vec![
                format!("<code>{}</code>", esc(k)),
                format!("<code>{}</code>", esc(v)),
            ]);
        }
        page.push("<p>Options set over the engine's defaults:</p>\n");
        page.push(&t.to_html("none"));
    }
    for g in Group::ALL {
        let runs: Vec<&&Run> = c.runs.iter().filter(|r| r.group == g).collect();
        if runs.is_empty() {
            continue;
        }
        let within = runs.iter().filter(|r| r.passed).count();
        page.push(&format!(
            "<h3 id=\"{}-{}\">{}: {within} of {}</h3>\n",
            c.profile,
            g.id(),
            esc(g.label()),
            runs.len()
        ));
        page.push(&runs_table(page.root(), &runs).to_html("no runs"));
    }
}

/// The runs of one group: scene, verdict, impulses, error, tolerance and
/// the first failure.
fn runs_table(root: &str, runs: &[&&Run]) -> Table {
    let mut head = vec!["scene"];
    head.extend(RUN_HEADINGS);
    head.push("first failure");
    let mut t = Table::new(&head);
    for r in runs {
        let mut row = vec![format!(
            "<a href=\"{root}scenes/{}.html\">{}</a>",
            file_name(&r.scene),
            esc(&r.scene)
        )];
        row.extend(run_cells(root, r));
        row.push(
            r.failures
                .first()
                .map_or(String::new(), |f| esc(first_line(f))),
        );
        t.row(row);
    }
    t
}

/// The first line of a failure, at most 200 characters.
pub(crate) fn first_line(f: &str) -> &str {
    let line = f.lines().next().unwrap_or("");
    match line.char_indices().nth(200) {
        Some((i, _)) => &line[..i],
        None => line,
    }
}

/// The engine's findings (`docs/upstream/`, by the engine's name).
fn findings(page: &mut Page, subject: &str, docs: &Docs) {
    let engine = subject.split('-').next().unwrap_or(subject);
    let mut prefixes = vec![format!("{engine}-")];
    if engine == "rapier" {
        // Rapier's collision library's finding is Rapier's users' too.
        prefixes.push("parry-".to_owned());
    }
    let found: Vec<&(String, String)> = docs
        .upstream
        .iter()
        .filter(|(file, _)| prefixes.iter().any(|p| file.starts_with(p.as_str())))
        .collect();
    page.push("<h2>Findings for the engine's developers</h2>\n");
    if found.is_empty() {
        page.push("<p class=\"empty\">none filed</p>\n");
        return;
    }
    page.push("<ul>\n");
    for (file, title) in found {
        page.push(&format!(
            "<li><a href=\"../upstream/{}.html\">{}</a></li>\n",
            esc(file),
            esc(title)
        ));
    }
    page.push("</ul>\n");
}

fn history(page: &mut Page, subject: &str, docs: &Docs) {
    if !docs.histories.iter().any(|h| h == subject) {
        return;
    }
    page.push(&format!(
        "<h2>Across releases</h2>\n<figure><img src=\"../history/{0}.svg\" alt=\"{0}: scenes within the targets by release\">\
         <figcaption>Scenes within the targets by release (<a href=\"../history/{0}.html\">the table and every change</a>, \
         generated by <code>caster history</code>).</figcaption></figure>\n",
        esc(subject)
    ));
}
