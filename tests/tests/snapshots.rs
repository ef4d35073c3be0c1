//! Every scene's report on every subject, rounded to the digits stated in
//! `caster_registry::snapshot`, is kept under `snapshots/<scene>.snap` (the
//! multibody's) and `snapshots/<scene>@<subject>.snap` (the others'): a
//! change to the model, the engine version or an engine setting that moves
//! any number shows as a snapshot difference. The scene's own tolerances
//! stay hard assertions beside it. A snapshot file that no scene (or the
//! model snapshot) uses fails the suite.

use std::panic::{AssertUnwindSafe, catch_unwind};

use caster_registry::validation::scene_label;
use caster_registry::{
    ProfileChoice, SceneReport, Selection, Subject, SubjectFilter, is_judged, load_scenes,
    run_subjects,
};
use caster_tests::snapshot::snapshot_text;
use caster_tests::{MODEL_SNAPSHOT, scenes_dir, snapshots_dir};

#[test]
fn every_scene_matches_its_snapshot_and_passes() {
    let scenes = load_scenes(&scenes_dir()).unwrap();
    assert!(!scenes.is_empty());
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    let selection = Selection {
        subjects: SubjectFilter::All,
        profiles: ProfileChoice::Both,
    };
    let reports = run_subjects(&scenes, threads, selection);
    let mut mismatched = Vec::new();
    let mut failed = Vec::new();
    for r in &reports {
        let text = snapshot_text(r);
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            insta::with_settings!({
                snapshot_path => snapshots_dir(),
                prepend_module_to_snapshot => false,
                omit_expression => true,
                description => format!("scene {} on {}{}", r.scene, r.subject, profile_note(r)),
            }, {
                insta::assert_snapshot!(scene_label(r), text);
            });
        }));
        if outcome.is_err() {
            mismatched.push(scene_label(r));
        }
        // A measured subject's failures are its gap, kept in its snapshots.
        if !r.passed && is_judged(r.subject) {
            failed.push(format!("{}: {}", r.scene, r.failures.join("; ")));
        }
    }
    assert!(
        mismatched.is_empty(),
        "snapshots differ for {} scene(s): {mismatched:?} (see docs/testing.md)",
        mismatched.len()
    );
    assert!(
        failed.is_empty(),
        "scenes outside their tolerances:\n{}",
        failed.join("\n")
    );
}

/// `, <profile> profile` for a measured subject's report.
fn profile_note(r: &SceneReport) -> String {
    if r.profile.is_as_stated() {
        String::new()
    } else {
        format!(", {} profile", r.profile.profile)
    }
}

#[test]
fn no_snapshot_file_is_unreferenced_or_pending() {
    let mut expected: Vec<String> = Vec::new();
    for (id, scene) in load_scenes(&scenes_dir()).unwrap() {
        for subject in caster_registry::KNOWN_SUBJECTS {
            if !scene.engine.subject.includes(subject) {
                continue;
            }
            if subject == caster_registry::RapierMultibody::NAME {
                expected.push(format!("{id}.snap"));
            } else {
                // A measured subject's best profile, then its defaults.
                expected.push(format!("{id}@{subject}.snap"));
                expected.push(format!("{id}@{subject}+defaults.snap"));
            }
        }
    }
    expected.push(format!("{MODEL_SNAPSHOT}.snap"));
    let mut stray = Vec::new();
    for entry in std::fs::read_dir(snapshots_dir()).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if name == "README.md" {
            continue;
        }
        if name.ends_with(".snap.new") || name.ends_with(".pending-snap") {
            stray.push(format!(
                "{name} (a changed snapshot awaiting review: `cargo insta review`)"
            ));
        } else if !expected.contains(&name) {
            stray.push(format!(
                "{name} (no scene uses it: delete it or restore its scene)"
            ));
        }
    }
    assert!(
        stray.is_empty(),
        "snapshot files no test uses:\n{}",
        stray.join("\n")
    );
}
