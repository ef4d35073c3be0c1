//! Scenes run on subjects named at run time: one scene on a named subject,
//! many scenes on every subject a filter lets through, each subject with
//! its own rest cache, results in input order whatever the scheduling.

use caster_harness::trace::{Trace, TraceObserver};
use caster_harness::{
    NoObserver, RestCache, Scene, SceneObserver, SceneReport, run_scene_cached,
    run_scene_cached_observed, run_scene_on,
};
use caster_sim::{RapierImpulseJoints, RapierMultibody};
use caster_sim_f32::RapierUrdfF32;
use caster_subject::{Profile, Subject};

/// Run one scene on the Rapier multibody. Never panics on a bad
/// simulation: a divergence, energy growth or a missing impact ends the
/// scene as failed with the reason.
#[must_use]
pub fn run_scene(id: &str, scene: &Scene) -> SceneReport {
    run_scene_on::<RapierMultibody>(id, scene, &mut NoObserver)
}

/// Run one scene on the subject named `subject` ([`crate::registry::with_subject`]),
/// as it is given: a measured subject's profile is applied by the caller
/// ([`crate::profiles::for_subject`]), as `caster run` does.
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
        // An in-process subject that is built needs no probe: no adapter is
        // started to run it (nor any other).
        if let Some(s) = crate::registry::SUBJECTS.iter().find(|s| **s == name) {
            return Ok(Self::Only(s));
        }
        match crate::process::availability(name) {
            Some(Ok(_)) => {
                return crate::registry::child_process_subjects()
                    .find(|s| *s == name)
                    .map(Self::Only)
                    .ok_or_else(|| format!("unknown subject `{name}`"));
            }
            Some(Err(why)) => {
                return Err(format!(
                    "subject `{name}` is not available here: {why} (docs/engines.md); available: {}",
                    crate::registry::subjects().join(", ")
                ));
            }
            None => {}
        }
        if crate::registry::KNOWN_SUBJECTS.contains(&name) {
            return Err(format!(
                "subject `{name}` is not built: build with `--features mujoco` after \
                 `scripts/install-mujoco.sh` (docs/engines.md); built: {}",
                crate::registry::SUBJECTS.join(", ")
            ));
        }
        Err(format!(
            "unknown subject `{name}`: expected `all`, `list` or one of {}",
            crate::registry::KNOWN_SUBJECTS.join(", ")
        ))
    }

    /// The subjects the filter runs, in [`crate::registry::subjects`]
    /// order: every one that can run here (each child-process adapter
    /// probed once), or the one named (nothing else probed).
    #[must_use]
    pub fn here(self) -> Vec<&'static str> {
        match self {
            Self::All => crate::registry::subjects(),
            Self::Only(name) => vec![name],
        }
    }

    /// Whether subject `name` passes the filter.
    fn lets(self, name: &str) -> bool {
        match self {
            Self::All => true,
            Self::Only(only) => only == name,
        }
    }
}

/// Which settings profiles the measured subjects run (the judged subject
/// always runs as the scenes state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProfileChoice {
    /// The best configuration `caster tune` found (the default).
    #[default]
    Best,
    /// The engine as it comes.
    Defaults,
    /// Both, defaults first: the engines table's two columns.
    Both,
    /// Each scene as it is given: configured already (`configure_with`,
    /// as `caster tune` does for each candidate).
    Preconfigured,
}

impl ProfileChoice {
    /// The profiles a measured subject runs, in report order.
    #[must_use]
    pub fn profiles(self) -> &'static [Profile] {
        match self {
            Self::Best => &[Profile::Best],
            Self::Defaults => &[Profile::Defaults],
            Self::Both => &Profile::MEASURED,
            Self::Preconfigured => &[Profile::AsStated],
        }
    }

    /// Its name, as [`ProfileChoice::from_name`] reads it
    /// (`preconfigured` for the one no flag names).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Best => "best",
            Self::Defaults => "defaults",
            Self::Both => "both",
            Self::Preconfigured => "preconfigured",
        }
    }

    /// The choice called `name` (`best`, `defaults` or `both`).
    ///
    /// # Errors
    /// Any other name: the message lists the three.
    pub fn from_name(name: &str) -> Result<Self, String> {
        match name {
            "best" => Ok(Self::Best),
            "defaults" => Ok(Self::Defaults),
            "both" => Ok(Self::Both),
            _ => Err(format!(
                "unknown settings profile `{name}`: expected `best`, `defaults` or `both`"
            )),
        }
    }
}

/// What a run selects: subjects, and the measured subjects' profiles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Selection {
    /// The subjects.
    pub subjects: SubjectFilter,
    /// The measured subjects' profiles.
    pub profiles: ProfileChoice,
}

impl From<SubjectFilter> for Selection {
    /// The subjects `filter` lets through, measured ones at their best.
    fn from(subjects: SubjectFilter) -> Self {
        Self {
            subjects,
            profiles: ProfileChoice::Best,
        }
    }
}

