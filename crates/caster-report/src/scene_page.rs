//! A page per scene (`scenes/<id>.html`): what it is and its reference,
//! every subject's numbers side by side, the residuals law by law against
//! their tolerances, the errors as a figure, and the 3D replay in Rerun's
//! web viewer where a recording was made; and the list of scenes.

use std::fmt::Write;

use caster_harness::consistency::IMPACT_LAWS;
use caster_subject::Precision;

use crate::html::{
    Format, Page, RUN_HEADINGS, Table, error_cell, esc, file_name, number, run_cells,
};
use crate::overview::Column;
use crate::read::Run;
use crate::subject_page::first_line;

/// The runs of one scene, in the overview's column order, each with its
/// column's title and whether its subject is judged.
#[derive(Debug)]
pub struct SceneRuns<'a> {
    /// The scene id.
    pub scene: &'a str,
    /// `(column title, judged, run)`.
    pub runs: Vec<(String, bool, &'a Run)>,
}

impl<'a> SceneRuns<'a> {
    /// The runs of `scene` in `columns`.
    #[must_use]
    pub fn of(scene: &'a str, columns: &'a [Column<'a>]) -> Self {
        let runs = columns
            .iter()
            .flat_map(|c| {
                c.runs
                    .iter()
                    .filter(|r| r.scene == scene)
                    .map(|r| (c.title(), c.facts.judged, *r))
            })
            .collect();
        Self { scene, runs }
    }
}

/// The page; `replays` are the recordings of this scene the site has
/// (their labels), `viewer` whether Rerun's web viewer is in the site.
#[must_use]
pub fn scene_page(s: &SceneRuns<'_>, plots: &[String], replays: &[String], viewer: bool) -> String {
    let mut page = Page::new(s.scene, 1);
    let Some((_, _, first)) = s.runs.first() else {
        return page.finish();
    };
    page.push(&format!(
        "<p>{}</p>\n<p>Group: {}.</p>\n",
        esc(&first.description),
        esc(first.group.label())
    ));
    page.push(&reference_text(s));
    page.push("<h2>Every subject</h2>\n");
    page.push(&side_by_side(s).to_html("no runs"));
    page.push("<h2>The impulse error by subject</h2>\n");
    page.push(&error_figure(s));
    page.push("<h2>Against time</h2>\n");
    if plots.is_empty() {
        page.push("<p class=\"empty\">No time series: this run kept none (<code>caster validate</code> writes <code>traces.json</code> unless it records \
                   every scene with <code>--rrd</code>, whose recordings have every step).</p>\n");
    }
    for p in plots {
        page.push(&format!(
            "<figure><img src=\"{0}\" alt=\"{0}\"><figcaption>From 10 ms before the first contact to the end of the run, every subject.</figcaption></figure>\n",
            esc(p)
        ));
    }
    page.push("<h2>Residuals, law by law</h2>\n");
    page.push(
        &residuals_table(s).to_html(
            "no residuals: no run of this scene reached an impact they could be measured on",
        ),
    );
    replay_section(&mut page, replays, viewer);
    page.finish()
}

fn reference_text(s: &SceneRuns<'_>) -> String {
    let with_reference = s.runs.iter().find_map(|(_, _, r)| r.reference.as_ref());
    let why_not = s
        .runs
        .iter()
        .find_map(|(_, _, r)| r.no_reference.as_deref());
    match (with_reference, why_not) {
        (Some((j, model)), _) => format!(
            "<p>Reference: the <strong>{}</strong> model, a wall impulse of {j:.4} N·s (each run's own, from the \
             state it reached before the impact, is in its row).</p>\n",
            esc(model)
        ),
        (None, Some(why)) => format!(
            "<p>Judged by its residuals: no exact model covers it ({}). Each run keeps the impact laws below \
             within their tolerances or fails.</p>\n",
            esc(why)
        ),
        (None, None) => "<p>No run of this scene has a reference impulse.</p>\n".to_owned(),
    }
}

fn side_by_side(s: &SceneRuns<'_>) -> Table {
    let mut head = vec!["subject"];
    head.extend(RUN_HEADINGS);
    head.extend(["twist error", "first failure"]);
    let mut t = Table::new(&head);
    let root = "../";
    for (title, _, r) in &s.runs {
        let mut row = vec![format!(
            "<a href=\"{root}subjects/{}.html#{}\">{}</a>",
            file_name(&r.subject),
            r.profile,
            esc(title)
        )];
        row.extend(run_cells(root, r));
        row.push(r.twist_error.map_or("—".to_owned(), |e| {
            format!(
                "{}&nbsp;%",
                number(root, &r.pointer("twist_rel_error"), e, Format::Percent(3))
            )
        }));
        row.push(
            r.failures
                .first()
                .map_or(String::new(), |f| esc(first_line(f))),
        );
        t.row(row);
    }
    t
}

/// Laws as rows, runs as columns: each residual against the law's
/// tolerance (`ok` kept, `bad` broken).
fn residuals_table(s: &SceneRuns<'_>) -> Table {
    let measured: Vec<&(String, bool, &Run)> = s
        .runs
        .iter()
        .filter(|(_, _, r)| !r.residuals.is_empty())
        .collect();
    let mut head = vec!["law".to_owned(), "tolerance".to_owned()];
    head.extend(measured.iter().map(|(t, _, _)| esc(t)));
    let head: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut t = Table::new(&head);
    if measured.is_empty() {
        return t;
    }
    let f32 = measured
        .iter()
        .any(|(_, _, r)| r.precision == Precision::Float32);
    for law in IMPACT_LAWS {
        let mut tolerance = format!("{:e}", law.tolerance());
        let at_f32 = law.tolerance_at(Precision::Float32);
        if f32 && at_f32 != law.tolerance() {
            tolerance += &format!(" (float32 engines: {at_f32:e})");
        }
        let mut row = vec![law.name().to_owned(), tolerance];
        for (_, _, r) in &measured {
            row.push(match r.residuals.iter().find(|(l, _)| *l == law) {
                None => "<td class=\"none\">—</td>".to_owned(),
                Some((_, v)) => format!(
                    "<td class=\"{}\">{}</td>",
                    if law.keeps_at(*v, r.precision) {
                        "ok"
                    } else {
                        "bad"
                    },
                    number(
                        "../",
                        &r.pointer(&format!("residuals/{}", law.report_key())),
                        *v,
                        Format::Exp(2)
                    )
                ),
            });
        }
        t.row(row);
    }
    t
}

/// Horizontal bars of |impulse error| per run, the run's tolerance as a
/// tick, on a log scale from 1e-5 to 1 (an SVG in the page).
fn error_figure(s: &SceneRuns<'_>) -> String {
    let rows: Vec<(&str, f64, f64, bool)> = s
        .runs
        .iter()
        .filter_map(|(t, _, r)| Some((t.as_str(), r.error()?.abs(), r.impulse_tolerance, r.passed)))
        .collect();
    if rows.is_empty() {
        return "<p class=\"empty\">no run has an error from a reference to show</p>\n".to_owned();
    }
    let (label_w, bar_w, row_h) = (230.0, 520.0, 20.0);
    let x = |v: f64| label_w + bar_w * ((v.max(1e-5).log10() + 5.0) / 5.0).clamp(0.0, 1.0);
    let height = row_h * rows.len() as f64 + 34.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"errors\" width=\"{}\" height=\"{height}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n",
        label_w + bar_w + 20.0
    );
    for (k, (title, e, tol, passed)) in rows.iter().enumerate() {
        let y = row_h * k as f64 + 4.0;
        let colour = if *passed { "#5aa469" } else { "#d9534f" };
        let _ = writeln!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\
             <rect x=\"{label_w}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{colour}\"/>\
             <line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{y:.1}\" y2=\"{:.1}\" stroke=\"black\" stroke-width=\"2\"/>",
            label_w - 6.0,
            y + 13.0,
            esc(title),
            x(*e) - label_w,
            row_h - 5.0,
            x(*tol),
            x(*tol),
            y + row_h - 5.0
        );
    }
    let base = row_h * rows.len() as f64 + 8.0;
    for p in 0..=5 {
        let v = 10f64.powi(p - 5);
        let _ = writeln!(
            svg,
            "<line x1=\"{0:.1}\" x2=\"{0:.1}\" y1=\"{base:.1}\" y2=\"{1:.1}\" stroke=\"#888\"/>\
             <text x=\"{0:.1}\" y=\"{2:.1}\" text-anchor=\"middle\">{3}</text>",
            x(v),
            base + 5.0,
            base + 18.0,
            if p == 5 {
                "100 %".to_owned()
            } else {
                format!("1e{}", p - 5)
            }
        );
    }
    svg.push_str("</svg>\n<p class=\"muted\">|impulse error| from the reference (log scale), green within the targets, red not; the black tick is the run's tolerance.</p>\n");
    svg
}

