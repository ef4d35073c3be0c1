//! The engines table of `docs/engines.md`: every subject that ran, side by
//! side, over the same groups of scenes, written from the scene reports by
//! `caster validate --engines-table FILE` (never by hand).

use crate::consistency::{IMPACT_LAWS, ImpactLaw};
use crate::group::Group;
use crate::report::SceneReport;
use crate::scene::RestitutionMode;
use crate::summary::{ErrorStats, stats};
use caster_subject::EngineBounce;
use caster_subject::{Profile, SubjectFacts};

/// Which error of a report a row reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Error {
    /// The impulse against the exact (planar) model.
    ImpulseExact,
    /// The post-impact twist against the row's reference.
    Twist,
    /// The impulse against the two-mass explanation (held level) or the
    /// spatial two-mass explanation (free root).
    ImpulseTwoMass,
    /// The impulse against the spatial model.
    ImpulseSpatial,
    /// The compression impulse against the spatial model's under the
    /// relaxed law (MuJoCo's).
    CompressionRelaxed,
    /// The impulse against the cylinder model's sticking solution (plastic
    /// and harness bounces; a solution shown, not judged).
    ImpulseCylinder,
    /// The twist against the cylinder model's sticking solution.
    TwistCylinder,
}

impl Error {
    fn of(self, r: &SceneReport) -> Option<f64> {
        match self {
            Self::ImpulseExact => r.impulse_rel_error,
            Self::Twist => r.twist_rel_error,
            Self::ImpulseTwoMass => r.two_mass_reference_rel_error(),
            Self::ImpulseSpatial => r.spatial_rel_error,
            Self::CompressionRelaxed => r.relaxed_rel_error,
            Self::ImpulseCylinder | Self::TwistCylinder
                if r.restitution_mode == RestitutionMode::Engine =>
            {
                None
            }
            Self::ImpulseCylinder => r.cylinder_rel_error,
            Self::TwistCylinder => r.cylinder_twist_rel_error,
        }
    }
}

/// One row: a group, an error, and which subjects it is the reference for
/// (`None`: every subject's).
struct Row {
    label: &'static str,
    group: Group,
    error: Error,
    reference_for: Option<EngineBounce>,
}

/// The rows, in the order of `docs/engines.md`.
const ROWS: [Row; 13] = [
    Row {
        label: "held level, plastic + harness: impulse vs exact",
        group: Group::HeldExact,
        error: Error::ImpulseExact,
        reference_for: None,
    },
    Row {
        label: "held level, plastic + harness: twist vs exact",
        group: Group::HeldExact,
        error: Error::Twist,
        reference_for: None,
    },
    Row {
        label: "held level, engine bounce: impulse vs two-mass",
        group: Group::HeldEngine,
        error: Error::ImpulseTwoMass,
        reference_for: Some(EngineBounce::TwoMass),
    },
    Row {
        label: "held level, engine bounce: impulse vs exact",
        group: Group::HeldEngine,
        error: Error::ImpulseExact,
        reference_for: Some(EngineBounce::Exact),
    },
    Row {
        label: "held level, engine bounce: twist vs exact",
        group: Group::HeldEngine,
        error: Error::Twist,
        reference_for: Some(EngineBounce::Exact),
    },
    Row {
        label: "free root, plastic + harness: impulse vs spatial",
        group: Group::FreeExact,
        error: Error::ImpulseSpatial,
        reference_for: None,
    },
    Row {
        label: "free root, plastic + harness: twist vs spatial",
        group: Group::FreeExact,
        error: Error::Twist,
        reference_for: None,
    },
    Row {
        label: "free root, plastic + harness: compression vs relaxed law (MuJoCo's; explanation, not judged)",
        group: Group::FreeExact,
        error: Error::CompressionRelaxed,
        reference_for: None,
    },
    Row {
        label: "free root, engine bounce: impulse vs spatial two-mass",
        group: Group::FreeEngine,
        error: Error::ImpulseTwoMass,
        reference_for: Some(EngineBounce::TwoMass),
    },
    Row {
        label: "free root, engine bounce: impulse vs spatial",
        group: Group::FreeEngine,
        error: Error::ImpulseSpatial,
        reference_for: Some(EngineBounce::Exact),
    },
    Row {
        label: "free root, engine bounce: twist vs spatial",
        group: Group::FreeEngine,
        error: Error::Twist,
        reference_for: Some(EngineBounce::Exact),
    },
    Row {
        label: "judged by residuals, plastic + harness: impulse vs the cylinder model's sticking solution (one solution of several; shown, not judged)",
        group: Group::Residuals,
        error: Error::ImpulseCylinder,
        reference_for: None,
    },
    Row {
        label: "judged by residuals, plastic + harness: twist vs the cylinder model's sticking solution (shown, not judged)",
        group: Group::Residuals,
        error: Error::TwistCylinder,
        reference_for: None,
    },
];

