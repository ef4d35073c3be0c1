//! The robot compiled from its MJCF by MuJoCo: set rolling, it holds the
//! model's kinetic energy `½uᵀ[I_uu]u` with no wheel slipping (the
//! placement identity of `caster-sim/tests/placement.rs`, read from
//! MuJoCo's own mass matrix); brought to rest it stays; set rolling on the
//! ground it keeps rolling; its contact impulses point the right way.
#![cfg(feature = "mujoco")]

use caster_model::{RobotParams, WheelDynamics, operational::operational_inertia};
use caster_mujoco::{MujocoRobot, MujocoSettings};
use caster_sim::{CombineRule, EngineSettings, Placement, RootMode, SimRobot, WallMaterial};
use nalgebra::Vector3;
use proptest::prelude::*;

/// Kinetic energy at placement, relative: MuJoCo computes in f64 from the
/// same masses and tensors; a wrong inertia, axis or sign is order one.
const KE_REL_TOL: f64 = 1e-9;
/// The twist read back from the joint velocities just set (relative): f64
/// rounding through the heading's rotation.
const TWIST_READ_REL_TOL: f64 = 1e-9;
/// Contact-point slip at placement (m/s): f64 rounding of 1 m/s rates.
const SLIP_TOL: f64 = 1e-9;
/// A step at rest after coming to rest moves the platform less than this
/// (m): a robot still sinking onto MuJoCo's soft contacts (0.02 s time
/// constant) moves 1e-5 m per step.
const REST_DRIFT_TOL: f64 = 1e-7;
/// Rolling on the ground for 0.2 s keeps the twist within this, relative
/// (as `caster-sim-f32`'s test): MuJoCo's soft friction lets loaded wheels
/// creep, and that shows here if it is large.
const COAST_TWIST_REL: f64 = 5e-3;

/// The ground's normal impulse per step at rest against weight × dt,
/// relative: the settled robot is still to 0.1 µm per step.
const WEIGHT_REL_TOL: f64 = 1e-3;
/// Driven at 1 m/s into a plastic wall, the wall must take at least this
/// much momentum off the 7 kg robot (N·s; the exact impulse is 7.4) and
/// leave it slower than this along the wall normal (m/s).
const WALL_MIN_IMPULSE_N_S: f64 = 1.0;
const WALL_STOPPED_M_PER_S: f64 = 0.05;

fn settings(root: RootMode) -> EngineSettings {
    EngineSettings {
        root,
        ..EngineSettings::default()
    }
}

fn placement(phi: [f64; 3], heading: f64) -> Placement {
    Placement {
        position_m: [0.3, -0.2],
        heading_rad: heading,
        phi_rad: phi,
    }
}

fn build(root: RootMode, p: &Placement) -> MujocoRobot {
    MujocoRobot::build(
        &RobotParams::default(),
        &settings(root),
        p,
        [0.0, 0.0],
        &MujocoSettings::default(),
    )
    .expect("Table 1's robot builds in MuJoCo")
}

fn angles() -> impl Strategy<Value = [f64; 3]> {
    let a = -std::f64::consts::PI..std::f64::consts::PI;
    (a.clone(), a.clone(), a).prop_map(|(x, y, z)| [x, y, z])
}

fn twists() -> impl Strategy<Value = [f64; 3]> {
    (-2.0..2.0, -2.0..2.0, -5.0..5.0).prop_map(|(x, y, w)| [x, y, w])
}

