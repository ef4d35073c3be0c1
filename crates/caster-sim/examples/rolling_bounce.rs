//! The smallest reproduction of Rapier's restitution pass bouncing with the
//! wrong mass (`docs/upstream/rapier-restitution-pass-sliding-mass.md`): a
//! 5 kg cart on a multibody, with one 0.5 kg ball wheel on a revolute axle
//! rolling on the ground (high friction), hits a wall at 1 m/s with
//! restitution e = 0.8 (wall and bumper frictionless).
//!
//! Rolling, the cart and wheel move as one body of mass
//! `m_roll = m_cart + m_wheel + I_w/r²` along the wall's normal, so Poisson's
//! impulse is `J = (1 + e)·m_roll·v`. The engine's compression is right
//! (`m_roll·v`), but its end-of-step restitution pass re-solves only the
//! wall's normal row, the wheel free to slide, so its bounce adds
//! `e·m_slide·v`, `m_slide = m_cart + m_wheel`. It prints both predictions
//! and what the engine does, at two time steps.
//!
//! `cargo run --release -p caster-sim --example rolling_bounce`
//! (needs nothing but `rapier3d-f64`).

use rapier3d_f64::prelude::*;

/// Cart and wheel masses (kg), wheel radius (m), wheel spin inertia (kg·m²).
const M_CART: f64 = 5.0;
const M_WHEEL: f64 = 0.5;
const R: f64 = 0.025;
const I_SPIN: f64 = 0.5 * M_WHEEL * R * R;
/// The cart's ball bumper radius (m), the approach speed (m/s), restitution.
const BUMPER_M: f64 = 0.2;
const SPEED: f64 = 1.0;
const E: f64 = 0.8;

/// The wall impulse summed over the impact (N·s) and the cart's velocity after.
fn run(dt: f64) -> (f64, f64) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = dt;
    world
        .integration_parameters
        .num_internal_stabilization_iterations = 16;
    let z = R;
    // The cart: its own mass and a small inertia; it hangs on the wheel and
    // on a frictionless skid under it (the skid carries most of the weight).
    let cart = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, z))
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                M_CART,
                Vector::splat(0.05),
            )),
    );
    let bumper = world.insert_collider(
        ColliderBuilder::ball(BUMPER_M)
            .density(0.0)
            .friction(0.0)
            .restitution(E)
            .restitution_combine_rule(CoefficientCombineRule::Max)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_1,
                Group::GROUP_2,
                InteractionTestMode::And,
            )),
        Some(cart),
    );
    for y in [-0.1, 0.1] {
        world.insert_collider(
            ColliderBuilder::ball(R)
                .translation(Vector::new(-0.1, y, 0.0))
                .density(0.0)
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    Group::GROUP_3,
                    Group::GROUP_4,
                    InteractionTestMode::And,
                )),
            Some(cart),
        );
    }
    let wheel = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.1, 0.0, z))
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                M_WHEEL,
                Vector::new(0.5 * I_SPIN, I_SPIN, 0.5 * I_SPIN),
            )),
    );
    world.insert_collider(
        ColliderBuilder::ball(R)
            .density(0.0)
            .friction(1000.0)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_3,
                Group::GROUP_4,
                InteractionTestMode::And,
            )),
        Some(wheel),
    );
    let axle = RevoluteJointBuilder::new(Vector::Y)
        .local_anchor1(Vector::new(0.1, 0.0, 0.0))
        .local_anchor2(Vector::ZERO)
        .contacts_enabled(false);
    world.insert_multibody_joint(cart, wheel, axle);
    world.insert_collider(
        ColliderBuilder::cuboid(50.0, 50.0, 0.5)
            .translation(Vector::new(0.0, 0.0, -0.5))
            .friction(1000.0)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_4,
                Group::GROUP_3,
                InteractionTestMode::And,
            )),
        None,
    );
    // Settle on the ground, then set rolling: cart at SPEED, wheel spinning.
    for _ in 0..((0.3 / dt) as usize) {
        world.step();
    }
    let set = &mut world.multibody_joints;
    let Some(link) = set.rigid_body_link(cart).copied() else {
        return (f64::NAN, f64::NAN);
    };
    let Some(mb) = set.get_multibody_mut(link.multibody) else {
        return (f64::NAN, f64::NAN);
    };
    let ndofs = mb.ndofs();
    let mut gv = mb.generalized_velocity_mut();
    for k in 0..ndofs {
        gv[k] = 0.0;
    }
    gv[0] = SPEED;
    // The wheel's axle DoF (the last): rolling forward along +x about +y.
    gv[ndofs - 1] = SPEED / R;
    let x = world.bodies[cart].translation().x;
    let wall_x = x + BUMPER_M + 0.25 * SPEED * dt;
    let wall = world.insert_collider(
        ColliderBuilder::cuboid(0.5, 5.0, 5.0)
            .translation(Vector::new(wall_x + 0.5, 0.0, 0.5))
            .friction(0.0)
            .restitution(E)
            .restitution_combine_rule(CoefficientCombineRule::Max)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_2,
                Group::GROUP_1,
                InteractionTestMode::And,
            )),
        None,
    );
    let mut total = 0.0;
    for _ in 0..((0.01 / dt) as usize) {
        world.step();
        if let Some(pair) = world.narrow_phase.contact_pair(bumper, wall) {
            for m in pair.solver_manifolds() {
                total += m.points.iter().map(|p| p.data.impulse).sum::<f64>();
            }
        }
    }
    let v = world
        .multibody_joints
        .rigid_body_link(cart)
        .and_then(|l| world.multibody_joints.get_multibody(l.multibody))
        .map_or(f64::NAN, |mb| mb.generalized_velocity()[0]);
    (total, v)
}

fn main() {
    let m_roll = M_CART + M_WHEEL + I_SPIN / (R * R);
    let m_slide = M_CART + M_WHEEL;
    let poisson = (1.0 + E) * m_roll * SPEED;
    let two_mass = m_roll * SPEED + E * m_slide * SPEED;
    println!("rolling mass {m_roll} kg, sliding mass {m_slide} kg, e = {E}");
    println!("Poisson (rolling throughout): J = (1 + e) m_roll v = {poisson:.4} N·s");
    println!(
        "rolling compression, sliding bounce: J = m_roll v + e m_slide v = {two_mass:.4} N·s\n"
    );
    println!("| dt (s) | engine J (N·s) | vs Poisson | vs two-mass | cart v after (m/s) |");
    println!("|---|---|---|---|---|");
    for dt in [1e-3, 2.5e-4] {
        let (j, v) = run(dt);
        println!(
            "| {dt} | {j:.4} | {:+.2} % | {:+.2} % | {v:+.4} |",
            100.0 * (j / poisson - 1.0),
            100.0 * (j / two_mass - 1.0)
        );
    }
}
