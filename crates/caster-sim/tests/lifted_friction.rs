//! The `μ W dt` friction of a one-step impact, on the example
//! `lifted_friction` (a solid ball rolling into a frictionless wall at its
//! own height, plastic): the rigid impact's wall impulse is `m v`, the
//! engine's first step adds the ground friction the step's weight allows,
//! `min(μ W dt, I v / r²)` (`docs/upstream/rapier-one-step-impact-friction.md`).

#[path = "../examples/lifted_friction.rs"]
mod example;

use example::{
    GRAVITY_M_PER_S2, INERTIA_KG_M2, MASS_KG, RADIUS_M, SPEED_M_PER_S, one_step_impulse_n_s,
    rigid_impulse_n_s, run,
};

/// The first step's friction against `min(μ W dt, I v / r²)`, relative:
/// the ground's normal impulse in the step is the weight's to 1e-3
/// (measured: its ratio to `W dt` prints as 1.000), and the friction is
/// exactly μ times it or exactly what stops the spin.
const FRICTION_REL_TOL: f64 = 2e-3;
/// With μ = 1000 the spin stops within the step and the wall takes the
/// whole rolling ball, `m v + I v / r²`, to the solver's tolerance
/// (measured: 1.40000 of 1.4).
const ROLLING_IMPULSE_REL_TOL: f64 = 1e-4;
/// The wall's impulse in the step after, once the spin is stopped: the
/// ball rests against the wall (measured: below 5e-6 N·s).
const NOTHING_LEFT_N_S: f64 = 1e-4;

#[test]
fn the_impact_steps_friction_is_mu_w_dt_or_what_stops_the_spin() {
    for mu in [1.0, 10.0, 1000.0] {
        for dt in [1e-3, 2.5e-4, 3.125e-5] {
            let r = run(mu, dt);
            let cap = mu * MASS_KG * GRAVITY_M_PER_S2 * dt;
            let stop_spin = INERTIA_KG_M2 * SPEED_M_PER_S / (RADIUS_M * RADIUS_M);
            let expected = cap.min(stop_spin);
            let w_dt = MASS_KG * GRAVITY_M_PER_S2 * dt;
            assert!(
                (r.first_step_ground_normal_n_s / w_dt - 1.0).abs() < FRICTION_REL_TOL,
                "μ {mu}, dt {dt}: the ground carries {} N·s, W dt = {w_dt} N·s",
                r.first_step_ground_normal_n_s
            );
            let rel = (r.first_step_friction_n_s - expected).abs() / expected;
            assert!(
                rel < FRICTION_REL_TOL,
                "μ {mu}, dt {dt}: friction {} N·s, expected {expected} N·s",
                r.first_step_friction_n_s
            );
        }
    }
}

#[test]
fn with_mu_1000_the_wall_takes_the_rolling_ball_where_the_rigid_impact_takes_m_v() {
    for dt in [1e-3, 2.5e-4] {
        let r = run(1000.0, dt);
        let j = r.first_step_wall_n_s;
        // The spin is gone: nothing is left for the next step.
        assert!(r.second_step_wall_n_s < NOTHING_LEFT_N_S, "dt {dt}: {r:?}");
        let rolling = one_step_impulse_n_s(1000.0, dt);
        assert!(
            (j / rolling - 1.0).abs() < ROLLING_IMPULSE_REL_TOL,
            "dt {dt}: {j} N·s, the rolling ball's {rolling} N·s"
        );
        // 40 % above the rigid impact: the finding, not a tolerance.
        assert!(j > 1.3 * rigid_impulse_n_s(), "dt {dt}: {j} N·s");
    }
}

#[test]
fn the_excess_over_the_rigid_impact_shrinks_with_the_time_step() {
    // μ = 10: the cap is below what stops the spin at every step, so the
    // excess follows μ W dt: 32 times smaller at a 32 times smaller step,
    // within a factor of two (the wall answers part of the step's friction
    // in the next step: measured ratio 34).
    let excess = |dt| run(10.0, dt).first_step_wall_n_s - rigid_impulse_n_s();
    let ratio = excess(1e-3) / excess(3.125e-5);
    assert!((16.0..64.0).contains(&ratio), "ratio {ratio}");
}
