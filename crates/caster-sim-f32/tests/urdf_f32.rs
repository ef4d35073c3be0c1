//! The robot loaded from its URDF into Rapier's f32 build: set rolling, it
//! holds the model's kinetic energy `½uᵀ[I_uu]u` with no wheel slipping
//! (the placement identity of `caster-sim/tests/placement.rs`, in single
//! precision); brought to rest it stays; set rolling on the ground it
//! keeps rolling.

use caster_model::{RobotParams, WheelDynamics, operational::operational_inertia};
use caster_sim::{EngineSettings, Placement, RootMode, SimRobot};
use caster_sim_f32::UrdfRobot;
use nalgebra::Vector3;
use proptest::prelude::*;

/// Kinetic energy at placement, relative: sums of products of f32 numbers
/// (velocities of 10–100 rad/s × 0.025 m, each good to 1e-7); a wrong
/// inertia, axis or sign is order one. The f64 robot meets 1e-9.
const KE_REL_TOL: f64 = 2e-5;
/// Contact-point slip at placement (m/s): f32 rounding of 1 m/s.
const SLIP_TOL: f64 = 2e-5;
/// A step at rest after coming to rest moves the platform less than this
/// (m): f32 positions near 0.07 m carry 1e-8 m; a robot still sinking onto
/// its soft contacts moves 1e-5 m per step.
const REST_DRIFT_TOL: f64 = 1e-6;
/// The placed height against the f64 multibody placed at rest (m): the
/// same solve of the same contact springs, from the engine's f32 readings
/// (positions near 0.07 m carry 1e-8 m, Jacobians and masses 6e-8
/// relative); a wrong projected mass or compliance is off by microns.
const PLACED_HEIGHT_TOL: f64 = 1e-7;
/// Each wheel's placed load against the f64 robot's, relative: f32 masses
/// and Jacobians (6e-8 relative) in the same solve; measured 3.3e-8 on the
/// fig08 free-root scene (28.9399735 N against 28.9399725 N).
const PLACED_LOAD_REL_TOL: f64 = 1e-6;
/// The settled height against the f64 multibody placed at rest, held level
/// (m): both sink onto the same contact springs (23 µm at Table 1), one by a
/// solve in f64, the other by settling in f32; measured 0.2 µm apart.
const REST_HEIGHT_TOL: f64 = 2e-6;
/// The same with a free root (m). The free robot rests tilted (7e-5 rad)
/// and, settling for 1 s, its casters creep down the slope (0.27° of
/// steering, the platform 0.12 mm sideways) where the f64 placement solves
/// the springs in place: measured 44 µm lower. A robot that had not come to
/// rest, or stood on the wrong springs, is off by the 0.1 mm it sinks.
const REST_HEIGHT_FREE_TOL: f64 = 6e-5;
/// Rolling on the ground for 0.2 s keeps the twist within this, relative:
/// the f64 multibody loses 0.1 % to contact damping in as long.
const COAST_TWIST_REL: f64 = 5e-3;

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
        let mut robot = UrdfRobot::build(&params, &settings(root), &placement(phi, heading), [0.0, 0.0]).unwrap();
        robot.set_twist(&u);
        let expected = 0.5 * Vector3::from(u).dot(&(operational_inertia(&params, &phi, WheelDynamics::Included) * Vector3::from(u)));
        let got = robot.kinetic_energy_j();
        prop_assert!((got - expected).abs() <= KE_REL_TOL * expected.max(1e-9), "{got} J vs {expected} J");
        for s in robot.wheel_slip_m_per_s() {
            prop_assert!(s[0].hypot(s[1]) < SLIP_TOL, "slip {s:?}");
        }
        let read = robot.state().twist_in_body;
        for k in 0..3 {
            prop_assert!((read[k] - u[k]).abs() < 1e-5 * (1.0 + u[k].abs()), "twist read {read:?} vs {u:?}");
        }
    }
}

/// Placed at rest, it stands where the f64 multibody placed at rest stands
/// (the same contact law, solved from the f32 engine's readings); settled
/// instead, it comes to the same rest within the settle's own creep; and
/// either way the next step leaves it there.
#[test]
fn at_rest_it_stands_where_the_f64_robot_does_and_stays() {
    let params = RobotParams::default();
    for root in [RootMode::HeldLevel, RootMode::Free] {
        let s = settings(root);
        let p = placement([0.3, -0.7, 1.2], 0.4);
        let mut reference = SimRobot::new(&params, &s, &p).unwrap();
        reference.place_at_rest().unwrap();
        let z_ref = reference.state().position_m[2];
        let settled_tol = match root {
            RootMode::HeldLevel => REST_HEIGHT_TOL,
            RootMode::Free => REST_HEIGHT_FREE_TOL,
        };
        for (how, tol) in [("placed", PLACED_HEIGHT_TOL), ("settled", settled_tol)] {
            let mut robot = UrdfRobot::build(&params, &s, &p, [0.0, 0.0]).unwrap();
            let record = if how == "placed" {
                robot.place_at_rest().unwrap()
            } else {
                robot.settle_in_place().unwrap()
            };
            let z = robot.state().position_m[2];
            assert!(
                (z - z_ref).abs() < tol,
                "{root:?} {how}: at {z} m, the f64 robot at {z_ref} m (dropped {} m)",
                record.platform_drop_m
            );
            let before = robot.state().position_m;
            robot.step().unwrap();
            let after = robot.state().position_m;
            let moved = (0..3)
                .map(|k| (after[k] - before[k]).abs())
                .fold(0.0, f64::max);
            assert!(
                moved < REST_DRIFT_TOL,
                "{root:?} {how}: moved {moved:e} m in a step at rest"
            );
        }
    }
}

