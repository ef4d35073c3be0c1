//! Repeated impacts between two parallel walls (`[repeat]`): every impact
//! is found at the wall the robot is travelling to and judged against its
//! own reference, computed from the state measured just before it; a robot
//! that arrives sliding is judged by that impact's residuals; an impact
//! that does not happen fails the scene by name.

use caster_registry::judge::ROLLING_SLIP_FRACTION;
use caster_registry::{JudgedBy, Scene, SceneReport};

fn scene(name: &str) -> Scene {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn on_multibody(id: &str, scene: &Scene) -> SceneReport {
    caster_registry::run_scene_as(id, scene, "rapier-multibody")
}

/// The multibody bouncing between two walls: the impacts alternate walls
/// (1, 2, 1), follow each other in time, each meets a wall facing the
/// other way, and each is judged against an exact model of its own (the
/// robot arrives slower after every bounce, so each reference is smaller)
/// and agrees with it within the impulse tolerance.
#[test]
fn each_impact_is_judged_against_the_reference_of_the_state_before_it() {
    let s = scene("repeat-fig11-headon-harness");
    let r = on_multibody("repeat", &s);
    assert!(r.passed, "{:?}", r.failures);
    let first = r.reference.unwrap_or_else(|| panic!("no reference"));
    let walls: Vec<usize> = r.later_impacts.iter().map(|l| l.wall).collect();
    assert_eq!(walls, [2, 1]);
    let mut previous_j = first.impulse_n_s;
    let mut previous_normal = r.normal_in_body;
    let mut previous_t = 0.0;
    for l in &r.later_impacts {
        assert_eq!(l.judged_by, JudgedBy::Reference, "impact {}", l.impact);
        let j = l
            .reference
            .unwrap_or_else(|| panic!("impact {}: no reference", l.impact));
        assert!(
            j.impulse_n_s < 0.95 * previous_j,
            "impact {}: {}",
            l.impact,
            j.impulse_n_s
        );
        assert!(l.time_before_s > previous_t);
        let dot =
            l.normal_in_body[0] * previous_normal[0] + l.normal_in_body[1] * previous_normal[1];
        assert!(
            dot < -0.9,
            "impact {}: the walls face each other ({dot})",
            l.impact
        );
        let rel = l.reference_rel_error.unwrap_or(f64::NAN);
        assert!(
            rel.abs() <= s.tolerances.impulse_rel,
            "impact {}: {}",
            l.impact,
            rel
        );
        (previous_j, previous_normal, previous_t) =
            (j.impulse_n_s, l.normal_in_body, l.time_before_s);
    }
}

/// With real friction the robot reaches the second wall with a wheel still
/// sliding from the first bounce, which neither exact model covers: that
/// impact is judged by its residuals (and keeps them), the next one,
/// reached rolling, against the spatial model again.
#[test]
fn a_robot_that_arrives_sliding_is_judged_by_that_impacts_residuals() {
    let s = scene("freeroot-mu150-repeat-fig10-headon-harness");
    let r = on_multibody("sliding", &s);
    assert!(r.passed, "{:?}", r.failures);
    let [second, third] = [&r.later_impacts[0], &r.later_impacts[1]];
    assert_eq!(second.judged_by, JudgedBy::Residuals);
    let approach = second.residuals.approach_speed_m_per_s;
    assert!(second.slip_before_m_per_s > ROLLING_SLIP_FRACTION * approach);
    assert_eq!(third.judged_by, JudgedBy::Reference);
    assert!(third.reference.is_some());
}

/// A time limit that the first impact fits in but not the flight to the
/// second wall: the scene fails, naming the impact and the wall.
#[test]
fn an_impact_that_does_not_happen_fails_the_scene_by_name() {
    let mut s = scene("repeat-fig11-headon-harness");
    s.run.time_limit_s = 0.01;
    let r = on_multibody("short", &s);
    assert!(!r.passed);
    assert!(
        r.failures
            .iter()
            .any(|f| f.starts_with("impact 2 (wall 2): ") && f.contains("no complete impact")),
        "{:?}",
        r.failures
    );
}
