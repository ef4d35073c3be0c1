//! Recording one scene: on the multibody or any subject by name, where its
//! recording goes and what it is called.

#[allow(clippy::wildcard_imports)]
use super::*;

/// Record one scene into a sink and return its report.
///
/// # Errors
/// [`ViewerError::Rerun`] if the recording fails (the report is still
/// computed: the scene's verdict never depends on the viewer).
pub fn record_scene(
    id: &str,
    scene: &Scene,
    sink: &Sink,
    extra_time_s: f64,
) -> (SceneReport, Result<(), ViewerError>) {
    // the scene as run (its Debug form: floats shortest round-trip)
    match Recorder::open(id, &format!("{scene:?}"), sink) {
        Ok(rec) => {
            let mut observer = SceneRecorder::new(rec, extra_time_s);
            let report = caster_registry::run_scene_observed(id, scene, &mut observer);
            (report, observer.close())
        }
        Err(e) => (caster_registry::run_scene(id, scene), Err(e)),
    }
}

/// [`record_scene`] on the subject named `subject` (one of
/// [`caster_registry::SUBJECTS`]; an unknown name records the multibody).
/// The recording is named by [`subject_recording_name`], with `+defaults`
/// after it for a measured subject's defaults profile (as its snapshot).
pub fn record_scene_on(
    id: &str,
    scene: &Scene,
    subject: &str,
    sink: &Sink,
    extra_time_s: f64,
) -> (SceneReport, Result<(), ViewerError>) {
    if subject == RapierMultibody::NAME {
        return record_scene(id, scene, sink, extra_time_s);
    }
    let name = format!(
        "{}{}",
        subject_recording_name(id, subject),
        scene.profile.profile.label_suffix()
    );
    let job = Record {
        id,
        scene,
        name: &name,
        sink,
        extra_time_s,
    };
    caster_registry::with_subject(subject, job)
}

/// One scene recorded on the subject [`caster_registry::with_subject`] names.
struct Record<'a> {
    id: &'a str,
    scene: &'a Scene,
    name: &'a str,
    sink: &'a Sink,
    extra_time_s: f64,
}

impl ForSubject for Record<'_> {
    type Out = (SceneReport, Result<(), ViewerError>);
    fn run<S: DrawnSubject + 'static>(self) -> Self::Out {
        match Recorder::open(self.name, &format!("{:?}", self.scene), self.sink) {
            Ok(rec) => {
                let mut observer = SceneRecorder::new(rec, self.extra_time_s);
                let report = run_scene_on::<S>(self.id, self.scene, &mut observer);
                (report, observer.close())
            }
            Err(e) => (
                run_scene_on::<S>(self.id, self.scene, &mut NoObserver),
                Err(e),
            ),
        }
    }
}

/// A recording's (and its file's) name: the scene's id, with
/// `@<subject>` for every subject but the multibody (whose recordings keep
/// the scene's name, as before there were several subjects).
#[must_use]
pub fn subject_recording_name(scene_id: &str, subject: &str) -> String {
    if subject == RapierMultibody::NAME {
        scene_id.to_owned()
    } else {
        format!("{scene_id}@{subject}")
    }
}

/// The `.rrd` path of a scene inside a folder.
#[must_use]
pub fn rrd_path(dir: &Path, scene_id: &str) -> PathBuf {
    dir.join(format!("{scene_id}.rrd"))
}
