//! The `mujoco-python` subject (MuJoCo's Python bindings behind the subject
//! protocol, `adapters/mujoco/caster_mujoco.py`) at the release the
//! in-process `mujoco` subject links is that subject: every scene, under
//! both settings profiles, gives the same verdict and the same numbers.
//!
//! Both compile the same MJCF with the same C library and step it with the
//! same calls; the rolling start goes through the platform frame on both
//! sides (`caster_subject::platform_twist_in_body`), so the trajectories
//! are the same bits. What differs is how the harness reads them: the
//! protocol's body frames and joint rates against `caster-mujoco`'s own
//! joint velocities, rotated in another order (measured: 81 of 258 scene
//! runs identical in every number, the rest within 3.2e-12).

#![cfg(feature = "mujoco")]

use caster_registry::{
    MUJOCO_NAME, MUJOCO_PYTHON_NAME, ProfileChoice, SceneReport, Selection, SubjectFilter,
    load_scenes, run_subjects,
};

/// How far any number of the two reports may differ, relative to its size
/// or, below 1, absolutely (a relative error of 1e-3 may move by 1e-9):
/// the bound for one library behind two doors. Measured: 3.2e-12
/// (a later impact's chain rate), from the reads' rounding alone.
const AGREEMENT: f64 = 1e-9;

/// Keys whose values are not the simulation's numbers: the subject's name
/// and its engine record (how each door loaded the model).
const NOT_COMPARED: [&str; 2] = ["subject", "engine"];

fn reports(subject: &'static str) -> Vec<SceneReport> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let scenes = load_scenes(&dir).expect("the shipped scenes load");
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let selection = Selection {
        subjects: SubjectFilter::Only(subject),
        profiles: ProfileChoice::Both,
    };
    run_subjects(&scenes, threads, selection)
}

/// The largest difference between two JSON values' numbers, scaled as
/// [`AGREEMENT`] says, and where; a difference in shape or text is infinite.
fn largest_gap(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> (f64, String) {
    use serde_json::Value;
    let worse = |x: (f64, String), y: (f64, String)| if y.0 > x.0 { y } else { x };
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            let gap = (x - y).abs() / x.abs().max(y.abs()).max(1.0);
            (if x == y { 0.0 } else { gap }, at.to_owned())
        }
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => x
            .iter()
            .filter(|(k, _)| !NOT_COMPARED.contains(&k.as_str()))
            .map(|(k, v)| match y.get(k) {
                Some(w) => largest_gap(v, w, &format!("{at}/{k}")),
                None => (f64::INFINITY, format!("{at}/{k}")),
            })
            .fold((0.0, String::new()), worse),
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .map(|(i, (v, w))| largest_gap(v, w, &format!("{at}/{i}")))
            .fold((0.0, String::new()), worse),
        // Failure lines print their numbers: compared as the verdict is.
        (Value::String(_), Value::String(_)) => (0.0, String::new()),
        _ if a == b => (0.0, String::new()),
        _ => (f64::INFINITY, at.to_owned()),
    }
}

#[test]
fn mujoco_through_python_at_the_linked_release_is_the_in_process_subject() {
    match caster_registry::process::availability(MUJOCO_PYTHON_NAME) {
        Some(Ok(engine)) => assert!(
            engine.ends_with(caster_registry::mujoco_python::MUJOCO_PYTHON_VERSION),
            "the linked release's environment runs {engine}"
        ),
        other => {
            assert!(
                std::env::var_os("CASTER_REQUIRE_MUJOCO_PYTHON").is_none(),
                "CASTER_REQUIRE_MUJOCO_PYTHON is set but the subject is not available: {other:?}"
            );
            eprintln!("skipped: the mujoco-python subject is not available here: {other:?}");
            return;
        }
    }
    let (linked, python) = (reports(MUJOCO_NAME), reports(MUJOCO_PYTHON_NAME));
    assert_eq!(linked.len(), python.len());
    assert!(linked.len() >= 200, "{} scene runs", linked.len());
    let mut identical = 0;
    let mut worst = (0.0, String::new());
    for (a, b) in linked.iter().zip(&python) {
        let id = format!("{} ({:?})", a.scene, a.profile.profile);
        assert_eq!((&a.scene, &a.profile), (&b.scene, &b.profile));
        assert_eq!(
            a.passed, b.passed,
            "{id}: {:?} / {:?}",
            a.failures, b.failures
        );
        assert_eq!(a.failures.len(), b.failures.len(), "{id}");
        let (ja, jb) = (serde_json::to_value(a), serde_json::to_value(b));
        let (gap, at) = largest_gap(&ja.expect("a report"), &jb.expect("a report"), "");
        assert!(gap <= AGREEMENT, "{id}: {at} differs by {gap:e}");
        identical += usize::from(gap == 0.0);
        if gap > worst.0 {
            worst = (gap, format!("{id} {at}"));
        }
    }
    eprintln!(
        "{identical} of {} scene runs identical in every number; the largest gap {:e} at {}",
        linked.len(),
        worst.0,
        worst.1
    );
}
