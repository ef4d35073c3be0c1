//! At placement the engine holds exactly the analytic model's system: its
//! kinetic energy is ½uᵀ[I_uu]u and, computed from the engine's own body
//! velocities, no wheel slips; on either formulation (multibody or
//! impulse joints).
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::{RobotParams, WheelDynamics, operational::operational_inertia};
use caster_sim::{EngineSettings, Joints, Placement, RootMode, SimRobot, WheelShape};
use nalgebra::Vector3;
use proptest::prelude::*;

/// Kinetic energy agreement at placement: both sides are sums of a dozen
/// products of the same numbers (the engine's body Jacobians vs Eqs. 13–15
/// and 45); 1e-9 relative is the bound and leaves 5 orders of margin
/// over rounding, while any wrong inertia, axis or sign is order one.
const KE_REL_TOL: f64 = 1e-9;
/// Contact-point slip at placement (m/s): rounding of velocities of order
/// 10–100 rad/s × 0.025 m.
const PLACEMENT_SLIP_TOL: f64 = 1e-9;

fn angles() -> impl Strategy<Value = [f64; 3]> {
    let a = -std::f64::consts::PI..std::f64::consts::PI;
    (a.clone(), a.clone(), a).prop_map(|(x, y, z)| [x, y, z])
}

fn twists() -> impl Strategy<Value = [f64; 3]> {
    (-2.0..2.0, -2.0..2.0, -5.0..5.0).prop_map(|(x, y, w)| [x, y, w])
}

fn joints() -> impl Strategy<Value = Joints> {
    prop_oneof![Just(Joints::Multibody), Just(Joints::Impulse)]
}

fn check(
    joints: Joints,
    root: RootMode,
    shape: WheelShape,
    phi: [f64; 3],
    u: [f64; 3],
    heading: f64,
) -> Result<(), TestCaseError> {
    let params = RobotParams::default();
    let settings = EngineSettings {
        root,
        wheel_shape: shape,
        ..EngineSettings::default()
    };
    let placement = Placement {
        position_m: [0.3, -0.2],
        heading_rad: heading,
        phi_rad: phi,
    };
    let mut robot = SimRobot::build(&params, &settings, &placement, [0.0, 0.0], joints).unwrap();
    robot.set_twist(&u);
    let expected = 0.5
        * Vector3::from(u)
            .dot(&(operational_inertia(&params, &phi, WheelDynamics::Included) * Vector3::from(u)));
    let got = robot.kinetic_energy_j();
    prop_assert!(
        (got - expected).abs() <= KE_REL_TOL * expected.max(1e-12),
        "KE engine {got} vs model {expected}"
    );
    for s in robot.wheel_slip_m_per_s() {
        prop_assert!(s[0].hypot(s[1]) <= PLACEMENT_SLIP_TOL, "slip {s:?}");
    }
    let state = robot.state();
    for (a, b) in state.twist_in_body.iter().zip(&u) {
        prop_assert!((a - b).abs() < 1e-12);
    }
    for i in 0..3 {
        prop_assert!((state.chains[i].phi_rad - phi[i]).abs() < 1e-12);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Direct("proptest-regressions/placement.txt"))), ..ProptestConfig::default() })]

    #[test]
    fn held_level_placement_is_the_model(phi in angles(), u in twists(), heading in -3.1..3.1f64, joints in joints()) {
        check(joints, RootMode::HeldLevel, WheelShape::Ball, phi, u, heading)?;
    }

    #[test]
    fn free_root_placement_is_the_model(phi in angles(), u in twists(), heading in -3.1..3.1f64, joints in joints()) {
        check(joints, RootMode::Free, WheelShape::Cylinder, phi, u, heading)?;
    }
}
