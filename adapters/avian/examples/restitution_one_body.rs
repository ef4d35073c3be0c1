//! Smallest reproduction (Avian only): restitution is solved after the
//! substeps for each contact alone, so a body joined to others bounces as
//! if it were alone, and a plastic contact ends with the bodies moving away.
//!
//! A 5 kg ball and a 1.65 kg ball joined by a fixed joint (gravity off) move
//! at 1 m/s into a static wall; the wall's contact has restitution e. Rigid
//! bodies joined rigidly leave at -e m/s. The example prints the two balls'
//! velocities after the contact, and the total momentum change against
//! (1 + e) m v, for e = 1 and e = 0.
//!
//! Run: cargo run --release --example restitution_one_body --manifest-path adapters/avian/Cargo.toml
//! (docs/upstream/avian-restitution-one-body.md has its output).

use std::time::Duration;

use avian3d::math::Vector;
use avian3d::prelude::*;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
struct Step;

fn ball(w: &mut World, x: f64, mass: f32, collides: bool) -> Entity {
    let mut e = w.spawn((
        RigidBody::Dynamic,
        Position(Vector::new(x, 0.0, 0.0)),
        LinearVelocity(Vector::new(1.0, 0.0, 0.0)),
        Mass(mass),
        AngularInertia::new(Vec3::splat(0.4 * mass * 0.01)),
        (
            NoAutoMass,
            NoAutoAngularInertia,
            NoAutoCenterOfMass,
            SleepingDisabled,
        ),
    ));
    if collides {
        e.insert((
            Collider::sphere(0.1),
            Restitution::new(1.0).with_combine_rule(CoefficientCombine::Multiply),
            Friction::new(0.0),
        ));
    }
    e.id()
}

fn bounce(e: f64) -> (f64, f64) {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins);
    app.init_schedule(Step);
    app.add_plugins(PhysicsPlugins::new(Step));
    app.insert_resource(Gravity(Vector::ZERO));
    app.insert_resource(avian3d::dynamics::solver::SolverConfig {
        restitution_threshold: 0.0,
        ..default()
    });
    app.finish();
    app.cleanup();
    let w = app.world_mut();
    w.spawn((
        RigidBody::Static,
        Position(Vector::new(0.65, 0.0, 0.0)),
        Collider::cuboid(1.0, 10.0, 10.0),
        Restitution::new(e).with_combine_rule(CoefficientCombine::Multiply),
        Friction::new(0.0),
    ));
    let front = ball(w, 0.0, 5.0, true);
    let back = ball(w, -0.2, 1.65, false);
    let mut joint = FixedJoint::new(front, back);
    joint.frame1 = JointFrame {
        anchor: JointAnchor::Local(Vector::new(-0.2, 0.0, 0.0)),
        basis: JointBasis::Local(Default::default()),
    };
    w.spawn(joint);
    for _ in 0..400 {
        let w = app.world_mut();
        w.resource_mut::<Time>()
            .advance_by(Duration::from_nanos(250_000));
        w.run_schedule(Step);
    }
    let v = |e: Entity| {
        app.world()
            .get::<LinearVelocity>(e)
            .map_or(f64::NAN, |v| v.0.x)
    };
    (v(front), v(back))
}

fn main() {
    println!("e  front ball (m/s)  back ball (m/s)  momentum change / ((1 + e) m v)");
    for e in [1.0, 0.0] {
        let (front, back) = bounce(e);
        let change = 5.0 * (1.0 - front) + 1.65 * (1.0 - back);
        println!(
            "{e}  {front:+.4}           {back:+.4}          {:.4}",
            change / ((1.0 + e) * 6.65)
        );
    }
}
