//! What Rapier reports as a contact's impulse, against the momentum the
//! contact changed, on the smallest scenes that show it:
//!
//! 1. a 1 kg ball resting on the ground: each step, the ground's impulse
//!    should be the ball's weight over the step, `m g dt`;
//! 2. the same ball, no gravity, at 1 m/s into a wall, both with
//!    restitution 0.8 (`Max`): it should leave at 0.8 m/s, and the impulses
//!    reported over the impact should sum to the momentum change,
//!    `m (1 + 0.8)`.
//!
//! Measured on rapier3d-f64 0.35.0-beta.0, 0.35.1, 0.35.2 and 0.36.1
//! (docs/upstream/rapier-0.35-contact-impulse-and-restitution.md).

use rapier3d_f64::prelude::*;

const MASS_KG: f64 = 1.0;
const RADIUS_M: f64 = 0.5;
const G_M_PER_S2: f64 = 9.81;

fn world(gravity: f64) -> PhysicsWorld {
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::new(0.0, 0.0, -gravity);
    w
}

fn ball(w: &mut PhysicsWorld, at: Vector, velocity: Vector) -> (RigidBodyHandle, ColliderHandle) {
    let body = w.insert_body(RigidBodyBuilder::dynamic().translation(at).linvel(velocity).build());
    let collider = ColliderBuilder::ball(RADIUS_M)
        .mass(MASS_KG)
        .friction(0.0)
        .restitution(0.8)
        .restitution_combine_rule(CoefficientCombineRule::Max)
        .build();
    (body, w.insert_collider(collider, Some(body)))
}

fn impulse(w: &PhysicsWorld, a: ColliderHandle, b: ColliderHandle) -> f64 {
    w.narrow_phase
        .contact_pair(a, b)
        .map_or(0.0, |p| p.total_impulse_magnitude())
}

fn resting() {
    let mut w = world(G_M_PER_S2);
    let ground = ColliderBuilder::cuboid(5.0, 5.0, 0.5)
        .translation(Vector::new(0.0, 0.0, -0.5))
        .build();
    let ground = w.insert_collider(ground, None);
    let (_, c) = ball(&mut w, Vector::new(0.0, 0.0, RADIUS_M), Vector::ZERO);
    for _ in 0..120 {
        w.step();
    }
    let dt = w.integration_parameters.dt;
    println!(
        "resting 1 kg ball: the ground's impulse in one step {:.6} N·s, the weight over the step m g dt = {:.6} N·s",
        impulse(&w, ground, c),
        MASS_KG * G_M_PER_S2 * dt
    );
}

fn bounce() {
    let mut w = world(0.0);
    let wall = ColliderBuilder::cuboid(0.5, 5.0, 5.0)
        .translation(Vector::new(RADIUS_M + 0.1 + 0.5, 0.0, 0.0))
        .restitution(0.8)
        .friction(0.0)
        .build();
    let wall = w.insert_collider(wall, None);
    let (b, c) = ball(&mut w, Vector::ZERO, Vector::new(1.0, 0.0, 0.0));
    let mut reported = 0.0;
    let mut steps = 0;
    for _ in 0..120 {
        w.step();
        let j = impulse(&w, wall, c);
        if j > 0.0 {
            steps += 1;
        }
        reported += j;
    }
    let v = w.bodies[b].linvel().x;
    println!(
        "ball at 1 m/s into a wall, e = 0.8: leaves at {v:+.6} m/s (e = {:.6}); impulses reported over {steps} step(s) sum to {reported:.6} N·s, the momentum change is {:.6} N·s",
        -v,
        MASS_KG * (1.0 - v)
    );
}

fn main() {
    resting();
    bounce();
}
