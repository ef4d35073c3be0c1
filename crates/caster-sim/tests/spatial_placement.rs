//! The free-root engine holds the spatial model's system: at placement, with
//! any 12-velocity (pitch, roll, heave, steering and spin rates, consistent
//! with the ground or not), the engine's kinetic energy from its own body
//! velocities and mass properties is ½νᵀMν of `caster_model::spatial` (any
//! platform centre-of-mass height and roll/pitch inertia); the
//! velocity set is the velocity read; and a rolling velocity from the model
//! leaves every engine wheel without slip. Both formulations: one
//! multibody, and seven bodies on impulse joints.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::RobotParams;
use caster_model::spatial::{SpatialGeometry, SpatialModel, Velocity};
use caster_sim::{EngineSettings, Joints, Placement, RootMode, SimRobot, WheelShape};
use nalgebra::Vector3;
use proptest::prelude::*;

/// As the planar placement test: sums of a few dozen products of the same
/// numbers, 1e-9 relative leaves orders of margin over rounding while any
/// wrong inertia, axis, sign or centre of mass is order one.
const KE_REL_TOL: f64 = 1e-9;
/// Reading back what was set: one rotation each way (rounding).
const ROUND_TRIP_TOL: f64 = 1e-12;
/// Contact-point slip of a rolling velocity (m/s), as the planar test.
const SLIP_TOL: f64 = 1e-9;

fn angles() -> impl Strategy<Value = [f64; 3]> {
    let a = -std::f64::consts::PI..std::f64::consts::PI;
    (a.clone(), a.clone(), a).prop_map(|(x, y, z)| [x, y, z])
}

fn velocities() -> impl Strategy<Value = [f64; 12]> {
    proptest::array::uniform12(-3.0..3.0f64)
}

fn joints() -> impl Strategy<Value = Joints> {
    prop_oneof![Just(Joints::Multibody), Just(Joints::Impulse)]
}

fn robot(
    joints: Joints,
    phi: [f64; 3],
    heading: f64,
    roll_pitch: Option<f64>,
    com_height: Option<f64>,
) -> (SimRobot, SpatialModel) {
    let params = RobotParams {
        platform_com_height_m: com_height,
        ..RobotParams::default()
    };
    let settings = EngineSettings {
        root: RootMode::Free,
        wheel_shape: WheelShape::Ball,
        platform_roll_pitch_inertia_kg_m2: roll_pitch,
        ..EngineSettings::default()
    };
    let placement = Placement {
        position_m: [0.3, -0.2],
        heading_rad: heading,
        phi_rad: phi,
    };
    let geometry = SpatialGeometry {
        platform_roll_pitch_inertia_kg_m2: roll_pitch
            .unwrap_or_else(|| params.platform_inertia_roll_pitch_kg_m2()),
    };
    (
        SimRobot::build(&params, &settings, &placement, [0.0, 0.0], joints).unwrap(),
        SpatialModel::new(&params, &geometry, &phi).unwrap(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn engine_energy_is_the_spatial_mass_matrix(
        phi in angles(),
        nu in velocities(),
        heading in -3.1..3.1f64,
        roll_pitch in proptest::option::of(0.005..0.1f64),
        com_height in proptest::option::of(0.01..0.2f64),
        joints in joints(),
    ) {
        let (mut sim, model) = robot(joints, phi, heading, roll_pitch, com_height);
        sim.set_spatial_velocity(&nu).unwrap();
        let read = sim.spatial_velocity();
        for (a, b) in read.iter().zip(&nu) {
            prop_assert!((a - b).abs() <= ROUND_TRIP_TOL * 3.0, "set {nu:?}, read {read:?}");
        }
        let expected = model.kinetic_energy_j(&Velocity::from(nu));
        let got = sim.kinetic_energy_j();
        prop_assert!(
            (got - expected).abs() <= KE_REL_TOL * expected,
            "KE engine {got} vs ½νᵀMν {expected}"
        );
    }

    #[test]
    fn a_rolling_velocity_of_the_model_does_not_slip_in_the_engine(
        phi in angles(),
        u in (-2.0..2.0f64, -2.0..2.0f64, -5.0..5.0f64),
        heading in -3.1..3.1f64,
        joints in joints(),
    ) {
        let (mut sim, model) = robot(joints, phi, heading, None, None);
        let nu = model.rolling_velocity(&Vector3::new(u.0, u.1, u.2)).unwrap();
        sim.set_spatial_velocity(&nu.into()).unwrap();
        for s in sim.wheel_slip_m_per_s() {
            prop_assert!(s[0].hypot(s[1]) <= SLIP_TOL, "slip {s:?}");
        }
    }
}

#[test]
fn a_held_level_root_refuses_a_spatial_velocity() {
    let settings = EngineSettings {
        root: RootMode::HeldLevel,
        ..EngineSettings::default()
    };
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.0,
        phi_rad: [0.0; 3],
    };
    let mut sim = SimRobot::new(&RobotParams::default(), &settings, &placement).unwrap();
    assert!(sim.set_spatial_velocity(&[0.0; 12]).is_err());
}
