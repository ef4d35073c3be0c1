//! The robot on impulse joints (`Joints::Impulse`; its energy identities
//! at placement are in `tests/placement.rs` and `tests/spatial_placement.rs`
//! with the multibody's): set rolling, no joint lets motion through; placed at rest it carries its weight on its wheels
//! and stays there; set rolling it rolls, with the slip, energy drift and
//! joint violation measured here.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::RobotParams;
use caster_model::kinematics::{CasterSense, steering_for_translation};
use caster_sim::{
    EngineSettings, IMPULSE_SETTLE_COARSE_DT_S, Joints, Placement, RootMode, SimRobot,
};

/// Joint violation at placement (m/s, rad/s): rounding of velocities of
/// order 10–100 rad/s × 0.025 m.
const PLACEMENT_TOL: f64 = 1e-9;
/// Slip while rolling against `ω·δ/2`, relative: the first step's
/// transient and the coast's small speed changes; measured below 2 %.
const SLIP_MODEL_REL: f64 = 0.05;
/// Kinetic-energy drift over a 1 s coast, relative: the multibody's bound.
const KE_DRIFT_BOUND: f64 = 5e-3;
/// Joint violation while rolling (m/s or rad/s): Rapier's joints are
/// constraints of 1 MHz stiffness solved with the contacts, and what they
/// let through is the solver's residual. At the defaults it is dominated by
/// the first steps after the twist is set (measured 0.09 in 200 steps, at
/// 1 ms with one PGS iteration): bounded at 0.2, a joint that comes apart is
/// order one and more.
const ROLLING_JOINT_BOUND: f64 = 0.2;
/// Wheel loads at rest against the weight, relative (three springs, one solve).
const STATICS_REL_TOL: f64 = 1e-12;
/// After placement the next step at rest moves the platform by less than
/// this (m), held level: measured 1.1e-11 m, the same after 0.1 s of sag,
/// a second placement and 0.1 s more as after a whole 1 s of settling; a
/// placement that left the chain out of balance moves it by 1e-5 m in one
/// step.
const REST_STEP_DRIFT_M: f64 = 1e-10;
/// The same with a free root (m): it rests tilted and its casters creep
/// down the slope, as on the multibody (`tests/rest.rs`); measured up to
/// 2.0e-9 m in the first step.
const REST_STEP_DRIFT_FREE_M: f64 = 1e-8;
/// The same at a step finer than 1 ms (m), either root: the sag is settled
/// at 1 ms (`IMPULSE_SETTLE_COARSE_DT_S`) and its balance there is not
/// quite the finer step's, which the 50 steps at the scene's step
/// (`IMPULSE_SETTLE_FINE_STEPS`) do not recover (it converges with a time
/// constant of about 0.3 s). Measured at 0.25 ms over these angles: up to
/// 4.4e-9 m in the next step held level, 7.6e-9 m with a free root (with
/// 0.05 s at the scene's step instead of 50 steps, held level: 3.9e-9; 3.0e-9
/// after 0.1 s there, 1.7e-9 after 0.2 s, within 1e-10 after a whole 1 s;
/// after 20 steps 6e-8). The settle costs a quarter of what it did
/// (`docs/performance.md`); the wall impulses move by 5.1e-5 (median)
/// against this subject's −20 % to +3 % gap.
const REST_STEP_DRIFT_COARSE_M: f64 = 1e-8;

fn settings(root: RootMode) -> EngineSettings {
    EngineSettings {
        root,
        ..EngineSettings::default()
    }
}

fn robot(settings: &EngineSettings, phi: [f64; 3], heading: f64) -> SimRobot {
    let placement = Placement {
        position_m: [0.3, -0.2],
        heading_rad: heading,
        phi_rad: phi,
    };
    SimRobot::build(
        &RobotParams::default(),
        settings,
        &placement,
        [0.0, 0.0],
        Joints::Impulse,
    )
    .unwrap()
}

/// Set rolling, every joint holds: the velocities are set from the chain's
/// rigid-body kinematics (`tests/placement.rs` checks their energy).
#[test]
fn set_rolling_no_joint_lets_motion_through() {
    for root in [RootMode::HeldLevel, RootMode::Free] {
        for phi in [[0.0, 0.0, 0.0], [0.3, -0.7, 1.2], [1.5, 2.5, -2.0]] {
            let mut r = robot(&settings(root), phi, 0.4);
            assert_eq!(r.joints(), Joints::Impulse);
            r.set_twist(&[0.7, -0.4, 2.0]);
            let v = r.joint_violation_m_per_s();
            assert!(v <= PLACEMENT_TOL, "{root:?} {phi:?}: {v:e}");
        }
    }
}

