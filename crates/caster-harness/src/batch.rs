//! Many scenes on many subjects, in parallel, in file-name order: which
//! subjects run (`SubjectFilter`), each subject's own rest cache, results
//! in input order whatever the scheduling.

use crate::engine::{RapierImpulseJoints, RapierMultibody, RapierUrdfF32, Subject};
use crate::report::SceneReport;
use crate::rest::RestCache;
use crate::run::run_scene_cached;
use crate::scene::Scene;

/// Which subjects a validation runs: every subject that is built, or one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SubjectFilter {
    /// Every subject each scene selects (`[engine] subject`).
    #[default]
    All,
    /// Only this one (a name of [`crate::subjects`]), on the scenes that select it.
    Only(&'static str),
}

impl SubjectFilter {
    /// The filter for a subject name, `all` or one of [`crate::subjects`].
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
    /// [`crate::subjects`] order.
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
/// [`crate::subjects`] order within a scene. Each subject has its own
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
