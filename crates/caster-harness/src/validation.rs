//! Running many scenes and summarizing them: the validation report.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::engine::{
    EngineBounce, RapierImpulseJoints, RapierMultibody, RapierUrdfF32, Subject, engine_bounce_of,
};
use crate::report::SceneReport;
use crate::rest::RestCache;
use crate::run::run_scene_cached;
use crate::scene::{Scene, SceneError, scene_files};
use crate::table::Group;

/// The target for the median impulse error of the plastic and
/// harness-mode scenes against the exact model (0.1 %). The worst case is
/// judged per scene by its own tolerance.
pub const MEDIAN_IMPULSE_REL_TARGET: f64 = 1e-3;

/// Statistics over a set of scenes.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorStats {
    /// How many scenes.
    pub scenes: usize,
    /// Median of |error|.
    pub median_abs: f64,
    /// Worst |error|.
    pub worst_abs: f64,
    /// The scene with the worst error.
    pub worst_scene: String,
}

/// Median and worst |error| over `(scene, error)` pairs (`None` if empty).
#[must_use]
pub fn stats<'a>(items: impl Iterator<Item = (&'a str, f64)>) -> Option<ErrorStats> {
    let mut v: Vec<(&str, f64)> = items.map(|(s, e)| (s, e.abs())).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.1.total_cmp(&b.1));
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2].1
    } else {
        0.5 * (v[n / 2 - 1].1 + v[n / 2].1)
    };
    let (worst_scene, worst) = v[n - 1];
    Some(ErrorStats {
        scenes: n,
        median_abs: median,
        worst_abs: worst,
        worst_scene: worst_scene.to_owned(),
    })
}

/// The summary over all scenes.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenes run.
    pub scenes: usize,
    /// Scenes passed.
    pub passed: usize,
    /// Plastic and harness-mode scenes, root held level: simulated vs exact
    /// impulse (the target: median 0.1 %).
    pub exact_impulse: Option<ErrorStats>,
    /// Plastic and harness-mode scenes with a free root: the documented
    /// deviation of a robot that may pitch.
    pub free_root_exact_impulse: Option<ErrorStats>,
    /// Whether their median meets [`MEDIAN_IMPULSE_REL_TARGET`].
    pub exact_impulse_median_ok: bool,
    /// Engine-mode scenes, root held level: simulated vs exact impulse (the measured gap).
    pub engine_gap_to_exact: Option<ErrorStats>,
    /// Engine-mode scenes, root held level: simulated vs the two-mass explanation.
    pub engine_vs_two_mass: Option<ErrorStats>,
    /// All scenes: the model without wheel dynamics vs the exact model.
    pub incomplete_vs_exact: Option<ErrorStats>,
    /// Plastic and harness-mode scenes, root held level: post-impact twist error.
    pub twist: Option<ErrorStats>,
    /// Plastic and harness-mode scenes with a free root: simulated vs the
    /// spatial model's impulse, their reference (`docs/spatial.md`).
    pub free_root_spatial_impulse: Option<ErrorStats>,
    /// Whether their median meets [`MEDIAN_IMPULSE_REL_TARGET`] too.
    pub free_root_spatial_median_ok: bool,
    /// Plastic and harness-mode scenes with a free root: post-impact twist
    /// error against the spatial model.
    pub free_root_spatial_twist: Option<ErrorStats>,
    /// Engine-mode scenes with a free root: simulated vs the spatial
    /// two-mass explanation.
    pub free_root_engine_vs_spatial_two_mass: Option<ErrorStats>,
}

/// A measured (not judged) subject's summary ([`crate::is_judged`]).
#[derive(Debug, Clone, Serialize)]
pub struct MeasuredSubject {
    /// The subject.
    pub subject: &'static str,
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
    /// Each measured subject's summary, in [`crate::KNOWN_SUBJECTS`] order.
    pub measured: Vec<MeasuredSubject>,
    /// One report per scene and subject, in file-name order (subjects in
    /// [`crate::subjects`] order within a scene).
    pub scenes: Vec<SceneReport>,
}

