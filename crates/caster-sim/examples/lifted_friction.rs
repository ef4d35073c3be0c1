//! The smallest reproduction of the `μ W dt` friction of a one-step impact
//! (`docs/upstream/rapier-one-step-impact-friction.md`): a solid ball
//! rolls on the ground and hits a frictionless wall at its own height,
//! plastically (e = 0).
//!
//! The rigid impact: the wall's impulse is horizontal through the ball's
//! centre, so it presses nothing into the ground; the ground's normal
//! impulse over the impact is the weight's, `W τ`, zero for an impact of
//! duration `τ → 0`, and so is its friction. The ball stops and keeps its
//! spin: `J = m v`. The engine resolves the impact within one step, in
//! which the ground carries `W dt`: its friction may reach `μ W dt`, and if
//! it does, it stops the spin too, which takes `F = I v / r²` and lets the
//! wall push `J = m v + F`. So the engine's first-step impulse is
//! `m v + min(μ W dt, I v / r²)`. The example prints both, for several
//! friction coefficients and time steps.
//!
//! `cargo run --release -p caster-sim --example lifted_friction`
//! (needs nothing but `rapier3d-f64`).

use rapier3d_f64::prelude::*;

/// Ball mass (kg), radius (m), moment of inertia of a solid ball (kg·m²).
pub const MASS_KG: f64 = 1.0;
/// Ball radius (m).
pub const RADIUS_M: f64 = 0.05;
/// A solid ball's moment of inertia about its centre (kg·m²).
pub const INERTIA_KG_M2: f64 = 0.4 * MASS_KG * RADIUS_M * RADIUS_M;
/// Approach speed (m/s) and gravity (m/s²).
pub const SPEED_M_PER_S: f64 = 1.0;
/// Gravity (m/s², downwards).
pub const GRAVITY_M_PER_S2: f64 = 9.81;

/// What one run measured.
#[derive(Debug, Clone, Copy)]
pub struct Run {
    /// The wall's impulse in the first step it touches (N·s).
    pub first_step_wall_n_s: f64,
    /// The ground's friction impulse in that step, from the spin it took
    /// away: `I Δω / r` (N·s).
    pub first_step_friction_n_s: f64,
    /// The ground's normal impulse in that step (N·s): about `W dt`.
    pub first_step_ground_normal_n_s: f64,
    /// The wall's impulse in the step after (N·s).
    pub second_step_wall_n_s: f64,
}

/// The rigid impact's impulse: the ball stops, its spin kept (N·s).
#[must_use]
pub fn rigid_impulse_n_s() -> f64 {
    MASS_KG * SPEED_M_PER_S
}

/// The impulse of an impact that lasts one step `dt` with ground friction
/// `mu`: the rigid one plus the friction the step allows, at most what
/// stops the spin (N·s).
#[must_use]
pub fn one_step_impulse_n_s(mu: f64, dt: f64) -> f64 {
    let cap = mu * MASS_KG * GRAVITY_M_PER_S2 * dt;
    let stop_spin = INERTIA_KG_M2 * SPEED_M_PER_S / (RADIUS_M * RADIUS_M);
    rigid_impulse_n_s() + cap.min(stop_spin)
}