fn replay_section(page: &mut Page, replays: &[String], viewer: bool) {
    page.push("<h2>The impact in 3D</h2>\n");
    if replays.is_empty() {
        page.push("<p class=\"empty\">No recording of this scene: <code>caster validate --rrd</code> (or \
                   <code>caster run SCENE --rrd target/validation/&lt;label&gt;.rrd</code>) makes one, and \
                   <code>caster report</code> puts it here.</p>\n");
        return;
    }
    if !viewer {
        page.push("<p class=\"empty\">Rerun's web viewer is not in this site: run <code>scripts/install-rerun-web-viewer.sh</code> \
                   and <code>caster report</code> again. The recordings, for the native viewer (<code>rerun FILE</code>):</p>\n<ul>\n");
        for r in replays {
            page.push(&format!("<li>{}.rrd</li>\n", esc(r)));
        }
        page.push("</ul>\n");
        return;
    }
    page.push("<p><label>Recording: <select id=\"recording\">");
    for r in replays {
        page.push(&format!("<option value=\"{0}\">{0}</option>", esc(r)));
    }
    page.push("</select></label> <span class=\"muted\">Rerun's own web viewer, at the SDK's version, with the native viewer's blueprint.</span></p>\n\
               <div id=\"replay\" class=\"replay-view\"></div>\n");
    page.script("viewer/rerun-viewer.js");
    page.script("assets/replay.js");
}

/// `scenes.html`: every scene, its group, its runs within the targets and
/// the judged subject's error.
#[must_use]
pub fn scenes_page(scenes: &[SceneRuns<'_>]) -> String {
    let mut page = Page::new("Scenes", 0);
    let mut t = Table::new(&[
        "scene",
        "group",
        "runs within the targets",
        "judged subject's error",
        "what it is",
    ]);
    for s in scenes {
        let Some((_, _, first)) = s.runs.first() else {
            continue;
        };
        let passed = s.runs.iter().filter(|(_, _, r)| r.passed).count();
        let judged = s
            .runs
            .iter()
            .find(|(_, j, _)| *j)
            .map_or("—".to_owned(), |(_, _, r)| error_cell("", r));
        t.row(vec![
            format!(
                "<a href=\"scenes/{}.html\">{}</a>",
                file_name(s.scene),
                esc(s.scene)
            ),
            esc(first.group.label()),
            format!(
                "<td data-sort=\"{passed}\">{passed} of {}</td>",
                s.runs.len()
            ),
            judged,
            esc(&first.description),
        ]);
    }
    page.push(&t.to_html("no scenes"));
    page.finish()
}
