//! Many scenes in parallel, in file-name order: one subject's scenes with
//! its own rest cache, results in input order whatever the scheduling.
//! Which subjects run, by name, is the registry's (`caster-registry`).

use caster_subject::Subject;

use crate::report::SceneReport;
use crate::rest::RestCache;
use crate::run::run_scene_cached;
use crate::scene::Scene;

/// Run scenes on subject `S` on `threads` threads; results come back in
/// input order, so the report does not depend on scheduling (each scene is
/// its own world). Scenes that share a configuration share one robot at
/// rest ([`RestCache`]): the reports are bit-identical to
/// [`crate::run_scene_on`]'s.
#[must_use]
pub fn run_scenes_on<S: Subject>(scenes: &[(String, Scene)], threads: usize) -> Vec<SceneReport> {
    let cache = RestCache::<S>::for_subject(scenes.len());
    run_scenes_with(scenes, threads, |id, scene| {
        run_scene_cached(id, scene, &cache)
    })
}

/// [`run_scenes_on`] with another way of running one scene (e.g. recording it).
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
pub fn in_parallel<F>(n: usize, threads: usize, run: F) -> Vec<SceneReport>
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