/// One cell: `median / worst` in percent over the scenes the error exists
/// for; the scene count when it differs from the row's; in parentheses
/// when the row is not this subject's reference.
fn cell(row: &Row, bounce: EngineBounce, runs: &[&SceneReport]) -> String {
    let in_group: Vec<&SceneReport> = runs
        .iter()
        .copied()
        .filter(|r| Group::of(r) == row.group)
        .collect();
    let Some(st): Option<ErrorStats> = stats(
        in_group
            .iter()
            .filter_map(|r| row.error.of(r).map(|e| (r.scene.as_str(), e))),
    ) else {
        return "—".to_owned();
    };
    let mut text = format!(
        "{:.3} % / {:.3} %",
        st.median_abs * 100.0,
        st.worst_abs * 100.0
    );
    if st.scenes != in_group.len() {
        text += &format!(" ({} of {})", st.scenes, in_group.len());
    }
    if row.reference_for.is_some_and(|b| b != bounce) {
        text = format!("({text}, not its reference)");
    }
    text
}

/// One column of the table: a subject under one settings profile, and its
/// runs.
struct Column<'a> {
    facts: &'a SubjectFacts,
    profile: Profile,
    runs: Vec<&'a SceneReport>,
}

impl Column<'_> {
    /// Its header: the subject, its profile, judged or measured.
    fn header(&self) -> String {
        let f = self.facts;
        if f.judged {
            format!("`{}` (judged, as the scenes state)", f.name)
        } else {
            format!("`{}` {} (measured)", f.name, self.profile)
        }
    }
}

/// The columns: every subject that ran, in the order of `known`, each
/// profile it ran under in [`Profile`] order.
fn columns<'a>(scenes: &'a [SceneReport], known: &'a [SubjectFacts]) -> Vec<Column<'a>> {
    let mut out = Vec::new();
    for facts in known {
        for profile in [
            Profile::AsStated,
            Profile::Defaults,
            Profile::Best,
            Profile::Custom,
        ] {
            let runs: Vec<&SceneReport> = scenes
                .iter()
                .filter(|r| r.subject == facts.name && r.profile.profile == profile)
                .collect();
            if !runs.is_empty() {
                out.push(Column {
                    facts,
                    profile,
                    runs,
                });
            }
        }
    }
    out
}

/// The engines table in Markdown: one column per subject and settings
/// profile that ran (in the order of `known`, the registry's), one row per
/// comparison (median / worst |error|), then the scenes of each group, the
/// scenes within their tolerances (and on the half `caster tune` held
/// out), and each column's settings.
#[must_use]
pub fn engines_table(scenes: &[SceneReport], known: &[SubjectFacts]) -> String {
    let subjects = columns(scenes, known);
    let mut md = String::from("| comparison |");
    for c in &subjects {
        md += &format!(" {}: median / worst |", c.header());
    }
    md += "\n|---|";
    md += &"---|".repeat(subjects.len());
    md += "\n";
    for row in &ROWS {
        md += &format!("| {} |", row.label);
        for c in &subjects {
            md += &format!(" {} |", cell(row, c.facts.engine_bounce, &c.runs));
        }
        md += "\n";
    }
    md += &residual_rows(&subjects);
    md += &count_row(
        "scenes: held level plastic + harness, held level engine, free root plastic + harness, free root engine, judged by residuals",
        &subjects,
        |runs| {
            [
                Group::HeldExact,
                Group::HeldEngine,
                Group::FreeExact,
                Group::FreeEngine,
                Group::Residuals,
            ]
            .map(|g| {
                runs.iter()
                    .filter(|r| Group::of(r) == g)
                    .count()
                    .to_string()
            })
            .join(", ")
        },
    );
    md += &count_row("scenes within their tolerances", &subjects, |runs| {
        format!(
            "{} of {}",
            runs.iter().filter(|r| r.passed).count(),
            runs.len()
        )
    });
    let held_out = held_out_ids(scenes);
    md += &count_row(
        "of them on the held-out half (scenes `caster tune` never sees)",
        &subjects,
        |runs| {
            let held: Vec<&&SceneReport> = runs
                .iter()
                .filter(|r| held_out.contains(&r.scene.as_str()))
                .collect();
            format!(
                "{} of {}",
                held.iter().filter(|r| r.passed).count(),
                held.len()
            )
        },
    );
    md + &settings_notes(&subjects)
}

