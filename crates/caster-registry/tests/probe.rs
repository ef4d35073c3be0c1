//! Start only what runs: naming an in-process subject starts no adapter
//! of a child-process subject to ask whether it could run. One test in its
//! own binary, so that no other test has probed first.

use caster_registry::{SubjectFilter, load_scenes, process::probed, run_subjects};

#[test]
fn an_in_process_subject_runs_without_probing_any_child_process_subject() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let scenes: Vec<_> = load_scenes(&dir)
        .unwrap()
        .into_iter()
        .filter(|(id, _)| id == "fig08-headon-plastic")
        .collect();
    let filter = SubjectFilter::from_name("rapier-multibody").unwrap();
    let reports = run_subjects(&scenes, 1, filter);
    assert_eq!(reports.len(), 1);
    assert!(reports[0].passed, "{:?}", reports[0].failures);
    assert_eq!(probed(), Vec::<&str>::new());
    // Asking for every subject probes every child-process one but those
    // that run only when named.
    let _ = SubjectFilter::All.here();
    let every: Vec<&str> = caster_registry::PROCESS_SUBJECTS
        .into_iter()
        .filter(|s| !caster_registry::NAMED_ONLY.contains(s))
        .collect();
    assert_eq!(probed(), every);
}
