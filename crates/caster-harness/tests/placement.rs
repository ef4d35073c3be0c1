//! Placing the robot at rest is settling without the wait. For every
//! shipped scene the placed robot (the default, `run.start = "place"`) gets
//! the settled robot's verdict (`"settle"`, the reference), and its report
//! agrees with the settled one on the measured impulse, the post-impact
//! twist and the prediction made from the pre-impact state.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::Path;

use caster_registry::{Scene, SceneReport, Start, load_scenes, run_scenes};
use caster_sim::RootMode;
use nalgebra::Vector3;

/// Placed against settled, relative: the bound. Measured worst with
/// the shipped settings: 4.9e-5 on the impulse, 9.2e-5 on the twist. Nearly
/// all of it is Rapier's contact recycling, which keeps a settled robot's
/// ground-contact lever arms from the first touch, 2e-5 m above its rest
/// depth, so that its first rolling step feels no friction, where a placed
/// robot's arms are those of its rest depth (see the next bound).
const PLACEMENT_EQUIVALENCE_REL: f64 = 1e-4;

/// The same without contact recycling, where both robots' lever arms are
/// current: what is left is the 0.3 s settle's own residual (its loads 1 %
/// and its depth 2e-7 m short of rest; measured worst 4.1e-7 impulse,
/// 9.0e-7 twist).
const NO_RECYCLING_EQUIVALENCE_REL: f64 = 2e-6;

/// The same for a free root, whose 0.3 s settle is further from rest: its
/// depth is still about 5 % short (its roll and pitch modes are slower than the
/// held root's heave); measured worst 3.7e-6 impulse, 1.7e-5 twist.
const NO_RECYCLING_FREE_ROOT_EQUIVALENCE_REL: f64 = 5e-5;

/// The shipped scenes that are placed (the cylinder-wheel scenes settle:
/// they cannot be placed, so there is nothing to compare).
fn shipped() -> Vec<(String, Scene)> {
    load_scenes(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes"))
        .unwrap()
        .into_iter()
        .filter(|(_, s)| s.run.start == Start::Place)
        .collect()
}

fn with(scenes: &[(String, Scene)], change: impl Fn(&mut Scene)) -> Vec<(String, Scene)> {
    scenes
        .iter()
        .map(|(id, s)| {
            let mut s = s.clone();
            change(&mut s);
            (id.clone(), s)
        })
        .collect()
}

fn settling(scenes: &[(String, Scene)]) -> Vec<(String, Scene)> {
    with(scenes, |s| s.run.start = Start::Settle)
}

/// `|(Δv_x, Δv_y, Δω·|ρ|)|`, the twists' difference as velocities at the
/// contact point `ρ`, against the larger of the approach speed `|v_C⁻|` and
/// the post-impact twist at the contact `|(v_x⁺, v_y⁺, ω⁺·|ρ|)|`: a corner
/// hit leaves the robot spinning at three times its approach speed at the
/// contact, and its twist is as precise relative to that; elsewhere the
/// approach speed is the larger.
fn twist_rel(a: &SceneReport, b: &SceneReport) -> f64 {
    let (ma, mb) = (a.sim.as_ref().unwrap(), b.sim.as_ref().unwrap());
    let lever = a.contact_in_body_m[0].hypot(a.contact_in_body_m[1]);
    let d: Vec<f64> = (0..3)
        .map(|i| ma.twist_after[i] - mb.twist_after[i])
        .collect();
    let after = &ma.twist_after;
    let speed = ma.twist_before[0]
        .hypot(ma.twist_before[1])
        .max(Vector3::new(after[0], after[1], after[2] * lever).norm());
    Vector3::new(d[0], d[1], d[2] * lever).norm() / speed
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Every placed report against its settled one within `tol(scene)`.
fn assert_agree(
    scenes: &[(String, Scene)],
    placed: &[SceneReport],
    settled: &[SceneReport],
    tol: impl Fn(&Scene) -> f64,
) {
    for ((p, s), (_, scene)) in placed.iter().zip(settled).zip(scenes) {
        let tol = tol(scene);
        assert_eq!((p.rest.start, s.rest.start), (Start::Place, Start::Settle));
        let (mp, ms) = (p.sim.as_ref().unwrap(), s.sim.as_ref().unwrap());
        let impulse = rel(mp.impulse_n_s, ms.impulse_n_s);
        let exact = rel(
            p.analytic.as_ref().unwrap().impulse_n_s,
            s.analytic.as_ref().unwrap().impulse_n_s,
        );
        let twist = twist_rel(p, s);
        assert!(
            impulse <= tol && exact <= tol && twist <= tol,
            "{}: impulse {impulse:e}, exact prediction {exact:e}, twist {twist:e} (bound {tol:e})",
            p.scene
        );
        assert_eq!(mp.impact_steps, ms.impact_steps, "{}", p.scene);
    }
}

/// Placed where the settled robot stands: at the scene's steering angles
/// with the root held level, where settling moves nothing; at the angles
/// it settled to with a free root, whose casters creep while it settles
/// (0.05° in 0.3 s: the soft contacts tilt the platform by 1e-4 rad and it
/// rolls down that slope), a drift its one-step impact, with the wheels
/// sliding at up to 0.9 m/s, turns into a 1 % different impulse.
fn placed_where_settled(scenes: &[(String, Scene)], settled: &[SceneReport]) -> Vec<SceneReport> {
    let moved: Vec<(String, Scene)> = scenes
        .iter()
        .zip(settled)
        .map(|((id, s), r)| {
            let mut s = s.clone();
            s.approach.phi_deg = r.sim.as_ref().unwrap().phi_before_deg;
            (id.clone(), s)
        })
        .collect();
    run_scenes(&moved, 2)
}

#[test]
fn every_shipped_scene_gets_the_same_verdict_placed_as_settled() {
    let scenes = shipped();
    assert!(scenes.len() >= 40, "the shipped scenes are found");
    let placed = run_scenes(&scenes, 2);
    let settled = run_scenes(&settling(&scenes), 2);
    for (p, s) in placed.iter().zip(&settled) {
        assert!(
            s.passed,
            "{}: the reference passes: {:?}",
            s.scene, s.failures
        );
        assert_eq!(p.passed, s.passed, "{}: {:?}", p.scene, p.failures);
        assert!(p.rest.placed.is_some() && s.rest.placed.is_none());
    }
}

#[test]
fn placed_where_the_settled_robot_stands_every_scene_agrees_with_it_settled() {
    let scenes = shipped();
    let settled = run_scenes(&settling(&scenes), 2);
    assert_agree(
        &scenes,
        &placed_where_settled(&scenes, &settled),
        &settled,
        |_| PLACEMENT_EQUIVALENCE_REL,
    );
}

#[test]
fn without_contact_recycling_placed_and_settled_agree_to_the_settles_residual() {
    let scenes = with(&shipped(), |s| s.engine.contact_recycling = false);
    let settled = run_scenes(&settling(&scenes), 2);
    assert_agree(
        &scenes,
        &placed_where_settled(&scenes, &settled),
        &settled,
        |s| match s.engine.root {
            RootMode::HeldLevel => NO_RECYCLING_EQUIVALENCE_REL,
            RootMode::Free => NO_RECYCLING_FREE_ROOT_EQUIVALENCE_REL,
        },
    );
}