impl ValidationReport {
    /// Summarize scene reports: the judged subjects' into the summary, each
    /// measured subject's into its own.
    #[must_use]
    pub fn new(scenes: Vec<SceneReport>) -> Self {
        let judged: Vec<&SceneReport> = scenes
            .iter()
            .filter(|r| crate::engine::is_judged(r.subject))
            .collect();
        let summary = Summary::of(&judged);
        let measured = crate::KNOWN_SUBJECTS
            .iter()
            .filter(|s| !crate::engine::is_judged(s))
            .filter_map(|s| {
                let runs: Vec<&SceneReport> = scenes.iter().filter(|r| r.subject == *s).collect();
                (!runs.is_empty()).then(|| MeasuredSubject {
                    subject: s,
                    because: crate::engine::measured_because(s).unwrap_or("measured"),
                    summary: Summary::of(&runs),
                })
            })
            .collect();
        Self {
            summary,
            measured,
            scenes,
        }
    }
}

impl Summary {
    /// The summary of some scene reports.
    #[must_use]
    pub fn of(scenes: &[&SceneReport]) -> Self {
        let in_group = |g: Group| move |r: &&SceneReport| Group::of(r) == g;
        let judged_exact = in_group(Group::HeldExact);
        let free_exact = in_group(Group::FreeExact);
        let engine = in_group(Group::HeldEngine);
        let free_engine = in_group(Group::FreeEngine);
        let free_root_spatial_impulse = stats(
            scenes
                .iter()
                .copied()
                .filter(free_exact)
                .filter_map(|r| r.spatial_rel_error.map(|e| (r.scene.as_str(), e))),
        );
        let exact_impulse = stats(
            scenes
                .iter()
                .copied()
                .filter(judged_exact)
                .filter_map(|r| r.impulse_rel_error.map(|e| (r.scene.as_str(), e))),
        );
        Self {
            scenes: scenes.len(),
            passed: scenes.iter().filter(|r| r.passed).count(),
            exact_impulse_median_ok: exact_impulse
                .as_ref()
                .is_none_or(|s| s.median_abs <= MEDIAN_IMPULSE_REL_TARGET),
            exact_impulse,
            free_root_exact_impulse: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(free_exact)
                    .filter_map(|r| r.impulse_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            engine_gap_to_exact: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(engine)
                    .filter_map(|r| r.impulse_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            engine_vs_two_mass: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(engine)
                    .filter_map(|r| r.two_mass_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            incomplete_vs_exact: stats(
                scenes
                    .iter()
                    .copied()
                    .filter_map(|r| r.incomplete_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            twist: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(judged_exact)
                    .filter_map(|r| r.twist_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            free_root_spatial_median_ok: free_root_spatial_impulse
                .as_ref()
                .is_none_or(|s| s.median_abs <= MEDIAN_IMPULSE_REL_TARGET),
            free_root_spatial_impulse,
            free_root_spatial_twist: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(free_exact)
                    .filter_map(|r| r.twist_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            free_root_engine_vs_spatial_two_mass: stats(
                scenes.iter().copied().filter(free_engine).filter_map(|r| {
                    r.two_mass_reference_rel_error()
                        .map(|e| (r.scene.as_str(), e))
                }),
            ),
        }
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
        md += "| scene | mode | e | J exact (N·s) | J sim (N·s) | sim vs exact (%) | J incomplete vs exact (%) | sim vs two-mass (%) | twist err (%) | e_eff | result |\n";
        md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
        for r in &self.scenes {
            let sim = r.sim.as_ref();
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                scene_label(r),
                r.restitution_mode.name(),
                r.restitution,
                num(r.analytic.as_ref().map(|a| a.impulse_n_s)),
                num(sim.map(|s| s.impulse_n_s)),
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
        md += &s.to_markdown(RapierMultibody::ENGINE_BOUNCE);
        for m in &self.measured {
            md += &format!(
                "\n`{}` ({}): {} of {} scenes within the targets.\n\n",
                m.subject, m.because, m.summary.passed, m.summary.scenes
            );
            md += &m.summary.to_markdown(engine_bounce_of(m.subject));
        }
        md
    }
}

/// A scene's name in tables: its id, with `@<subject>` for every subject
/// but the multibody.
#[must_use]
pub fn scene_label(r: &SceneReport) -> String {
    if r.subject == RapierMultibody::NAME {
        r.scene.clone()
    } else {
        format!("{}@{}", r.scene, r.subject)
    }
}

impl Summary {
    /// The summary as a Markdown table, for a subject whose own bounce is
    /// judged against `bounce`: the engine-bounce row that is not its
    /// reference says so.
    #[must_use]
    pub fn to_markdown(&self, bounce: EngineBounce) -> String {
        let (gap, two_mass) = match bounce {
            EngineBounce::TwoMass => ("(the gap)", ""),
            EngineBounce::Exact => ("(its reference)", " (not its reference)"),
        };
        let s = self;
        let mut md = String::new();
        let line = |name: &str, st: &Option<ErrorStats>| {
            st.as_ref().map_or_else(String::new, |st| {
                format!(
                    "| {name} | {} | {:.3} | {:.3} | {} |\n",
                    st.scenes,
                    st.median_abs * 100.0,
                    st.worst_abs * 100.0,
                    st.worst_scene
                )
            })
        };
        md += "| comparison | scenes | median abs (%) | worst abs (%) | worst scene |\n|---|---|---|---|---|\n";
        md += &line(
            "held level, plastic + harness: sim vs exact impulse",
            &s.exact_impulse,
        );
        md += &line("held level, plastic + harness: post-impact twist", &s.twist);
        md += &line(
            &format!("held level, engine: sim vs exact impulse {gap}"),
            &s.engine_gap_to_exact,
        );
        md += &line(
            &format!("held level, engine: sim vs two-mass explanation{two_mass}"),
            &s.engine_vs_two_mass,
        );
        md += &line(
            "free root, plastic + harness: sim vs spatial impulse",
            &s.free_root_spatial_impulse,
        );
        md += &line(
            "free root, plastic + harness: post-impact twist vs spatial",
            &s.free_root_spatial_twist,
        );
        md += &line(
            &format!("free root, engine: sim vs spatial two-mass explanation{two_mass}"),
            &s.free_root_engine_vs_spatial_two_mass,
        );
        md += &line(
            "free root, plastic + harness: sim vs exact (planar) impulse",
            &s.free_root_exact_impulse,
        );
        md += &line("incomplete model vs exact impulse", &s.incomplete_vs_exact);
        md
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

/// Which subjects a validation runs: every subject that is built, or one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SubjectFilter {
    /// Every subject each scene selects (`[engine] subject`).
    #[default]
    All,
    /// Only this one (a name of [`SUBJECTS`]), on the scenes that select it.
    Only(&'static str),
}

impl SubjectFilter {
    /// The filter for a subject name, `all` or one of [`SUBJECTS`].
    ///
    /// # Errors
    /// The name is neither: the message lists the names.
    pub fn from_name(name: &str) -> Result<Self, String> {
        if name == "all" {
            return Ok(Self::All);
        }
        let here = crate::subjects();
        if let Some(s) = here.iter().find(|s| **s == name) {
            return Ok(Self::Only(s));
        }
        if let Some(Err(why)) = crate::process::availability(name) {
            return Err(format!(
                "subject `{name}` is not available here: {why} (docs/engines.md); available: {}",
                here.join(", ")
            ));
        }
        if crate::KNOWN_SUBJECTS.contains(&name) {
            return Err(format!(
                "subject `{name}` is not built: build with `--features mujoco` after \
                 `scripts/install-mujoco.sh` (docs/engines.md); built: {}",
                here.join(", ")
            ));
        }
        Err(format!(
            "unknown subject `{name}`: expected `all`, `list` or one of {}",
            crate::KNOWN_SUBJECTS.join(", ")
        ))
    }

    /// The (scene index, subject) pairs to run, scene-major, subjects in
    /// [`SUBJECTS`] order.
    fn jobs(self, scenes: &[(String, Scene)]) -> Vec<(usize, &'static str)> {
        let mut jobs = Vec::new();
        let here = crate::subjects();
        for (i, (_, scene)) in scenes.iter().enumerate() {
            for &name in &here {
                let wanted = match self {
                    Self::All => true,
                    Self::Only(only) => only == name,
                };
                if wanted && scene.engine.subject.includes(name) {
                    jobs.push((i, name));
                }
            }
        }
        jobs
    }
}

/// Run every scene on every subject it selects that `filter` lets through,
/// on `threads` threads: one report per (scene, subject), scene-major, in
/// [`SUBJECTS`] order within a scene. Each subject has its own
/// [`RestCache`].
#[must_use]
pub fn run_subjects(
    scenes: &[(String, Scene)],
    threads: usize,
    filter: SubjectFilter,
) -> Vec<SceneReport> {
    let multibody = RestCache::<RapierMultibody>::for_subject(scenes.len());
    let impulse = RestCache::<RapierImpulseJoints>::for_subject(scenes.len());
    let urdf = RestCache::<RapierUrdfF32>::for_subject(scenes.len());
    #[cfg(feature = "mujoco")]
    let mujoco = RestCache::<crate::Mujoco>::for_subject(scenes.len());
    let bullet = RestCache::<crate::process::Bullet>::for_subject(scenes.len());
    run_subjects_with(
        scenes,
        threads,
        filter,
        |id, scene, subject| match subject {
            RapierImpulseJoints::NAME => run_scene_cached(id, scene, &impulse),
            RapierUrdfF32::NAME => run_scene_cached(id, scene, &urdf),
            #[cfg(feature = "mujoco")]
            crate::MUJOCO_NAME => run_scene_cached(id, scene, &mujoco),
            crate::process::BULLET_NAME => run_scene_cached(id, scene, &bullet),
            _ => run_scene_cached(id, scene, &multibody),
        },
    )
}

/// [`run_subjects`] with another way of running one scene on one subject
/// (e.g. recording it).
#[must_use]
pub fn run_subjects_with<F>(
    scenes: &[(String, Scene)],
    threads: usize,
    filter: SubjectFilter,
    run: F,
) -> Vec<SceneReport>
where
    F: Fn(&str, &Scene, &'static str) -> SceneReport + Sync,
{
    let jobs = filter.jobs(scenes);
    in_parallel(jobs.len(), threads, |k| {
        let (i, subject) = jobs[k];
        let (id, scene) = &scenes[i];
        run(id, scene, subject)
    })
}

/// Run scenes on the Rapier multibody on `threads` threads; results come
/// back in input order, so the report does not depend on scheduling (each
/// scene is its own world). Scenes that share a configuration share one
/// robot at rest ([`RestCache`]): the reports are bit-identical to
/// [`crate::run_scene`]'s. [`run_subjects`] runs every subject.
#[must_use]
pub fn run_scenes(scenes: &[(String, Scene)], threads: usize) -> Vec<SceneReport> {
    let cache = RestCache::new(scenes.len());
    run_scenes_with(scenes, threads, |id, scene| {
        run_scene_cached(id, scene, &cache)
    })
}

/// [`run_scenes`] with another way of running one scene (e.g. recording it).
#[must_use]
pub fn run_scenes_with<F>(scenes: &[(String, Scene)], threads: usize, run: F) -> Vec<SceneReport>
where
    F: Fn(&str, &Scene) -> SceneReport + Sync,
{
    in_parallel(scenes.len(), threads, |i| {
        let (id, scene) = &scenes[i];
        run(id, scene)
    })
}

/// `run(0..n)` on `threads` threads, results in index order.
fn in_parallel<F>(n: usize, threads: usize, run: F) -> Vec<SceneReport>
where
    F: Fn(usize) -> SceneReport + Sync,
{
    let threads = threads.clamp(1, n.max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<Option<SceneReport>> = vec![None; n];
    let results = std::sync::Mutex::new(&mut out);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if i >= n {
                        break;
                    }
                    let r = run(i);
                    if let Ok(mut guard) = results.lock() {
                        guard[i] = Some(r);
                    }
                }
            });
        }
    });
    out.into_iter().flatten().collect()
}

/// Where `caster validate` writes its reports.
#[must_use]
pub fn default_output_dir() -> PathBuf {
    PathBuf::from("target/validation")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A summary whose engine-bounce rows all have figures.
    fn with_engine_rows() -> Summary {
        let some = || stats([("s", 0.01)].into_iter());
        let mut s = Summary::of(&[]);
        s.engine_gap_to_exact = some();
        s.engine_vs_two_mass = some();
        s.free_root_engine_vs_spatial_two_mass = some();
        s
    }

    /// A subject judged against the two-mass explanation reads the exact
    /// row as its gap; one whose bounce claims e reads it as its reference,
    /// and its two-mass rows say they are not.
    #[test]
    fn the_summary_marks_the_rows_that_are_not_the_subjects_reference() {
        let s = with_engine_rows();
        let rapier = s.to_markdown(EngineBounce::TwoMass);
        assert!(
            rapier.contains("sim vs exact impulse (the gap) |"),
            "{rapier}"
        );
        assert!(!rapier.contains("not its reference"), "{rapier}");
        let mujoco = s.to_markdown(EngineBounce::Exact);
        assert!(
            mujoco.contains("sim vs exact impulse (its reference) |"),
            "{mujoco}"
        );
        assert_eq!(
            mujoco.matches("(not its reference) |").count(),
            2,
            "{mujoco}"
        );
    }
}
