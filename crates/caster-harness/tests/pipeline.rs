//! The scene pipeline's parts without an engine: the impact episode ends
//! where its restitution mode says (plastic at compression end, harness one
//! push later, engine at the first step without wall impulse); the verdict
//! fails exactly the checks that are off; the settle specification's key
//! changes with everything settling reads and with nothing else.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::{RobotParams, WallContact};
use caster_registry::EngineBounce;
use caster_registry::consistency::ImpactResiduals;
use caster_registry::episode::{Action, Episode, Observation, Rules, Snapshot};
use caster_registry::judge::judge;
use caster_registry::predict::{Predictions, compare, predict};
use caster_registry::scene::DEFAULT_SETTLE_S;
use caster_registry::scene::{RestitutionMode, Scene, Tolerances};
use caster_registry::{Measured, RestSpec, Start};
use caster_sim::{ChainState, PairImpulse, SimState};
use nalgebra::{Vector2, Vector3};

/// A state with platform twist `(v, 0, 0)`.
fn snapshot(time_s: f64, v: f64) -> Snapshot {
    let chain = ChainState {
        phi_rad: 0.0,
        eta_dot: 0.0,
        theta_dot: 0.0,
        phi_dot: 0.0,
    };
    Snapshot {
        state: SimState {
            time_s,
            position_m: [0.0; 3],
            heading_rad: 0.0,
            twist_in_body: [v, 0.0, 0.0],
            vertical_velocity_m_per_s: 0.0,
            chains: [chain; 3],
            // the same motion in the spatial model's coordinates
            spatial_velocity: [v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        },
        kinetic_energy_j: 0.5 * v * v,
    }
}

/// One step: wall impulse `j`, contact normal velocity `vn` (approach speed 1).
fn step(time_s: f64, j: f64, vn: f64) -> Observation {
    Observation {
        now: snapshot(time_s, -vn),
        wall: PairImpulse {
            normal_n_s: j,
            ..PairImpulse::default()
        },
        other_walls: PairImpulse::default(),
        wheels: [PairImpulse::default(); 3],
        wheel_slip_m_per_s: [[0.0; 2]; 3],
        contact_normal_velocity_m_per_s: vn,
    }
}

fn rules(mode: RestitutionMode) -> Rules {
    Rules {
        mode,
        restitution: 0.8,
        approach_normal_speed_m_per_s: 1.0,
        until_separated: false,
    }
}

/// Feed the steps; return the final episode and the actions taken.
fn run(mode: RestitutionMode, steps: &[Observation]) -> (Episode, Vec<Action>) {
    let mut e = Episode::start(snapshot(0.0, 1.0));
    let mut actions = Vec::new();
    for o in steps {
        let a;
        (e, a) = e.advance(o, &rules(mode));
        actions.push(a);
        if e.impact().is_some() {
            break;
        }
    }
    (e, actions)
}

/// Residuals that keep every law (the verdicts below are the reference's).
const KEPT: ImpactResiduals = ImpactResiduals {
    momentum: 0.0,
    no_pull: 0.0,
    approach_after: 0.0,
    complementarity: 0.0,
    cone: 0.0,
    maximum_dissipation: None,
    energy_gain: 0.0,
    newton_restitution: 0.0,
    poisson_restitution: 0.0,
    restitution: 0.8,
    wall_impulse_n_s: 1.0,
    approach_speed_m_per_s: 1.0,
    precision: caster_registry::Precision::Float64,
};

#[test]
fn a_plastic_impact_ends_when_compression_ends_and_starts_after_the_last_free_step() {
    let steps = [
        step(1.0, 0.0, -1.0),
        step(2.0, 3.0, -0.5),
        step(3.0, 2.0, -0.0005),
        step(4.0, 0.0, 0.0),
    ];
    let (e, actions) = run(RestitutionMode::Plastic, &steps);
    let impact = e.impact().unwrap();
    assert_eq!(
        impact.pre.state.time_s, 1.0,
        "pre is the last step without impulse"
    );
    assert_eq!(
        impact.post.state.time_s, 3.0,
        "|v_n| < 1e-3 of the approach ends it"
    );
    assert_eq!(impact.sums.engine_impulse_n_s, 5.0);
    assert_eq!(impact.sums.steps_with_impulse, 2);
    assert_eq!(impact.harness_impulse_n_s, 0.0);
    assert!(actions.iter().all(|a| *a == Action::Continue));
}

#[test]
fn the_harness_pushes_e_times_the_compression_impulse_once_and_the_next_step_ends_it() {
    let steps = [
        step(1.0, 4.0, -0.2),
        step(2.0, 1.0, 0.0),
        step(3.0, 0.0, 0.8),
        step(4.0, 0.0, 0.8),
    ];
    let mut e = Episode::start(snapshot(0.0, 1.0));
    let r = rules(RestitutionMode::Harness);
    let (e1, a1) = e.advance(&steps[0], &r);
    assert_eq!(a1, Action::Continue);
    let (e2, a2) = e1.advance(&steps[1], &r);
    assert_eq!(
        a2,
        Action::Push {
            impulse_n_s: 0.8 * 5.0
        }
    );
    assert_eq!(
        e2.push_in_flight_n_s(),
        0.8 * 5.0,
        "the push is recorded with the next step"
    );
    e = e2;
    let (e3, _) = e.advance(&steps[2], &r);
    let impact = e3.impact().unwrap();
    assert_eq!(impact.post.state.time_s, 3.0);
    assert_eq!(impact.harness_impulse_n_s, 4.0);
    assert_eq!(e3.push_in_flight_n_s(), 0.0);
}

#[test]
fn the_engine_bounce_ends_at_the_last_step_with_wall_impulse() {
    let steps = [
        step(1.0, 0.0, -1.0),
        step(2.0, 4.0, -0.1),
        step(3.0, 3.0, 0.6),
        step(4.0, 0.0, 0.8),
    ];
    let (e, _) = run(RestitutionMode::Engine, &steps);
    let impact = e.impact().unwrap();
    assert_eq!(impact.post.state.time_s, 3.0);
    assert_eq!(impact.sums.engine_impulse_n_s, 7.0);
}

/// A corner's engine bounce: the first wall bounces, a step later the
/// second contact (still approaching) takes impulse; the impact ends only
/// once no contact approaches, and sums both.
#[test]
fn a_corner_engine_bounce_lasts_until_no_contact_approaches() {
    let steps = [
        step(1.0, 0.0, -1.0),
        step(2.0, 4.0, -0.5),
        step(3.0, 0.0, -0.5),
        step(4.0, 2.0, 0.3),
        step(5.0, 0.0, 0.3),
    ];
    let corner = Rules {
        until_separated: true,
        ..rules(RestitutionMode::Engine)
    };
    let mut e = Episode::start(snapshot(0.0, 1.0));
    for o in &steps {
        (e, _) = e.advance(o, &corner);
    }
    let impact = e.impact().unwrap_or_else(|| panic!("not done: {e:?}"));
    assert_eq!(impact.post.state.time_s, 4.0);
    assert_eq!(impact.sums.engine_impulse_n_s, 6.0);
    // One wall's rule would have ended it after the first bounce.
    let (single, _) = run(RestitutionMode::Engine, &steps);
    assert_eq!(
        single.impact().map(|i| i.sums.engine_impulse_n_s),
        Some(4.0)
    );
}

#[test]
fn an_approach_without_wall_impulse_never_starts_an_episode() {
    let steps = [step(1.0, 0.0, -1.0), step(2.0, 0.0, -1.0)];
    let (e, _) = run(RestitutionMode::Plastic, &steps);
    assert!(!e.started() && e.impact().is_none());
    assert!(e.is_approach(0.0) && !e.is_approach(1.0));
}

/// The exact model at Fig. 8's configuration, 1 m/s head-on, and a
/// measurement that agrees with it except for `impulse_scale`.
fn case(impulse_scale: f64) -> (Measured, Predictions, WallContact) {
    let params = RobotParams::default();
    let contact = WallContact {
        contact_in_body: Vector2::new(-0.15, 0.0),
        normal_in_body: Vector2::new(1.0, 0.0),
        restitution: 0.8,
    };
    let phi = caster_model::deg_to_rad(&[45.0, 45.0, 45.0]);
    let u = Vector3::new(-1.0, 0.0, 0.0);
    let p = predict(&params, &phi, &u, &contact).unwrap();
    let j = p.exact.impulse_n_s * impulse_scale;
    let m = Measured {
        impulse_n_s: j,
        engine_impulse_n_s: j / 1.8,
        harness_impulse_n_s: j * 0.8 / 1.8,
        tangential_impulse_n_s: 0.0,
        impact_steps: 3,
        twist_before: p.exact.twist_before,
        twist_after: p.exact.twist_after,
        phi_before_deg: [45.0; 3],
        chain_rates_before: [[0.0; 3]; 3],
        chain_rates_after: p.chain_rates_after,
        effective_restitution: 0.8,
        energy_lost_j: p.exact.energy_lost_j,
        max_slip_during_impact_m_per_s: 0.0,
        momentum_impulse_n_s: j,
    };
    (m, p, contact)
}

#[test]
fn a_measurement_equal_to_the_model_passes_and_one_outside_the_impulse_tolerance_fails_once() {
    let tol = Tolerances::default();
    let (m, p, _) = case(1.0);
    let e = compare(&m, &p, 0.15);
    assert!(e.impulse_rel.abs() < 1e-15 && e.twist_rel < 1e-15);
    assert!(
        judge(
            RestitutionMode::Harness,
            EngineBounce::TwoMass,
            0.8,
            &tol,
            &m,
            &p,
            &e,
            &KEPT
        )
        .is_empty()
    );
    let (m, p, _) = case(1.0 + 2.0 * tol.impulse_rel);
    let e = compare(&m, &p, 0.15);
    let failures = judge(
        RestitutionMode::Plastic,
        EngineBounce::TwoMass,
        0.8,
        &tol,
        &m,
        &p,
        &e,
        &KEPT,
    );
    assert_eq!(failures.len(), 1, "{failures:?}");
    assert!(failures[0].contains("the exact model"), "{failures:?}");
}

#[test]
fn a_non_finite_error_fails_its_check() {
    let tol = Tolerances::default();
    let (mut m, p, _) = case(1.0);
    m.twist_after[0] = f64::NAN;
    let e = compare(&m, &p, 0.15);
    let failures = judge(
        RestitutionMode::Plastic,
        EngineBounce::TwoMass,
        0.8,
        &tol,
        &m,
        &p,
        &e,
        &KEPT,
    );
    assert!(failures.iter().any(|f| f.contains("twist")), "{failures:?}");
}

#[test]
fn the_engine_bounce_is_judged_against_the_two_mass_explanation_only() {
    let tol = Tolerances::default();
    let (mut m, p, _) = case(1.0);
    m.impulse_n_s = p.two_mass.impulse_n_s;
    m.twist_after = [9.0, 9.0, 9.0]; // not judged in engine mode
    m.effective_restitution = 0.0; // nor is e_eff
    let e = compare(&m, &p, 0.15);
    assert!(
        judge(
            RestitutionMode::Engine,
            EngineBounce::TwoMass,
            0.8,
            &tol,
            &m,
            &p,
            &e,
            &KEPT
        )
        .is_empty()
    );
    let failures = judge(
        RestitutionMode::Harness,
        EngineBounce::TwoMass,
        0.8,
        &tol,
        &m,
        &p,
        &e,
        &KEPT,
    );
    assert!(
        failures.iter().any(|f| f.contains("effective restitution")),
        "{failures:?}"
    );
}

/// A bounce that claims `e` (MuJoCo's) is judged as the harness's is:
/// the exact model, the twist and the effective restitution.
#[test]
fn an_exact_engine_bounce_is_judged_like_the_harness_bounce() {
    let tol = Tolerances::default();
    let (m, p, _) = case(1.0);
    let e = compare(&m, &p, 0.15);
    assert!(
        judge(
            RestitutionMode::Engine,
            EngineBounce::Exact,
            0.8,
            &tol,
            &m,
            &p,
            &e,
            &KEPT
        )
        .is_empty()
    );
    let (mut m, p, _) = case(1.0);
    m.impulse_n_s = p.two_mass.impulse_n_s;
    m.effective_restitution = 0.0;
    let e = compare(&m, &p, 0.15);
    let failures = judge(
        RestitutionMode::Engine,
        EngineBounce::Exact,
        0.8,
        &tol,
        &m,
        &p,
        &e,
        &KEPT,
    );
    assert!(
        failures.iter().any(|f| f.contains("the exact model"))
            && failures.iter().any(|f| f.contains("effective restitution")),
        "{failures:?}"
    );
}

const SCENE: &str = "description = \"t\"\n[approach]\nphi_deg = [45, 45, 45]\nspeed_m_per_s = 1.0\n[wall]\nrestitution = 0.8\nrestitution_mode = \"harness\"\n";

/// Whether changing `f` changes the rest key of `base`.
fn key_moves(base: &Scene, f: &dyn Fn(&mut Scene)) -> bool {
    let mut s = base.clone();
    f(&mut s);
    RestSpec::of(&s).key() != RestSpec::of(base).key()
}

#[test]
fn the_settle_key_changes_with_what_settling_reads_and_with_nothing_else() {
    let mut base = Scene::from_toml_str(SCENE, "t.toml").unwrap();
    base.run.start = Start::Settle;
    let differs = |f: &dyn Fn(&mut Scene)| key_moves(&base, f);
    assert!(differs(&|s| s.robot.platform_mass_kg *= 1.01));
    assert!(differs(&|s| s.approach.phi_deg[2] = 46.0));
    assert!(differs(&|s| s.wall.bumper_offset_m[1] = 0.01));
    assert!(differs(&|s| s.engine.stabilization_iterations += 1));
    assert!(differs(&|s| s.engine.wheel_friction = 1.0));
    assert!(differs(&|s| s.run.settle_dt_s = Some(5e-4)));
    assert!(differs(&|s| s.run.settle_s = Some(0.1)));
    assert!(differs(&|s| s.run.start = Start::Place));
    // the impact step is replaced by the settling step while settling
    assert!(!differs(&|s| s.engine.dt_s = 1e-4));
    assert!(!differs(&|s| s.run.settle_s = Some(DEFAULT_SETTLE_S)));
    assert!(!differs(&|s| s.approach.speed_m_per_s = 2.0));
    assert!(!differs(&|s| s.wall.restitution = 0.5));
    assert!(!differs(&|s| s.wall.incidence_deg = 30.0));
    assert!(!differs(&|s| s.tolerances.impulse_rel = 0.1));
    assert!(!differs(&|s| s.run.time_limit_s = 1.0));
    assert_eq!(RestSpec::of(&base).steps(), 300);
}

/// A placed robot is placed at the impact step (its warm-start impulses
/// are per step), so the key moves with it; settling keys do not apply.
#[test]
fn the_placement_key_changes_with_what_placement_reads_and_with_nothing_else() {
    let base = Scene::from_toml_str(SCENE, "t.toml").unwrap();
    assert_eq!(base.run.start, Start::Place);
    let differs = |f: &dyn Fn(&mut Scene)| key_moves(&base, f);
    assert!(differs(&|s| s.robot.r_m *= 1.01));
    assert!(differs(&|s| s.approach.phi_deg[0] = 46.0));
    assert!(differs(&|s| s.wall.bumper_offset_m[0] = 0.01));
    assert!(differs(&|s| s.engine.stabilization_iterations += 1));
    assert!(differs(&|s| s.engine.dt_s = 1e-4));
    assert!(!differs(&|s| s.approach.speed_m_per_s = 2.0));
    assert!(!differs(&|s| s.approach.direction_deg = 10.0));
    assert!(!differs(&|s| s.wall.incidence_deg = 30.0));
    assert!(!differs(&|s| s.run.time_limit_s = 1.0));
    assert_eq!(RestSpec::of(&base).steps(), 0, "placing advances no clock");
}

/// The contact's normal velocity is the platform point's at the bumper's
/// height: a pitching robot's bumper 2 cm above `C` moves 4 % faster into
/// the wall than `C` (ω_y = 2 rad/s × 0.02 m), which the planar `wᵀu` misses;
/// at `C`'s height they agree.
#[test]
fn the_contact_velocity_is_read_at_the_bumper_height() {
    use caster_registry::predict::contact_normal_velocity;
    let mut state = snapshot(0.0, 1.0).state;
    state.spatial_velocity = [1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let contact = WallContact {
        contact_in_body: Vector2::new(0.3, 0.0),
        normal_in_body: Vector2::new(-1.0, 0.0),
        restitution: 0.8,
    };
    let planar = contact
        .wrench_direction()
        .dot(&Vector3::from(state.twist_in_body));
    assert_eq!(contact_normal_velocity(&state, &contact, 0.0), planar);
    let raised = contact_normal_velocity(&state, &contact, 0.02);
    assert!((raised - (-1.04)).abs() < 1e-15, "{raised}");
}

/// A scene judged by its residuals fails on each judged law it breaks,
/// named with its value, and on nothing else: the restitution laws and the
/// per-point laws are measured there, not judged.
#[test]
fn a_scene_judged_by_its_residuals_fails_on_the_laws_it_breaks() {
    assert!(caster_registry::judge::by_residuals(&KEPT).is_empty());
    let broken = ImpactResiduals {
        momentum: 0.05,
        cone: 1e-6,
        newton_restitution: 0.5,
        complementarity: 0.5,
        ..KEPT
    };
    let failures = caster_registry::judge::by_residuals(&broken);
    assert_eq!(failures.len(), 2, "{failures:?}");
    assert!(
        failures[0].contains("momentum 5.0e-2 > 1e-2"),
        "{failures:?}"
    );
    assert!(
        failures[1].contains("friction-cone 1.0e-6 > 1e-9"),
        "{failures:?}"
    );
}
