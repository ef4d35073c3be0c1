//! Free rolling without slipping conserves kinetic energy and, at a motion
//! the exact model says is steady, keeps the steering angles and the twist:
//! a spin about C with trailing casters, and a straight coast.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::RobotParams;
use caster_model::kinematics::{
    CasterSense, steering_for_rotation_about, steering_for_translation,
};
use caster_sim::{EngineSettings, Placement, SimRobot};

/// Wheel contact slip while rolling (m/s). The contact is soft (the wheel
/// sinks about a millimetre, so its effective rolling radius is slightly
/// below r) and friction per substep is capped at μ times the normal impulse;
/// the aim is 1 mm/s. Measured (docs/simulation.md): 0.09 mm/s
/// spinning, 0.24 mm/s coasting.
const ROLLING_SLIP_BOUND_M_PER_S: f64 = 1e-3;
/// Kinetic-energy drift over the run, relative. No force does work in ideal
/// rolling, so any change is the integrator and the soft contact; aim 0.5 %.
/// Measured: 0.10 % spinning, < 0.001 % coasting.
const KE_DRIFT_BOUND: f64 = 5e-3;
/// Steering-angle drift over the run (rad): the motion is steady in the exact
/// model, so the casters must not swivel. Measured: below 1e-6 rad; 1e-3 rad
/// (0.06°) flags a caster that starts to swivel long before it turns.
const STEERING_DRIFT_BOUND_RAD: f64 = 1e-3;
/// Change of the twist over the run, relative to its size: steady motion
/// keeps it, up to the energy drift above.
const TWIST_DRIFT_BOUND: f64 = 5e-3;
/// Time to let the robot settle on its wheels before it is set rolling (s).
const SETTLE_S: f64 = 0.3;
/// Length of each free-rolling run (s).
const ROLL_S: f64 = 1.0;

fn roll(phi: [f64; 3], twist: [f64; 3]) {
    let params = RobotParams::default();
    let settings = EngineSettings::default();
    let mut robot = SimRobot::new(
        &params,
        &settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: phi,
        },
    )
    .unwrap();
    robot.settle(SETTLE_S).unwrap();
    robot.set_twist(&twist);
    let ke0 = robot.kinetic_energy_j();
    let phi0 = robot.phi_rad();
    let steps = (ROLL_S / settings.dt_s).round() as usize;
    let (mut slip, mut ke_drift, mut phi_drift) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps {
        robot.step().unwrap();
        for s in robot.wheel_slip_m_per_s() {
            slip = slip.max(s[0].hypot(s[1]));
        }
        ke_drift = ke_drift.max((robot.kinetic_energy_j() / ke0 - 1.0).abs());
        for (a, b) in robot.phi_rad().iter().zip(&phi0) {
            phi_drift = phi_drift.max((a - b).abs());
        }
    }
    assert!(slip < ROLLING_SLIP_BOUND_M_PER_S, "slip {slip} m/s");
    assert!(ke_drift < KE_DRIFT_BOUND, "kinetic energy drift {ke_drift}");
    assert!(
        phi_drift < STEERING_DRIFT_BOUND_RAD,
        "steering drift {phi_drift} rad"
    );
    let end = robot.state().twist_in_body;
    let size = twist.iter().map(|x| x.abs()).fold(0.0, f64::max);
    for (a, b) in end.iter().zip(&twist) {
        assert!(
            (a - b).abs() < TWIST_DRIFT_BOUND * size,
            "twist {end:?} vs {twist:?}"
        );
    }
    assert!((robot.time_s() - SETTLE_S - ROLL_S).abs() < 1e-9);
}

/// Spinning about C with trailing casters is a steady free motion of the
/// exact model (T_u = 0 at u̇ = 0); the engine keeps it.
#[test]
fn spin_about_centre_rolls_steadily() {
    let params = RobotParams::default();
    let omega = 2.0;
    let phi =
        steering_for_rotation_about(&params, [0.0, 0.0], omega, CasterSense::Trailing).unwrap();
    let steady = caster_model::operational::operational_force(
        &params,
        &phi,
        &nalgebra::Vector3::new(0.0, 0.0, omega),
        &nalgebra::Vector3::zeros(),
        caster_model::WheelDynamics::Included,
        caster_model::ChainPower::Corrected,
    );
    assert!(
        steady.amax() < 1e-12,
        "the exact model needs no force for this motion: {steady:?}"
    );
    roll(phi, [0.0, 0.0, omega]);
}

/// A straight coast with trailing casters keeps speed, heading and steering.
#[test]
fn straight_coast_rolls_steadily() {
    let dir: f64 = 0.6;
    let speed = 0.5;
    roll(
        steering_for_translation(dir, CasterSense::Trailing),
        [speed * dir.cos(), speed * dir.sin(), 0.0],
    );
}

/// Contact impulses read back per step: at rest the ground carries the
/// robot's weight, m g dt per step, through the three wheels.
#[test]
fn ground_impulses_carry_the_weight_at_rest() {
    let params = RobotParams::default();
    let settings = EngineSettings::default();
    let mut robot = SimRobot::new(
        &params,
        &settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: [0.3, 1.0, -2.0],
        },
    )
    .unwrap();
    robot.settle(SETTLE_S).unwrap();
    robot.step().unwrap();
    let total_mass = params.platform_mass_kg + 3.0 * (params.wheel_mass_kg + params.link_mass_kg);
    let weight_impulse = total_mass * settings.gravity_m_per_s2 * settings.dt_s;
    let mut sum = 0.0;
    for w in robot.wheel_colliders {
        let j = robot.pair_impulse(w, robot.ground);
        assert!(j.points >= 1);
        // the ground pushes the wheel up
        assert!(j.normal_on_first_in_world[2] > 0.0, "{j:?}");
        sum += j.normal_on_first_in_world[2];
    }
    // At rest after settling the normal impulses balance gravity to within
    // the residual vertical motion of the soft contact (0.5 %).
    assert!(
        (sum / weight_impulse - 1.0).abs() < 5e-3,
        "ground impulse {sum} vs weight {weight_impulse}"
    );
}

