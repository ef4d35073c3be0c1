//! The Rapier release subjects (`caster-sim`'s source built against a
//! chosen `rapier3d-f64` by `scripts/install-rapier.sh`, driven call for
//! call through `caster_subject::remote`) at the release this build links
//! are the in-process subjects, bit for bit: every scene, the multibody
//! as stated and the impulse joints under both settings profiles, gives
//! the same report in every number and every word but the subject's name.
//!
//! That holds by construction (the same source, the same crates at the
//! same versions: the adapter's lock starts from the repository's; floats
//! cross the pipe in shortest round-trip form and are parsed exactly), so
//! any difference is a bug in the wire or in the build, not rounding.

use caster_registry::{
    ProfileChoice, RAPIER_RELEASE_IMPULSE_NAME, RAPIER_RELEASE_MULTIBODY_NAME, RapierImpulseJoints,
    RapierMultibody, SceneReport, Selection, SubjectFilter, load_scenes, run_subjects,
};
use caster_subject::Subject;

fn reports(subject: &'static str, profiles: ProfileChoice) -> Vec<SceneReport> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let scenes = load_scenes(&dir).expect("the shipped scenes load");
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let selection = Selection {
        subjects: SubjectFilter::Only(subject),
        profiles,
    };
    run_subjects(&scenes, threads, selection)
}

/// The report as JSON without the subject's name.
fn unnamed(r: &SceneReport) -> serde_json::Value {
    let mut v = serde_json::to_value(r).expect("a report serializes");
    if let Some(o) = v.as_object_mut() {
        o.remove("subject");
    }
    v
}

/// Whether the linked release's adapter is here (required in CI).
fn adapter_here(release: &str) -> bool {
    match caster_registry::process::availability(release) {
        Some(Ok(engine)) => {
            assert_eq!(
                engine,
                format!("rapier {}", caster_sim::RAPIER_VERSION),
                "the adapter found is not the linked release's"
            );
            true
        }
        other => {
            assert!(
                std::env::var_os("CASTER_REQUIRE_RAPIER_RELEASE").is_none(),
                "CASTER_REQUIRE_RAPIER_RELEASE is set but {release} is not available: {other:?}"
            );
            eprintln!("skipped: {release} is not available here: {other:?}");
            false
        }
    }
}

fn same_reports(linked: &'static str, release: &'static str, profiles: ProfileChoice) {
    if !adapter_here(release) {
        return;
    }
    let (a, b) = (reports(linked, profiles), reports(release, profiles));
    assert_eq!(a.len(), b.len());
    assert!(a.len() >= 129, "{} scene runs", a.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((x.subject, y.subject), (linked, release));
        assert_eq!(
            unnamed(x),
            unnamed(y),
            "{} ({:?}): the release subject's report differs",
            x.scene,
            x.profile.profile
        );
    }
}

#[test]
fn the_multibody_at_the_linked_release_is_the_in_process_multibody_bit_for_bit() {
    same_reports(
        RapierMultibody::NAME,
        RAPIER_RELEASE_MULTIBODY_NAME,
        ProfileChoice::Both,
    );
}

#[test]
fn the_impulse_joints_at_the_linked_release_are_the_in_process_ones_bit_for_bit() {
    same_reports(
        RapierImpulseJoints::NAME,
        RAPIER_RELEASE_IMPULSE_NAME,
        ProfileChoice::Both,
    );
}
