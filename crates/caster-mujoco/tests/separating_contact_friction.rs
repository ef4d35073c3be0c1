//! MuJoCo holds a contact that separates slower than μ times its sliding
//! speed, on the example `separating_contact_friction`
//! (`docs/upstream/mujoco-separating-contact-friction.md`): a weightless
//! ball touching the floor, sliding at `v_t` and leaving at `v_n`. Coulomb's
//! law with Signorini's condition gives it nothing for every `v_n ≥ 0`;
//! MuJoCo gives nothing exactly when `v_n ≥ μ v_t` (the dual cone), and
//! below that brakes the ball and pushes it off along the cone's edge.
#![cfg(feature = "mujoco")]

#[path = "../examples/separating_contact_friction.rs"]
mod example;

use example::{Cone, SLIDE_M_PER_S, run};

/// Without friction the only force is the contact's reference spring on
/// the 1 nm the ball starts inside the floor, and only while it stays there
/// (`v_n = 0`): measured 1.8e-6 N·s over two steps, four orders of
/// magnitude below the held ball's friction (1e-2 N·s).
const FRICTIONLESS_IMPULSE_N_S: f64 = 1e-5;
/// Held, the impulse lies on the friction cone's edge, `|p_t| = μ p_n`;
/// measured within 0.07 % on both cones (the spring term and the pyramid's
/// edges are what is left).
const EDGE_REL: f64 = 0.01;
/// Just either side of the dual cone's edge `v_n = μ v_t`.
const EDGE_MARGIN: f64 = 0.01;

#[test]
fn without_friction_a_separating_or_sliding_ball_is_left_alone() {
    for cone in [Cone::Elliptic, Cone::Pyramidal] {
        for v_n in [0.0, 0.5, 2.0] {
            let o = run(0.0, v_n, cone).unwrap();
            assert!(
                o.tangential_impulse_n_s.abs() < FRICTIONLESS_IMPULSE_N_S,
                "{o:?}"
            );
            assert!(
                o.normal_impulse_n_s.abs() < FRICTIONLESS_IMPULSE_N_S,
                "{o:?}"
            );
        }
    }
}

#[test]
fn a_ball_leaving_faster_than_mu_times_its_slide_is_left_alone() {
    for cone in [Cone::Elliptic, Cone::Pyramidal] {
        for mu in [0.5, 1.0, 2.0] {
            let o = run(mu, (1.0 + EDGE_MARGIN) * mu * SLIDE_M_PER_S, cone).unwrap();
            assert_eq!(o.steps_with_force, 0, "{cone:?} μ {mu}: {o:?}");
            assert_eq!(o.tangential_impulse_n_s, 0.0, "{o:?}");
        }
    }
}

#[test]
fn a_ball_leaving_slower_is_braked_and_pushed_off_along_the_cone_edge() {
    for cone in [Cone::Elliptic, Cone::Pyramidal] {
        for mu in [0.5, 1.0, 2.0] {
            for fraction in [0.0, 0.5, 1.0 - EDGE_MARGIN] {
                let o = run(mu, fraction * mu * SLIDE_M_PER_S, cone).unwrap();
                let tag = format!("{cone:?} μ {mu} v_n = {fraction} μ v_t: {o:?}");
                assert!(o.steps_with_force >= 1, "{tag}");
                assert!(
                    o.tangential_impulse_n_s < 0.0 && o.normal_impulse_n_s > 0.0,
                    "{tag}"
                );
                let along = -o.tangential_impulse_n_s;
                assert!(
                    (along / (mu * o.normal_impulse_n_s) - 1.0).abs() < EDGE_REL,
                    "{tag}"
                );
            }
        }
    }
}