/// The headline: one row per subject that ran, its scenes within the
/// targets as the engine comes and at its best (and of them on the
/// held-out half `caster tune` never saw); the judged subject's as the
/// scenes state, in the best column.
#[must_use]
pub fn headline_table(scenes: &[SceneReport], known: &[SubjectFacts]) -> String {
    let held_out = held_out_ids(scenes);
    let count = |runs: &[&SceneReport]| {
        let held: Vec<&&SceneReport> = runs
            .iter()
            .filter(|r| held_out.contains(&r.scene.as_str()))
            .collect();
        format!(
            "{} of {} ({} of {} held out)",
            runs.iter().filter(|r| r.passed).count(),
            runs.len(),
            held.iter().filter(|r| r.passed).count(),
            held.len()
        )
    };
    let mut md = String::from(
        "| subject | status | as the engine comes (`defaults`) | at its best (`best`) |\n|---|---|---|---|\n",
    );
    let cols = columns(scenes, known);
    for facts in known {
        let of = |p: Profile| {
            cols.iter()
                .find(|c| c.facts.name == facts.name && c.profile == p)
        };
        let (defaults, best) = if facts.judged {
            (None, of(Profile::AsStated))
        } else {
            (of(Profile::Defaults), of(Profile::Best))
        };
        if defaults.is_none() && best.is_none() {
            continue;
        }
        let cell = |c: Option<&Column<'_>>| c.map_or_else(|| "—".to_owned(), |c| count(&c.runs));
        let (status, first) = if facts.judged {
            ("judged", "— (runs as the scenes state)".to_owned())
        } else {
            ("measured", cell(defaults))
        };
        md += &format!(
            "| `{}` | {status} | {first} | {} |\n",
            facts.name,
            cell(best)
        );
    }
    md
}

/// The ids of the scenes on the held-out half ([`crate::halves`]), of
/// every scene id the reports carry.
fn held_out_ids(scenes: &[SceneReport]) -> Vec<&str> {
    let mut ids: Vec<&str> = scenes.iter().map(|r| r.scene.as_str()).collect();
    ids.sort_unstable();
    ids.dedup();
    let halves = crate::halves::halves_of(&ids);
    ids.into_iter()
        .zip(halves)
        .filter(|(_, h)| *h == crate::halves::Half::HeldOut)
        .map(|(id, _)| id)
        .collect()
}

/// Every measured column's settings: the options its profile set (the
/// record of each report has every setting in force).
fn settings_notes(subjects: &[Column<'_>]) -> String {
    let mut md = String::from(
        "\nSettings of each measured column (every other setting at the engine's default; each report's `produced_by.record` lists every setting in force):\n\n",
    );
    for c in subjects.iter().filter(|c| !c.facts.judged) {
        let options = c
            .runs
            .first()
            .map(|r| r.profile.options.summary())
            .unwrap_or_default();
        let from = match c.profile {
            Profile::Best => format!(" (`settings/{}.best.toml`)", c.facts.name),
            _ => String::new(),
        };
        md += &format!("- `{}` {}{from}: {options}\n", c.facts.name, c.profile);
    }
    md
}

/// A row per residual and kind of bounce: `median / worst` of `|residual|`
/// over the subject's scenes, and how many break the law's tolerance.
fn residual_rows(subjects: &[Column<'_>]) -> String {
    let mut md = String::new();
    for (bounce, engine) in [("plastic + harness", false), ("engine bounce", true)] {
        for law in IMPACT_LAWS {
            md += &format!(
                "| residual, {bounce}: {} (tolerance {:e}) |",
                law.name(),
                law.tolerance()
            );
            for c in subjects {
                md += &format!(" {} |", residual_cell(law, engine, &c.runs));
            }
            md += "\n";
        }
    }
    md
}

/// One residual's cell: `median / worst`, and the scenes it broke.
fn residual_cell(law: ImpactLaw, engine: bool, runs: &[&SceneReport]) -> String {
    let mut broken = 0;
    let values: Vec<(&str, f64)> = runs
        .iter()
        .filter(|r| (r.restitution_mode == RestitutionMode::Engine) == engine)
        .filter_map(|r| {
            let res = r.residuals.as_ref()?;
            let (_, v) = res.by_law().into_iter().find(|(l, _)| *l == law)?;
            broken += usize::from(!law.keeps_at(v, res.precision));
            Some((r.scene.as_str(), v))
        })
        .collect();
    let Some(st) = stats(values.into_iter()) else {
        return "—".to_owned();
    };
    let e = |x: f64| {
        if x == 0.0 {
            "0".to_owned()
        } else {
            format!("{x:.1e}")
        }
    };
    let mut text = format!("{} / {}", e(st.median_abs), e(st.worst_abs));
    if broken > 0 {
        text += &format!(", broken in {broken} of {}", st.scenes);
    }
    text
}

/// A row of counts, one per subject.
fn count_row(
    label: &str,
    subjects: &[Column<'_>],
    count: impl Fn(&[&SceneReport]) -> String,
) -> String {
    let mut md = format!("| {label} |");
    for c in subjects {
        md += &format!(" {} |", count(&c.runs));
    }
    md + "\n"
}