/// One scene on one subject under one profile: the scene configured for it,
/// or why it cannot be.
struct Job {
    scene: usize,
    subject: &'static str,
    configured: Result<Scene, String>,
}

impl Selection {
    /// How many scene runs `scenes` make under this selection (one per
    /// scene, subject and profile), for a progress line.
    #[must_use]
    pub fn run_count(self, scenes: &[(String, Scene)]) -> usize {
        self.jobs(scenes).len()
    }

    /// The jobs to run, scene-major, subjects in
    /// [`crate::registry::subjects`] order, profiles in
    /// [`ProfileChoice::profiles`] order.
    fn jobs(self, scenes: &[(String, Scene)]) -> Vec<Job> {
        let here = self.subjects.here();
        let mut jobs = Vec::new();
        for (i, (_, scene)) in scenes.iter().enumerate() {
            for &name in &here {
                if !(self.subjects.lets(name) && scene.engine.subject.includes(name)) {
                    continue;
                }
                let profiles: &[Profile] = if crate::profiles::target_of(name).is_some() {
                    self.profiles.profiles()
                } else {
                    &[Profile::AsStated]
                };
                for &profile in profiles {
                    jobs.push(Job {
                        scene: i,
                        subject: name,
                        configured: configured(scene, name, profile),
                    });
                }
            }
        }
        jobs
    }
}

/// `scene` as `subject` runs it under `profile`, with the shipped settings
/// files, or why not.
fn configured(scene: &Scene, subject: &str, profile: Profile) -> Result<Scene, String> {
    crate::profiles::for_subject(scene, subject, profile).map_err(|e| e.to_string())
}

/// The report of a scene whose profile could not be applied: failed, with
/// the reason, on the subject's own facts.
fn unconfigured(id: &str, scene: &Scene, subject: &str, why: &str) -> SceneReport {
    struct Unconfigured<'a>(&'a str, &'a Scene, &'a str);
    impl crate::registry::ForSubject for Unconfigured<'_> {
        type Out = SceneReport;
        fn run<S: caster_subject::DrawnSubject + 'static>(self) -> SceneReport {
            let facts = caster_subject::SubjectFacts::of::<S>();
            SceneReport::initial(self.0, self.1, &facts, S::ENGINE_BOUNCE_BY)
                .failed(format!("the settings profile cannot be used: {}", self.2))
        }
    }
    crate::registry::with_subject(subject, Unconfigured(id, scene, why))
}

/// Every subject's [`RestCache`], one per subject (shared by its profiles:
/// their settings are part of its key), and one scene run on a subject
/// from its cache, observed or not.
struct Caches {
    multibody: RestCache<RapierMultibody>,
    impulse: RestCache<RapierImpulseJoints>,
    urdf: RestCache<RapierUrdfF32>,
    #[cfg(feature = "mujoco")]
    mujoco: RestCache<caster_mujoco::Mujoco>,
    bullet: RestCache<crate::bullet::Bullet>,
    dart: RestCache<crate::dart::Dart>,
    drake: RestCache<crate::drake::Drake>,
    avian: RestCache<crate::avian::Avian>,
    mujoco_python: RestCache<crate::mujoco_python::MujocoPython>,
    newton_steel: RestCache<crate::newton::NewtonSteel>,
    mujoco_warp: RestCache<crate::mujoco_warp::MujocoWarp>,
    release_multibody: RestCache<crate::rapier_release::RapierReleaseMultibody>,
    release_impulse: RestCache<crate::rapier_release::RapierReleaseImpulseJoints>,
}

impl Caches {
    fn new(scenes: usize) -> Self {
        Self {
            multibody: RestCache::for_subject(scenes),
            impulse: RestCache::for_subject(scenes),
            urdf: RestCache::for_subject(scenes),
            #[cfg(feature = "mujoco")]
            mujoco: RestCache::for_subject(scenes),
            bullet: RestCache::for_subject(scenes),
            dart: RestCache::for_subject(scenes),
            drake: RestCache::for_subject(scenes),
            avian: RestCache::for_subject(scenes),
            mujoco_python: RestCache::for_subject(scenes),
            newton_steel: RestCache::for_subject(scenes),
            mujoco_warp: RestCache::for_subject(scenes),
            release_multibody: RestCache::for_subject(scenes),
            release_impulse: RestCache::for_subject(scenes),
        }
    }

