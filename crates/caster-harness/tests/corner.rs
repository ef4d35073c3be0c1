//! Corner impacts (`[corner]`): the bumper against two walls at once or
//! nearly. A plastic corner held level has one exact answer (the
//! two-contact model of `caster_model::corner`), which the multibody meets
//! at every offset; with a bounce there is no single answer, and the sweep
//! of the offset through zero shows the outcome's spread.

use caster_registry::{JudgedBy, Scene, SceneReport};

fn run(name: &str) -> SceneReport {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    let scene = Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    caster_registry::run_scene_as(name, &scene, "rapier-multibody")
}

/// The twist after, as a velocity (ω scaled by 0.15 m, the bumper's size).
fn twist(r: &SceneReport) -> [f64; 3] {
    let t = r.sim.as_ref().map_or([f64::NAN; 3], |s| s.twist_after);
    [t[0], t[1], t[2] * 0.15]
}

fn spread(reports: &[SceneReport]) -> f64 {
    let ts: Vec<[f64; 3]> = reports.iter().map(twist).collect();
    ts.iter()
        .flat_map(|a| {
            ts.iter()
                .map(move |b| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt())
        })
        .fold(0.0, f64::max)
}

/// Both walls at once, plastic: the multibody is judged by its residuals
/// and against the exact two-contact model, both walls take impulse, and
/// each wall's impulse is the model's within the impulse tolerance.
#[test]
fn a_plastic_corner_meets_the_exact_two_contact_model() {
    let r = run("corner90-fig09-offset000-plastic");
    assert_eq!(r.judged_by, JudgedBy::Residuals);
    assert!(r.passed, "{:?}", r.failures);
    let c = r.corner.unwrap_or_else(|| panic!("no corner"));
    let exact = c.exact.unwrap_or_else(|| panic!("no exact model"));
    let total: f64 = exact.impulses_n_s.iter().sum();
    for k in 0..2 {
        assert!(exact.impulses_n_s[k] > 0.2 * total, "{exact:?}");
        let rel = (c.wall_impulses_n_s[k] - exact.impulses_n_s[k]) / total;
        assert!(
            rel.abs() <= r.tolerances.impulse_rel,
            "wall {}: {rel}",
            k + 1
        );
    }
}

/// Through zero offset the plastic outcome does not move (sequential
/// plastic impacts converge to the simultaneous one), while the bouncing
/// one does: its spread over the sweep is many times the plastic one's.
#[test]
fn only_a_bouncing_corner_spreads_as_the_offset_goes_through_zero() {
    let plastic: Vec<SceneReport> = ["m200", "000", "p200"]
        .iter()
        .map(|o| run(&format!("corner90-fig09-offset{o}-plastic")))
        .collect();
    let engine: Vec<SceneReport> = ["m800", "m200", "m050", "000", "p050", "p200", "p800"]
        .iter()
        .map(|o| run(&format!("corner90-fig09-offset{o}-engine")))
        .collect();
    for r in plastic.iter().chain(&engine) {
        assert!(r.passed, "{}: {:?}", r.scene, r.failures);
    }
    let (p, e) = (spread(&plastic), spread(&engine));
    assert!(e > 5.0 * p, "engine spread {e} m/s, plastic {p} m/s");
}
