//! Scenes run on subjects named at run time: one scene on a named subject,
//! many scenes on every subject a filter lets through, each subject with
//! its own rest cache, results in input order whatever the scheduling.

use caster_harness::{
    NoObserver, RestCache, Scene, SceneObserver, SceneReport, run_scene_cached, run_scene_on,
};
use caster_sim::{RapierImpulseJoints, RapierMultibody};
use caster_sim_f32::RapierUrdfF32;
use caster_subject::Subject;

/// Run one scene on the Rapier multibody. Never panics on a bad
/// simulation: a divergence, energy growth or a missing impact ends the
/// scene as failed with the reason.
#[must_use]
pub fn run_scene(id: &str, scene: &Scene) -> SceneReport {
    run_scene_on::<RapierMultibody>(id, scene, &mut NoObserver)
}

/// Run one scene on the subject named `subject` ([`crate::registry::with_subject`]).
#[must_use]
pub fn run_scene_as(id: &str, scene: &Scene, subject: &str) -> SceneReport {
    struct Plain<'a>(&'a str, &'a Scene);
    impl crate::registry::ForSubject for Plain<'_> {
        type Out = SceneReport;
        fn run<S: caster_subject::DrawnSubject + 'static>(self) -> SceneReport {
            run_scene_on::<S>(self.0, self.1, &mut NoObserver)
        }
    }
    crate::registry::with_subject(subject, Plain(id, scene))
}

/// [`run_scene`], telling `observer` about every step (settling's included).
#[must_use]
pub fn run_scene_observed(
    id: &str,
    scene: &Scene,
    observer: &mut dyn SceneObserver<RapierMultibody>,
) -> SceneReport {
    run_scene_on::<RapierMultibody>(id, scene, observer)
}

/// Which subjects a validation runs: every subject that is built, or one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SubjectFilter {
    /// Every subject each scene selects (`[engine] subject`).
    #[default]
    All,
    /// Only this one (a name of [`crate::registry::subjects`]), on the scenes that select it.
    Only(&'static str),
}

impl SubjectFilter {
    /// The filter for a subject name, `all` or one of [`crate::registry::subjects`].
    ///
    /// # Errors
    /// The name is neither: the message lists the names.
    pub fn from_name(name: &str) -> Result<Self, String> {
        if name == "all" {
            return Ok(Self::All);
        }
        let here = crate::registry::subjects();
        if let Some(s) = here.iter().find(|s| **s == name) {
            return Ok(Self::Only(s));
        }
        if let Some(Err(why)) = crate::process::availability(name) {
            return Err(format!(
                "subject `{name}` is not available here: {why} (docs/engines.md); available: {}",
                here.join(", ")
            ));
        }
        if crate::registry::KNOWN_SUBJECTS.contains(&name) {
            return Err(format!(
                "subject `{name}` is not built: build with `--features mujoco` after \
                 `scripts/install-mujoco.sh` (docs/engines.md); built: {}",
                here.join(", ")
            ));
        }
        Err(format!(
            "unknown subject `{name}`: expected `all`, `list` or one of {}",
            crate::registry::KNOWN_SUBJECTS.join(", ")
        ))
    }

    /// The (scene index, subject) pairs to run, scene-major, subjects in
    /// [`crate::registry::subjects`] order.
    fn jobs(self, scenes: &[(String, Scene)]) -> Vec<(usize, &'static str)> {
        let mut jobs = Vec::new();
        let here = crate::registry::subjects();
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
/// [`crate::registry::subjects`] order within a scene. Each subject has its own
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
    let mujoco = RestCache::<caster_mujoco::Mujoco>::for_subject(scenes.len());
    let bullet = RestCache::<crate::bullet::Bullet>::for_subject(scenes.len());
    let dart = RestCache::<crate::dart::Dart>::for_subject(scenes.len());
    let drake = RestCache::<crate::drake::Drake>::for_subject(scenes.len());
    let avian = RestCache::<crate::avian::Avian>::for_subject(scenes.len());
    run_subjects_with(
        scenes,
        threads,
        filter,
        |id, scene, subject| match subject {
            RapierImpulseJoints::NAME => run_scene_cached(id, scene, &impulse),
            RapierUrdfF32::NAME => run_scene_cached(id, scene, &urdf),
            #[cfg(feature = "mujoco")]
            caster_mujoco::MUJOCO_NAME => run_scene_cached(id, scene, &mujoco),
            crate::bullet::BULLET_NAME => run_scene_cached(id, scene, &bullet),
            crate::dart::DART_NAME => run_scene_cached(id, scene, &dart),
            crate::drake::DRAKE_NAME => run_scene_cached(id, scene, &drake),
            crate::avian::AVIAN_NAME => run_scene_cached(id, scene, &avian),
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
    let order = first_rests_first(scenes, &jobs);
    let mut reports = caster_harness::in_parallel(jobs.len(), threads, |k| {
        let (i, subject) = jobs[order[k]];
        let (id, scene) = &scenes[i];
        run(id, scene, subject)
    });
    // Back to the jobs' order (scene-major): the report does not depend on
    // the schedule.
    let mut by_job: Vec<Option<SceneReport>> = vec![None; jobs.len()];
    for (k, report) in order.iter().zip(reports.drain(..)) {
        by_job[*k] = Some(report);
    }
    by_job.into_iter().flatten().collect()
}

/// The order to run `jobs` in: each (subject, configuration at rest)'s
/// first scene before any second one, and so on, each round in the jobs'
/// order. Scenes that share a robot at rest wait for the one bringing it to
/// rest ([`RestCache`]); run next to each other on two threads, one of
/// them would idle while the other settles.
fn first_rests_first(scenes: &[(String, Scene)], jobs: &[(usize, &'static str)]) -> Vec<usize> {
    let mut seen: std::collections::HashMap<(String, &str), usize> =
        std::collections::HashMap::new();
    let mut ranked: Vec<(usize, usize)> = jobs
        .iter()
        .enumerate()
        .map(|(k, &(i, subject))| {
            let key = caster_harness::RestSpec::of(&scenes[i].1).key();
            let rank = seen.entry((key, subject)).or_insert(0);
            *rank += 1;
            (*rank, k)
        })
        .collect();
    ranked.sort_unstable();
    ranked.into_iter().map(|(_, k)| k).collect()
}

/// Run scenes on the Rapier multibody on `threads` threads, sharing robots
/// at rest ([`caster_harness::run_scenes_on`]); [`run_subjects`] runs every subject.
#[must_use]
pub fn run_scenes(scenes: &[(String, Scene)], threads: usize) -> Vec<SceneReport> {
    caster_harness::run_scenes_on::<RapierMultibody>(scenes, threads)
}
