//! Smallest reproduction (Avian only): a light link between two heavier
//! bodies, joined by XPBD revolute joints, does not come to rest on the
//! ground: it keeps turning back and forth at several rad/s, where a
//! still chain is an equilibrium.
//!
//! A 5 kg "platform" that may only move up and down holds a caster chain:
//! a steering link (revolute about z) and a wheel (a 25 mm ball, revolute about y, 0.5 kg) resting on
//! the ground under gravity, so the platform's weight reaches the ground
//! through the link. The link's mass is 0.05 kg (the caster robot's
//! Table 1) or 0.5 kg; the example prints the link's largest angular speed
//! over the second half of 0.2 s, for 5 and 50 substeps.
//!
//! Run: cargo run --release --example light_link_jitter --manifest-path adapters/avian/Cargo.toml
//! (docs/upstream/avian-xpbd-light-link-jitter.md has its output).

use std::time::Duration;

use avian3d::math::Vector;
use avian3d::prelude::*;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
struct Step;

const DT_NS: u64 = 250_000;

fn largest_link_spin(link_mass_kg: f32, substeps: u32) -> f64 {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins);
    app.init_schedule(Step);
    app.add_plugins(PhysicsPlugins::new(Step));
    app.insert_resource(Gravity(Vector::new(0.0, 0.0, -9.81)));
    app.insert_resource(SubstepCount(substeps));
    app.finish();
    app.cleanup();
    let w = app.world_mut();
    w.spawn((
        RigidBody::Static,
        Position(Vector::new(0.0, 0.0, -0.5)),
        Collider::cuboid(10.0, 10.0, 1.0),
    ));
    // The steering joint at 0.07 m, the wheel centre 0.045 m below and 0.025 m behind it.
    let platform = w
        .spawn((
            RigidBody::Dynamic,
            Position(Vector::new(0.0, 0.0, 0.07)),
            Mass(5.0),
            AngularInertia::new(Vec3::new(0.0125, 0.0125, 0.025)),
            // It may only sink: it rests on the wheel through the link.
            LockedAxes::ROTATION_LOCKED
                .lock_translation_x()
                .lock_translation_y(),
            (
                NoAutoMass,
                NoAutoAngularInertia,
                NoAutoCenterOfMass,
                SleepingDisabled,
            ),
        ))
        .id();
    let scale = link_mass_kg / 0.05;
    let link = w
        .spawn((
            RigidBody::Dynamic,
            Position(Vector::new(0.0, 0.0, 0.07)),
            Mass(link_mass_kg),
            AngularInertia::new(Vec3::new(8.438e-6, 1.1042e-5, 2.604e-6) * scale),
            CenterOfMass(Vec3::new(0.0125, 0.0, -0.0225)),
            (
                NoAutoMass,
                NoAutoAngularInertia,
                NoAutoCenterOfMass,
                SleepingDisabled,
            ),
        ))
        .id();
    let wheel = w
        .spawn((
            RigidBody::Dynamic,
            Position(Vector::new(0.025, 0.0, 0.025)),
            Collider::sphere(0.025),
            Mass(0.5),
            AngularInertia::new(Vec3::new(7.813e-5, 1.5625e-4, 7.813e-5)),
            (
                NoAutoMass,
                NoAutoAngularInertia,
                NoAutoCenterOfMass,
                SleepingDisabled,
            ),
        ))
        .id();
    let mut steer = RevoluteJoint::new(platform, link).with_hinge_axis(Vector::Z);
    steer.frame1 = JointFrame {
        anchor: JointAnchor::Local(Vector::ZERO),
        basis: JointBasis::Local(Default::default()),
    };
    let mut spin = RevoluteJoint::new(link, wheel).with_hinge_axis(Vector::Y);
    spin.frame1 = JointFrame {
        anchor: JointAnchor::Local(Vector::new(0.025, 0.0, -0.045)),
        basis: JointBasis::Local(Default::default()),
    };
    w.spawn(steer);
    w.spawn(spin);
    let mut largest: f64 = 0.0;
    for k in 0..800 {
        let w = app.world_mut();
        w.resource_mut::<Time>()
            .advance_by(Duration::from_nanos(DT_NS));
        w.run_schedule(Step);
        if k >= 400 {
            let spin_z = w.get::<AngularVelocity>(link).map_or(0.0, |v| v.0.length());
            largest = largest.max(spin_z.abs());
        }
    }
    largest
}

fn main() {
    println!("link mass (kg)  substeps  largest |omega| of the link over 0.1-0.2 s (rad/s)");
    for mass in [0.05, 0.5] {
        for substeps in [5, 50] {
            println!(
                "{mass:<14}  {substeps:<8}  {:.3e}",
                largest_link_spin(mass, substeps)
            );
        }
    }
}
