//! The smallest reproduction of what the harness finds on Rapier's impulse
//! joints (`docs/upstream/rapier-impulse-joint-chain-impact.md`): a chain
//! of three bodies (5 kg, 0.05 kg, 0.5 kg, the robot's platform, steering
//! link and wheel) welded by fixed joints slides at 1 m/s, with no gravity
//! and no friction, into a wall, plastically (e = 0). The chain is one rigid
//! body of 5.55 kg: the exact wall impulse is 5.55 N·s and every body stops.
//! It prints the wall impulse and the bodies' velocities after the impact,
//! joined as a multibody and by impulse joints, at several solver settings.
//!
//! `cargo run --release -p caster-sim --example chain_impact`
//! (needs nothing but `rapier3d-f64`).

use rapier3d_f64::prelude::*;

/// The chain's masses (kg): platform, link, wheel.
const MASSES_KG: [f64; 3] = [5.0, 0.05, 0.5];
/// Where each body sits along x (m): the link between, the wheel behind.
const X_M: [f64; 3] = [0.0, -0.1125, -0.125];
/// The bumper's radius on the first body (m).
const BUMPER_M: f64 = 0.2;
/// The approach speed (m/s).
const SPEED: f64 = 1.0;
/// The time step (s), the scenes' 0.25 ms.
const DT_S: f64 = 0.00025;

/// One run: the summed wall impulse (N·s) and the bodies' x velocities.
fn run(multibody: bool, substeps: usize, pgs: usize) -> (f64, [f64; 3]) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let ip = &mut world.integration_parameters;
    ip.dt = DT_S;
    ip.num_solver_iterations = substeps;
    ip.num_internal_pgs_iterations = pgs;
    let bodies: Vec<RigidBodyHandle> = (0..3)
        .map(|i| {
            let inertia = MASSES_KG[i] * 1e-3;
            world.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(X_M[i], 0.0, 0.0))
                    .linvel(Vector::new(SPEED, 0.0, 0.0))
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        MASSES_KG[i],
                        Vector::splat(inertia),
                    )),
            )
        })
        .collect();
    let bumper = world.insert_collider(
        ColliderBuilder::ball(BUMPER_M)
            .density(0.0)
            .friction(0.0)
            .restitution(0.0),
        Some(bodies[0]),
    );
    for i in 0..2 {
        let joint = FixedJointBuilder::new()
            .local_frame1(Pose::from_translation(Vector::new(
                X_M[i + 1] - X_M[i],
                0.0,
                0.0,
            )))
            .local_frame2(Pose::IDENTITY);
        if multibody {
            world.insert_multibody_joint(bodies[i], bodies[i + 1], joint);
        } else {
            world.insert_impulse_joint(bodies[i], bodies[i + 1], joint);
        }
    }
    if multibody {
        // A multibody's velocities are its generalized ones (the root's
        // first three: its centre of mass's linear velocity).
        let set = &mut world.multibody_joints;
        if let Some(link) = set.rigid_body_link(bodies[0]).copied()
            && let Some(mb) = set.get_multibody_mut(link.multibody)
        {
            mb.generalized_velocity_mut()[0] = SPEED;
            mb.forward_kinematics(&world.bodies, true);
        }
    }
    // The wall a quarter step of travel ahead of the bumper.
    let wall_x = BUMPER_M + 0.25 * SPEED * DT_S;
    let wall = world.insert_collider(
        ColliderBuilder::cuboid(0.5, 5.0, 5.0)
            .translation(Vector::new(wall_x + 0.5, 0.0, 0.0))
            .friction(0.0)
            .restitution(0.0),
        None,
    );
    let mut total = 0.0;
    for _ in 0..40 {
        world.step();
        if let Some(pair) = world.narrow_phase.contact_pair(bumper, wall) {
            for m in pair.solver_manifolds() {
                total += m.points.iter().map(|p| p.data.impulse).sum::<f64>();
            }
        }
    }
    let v = if multibody {
        let set = &world.multibody_joints;
        let link = set.rigid_body_link(bodies[0]).copied();
        let gv = link
            .and_then(|l| set.get_multibody(l.multibody))
            .map_or(f64::NAN, |mb| mb.generalized_velocity()[0]);
        [gv; 3]
    } else {
        [0, 1, 2].map(|i| world.bodies[bodies[i]].linvel().x)
    };
    (total, v)
}

fn main() {
    let exact: f64 = MASSES_KG.iter().sum::<f64>() * SPEED;
    println!("exact (one rigid body of 5.55 kg): impulse {exact:.4} N·s, every body stops\n");
    println!("| joints | substeps | PGS iterations | impulse (N·s) | vs exact | v after (m/s) |");
    println!("|---|---|---|---|---|---|");
    for multibody in [true, false] {
        for (substeps, pgs) in [(4, 1), (4, 4), (4, 16), (16, 1), (16, 4)] {
            let (j, v) = run(multibody, substeps, pgs);
            println!(
                "| {} | {substeps} | {pgs} | {j:.4} | {:+.2} % | [{:+.4}, {:+.4}, {:+.4}] |",
                if multibody { "multibody" } else { "impulse" },
                100.0 * (j / exact - 1.0),
                v[0],
                v[1],
                v[2]
            );
        }
    }
}
