//! The overview (`index.html`): every subject and settings profile
//! against every group of scenes, coloured by how its errors sit against
//! the scenes' own tolerances, with the scenes within the targets; and the
//! subjects' list (`subjects.html`).

use caster_harness::halves::{Half, halves_of};
use caster_harness::summary::stats;
use caster_subject::{Profile, SubjectFacts};

use crate::html::{Page, Table, esc, file_name};
use crate::read::{Report, Run};
use caster_harness::group::Group;

/// One column of the engines table: a subject under one profile.
#[derive(Debug)]
pub struct Column<'a> {
    /// The subject's facts (name, judged, why measured).
    pub facts: Facts,
    /// The profile.
    pub profile: Profile,
    /// Its runs, in the report's order.
    pub runs: Vec<&'a Run>,
}

impl Column<'_> {
    /// `bullet · best` (the judged subject's name alone).
    #[must_use]
    pub fn title(&self) -> String {
        if self.facts.judged {
            self.facts.name.clone()
        } else {
            format!("{} · {}", self.facts.name, self.profile)
        }
    }

    /// Runs that passed, of all.
    #[must_use]
    pub fn passed(&self) -> (usize, usize) {
        (
            self.runs.iter().filter(|r| r.passed).count(),
            self.runs.len(),
        )
    }

    /// Runs that passed, of those on the half `caster tune` held out.
    #[must_use]
    pub fn held_out_passed(&self, report: &Report) -> (usize, usize) {
        let ids = report.scenes();
        let halves = halves_of(&ids);
        let held: Vec<&str> = ids
            .iter()
            .zip(halves)
            .filter(|(_, h)| *h == Half::HeldOut)
            .map(|(id, _)| *id)
            .collect();
        let on_half: Vec<&&Run> = self
            .runs
            .iter()
            .filter(|r| held.binary_search(&r.scene.as_str()).is_ok())
            .collect();
        (on_half.iter().filter(|r| r.passed).count(), on_half.len())
    }
}

/// The columns: each subject of `known` that ran, each profile it ran
/// under, in profile order; then any subject the report has that `known`
/// does not (an older build's), as measured.
#[must_use]
pub fn columns<'a>(report: &'a Report, known: &[SubjectFacts]) -> Vec<Column<'a>> {
    let mut names: Vec<&str> = report.runs.iter().map(|r| r.subject.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    let mut facts: Vec<Facts> = known
        .iter()
        .filter(|f| names.contains(&f.name))
        .map(Facts::from)
        .collect();
    for n in names {
        if !known.iter().any(|f| f.name == n) {
            facts.push(unknown_facts(n));
        }
    }
    let mut out = Vec::new();
    for f in facts {
        for profile in [
            Profile::AsStated,
            Profile::Defaults,
            Profile::Best,
            Profile::Custom,
        ] {
            let runs: Vec<&Run> = report
                .runs
                .iter()
                .filter(|r| r.subject == f.name && r.profile == profile)
                .collect();
            if !runs.is_empty() {
                out.push(Column {
                    facts: f.clone(),
                    profile,
                    runs,
                });
            }
        }
    }
    out
}

/// What the site says of a subject: the registry's facts, or, for a
/// subject this build does not know (a report from another build), its
/// name as measured.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Facts {
    /// Its name.
    pub name: String,
    /// Whether its failures fail the run.
    pub judged: bool,
    /// Why it is measured, when it is.
    pub measured_because: Option<String>,
}

impl From<&SubjectFacts> for Facts {
    fn from(f: &SubjectFacts) -> Self {
        Self {
            name: f.name.to_owned(),
            judged: f.judged,
            measured_because: f.measured_because.map(str::to_owned),
        }
    }
}

fn unknown_facts(name: &str) -> Facts {
    Facts {
        name: name.to_owned(),
        judged: false,
        measured_because: Some(
            "a subject this build does not know (the report is from another build)".to_owned(),
        ),
    }
}