/// Placed, the wheels carry the robot's weight; with a free root each
/// carries the load the f64 multibody's placement gives it (the loads are
/// the rest equations' solution, not a reading). Held level the loads
/// follow each point's projected mass, which the two robots' holds make
/// differ (the f32 one a generic joint from a fixed anchor, measured 1.6e-4
/// apart at these angles), so there only the sum is the weight.
#[test]
fn placed_the_wheels_carry_the_weight_as_the_f64_robots_do() {
    let params = RobotParams::default();
    let mass_kg = params.platform_mass_kg + 3.0 * (params.link_mass_kg + params.wheel_mass_kg);
    for root in [RootMode::HeldLevel, RootMode::Free] {
        let s = settings(root);
        let weight_n = mass_kg * s.gravity_m_per_s2;
        let p = placement([0.3, -0.7, 1.2], 0.4);
        let record = UrdfRobot::build(&params, &s, &p, [0.0, 0.0])
            .unwrap()
            .place_at_rest()
            .unwrap();
        assert_eq!(record.contacts.len(), 3, "{root:?}");
        let total: f64 = record.contacts.iter().map(|c| c.normal_force_n).sum();
        assert!(
            (total - weight_n).abs() / weight_n < PLACED_LOAD_REL_TOL,
            "{root:?}: the wheels carry {total} N of {weight_n} N"
        );
        if root == RootMode::HeldLevel {
            continue;
        }
        let reference = SimRobot::new(&params, &s, &p)
            .unwrap()
            .place_at_rest()
            .unwrap();
        for (c, r) in record.contacts.iter().zip(&reference.contacts) {
            let rel = (c.normal_force_n - r.normal_force_n).abs() / r.normal_force_n;
            assert!(
                rel < PLACED_LOAD_REL_TOL,
                "{root:?} wheel {}: {} N against the f64 robot's {} N",
                c.wheel,
                c.normal_force_n,
                r.normal_force_n
            );
        }
    }
}

/// Set rolling on the ground from rest, it keeps its twist for 0.2 s.
#[test]
fn it_keeps_rolling() {
    let params = RobotParams::default();
    for root in [RootMode::HeldLevel, RootMode::Free] {
        let s = settings(root);
        let mut robot =
            UrdfRobot::build(&params, &s, &placement([0.0; 3], 0.0), [0.0, 0.0]).unwrap();
        robot.place_at_rest().unwrap();
        let u = [0.5, 0.0, 0.0];
        robot.set_twist(&u);
        for _ in 0..caster_sim::steps::steps_in(0.2, s.dt_s) {
            robot.step().unwrap();
        }
        let got = robot.state().twist_in_body;
        assert!(
            (got[0] - u[0]).abs() < COAST_TWIST_REL * u[0] && got[1].abs() < COAST_TWIST_REL * u[0],
            "{root:?}: twist {got:?} after 0.2 s from {u:?}"
        );
    }
}

/// With the tensors as `rapier3d-urdf` sets them, each steering link turns
/// with a vertical moment 4.2 times Table 1's (parry permutes its axes:
/// `docs/upstream/parry-small-inertia-eigenvectors.md`), and the robot set
/// turning holds more energy than the model's: measured +0.49 % at 2 rad/s.
/// Re-set from the file, the identity holds to f32 rounding. If the first
/// assertion fails, the loader keeps the axes now: drop `Inertia::FromFile`.
#[test]
fn as_loaded_the_links_turn_with_the_wrong_inertia() {
    let params = RobotParams::default();
    let phi = [0.3, -0.7, 1.2];
    let u = [0.0, 0.0, 2.0];
    let expected = 0.5
        * Vector3::from(u)
            .dot(&(operational_inertia(&params, &phi, WheelDynamics::Included) * Vector3::from(u)));
    let energy = |inertia| {
        let s = settings(RootMode::HeldLevel);
        let mut r =
            UrdfRobot::build_with(&params, &s, &placement(phi, 0.0), [0.0, 0.0], inertia).unwrap();
        r.set_twist(&u);
        (r.kinetic_energy_j() - expected) / expected
    };
    let as_loaded = energy(caster_sim_f32::Inertia::AsLoaded);
    assert!(
        (4e-3..6e-3).contains(&as_loaded),
        "as loaded: {as_loaded:+e}"
    );
    let from_file = energy(caster_sim_f32::Inertia::FromFile);
    assert!(
        from_file.abs() < KE_REL_TOL,
        "from the file: {from_file:+e}"
    );
}