    /// One scene on `subject`, from its cache; `trace` observes it.
    fn run(
        &self,
        id: &str,
        scene: &Scene,
        subject: &str,
        trace: Option<&mut TraceObserver>,
    ) -> SceneReport {
        fn on<S: Subject>(
            id: &str,
            scene: &Scene,
            cache: &RestCache<S>,
            trace: Option<&mut TraceObserver>,
        ) -> SceneReport {
            match trace {
                Some(t) => run_scene_cached_observed(id, scene, cache, t),
                None => run_scene_cached(id, scene, cache),
            }
        }
        match subject {
            RapierImpulseJoints::NAME => on(id, scene, &self.impulse, trace),
            RapierUrdfF32::NAME => on(id, scene, &self.urdf, trace),
            #[cfg(feature = "mujoco")]
            caster_mujoco::MUJOCO_NAME => on(id, scene, &self.mujoco, trace),
            crate::bullet::BULLET_NAME => on(id, scene, &self.bullet, trace),
            crate::dart::DART_NAME => on(id, scene, &self.dart, trace),
            crate::drake::DRAKE_NAME => on(id, scene, &self.drake, trace),
            crate::avian::AVIAN_NAME => on(id, scene, &self.avian, trace),
            crate::mujoco_python::MUJOCO_PYTHON_NAME => on(id, scene, &self.mujoco_python, trace),
            crate::newton::NEWTON_STEEL_NAME => on(id, scene, &self.newton_steel, trace),
            crate::mujoco_warp::MUJOCO_WARP_NAME => on(id, scene, &self.mujoco_warp, trace),
            crate::rapier_release::RAPIER_RELEASE_MULTIBODY_NAME => {
                on(id, scene, &self.release_multibody, trace)
            }
            crate::rapier_release::RAPIER_RELEASE_IMPULSE_NAME => {
                on(id, scene, &self.release_impulse, trace)
            }
            _ => on(id, scene, &self.multibody, trace),
        }
    }
}

/// Run every scene on every subject it selects that `selection` lets
/// through, each measured subject under each profile it selects, on
/// `threads` threads: one report per (scene, subject, profile),
/// scene-major, in [`crate::registry::subjects`] order within a scene and
/// profile order within a subject. Each subject has its own [`RestCache`]
/// (shared by its profiles: their settings are part of its key).
#[must_use]
pub fn run_subjects(
    scenes: &[(String, Scene)],
    threads: usize,
    selection: impl Into<Selection>,
) -> Vec<SceneReport> {
    let caches = Caches::new(scenes.len());
    run_subjects_with(scenes, threads, selection, |id, scene, subject| {
        caches.run(id, scene, subject, None)
    })
}

/// [`run_subjects`], each run's [`Trace`] beside its report (the same
/// reports, bit for bit: observing changes nothing the run computes),
/// `done` called as each run ends (a progress line).
#[must_use]
pub fn run_subjects_traced(
    scenes: &[(String, Scene)],
    threads: usize,
    selection: impl Into<Selection>,
    done: &(dyn Fn() + Sync),
) -> (Vec<SceneReport>, Vec<Trace>) {
    let caches = Caches::new(scenes.len());
    let traces = std::sync::Mutex::new(Vec::new());
    let reports = run_subjects_with(scenes, threads, selection, |id, scene, subject| {
        let mut observer = TraceObserver::default();
        let report = caches.run(id, scene, subject, Some(&mut observer));
        let key = (id.to_owned(), subject, scene.profile.profile);
        if let Ok(mut t) = traces.lock() {
            t.push((key, observer.trace()));
        }
        done();
        report
    });
    // In the reports' order, whatever the schedule (a run whose profile
    // could not be applied never stepped: its trace is empty).
    let mut by_key: std::collections::BTreeMap<_, Trace> = traces
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .collect();
    let out = reports
        .iter()
        .map(|r| {
            by_key
                .remove(&(r.scene.clone(), r.subject, r.profile.profile))
                .unwrap_or_default()
        })
        .collect();
    (reports, out)
}

/// [`run_subjects`] with another way of running one scene on one subject
/// (e.g. recording it): `run` gets the scene configured for the subject's
/// profile.
#[must_use]
pub fn run_subjects_with<F>(
    scenes: &[(String, Scene)],
    threads: usize,
    selection: impl Into<Selection>,
    run: F,
) -> Vec<SceneReport>
where
    F: Fn(&str, &Scene, &'static str) -> SceneReport + Sync,
{
    let jobs = selection.into().jobs(scenes);
    let order = first_rests_first(&jobs);
    let mut reports = caster_harness::in_parallel(jobs.len(), threads, |k| {
        let job = &jobs[order[k]];
        let id = &scenes[job.scene].0;
        match &job.configured {
            Ok(scene) => run(id, scene, job.subject),
            Err(why) => unconfigured(id, &scenes[job.scene].1, job.subject, why),
        }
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
fn first_rests_first(jobs: &[Job]) -> Vec<usize> {
    let mut seen: std::collections::HashMap<(String, &str), usize> =
        std::collections::HashMap::new();
    let mut ranked: Vec<(usize, usize)> = jobs
        .iter()
        .enumerate()
        .map(|(k, job)| {
            let key = job
                .configured
                .as_ref()
                .map_or_else(|e| e.clone(), |s| caster_harness::RestSpec::of(s).key());
            let rank = seen.entry((key, job.subject)).or_insert(0);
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
