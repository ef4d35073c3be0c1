//! Cost of one engine step of the robot rolling on the ground (release),
//! at the default settings (dt 1 ms, 4 substeps, 4 stabilization iterations)
//! and at 16 substeps. `cargo bench -p caster-sim --bench step`

use caster_model::RobotParams;
use caster_model::kinematics::{CasterSense, steering_for_rotation_about};
use caster_sim::{EngineSettings, Placement, SimRobot};
use criterion::{Criterion, criterion_group, criterion_main};

fn rolling_robot(settings: &EngineSettings) -> SimRobot {
    let params = RobotParams::default();
    let phi = steering_for_rotation_about(&params, [0.0, 0.0], 2.0, CasterSense::Trailing)
        .expect("C is far from every axis");
    let mut robot = SimRobot::new(
        &params,
        settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: phi,
        },
    )
    .expect("default parameters are valid");
    robot.settle(0.3).expect("settles");
    robot.set_twist(&[0.0, 0.0, 2.0]);
    robot
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("engine");
    for substeps in [4, 16] {
        let settings = EngineSettings {
            substeps,
            ..EngineSettings::default()
        };
        let mut robot = rolling_robot(&settings);
        g.bench_function(format!("step_rolling_{substeps}_substeps"), |b| {
            b.iter(|| robot.step().expect("finite"));
        });
    }
    // The wall scenes' settings (dt 0.25 ms, 16 stabilization iterations,
    // μ = 1000): the robot's `step` against Rapier's own `world.step()`,
    // whose difference is what `SimRobot` adds per step (time keeping, the
    // push reset, the finite-velocity check).
    let impact = EngineSettings {
        dt_s: 2.5e-4,
        stabilization_iterations: 16,
        wheel_friction: 1000.0,
        ..EngineSettings::default()
    };
    let mut robot = rolling_robot(&impact);
    g.bench_function("step_rolling_impact_settings", |b| {
        b.iter(|| robot.step().expect("finite"));
    });
    let mut robot = rolling_robot(&impact);
    g.bench_function("world_step_rolling_impact_settings", |b| {
        b.iter(|| robot.world.step());
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
