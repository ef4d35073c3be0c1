//! The speed–accuracy frontier measures what validation measures: each
//! point's errors are its scenes' reports' own, the multibody meets the
//! per-scene target (and so does the URDF-loaded f32 robot) where the
//! impulse-joint robot (the measured gap of `docs/engines.md`) does not,
//! and the statement names who reaches it.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::Path;

use caster_registry::{SubjectFilter, load_scenes, run_subjects};
use caster_sweep::frontier::{
    FRONTIER_SCENES, FRONTIER_WORST_TARGET, FrontierError, coarsest_accurate, frontier,
    frontier_scenes, to_csv, to_markdown,
};

fn scenes() -> Vec<(String, caster_registry::Scene)> {
    let all = load_scenes(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")).unwrap();
    frontier_scenes(&all).unwrap()
}

#[test]
fn the_twelve_scenes_are_shipped_and_a_missing_one_is_named() {
    assert_eq!(scenes().len(), FRONTIER_SCENES.len());
    assert_eq!(
        frontier_scenes(&[]).unwrap_err(),
        FrontierError::MissingScene(FRONTIER_SCENES[0])
    );
}

#[test]
fn a_point_is_its_scenes_reports() {
    let two: Vec<_> = scenes().into_iter().take(2).collect();
    let points = frontier(&two, &[2.5e-4], 1).unwrap();
    assert_eq!(points.len(), caster_registry::subjects().len());
    let reports = run_subjects(&two, 1, SubjectFilter::All);
    for p in &points {
        let mine: Vec<Option<f64>> = reports
            .iter()
            .filter(|r| r.subject == p.subject)
            .map(|r| r.impulse_rel_error.map(f64::abs))
            .collect();
        let worst = mine.iter().flatten().copied().fold(0.0, f64::max);
        let missing = mine.iter().filter(|e| e.is_none()).count();
        assert_eq!(p.without_error, missing, "{}", p.subject);
        if missing < mine.len() {
            assert_eq!(p.worst_impulse_abs, worst, "{}", p.subject);
        }
        assert!(p.scene_s > 0.0 && p.rest_s >= 0.0);
    }
    let (mb, ij, f32) = (&points[0], &points[1], &points[2]);
    assert_eq!(mb.subject, "rapier-multibody");
    assert_eq!(f32.subject, "rapier-urdf-f32");
    assert!(mb.worst_impulse_abs <= FRONTIER_WORST_TARGET);
    assert!(ij.worst_impulse_abs > FRONTIER_WORST_TARGET);
    assert!(f32.worst_impulse_abs <= FRONTIER_WORST_TARGET);
    assert_eq!(
        coarsest_accurate(&points, "rapier-multibody").unwrap().dt_s,
        2.5e-4
    );
    assert!(coarsest_accurate(&points, "rapier-impulse-joints").is_none());
    let md = to_markdown(&points);
    assert!(
        md.contains("`rapier-multibody` reaches 0.5 % worst"),
        "{md}"
    );
    assert!(
        md.contains("`rapier-impulse-joints` does not reach 0.5 %"),
        "{md}"
    );
    assert!(md.contains("costs"), "{md}");
    assert_eq!(to_csv(&points).lines().count(), 1 + points.len());
}
