//! The validation report: every scene's report, the judged subjects'
//! summary and each measured subject's; the scene folder read. Running
//! them is `batch`, summarizing them `summary`.

use std::path::{Path, PathBuf};

use serde::Serialize;

use caster_subject::{EngineBounce, Profile, SubjectFacts};

use crate::report::SceneReport;
use crate::scene::{Scene, SceneError, scene_files};

pub use crate::batch::{in_parallel, run_scenes_on, run_scenes_with};
pub use crate::summary::{ErrorStats, MEDIAN_IMPULSE_REL_TARGET, Summary, stats};

/// A measured (not judged) subject's summary under one settings profile
/// ([`caster_subject::Subject::JUDGED`]).
#[derive(Debug, Clone, Serialize)]
pub struct MeasuredSubject {
    /// The subject.
    pub subject: &'static str,
    /// Its settings profile.
    pub profile: Profile,
    /// Why it is measured, not judged.
    pub because: &'static str,
    /// Its summary over the scenes it ran.
    pub summary: Summary,
}

/// Every scene's report and the summary.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// The summary over the judged subjects' scenes (the multibody's).
    pub summary: Summary,
    /// Each measured subject's summary per profile, in the registry's
    /// order (profiles in [`Profile`] order).
    pub measured: Vec<MeasuredSubject>,
    /// One report per scene and subject, in file-name order (subjects in
    /// the registry's order within a scene).
    pub scenes: Vec<SceneReport>,
    /// The known subjects' facts it was summarized by (for the tables:
    /// how each subject's own bounce is judged).
    #[serde(skip)]
    known: Vec<SubjectFacts>,
}

impl ValidationReport {
    /// Summarize scene reports: the judged subjects' into the summary, each
    /// measured subject's into its own, in the order of `known` (the
    /// registry's subjects, built or not).
    #[must_use]
    pub fn new(scenes: Vec<SceneReport>, known: &[SubjectFacts]) -> Self {
        let judged: Vec<&SceneReport> = scenes.iter().filter(|r| r.judged).collect();
        let summary = Summary::of(&judged);
        let profiles = [
            Profile::AsStated,
            Profile::Defaults,
            Profile::Best,
            Profile::Custom,
        ];
        let measured = known
            .iter()
            .filter(|f| !f.judged)
            .flat_map(|f| profiles.iter().map(move |p| (f, *p)))
            .filter_map(|(f, profile)| {
                let runs: Vec<&SceneReport> = scenes
                    .iter()
                    .filter(|r| r.subject == f.name && r.profile.profile == profile)
                    .collect();
                (!runs.is_empty()).then(|| MeasuredSubject {
                    subject: f.name,
                    profile,
                    because: f.measured_because.unwrap_or("measured"),
                    summary: Summary::of(&runs),
                })
            })
            .collect();
        Self {
            summary,
            measured,
            scenes,
            known: known.to_vec(),
        }
    }

    /// How the first subject `pick` chooses has its own bounce judged (the
    /// multibody's, Rapier's two-mass explanation, when none does).
    fn bounce_of(&self, pick: impl Fn(&SubjectFacts) -> bool) -> EngineBounce {
        self.known
            .iter()
            .find(|f| pick(f))
            .map_or(EngineBounce::TwoMass, |f| f.engine_bounce)
    }
}

impl ValidationReport {
    /// Every scene passed and the median targets are met (held level
    /// against the exact model, free root against the spatial model).
    #[must_use]
    pub fn passed(&self) -> bool {
        self.summary.passed == self.summary.scenes
            && self.summary.exact_impulse_median_ok
            && self.summary.free_root_spatial_median_ok
    }

    /// A Markdown table of every scene and the summary.
    #[must_use]
    pub fn to_markdown(&self) -> String {
        let pct =
            |x: Option<f64>| x.map_or_else(|| "—".to_owned(), |v| format!("{:+.3}", v * 100.0));
        let num = |x: Option<f64>| x.map_or_else(|| "—".to_owned(), |v| format!("{v:.4}"));
        let mut md = String::new();
        md += "| scene | mode | e | judged against | J reference (N·s) | J sim (N·s) | sim vs reference (%) | J planar exact (N·s) | sim vs planar exact (%) | J incomplete vs planar exact (%) | sim vs two-mass (%) | twist err vs reference (%) | e_eff | result |\n";
        md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for r in &self.scenes {
            let sim = r.sim.as_ref();
            let reference = r.reference.as_ref();
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                scene_label(r),
                r.restitution_mode.name(),
                r.restitution,
                reference.map_or_else(|| "—".to_owned(), |j| j.impulse_model.to_string()),
                num(reference.map(|j| j.impulse_n_s)),
                num(sim.map(|s| s.impulse_n_s)),
                pct(reference
                    .zip(sim)
                    .map(|(j, s)| j.impulse_rel_error(s.impulse_n_s))),
                num(r.analytic.as_ref().map(|a| a.impulse_n_s)),
                pct(r.impulse_rel_error),
                pct(r.incomplete_rel_error),
                pct(r.two_mass_rel_error),
                r.twist_rel_error
                    .map_or_else(|| "—".to_owned(), |v| format!("{:.3}", v * 100.0)),
                num(sim.map(|s| s.effective_restitution)),
                if r.passed {
                    "pass".to_owned()
                } else {
                    format!("**FAIL**: {}", r.failures.join("; "))
                },
            );
        }
        let s = &self.summary;
        md += &format!("\n{} of {} scenes passed.\n\n", s.passed, s.scenes);
        md += &s.to_markdown(self.bounce_of(|f| f.judged));
        for m in &self.measured {
            md += &format!(
                "\n`{}`, {} ({}): {} of {} scenes within the targets.\n\n",
                m.subject, m.profile, m.because, m.summary.passed, m.summary.scenes
            );
            md += &m
                .summary
                .to_markdown(self.bounce_of(|f| f.name == m.subject));
        }
        md
    }
}

/// A scene's name in tables and snapshot files: its id, with
/// `@<subject>` for every subject but the judged one (the multibody), and
/// `+defaults` after it for a measured subject's defaults profile.
#[must_use]
pub fn scene_label(r: &SceneReport) -> String {
    if r.judged {
        r.scene.clone()
    } else {
        format!(
            "{}@{}{}",
            r.scene,
            r.subject,
            r.profile.profile.label_suffix()
        )
    }
}

/// Read every scene file of a folder, refusing the whole run on the first
/// bad file (a typo must not silently drop a scene).
///
/// # Errors
/// The first [`SceneError`].
pub fn load_scenes(dir: &Path) -> Result<Vec<(String, Scene)>, SceneError> {
    scene_files(dir)?
        .into_iter()
        .map(|p| Ok((scene_id(&p), Scene::from_file(&p)?)))
        .collect()
}

/// A scene's id: its file stem.
#[must_use]
pub fn scene_id(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// Where `caster validate` writes its reports.
#[must_use]
pub fn default_output_dir() -> PathBuf {
    PathBuf::from("target/validation")
}
