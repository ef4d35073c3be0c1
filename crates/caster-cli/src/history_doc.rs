//! What `caster history` writes: `docs/history/<subject>.md` (releases ×
//! profiles, every change between neighbouring releases, each release's
//! groups of scenes) and `<subject>.svg` (scenes within the targets by
//! release). Generated, never edited by hand: the same runs give the same
//! text.

use std::fmt::Write;

use caster_plot::{Plot, Series};
use caster_registry::Thresholds;
use caster_registry::baseline::{Baseline, Run, compare_runs};

/// One release's run.
pub(crate) struct Release {
    /// Its version.
    pub version: String,
    /// Its `report.json`, read.
    pub report: Baseline,
    /// Its engines table (median and worst per group of scenes), without
    /// the line that says how it was written.
    pub groups: String,
}

/// The profiles in the order the tables show them.
const PROFILES: [&str; 3] = ["as_stated", "defaults", "best"];

/// One release's runs under one profile.
fn runs<'a>(r: &'a Baseline, profile: &'a str) -> impl Iterator<Item = &'a Run> + 'a {
    r.runs
        .values()
        .filter(move |run| run.key.profile == profile)
}

/// `defaults 43 of 129, best 96 of 129`: scenes within the targets.
pub(crate) fn counts(r: &Baseline) -> String {
    PROFILES
        .iter()
        .filter_map(|p| {
            let all: Vec<&Run> = runs(r, p).collect();
            (!all.is_empty()).then(|| {
                let passed = all.iter().filter(|run| run.passed).count();
                format!("{p} {passed} of {}", all.len())
            })
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A history to write.
pub(crate) struct History<'a> {
    /// The command that made it.
    pub command: String,
    /// The subject.
    pub subject: &'a str,
    /// The releases, oldest first.
    pub releases: &'a [Release],
    /// The gate's thresholds between neighbours.
    pub thresholds: Thresholds,
}

impl History<'_> {
    /// The Markdown page; `svg` is the plot's file name beside it.
    pub(crate) fn markdown(&self, svg: &str) -> String {
        let mut t = format!(
            "<!-- Written by `{}`; do not edit by hand. -->\n\n# {} across its releases\n\n",
            self.command, self.subject
        );
        let _ = write!(
            t,
            "Each release through the same adapter, scenes and settings profiles, in a \
             process of its own (`docs/regression-gate.md`), and each against the release \
             before it: a verdict that changed, or an impulse error from the scene's \
             reference whose magnitude moved by more than {:.4} percentage points (the \
             gate's threshold; a release run twice moves by nothing, bit for bit).\n\n\
             ![scenes within the targets by release]({svg})\n\n",
            self.thresholds.error_growth * 100.0
        );
        t += "| release | profile | scenes within the targets | median \\|error\\| | worst \\|error\\| |\n";
        t += "|---|---|---|---|---|\n";
        for r in self.releases {
            for p in PROFILES {
                let all: Vec<&Run> = runs(&r.report, p).collect();
                if all.is_empty() {
                    continue;
                }
                let passed = all.iter().filter(|run| run.passed).count();
                let errors = all
                    .iter()
                    .filter_map(|r| Some((r.key.scene.as_str(), r.error?)));
                let (median, worst) = caster_registry::validation::stats(errors).map_or_else(
                    || ("—".to_owned(), "—".to_owned()),
                    |e| {
                        (
                            format!("{:.4} %", e.median_abs * 100.0),
                            format!("{:.4} % ({})", e.worst_abs * 100.0, e.worst_scene),
                        )
                    },
                );
                let _ = writeln!(
                    t,
                    "| {} | {p} | {passed} of {} | {median} | {worst} |",
                    r.version,
                    all.len()
                );
            }
        }
        t += "\nThe error is the impulse's from each scene's own reference; a scene judged by its \
              residuals, or without an impact, counts in the third column only.\n";
        t += &self.changes();
        for r in self.releases {
            let _ = write!(
                t,
                "\n## {} {}: each group of scenes\n\n{}\n",
                self.subject, r.version, r.groups
            );
        }
        t
    }

    /// Every change between neighbouring releases.
    fn changes(&self) -> String {
        let mut t = String::new();
        for pair in self.releases.windows(2) {
            let (before, after) = (&pair[0], &pair[1]);
            let c = compare_runs(&before.report, &after.report.runs, self.thresholds);
            let _ = write!(
                t,
                "\n## {} → {}\n\n{} scene runs compared: ",
                before.version, after.version, c.compared
            );
            if c.changes.is_empty() {
                t += "none moved.\n";
                continue;
            }
            let regressed = c.regressions().count();
            let improved = c
                .changes
                .iter()
                .filter(|c| c.moved.is_improvement())
                .count();
            let unjudged = c.changes.len() - regressed - improved;
            let _ = write!(t, "{regressed} regressed, {improved} improved");
            if unjudged > 0 {
                let _ = write!(
                    t,
                    ", {unjudged} moved with no reference to judge them by (their impulse)"
                );
            }
            t += ".\n\n";
            for change in &c.changes {
                let _ = writeln!(t, "- {}", change.line());
            }
        }
        t
    }

    /// Scenes within the targets by release, one line per profile.
    pub(crate) fn svg(&self) -> String {
        let colours = ["#1f77b4", "#d62728", "#2ca02c"];
        let series = PROFILES
            .iter()
            .zip(colours)
            .filter_map(|(p, color)| {
                let points: Vec<(f64, f64)> = self
                    .releases
                    .iter()
                    .enumerate()
                    .filter_map(|(i, r)| {
                        let all: Vec<&Run> = runs(&r.report, p).collect();
                        let passed = all.iter().filter(|run| run.passed).count();
                        #[expect(clippy::cast_precision_loss)] // counts of scenes and releases
                        (!all.is_empty()).then_some((i as f64, passed as f64))
                    })
                    .collect();
                (!points.is_empty()).then(|| Series {
                    name: (*p).to_owned(),
                    points,
                    color,
                    markers: false,
                })
            })
            .collect();
        let versions: Vec<&str> = self.releases.iter().map(|r| r.version.as_str()).collect();
        Plot {
            title: format!("{}: scenes within the targets by release", self.subject),
            x_label: format!(
                "release (0 … {}: {})",
                versions.len().saturating_sub(1),
                versions.join(", ")
            ),
            y_label: "scenes within the targets".to_owned(),
            series,
            equal_aspect: false,
        }
        .to_svg()
    }
}