/// Bad settings are refused with the field's name.
#[test]
fn bad_settings_are_refused() {
    let params = RobotParams::default();
    let placement = Placement {
        position_m: [0.0; 2],
        heading_rad: 0.0,
        phi_rad: [0.0; 3],
    };
    for (s, field) in [
        (
            EngineSettings {
                dt_s: 0.0,
                ..EngineSettings::default()
            },
            "dt_s",
        ),
        (
            EngineSettings {
                substeps: 0,
                ..EngineSettings::default()
            },
            "substeps",
        ),
        (
            EngineSettings {
                wheel_friction: -1.0,
                ..EngineSettings::default()
            },
            "wheel_friction",
        ),
    ] {
        let err = SimRobot::new(&params, &s, &placement)
            .unwrap_err()
            .to_string();
        assert!(err.contains(field), "{err}");
    }
    let bad = RobotParams { d_m: 0.0, ..params };
    assert!(
        SimRobot::new(&bad, &EngineSettings::default(), &placement)
            .unwrap_err()
            .to_string()
            .contains("d_m")
    );
}

/// The record reports what the engine runs with: damping zeroed (Rapier's
/// default is 0.1 per angular DoF), the settings' step and iterations.
#[test]
fn engine_record_reflects_the_settings() {
    let params = RobotParams::default();
    let settings = EngineSettings {
        substeps: 7,
        ..EngineSettings::default()
    };
    let robot = SimRobot::new(
        &params,
        &settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: [0.0; 3],
        },
    )
    .unwrap();
    let rec = robot.engine_record();
    assert_eq!(rec.max_joint_damping, 0.0);
    assert_eq!(rec.num_solver_iterations, 7);
    assert_eq!(rec.dt_s, settings.dt_s);
    assert_eq!(rec.gravity_m_per_s2, [0.0, 0.0, -settings.gravity_m_per_s2]);
    let damped = SimRobot::new(
        &params,
        &EngineSettings {
            joint_damping: 0.1,
            ..settings
        },
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: [0.0; 3],
        },
    )
    .unwrap();
    assert_eq!(damped.engine_record().max_joint_damping, 0.1);
}

/// A push lasts exactly one step: an impulse applied off the centre (a force
/// and a torque) changes the yaw rate once, and the step after it rolls on
/// freely (found by a recording: the torque used to persist).
#[test]
fn a_push_lasts_one_step() {
    let params = RobotParams::default();
    let settings = EngineSettings::default();
    let phi = steering_for_rotation_about(&params, [0.0, 0.0], 1.0, CasterSense::Trailing).unwrap();
    let mut robot = SimRobot::new(
        &params,
        &settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: phi,
        },
    )
    .unwrap();
    robot.settle(SETTLE_S).unwrap();
    robot.set_twist(&[0.0, 0.0, 1.0]);
    let p = robot.state().position_m;
    robot.push_platform([0.0, 0.05, 0.0], [p[0] + 0.1, p[1], p[2]]);
    robot.step().unwrap();
    let w1 = robot.state().twist_in_body[2];
    assert!(w1 > 1.05, "the push spins the robot up: ω = {w1}");
    let ke1 = robot.kinetic_energy_j();
    robot.run_for(0.05).unwrap();
    // free rolling afterwards: energy kept (see KE_DRIFT_BOUND), no further spin-up
    assert!(
        (robot.kinetic_energy_j() / ke1 - 1.0).abs() < KE_DRIFT_BOUND,
        "{} vs {ke1}",
        robot.kinetic_energy_j()
    );
}

/// Actuator torques act on the paper's joints with the paper's signs: from
/// rest, torques τ on (θ1, θ2, φ3) accelerate the platform by
/// u̇ = [G_a^*] [I_aa]⁻¹ τ (Eqs. 51–53), within the first step.
#[test]
fn actuator_torques_accelerate_the_robot_as_eq52_says() {
    let params = RobotParams::default();
    let settings = EngineSettings {
        dt_s: 1e-4,
        ..EngineSettings::default()
    };
    let phi = caster_model::deg_to_rad(&[94.7, 93.95, 85.7]); // the circle's configuration: well conditioned
    let mut robot = SimRobot::new(
        &params,
        &settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: phi,
        },
    )
    .unwrap();
    robot.settle(SETTLE_S).unwrap();
    let phi_now = robot.phi_rad();
    let tau = nalgebra::Vector3::new(0.002, -0.001, 0.0005);
    robot.set_actuator_torques([tau.x, tau.y, tau.z]);
    robot.step().unwrap();
    let ak = caster_model::kinematics::actuator_kinematics(&params, &phi_now).unwrap();
    let i_aa = caster_model::joint_space::joint_space_inertia(
        &params,
        &phi_now,
        caster_model::WheelDynamics::Included,
    )
    .unwrap();
    let expected = ak.jacobian_inverse * i_aa.try_inverse().unwrap() * tau;
    let got = nalgebra::Vector3::from(robot.state().twist_in_body) / settings.dt_s;
    // From rest the velocity products vanish; the soft contact and the first
    // step's friction solve leave a few per cent.
    assert!(
        (got - expected).norm() < 0.05 * expected.norm(),
        "engine {got:?} vs model {expected:?}"
    );
}