/// Placed at rest, the three wheels carry the weight (statics), and the
/// next step leaves the robot where it was: at the default 1 ms step, and
/// at the scenes' 0.25 ms, where the settle's sag is stepped at 1 ms
/// (`IMPULSE_SETTLE_COARSE_DT_S`) and finished at the scene's step.
#[test]
fn placed_at_rest_the_wheels_carry_the_weight_and_it_stays() {
    let params = RobotParams::default();
    let weight = (params.platform_mass_kg + 3.0 * (params.link_mass_kg + params.wheel_mass_kg))
        * EngineSettings::default().gravity_m_per_s2;
    let steps = [EngineSettings::default().dt_s, 0.25e-3];
    for (root, dt_s) in [RootMode::HeldLevel, RootMode::Free]
        .into_iter()
        .flat_map(|root| steps.map(|dt_s| (root, dt_s)))
    {
        for phi in [[0.0, 0.0, 0.0], [0.3, -0.7, 1.2], [1.5, 2.5, -2.0]] {
            let s = EngineSettings {
                dt_s,
                ..settings(root)
            };
            let mut r = robot(&s, phi, 0.4);
            let rec = r.place_at_rest().unwrap();
            let total: f64 = rec.contacts.iter().map(|c| c.normal_force_n).sum();
            assert!(
                ((total - weight) / weight).abs() < STATICS_REL_TOL,
                "{root:?} {phi:?}: loads {total} N, weight {weight} N"
            );
            let before = r.state().position_m;
            r.step().unwrap();
            let after = r.state().position_m;
            let drift = (0..3)
                .map(|i| (after[i] - before[i]).abs())
                .fold(0.0, f64::max);
            let bound = match root {
                _ if dt_s < IMPULSE_SETTLE_COARSE_DT_S => REST_STEP_DRIFT_COARSE_M,
                RootMode::HeldLevel => REST_STEP_DRIFT_M,
                RootMode::Free => REST_STEP_DRIFT_FREE_M,
            };
            assert!(
                drift <= bound,
                "{root:?} {phi:?} dt {dt_s} s: moved {drift:e} m"
            );
        }
    }
}

/// A straight coast with trailing casters from rest, one second: energy
/// is kept and the joints hold; the slip at the point `r` below the wheel
/// centre is the soft contact's, `ω·δ/2` with `δ` the wheel's resting
/// penetration (the contact point sits halfway into the overlap, so the
/// wheel rolls on radius `r − δ/2`): the wheel's own projected mass
/// (0.5 kg, not the multibody's chain mass) makes `δ` 0.31 mm, thirteen
/// times the multibody's.
#[test]
fn a_straight_coast_rolls_on_impulse_joints() {
    let speed = 0.5;
    let dir: f64 = 0.6;
    for root in [RootMode::HeldLevel, RootMode::Free] {
        let mut r = robot(
            &settings(root),
            steering_for_translation(dir, CasterSense::Trailing),
            0.0,
        );
        let rec = r.place_at_rest().unwrap();
        r.set_twist(&[speed * dir.cos(), speed * dir.sin(), 0.0]);
        let ke0 = r.kinetic_energy_j();
        let (mut slip, mut drift, mut joint) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..1000 {
            r.step().unwrap();
            for s in r.wheel_slip_m_per_s() {
                slip = slip.max(s[0].hypot(s[1]));
            }
            drift = drift.max((r.kinetic_energy_j() / ke0 - 1.0).abs());
            joint = joint.max(r.joint_violation_m_per_s());
        }
        let depth = rec
            .contacts
            .iter()
            .map(|c| c.penetration_m)
            .fold(0.0, f64::max);
        let expected = speed / RobotParams::default().r_m * depth / 2.0;
        assert!(
            (slip - expected).abs() <= SLIP_MODEL_REL * expected,
            "{root:?}: slip {slip:e} m/s, ω·δ/2 = {expected:e} m/s"
        );
        assert!(drift < KE_DRIFT_BOUND, "{root:?}: KE drift {drift}");
        assert!(
            joint < ROLLING_JOINT_BOUND,
            "{root:?}: joint violation {joint:e}"
        );
    }
}
