//! What `caster validate` prints when not `--verbose`: one screen. Each
//! subject's scenes within the targets (a measured one as it comes and at
//! its best), the judged subject's summary against the median targets, and
//! the scenes furthest from their references; every scene's row is in
//! `report.md`.

use caster_registry::validation::ValidationReport;
use caster_registry::{Profile, SceneReport};

/// How many of each subject's worst scenes the screen names.
pub const WORST_SHOWN: usize = 3;

/// The screen.
#[must_use]
pub fn screen(r: &ValidationReport) -> String {
    let mut t =
        String::from("  subject                 status    as the engine comes    at its best\n");
    let mut names: Vec<&str> = r.scenes.iter().map(|s| s.subject).collect();
    names.dedup();
    let mut seen = Vec::new();
    for name in names {
        if seen.contains(&name) {
            continue;
        }
        seen.push(name);
        t += &row(r, name);
    }
    let judged: Vec<&SceneReport> = r.scenes.iter().filter(|s| s.judged).collect();
    if !judged.is_empty() {
        t += &format!(
            "\n{} of {} scenes of the judged subject passed; its medians against the targets:\n\n",
            r.summary.passed, r.summary.scenes
        );
        t += &r
            .summary
            .to_markdown(caster_registry::engine_bounce_of(judged[0].subject));
    }
    t += &worst_lines(r);
    t
}

/// One subject's line: scenes within the targets per profile.
fn row(r: &ValidationReport, name: &str) -> String {
    let count = |p: Profile| {
        let runs: Vec<&SceneReport> = r
            .scenes
            .iter()
            .filter(|s| s.subject == name && s.profile.profile == p)
            .collect();
        (!runs.is_empty()).then(|| {
            format!(
                "{} of {}",
                runs.iter().filter(|s| s.passed).count(),
                runs.len()
            )
        })
    };
    let judged = caster_registry::is_judged(name);
    let dash = || "—".to_owned();
    let (first, second) = if judged {
        (
            "(as the scenes state)".to_owned(),
            count(Profile::AsStated).unwrap_or_else(dash),
        )
    } else {
        (
            count(Profile::Defaults).unwrap_or_else(dash),
            count(Profile::Best)
                .or_else(|| count(Profile::Custom))
                .unwrap_or_else(dash),
        )
    };
    format!(
        "  {name:<23} {:<9} {first:<22} {second}\n",
        if judged { "judged" } else { "measured" }
    )
}

/// The scenes furthest from their references: the judged subject's, and
/// each measured subject's at its best.
fn worst_lines(r: &ValidationReport) -> String {
    let error = |s: &SceneReport| {
        let (j, sim) = s.reference.as_ref().zip(s.sim.as_ref())?;
        Some(j.impulse_rel_error(sim.impulse_n_s))
    };
    let mut t = String::new();
    let mut names: Vec<&str> = Vec::new();
    for s in &r.scenes {
        if !names.contains(&s.subject) {
            names.push(s.subject);
        }
    }
    for name in names {
        let mut failed: Vec<(&SceneReport, Option<f64>)> = r
            .scenes
            .iter()
            .filter(|s| {
                s.subject == name
                    && !s.passed
                    && matches!(s.profile.profile, Profile::AsStated | Profile::Best)
            })
            .map(|s| (s, error(s)))
            .collect();
        if failed.is_empty() {
            continue;
        }
        // The largest errors from a reference first, then the scenes judged
        // by their residuals, then those that never had an impact.
        let rank = |s: &SceneReport, e: Option<f64>| match (e, &s.sim) {
            (Some(e), _) => (0, -e.abs()),
            (None, Some(_)) => (1, 0.0),
            (None, None) => (2, 0.0),
        };
        failed.sort_by(|a, b| {
            let (ka, kb) = (rank(a.0, a.1), rank(b.0, b.1));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        });
        let shown: Vec<String> = failed
            .iter()
            .take(WORST_SHOWN)
            .map(|(s, e)| match (e, &s.sim) {
                (Some(e), _) => format!("{} ({:+.2} %)", s.scene, e * 100.0),
                (None, Some(_)) => format!("{} (by its residuals)", s.scene),
                (None, None) => format!("{} (no impact)", s.scene),
            })
            .collect();
        t += &format!(
            "  {name}: {} failed; worst {}\n",
            failed.len(),
            shown.join(", ")
        );
    }
    if t.is_empty() {
        t
    } else {
        format!(
            "\nScenes outside their targets (at the best profile; every one in report.md):\n{t}"
        )
    }
}