fn roots() -> impl Strategy<Value = RootMode> {
    prop_oneof![Just(RootMode::HeldLevel), Just(RootMode::Free)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn set_rolling_the_energy_is_the_models(phi in angles(), u in twists(), heading in -3.0..3.0f64, root in roots()) {
        let params = RobotParams::default();
        let mut robot = build(root, &placement(phi, heading));
        robot.set_twist(&u);
        let expected = 0.5 * Vector3::from(u).dot(&(operational_inertia(&params, &phi, WheelDynamics::Included) * Vector3::from(u)));
        let got = robot.kinetic_energy_j();
        prop_assert!((got - expected).abs() <= KE_REL_TOL * expected.max(1e-9), "{got} J vs {expected} J");
        for s in robot.wheel_slip_m_per_s() {
            prop_assert!(s[0].hypot(s[1]) < SLIP_TOL, "slip {s:?}");
        }
        let read = robot.state().twist_in_body;
        for k in 0..3 {
            prop_assert!((read[k] - u[k]).abs() < TWIST_READ_REL_TOL * (1.0 + u[k].abs()), "twist read {read:?} vs {u:?}");
        }
    }
}

/// Brought to rest, it sinks into MuJoCo's soft ground contacts (deeper
/// than Rapier's springs: it is reported, not bounded by Rapier's), stays
/// level when held, and the next step leaves it there.
#[test]
fn at_rest_it_stays() {
    let params = RobotParams::default();
    for root in [RootMode::HeldLevel, RootMode::Free] {
        let p = placement([0.3, -0.7, 1.2], 0.4);
        let mut robot = build(root, &p);
        let record = robot.place_at_rest().unwrap();
        let mut reference = SimRobot::new(&params, &settings(root), &p).unwrap();
        reference.place_at_rest().unwrap();
        let z = robot.state().position_m[2];
        let z_ref = reference.state().position_m[2];
        eprintln!(
            "{root:?}: MuJoCo at rest {z} m (dropped {:e} m, tilt {:?}); Rapier {z_ref} m",
            record.platform_drop_m, record.platform_tilt_rad
        );
        assert!(record.platform_drop_m > 0.0, "{root:?}: it did not sink");
        let before = robot.state().position_m;
        robot.step().unwrap();
        let after = robot.state().position_m;
        let moved = (0..3)
            .map(|k| (after[k] - before[k]).abs())
            .fold(0.0, f64::max);
        assert!(
            moved < REST_DRIFT_TOL,
            "{root:?}: moved {moved:e} m in a step at rest"
        );
    }
}

/// Set rolling on the ground from rest, it keeps its twist for 0.2 s.
#[test]
fn it_keeps_rolling() {
    for root in [RootMode::HeldLevel, RootMode::Free] {
        let mut robot = build(root, &placement([0.0; 3], 0.0));
        robot.place_at_rest().unwrap();
        let u = [0.5, 0.0, 0.0];
        robot.set_twist(&u);
        for _ in 0..caster_sim::steps::steps_in(0.2, robot.settings().dt_s) {
            robot.step().unwrap();
        }
        let got = robot.state().twist_in_body;
        assert!(
            (got[0] - u[0]).abs() < COAST_TWIST_REL * u[0] && got[1].abs() < COAST_TWIST_REL * u[0],
            "{root:?}: twist {got:?} after 0.2 s from {u:?}"
        );
    }
}

/// At rest the wheels carry the robot's weight (ground impulses per step
/// sum to `m g dt`, upwards on the wheels); driven into a wall along +x the
/// wall's impulse on the bumper points back, along −x.
#[test]
fn contact_impulses_point_the_right_way() {
    let params = RobotParams::default();
    let mut robot = build(RootMode::HeldLevel, &placement([0.0; 3], 0.0));
    robot.place_at_rest().unwrap();
    robot.step().unwrap();
    let dt = robot.settings().dt_s;
    let mass = params.platform_mass_kg + 3.0 * (params.link_mass_kg + params.wheel_mass_kg);
    let weight = mass * robot.settings().gravity_m_per_s2 * dt;
    let ground: f64 = robot
        .wheel_ground_impulses()
        .iter()
        .map(|p| p.normal_on_first_in_world[2])
        .sum();
    assert!(
        (ground - weight).abs() < WEIGHT_REL_TOL * weight,
        "ground impulse {ground} N·s per step, weight × dt {weight}"
    );
    let front = robot.state().position_m[0] + robot.bumper_radius_m();
    robot
        .add_wall(
            [front + 0.001, 0.0],
            [-1.0, 0.0],
            &WallMaterial {
                restitution: 0.0,
                restitution_combine: CombineRule::Max,
                friction: 0.0,
                friction_combine: CombineRule::Max,
            },
        )
        .unwrap();
    robot.set_twist(&[1.0, 0.0, 0.0]);
    let mut total = [0.0; 3];
    for _ in 0..200 {
        robot.step().unwrap();
        let j = robot.wall_impulse(0).normal_on_first_in_world;
        for k in 0..3 {
            total[k] += j[k];
        }
    }
    assert!(
        total[0] < -WALL_MIN_IMPULSE_N_S,
        "wall impulse on the bumper {total:?}"
    );
    assert!(
        robot.state().twist_in_body[0] < WALL_STOPPED_M_PER_S,
        "still moving into the wall"
    );
}

/// MuJoCo's restitution against the restitution asked of the mapping, at
/// the subject's settings (a wall contact of two steps): a bounce takes 5–6
/// steps and lands within 0.004 of `e` from 0.5 to 1 (measured). The
/// textbook mapping (a contact that may pull) would give 0.808 for 0.8
/// and 0.55 for 0.5, outside.
const BOUNCE_E_TOL: f64 = 0.005;

#[test]
fn the_wall_bounces_with_the_restitution_asked() {
    for e in [0.5, 0.8, 0.95, 1.0] {
        let (measured, steps) = caster_mujoco::head_on_bounce(2.0, e).unwrap();
        assert!(
            (measured - e).abs() < BOUNCE_E_TOL,
            "e = {e}: MuJoCo bounced with {measured} over {steps} steps"
        );
    }
}

/// Two walls, the second ahead of the bumper and the first far behind it:
/// the hit comes back as wall 1's impulse, wall 0 reports none; a third wall
/// (the model holds `MAX_WALLS` parked geoms) is refused with the reason.
#[test]
fn each_wall_reports_its_own_impulse_and_a_third_is_refused() {
    let p = placement([0.0; 3], 0.0);
    let mut robot = build(RootMode::HeldLevel, &p);
    robot.place_at_rest().unwrap();
    let material = WallMaterial {
        restitution: 0.0,
        restitution_combine: CombineRule::Max,
        friction: 0.0,
        friction_combine: CombineRule::Max,
    };
    let x = robot.state().position_m[0];
    let front = x + robot.bumper_radius_m();
    robot
        .add_wall([x - 1.0, 0.0], [1.0, 0.0], &material)
        .unwrap();
    robot
        .add_wall([front + 0.001, 0.0], [-1.0, 0.0], &material)
        .unwrap();
    robot.set_twist(&[1.0, 0.0, 0.0]);
    let (mut behind, mut ahead) = (0.0, 0.0);
    for _ in 0..200 {
        robot.step().unwrap();
        behind += robot.wall_impulse(0).normal_n_s;
        ahead += robot.wall_impulse(1).normal_n_s;
    }
    assert_eq!(behind, 0.0);
    assert!(ahead > WALL_MIN_IMPULSE_N_S, "{ahead}");
    let third = robot.add_wall([x + 1.0, 0.0], [0.0, 1.0], &material);
    let why = third.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(why.contains("holds 2 walls"), "{why}");
}