/// Roll the ball into the wall with ground friction `mu` at time step `dt`.
#[must_use]
pub fn run(mu: f64, dt: f64) -> Run {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -GRAVITY_M_PER_S2);
    world.integration_parameters.dt = dt;
    world
        .integration_parameters
        .num_internal_stabilization_iterations = 16;
    let ball = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, RADIUS_M))
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                MASS_KG,
                Vector::splat(INERTIA_KG_M2),
            )),
    );
    let ball_collider = world.insert_collider(
        ColliderBuilder::ball(RADIUS_M)
            .density(0.0)
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0),
        Some(ball),
    );
    let ground = world.insert_collider(
        ColliderBuilder::cuboid(50.0, 50.0, 0.5)
            .translation(Vector::new(0.0, 0.0, -0.5))
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Min),
        None,
    );
    // Rest on the ground, then roll along +x (spin about +y).
    for _ in 0..((0.3 / dt) as usize) {
        world.step();
    }
    let x = world.bodies[ball].translation().x;
    let body = &mut world.bodies[ball];
    body.set_linvel(Vector::new(SPEED_M_PER_S, 0.0, 0.0), true);
    body.set_angvel(Vector::new(0.0, SPEED_M_PER_S / RADIUS_M, 0.0), true);
    let wall_x = x + RADIUS_M + 0.25 * SPEED_M_PER_S * dt;
    let wall = world.insert_collider(
        ColliderBuilder::cuboid(0.5, 5.0, 5.0)
            .translation(Vector::new(wall_x + 0.5, 0.0, 0.0))
            .friction(0.0)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0),
        None,
    );
    let mut out = Run {
        first_step_wall_n_s: 0.0,
        first_step_friction_n_s: 0.0,
        first_step_ground_normal_n_s: 0.0,
        second_step_wall_n_s: 0.0,
    };
    for _ in 0..((0.01 / dt) as usize) {
        let spin_before = world.bodies[ball].angvel().y;
        world.step();
        let (wall_n, _) = impulses(&world, ball_collider, wall);
        if wall_n > 0.0 {
            let (ground_n, _) = impulses(&world, ball_collider, ground);
            let spin_after = world.bodies[ball].angvel().y;
            world.step();
            out = Run {
                first_step_wall_n_s: wall_n,
                first_step_friction_n_s: INERTIA_KG_M2 * (spin_before - spin_after) / RADIUS_M,
                first_step_ground_normal_n_s: ground_n,
                second_step_wall_n_s: impulses(&world, ball_collider, wall).0,
            };
            break;
        }
    }
    out
}

/// The step's normal and tangential impulses between two colliders (N·s)
/// as the solver contacts store them.
fn impulses(world: &PhysicsWorld, a: ColliderHandle, b: ColliderHandle) -> (f64, f64) {
    let Some(pair) = world.narrow_phase.contact_pair(a, b) else {
        return (0.0, 0.0);
    };
    let (mut n, mut t) = (0.0, 0.0);
    for m in pair.solver_manifolds() {
        for p in &m.points {
            n += p.data.impulse;
            t += p.data.tangent_impulse.norm();
        }
    }
    (n, t)
}

#[cfg_attr(
    test,
    expect(
        dead_code,
        reason = "the test that includes this file has its own entry points"
    )
)]
fn main() {
    println!(
        "rigid impact: J = m v = {:.4} N·s; the spin is stopped by F = I v / r² = {:.4} N·s",
        rigid_impulse_n_s(),
        INERTIA_KG_M2 * SPEED_M_PER_S / (RADIUS_M * RADIUS_M)
    );
    println!(
        "\n| μ | dt (s) | μ W dt (N·s) | engine J, first step (N·s) | m v + min(μ W dt, I v/r²) | vs rigid | friction, first step (N·s) | ground normal / W dt | wall, next step (N·s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for mu in [0.1, 1.0, 10.0, 1000.0] {
        for dt in [1e-3, 2.5e-4, 3.125e-5] {
            let r = run(mu, dt);
            let w_dt = MASS_KG * GRAVITY_M_PER_S2 * dt;
            println!(
                "| {mu} | {dt} | {:.5} | {:.5} | {:.5} | {:+.2} % | {:.5} | {:.3} | {:.5} |",
                mu * w_dt,
                r.first_step_wall_n_s,
                one_step_impulse_n_s(mu, dt),
                100.0 * (r.first_step_wall_n_s / rigid_impulse_n_s() - 1.0),
                r.first_step_friction_n_s,
                r.first_step_ground_normal_n_s / w_dt,
                r.second_step_wall_n_s
            );
        }
    }
}