/// One matrix cell: median and worst |error| from the reference over the
/// group's runs that have one, and the runs within their targets; its
/// colour: `ok` when every run passed, `part` when the median error is
/// within the group's tightest tolerance, `bad` otherwise.
fn cell(root: &str, column: &Column<'_>, group: Group) -> String {
    let runs: Vec<&&Run> = column.runs.iter().filter(|r| r.group == group).collect();
    if runs.is_empty() {
        return "<td class=\"none\">—</td>".to_owned();
    }
    let passed = runs.iter().filter(|r| r.passed).count();
    let st = stats(
        runs.iter()
            .filter_map(|r| Some((r.scene.as_str(), r.error()?))),
    );
    let tightest = runs
        .iter()
        .map(|r| r.impulse_tolerance)
        .fold(f64::INFINITY, f64::min);
    let class = if passed == runs.len() {
        "ok"
    } else if st.as_ref().is_some_and(|s| s.median_abs <= tightest) {
        "part"
    } else {
        "bad"
    };
    let errors = st.map_or_else(
        || "no reference".to_owned(),
        |s| {
            format!(
                "{:.3} % / {:.3} %",
                s.median_abs * 100.0,
                s.worst_abs * 100.0
            )
        },
    );
    format!(
        "<td class=\"{class}\" data-sort=\"{passed}\"><a href=\"{root}subjects/{}.html#{}-{}\">{passed} of {}</a><br><span class=\"muted\">{errors}</span></td>",
        file_name(&column.facts.name),
        column.profile,
        group.id(),
        runs.len()
    )
}

/// `index.html`.
#[must_use]
pub fn index_page(report: &Report, columns: &[Column<'_>]) -> String {
    let mut page = Page::new("Every engine against the exact impact", 0);
    let (n_runs, n_scenes) = (report.runs.len(), report.scenes().len());
    page.push(&format!(
        "<p>{n_runs} scene runs: {n_scenes} wall-collision scenes of the three-caster robot of Chung, Yi, Kim and Lee \
         (<em>The Dynamic Modeling and Analysis for an Omnidirectional Mobile Robot with Three Caster Wheels</em>), \
         each on every subject below, judged against the exact rigid-body impact. The run's verdict: {}.</p>\n",
        crate::html::verdict(report.passed)
    ));
    page.push(
        "<p class=\"legend\">Each cell: runs within their targets (each scene's own tolerances: impulse, twist, momentum, \
         residuals), then the median / worst |impulse error| from the scene's reference. \
         <span class=\"ok\" style=\"background:#d6f0d2\">every run within</span>\
         <span style=\"background:#fbeec2\">median error within the tightest tolerance</span>\
         <span style=\"background:#f6d0cb\">median beyond it</span>. A measured subject runs twice: \
         as the engine comes (<code>defaults</code>) and at its best documented settings (<code>best</code>, \
         found by <code>caster tune</code> on half of the scenes).</p>\n",
    );
    let mut head = vec![
        "subject".to_owned(),
        "within the targets".to_owned(),
        "held-out half".to_owned(),
    ];
    head.extend(Group::ALL.iter().map(|g| esc(g.label())));
    let head: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut t = Table::new(&head);
    for c in columns {
        let (p, n) = c.passed();
        let (hp, hn) = c.held_out_passed(report);
        let mut row = vec![
            format!(
                "<a href=\"subjects/{}.html\">{}</a> <span class=\"muted\">{}</span>",
                file_name(&c.facts.name),
                esc(&c.title()),
                if c.facts.judged { "judged" } else { "measured" }
            ),
            format!("<td data-sort=\"{p}\">{p} of {n}</td>"),
            format!("<td data-sort=\"{hp}\">{hp} of {hn}</td>"),
        ];
        row.extend(Group::ALL.iter().map(|g| cell("", c, *g)));
        t.row(row);
    }
    page.push(&t.to_html("no subject ran"));
    page.push("<p>Every scene, every subject's numbers side by side: <a href=\"scenes.html\">Scenes</a>. \
               What each subject is: <a href=\"subjects.html\">Subjects</a>. The sweeps, the frontier, the histories \
               and the reproduction of the paper's Section 5: <a href=\"figures.html\">Figures</a>.</p>\n");
    page.finish()
}

/// `subjects.html`: what each subject is.
#[must_use]
pub fn subjects_page(columns: &[Column<'_>]) -> String {
    let mut page = Page::new("Subjects", 0);
    let mut t = Table::new(&["subject", "engine", "status", "profiles", "why measured"]);
    let mut seen: Vec<&str> = Vec::new();
    for c in columns {
        if seen.contains(&c.facts.name.as_str()) {
            continue;
        }
        seen.push(&c.facts.name);
        let profiles: Vec<String> = columns
            .iter()
            .filter(|d| d.facts.name == c.facts.name)
            .map(|d| d.profile.to_string())
            .collect();
        let engine = c.runs.first().map_or("—", |r| r.engine.as_str());
        t.row(vec![
            format!(
                "<a href=\"subjects/{}.html\">{}</a>",
                file_name(&c.facts.name),
                esc(&c.facts.name)
            ),
            esc(engine),
            if c.facts.judged {
                "judged".to_owned()
            } else {
                "measured".to_owned()
            },
            profiles.join(", "),
            esc(c.facts.measured_because.as_deref().unwrap_or("—")),
        ]);
    }
    page.push(&t.to_html("no subject ran"));
    page.finish()
}
