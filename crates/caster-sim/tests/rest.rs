//! Placing at rest (`SimRobot::place_at_rest`) puts the robot where a long
//! settle ends: the same depth and the same wheel loads, the weight carried
//! by the wheels alone, and a warm start that keeps it there.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::RobotParams;
use caster_sim::{EngineSettings, Placement, RestRecord, RootMode, SimRobot, WheelShape};

/// Placed against a 2 s settle, held level (m): the settle's slow mode
/// (`2ζ/ω` ≈ 53 ms) has decayed by e⁻³⁸ from a 2e-5 m start, far below the
/// rounding of a height of 0.07 m (1e-17 m); 1e-12 m leaves room for the
/// solver's own convergence.
const DEPTH_TOL_M: f64 = 1e-12;
/// Wheel loads placed against the 2 s settle's, relative: Gauss–Seidel
/// with sixteen stabilization iterations converges far below this.
const LOAD_REL_TOL: f64 = 1e-9;
/// Statics (N, N·m): sums of three products of numbers of order 10 and 0.1.
const STATICS_TOL: f64 = 1e-10;
/// After the warm start, the next step at rest moves the platform by less
/// than this (m): measured 4e-13 held level (a 0.3 s settle is still 2e-7 m
/// from rest, and its first step moves it by 8e-10 m).
const WARM_STEP_DRIFT_M: f64 = 1e-11;
/// The same with a free root (m): its platform rests tilted by 1e-4 rad
/// (unequal projected masses, unequal depths), its casters feel that slope
/// and it starts to creep down it; measured 4.3e-10 m in the first 1 ms
/// step (a 0.3 s settle has crept 8e-6 m by then).
const WARM_STEP_DRIFT_FREE_M: f64 = 2e-9;
/// ...and its ground impulses are the resting ones to this, relative
/// (measured 2e-5 held level after four warm-start steps; 36 % after none).
const WARM_LOAD_REL_TOL: f64 = 1e-4;

fn settings(root: RootMode, shape: WheelShape) -> EngineSettings {
    EngineSettings {
        stabilization_iterations: 16,
        wheel_friction: 1000.0,
        root,
        wheel_shape: shape,
        ..EngineSettings::default()
    }
}

fn robot(settings: &EngineSettings, phi_rad: [f64; 3]) -> SimRobot {
    let placement = Placement {
        position_m: [0.1, -0.2],
        heading_rad: 0.4,
        phi_rad,
    };
    SimRobot::new(&RobotParams::default(), settings, &placement).unwrap()
}

const CONFIGS: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [0.3, -0.7, 1.2], [1.5, 2.5, -2.0]];

/// Each wheel's normal force in the last step (N): its impulse over the step.
fn wheel_loads_n(r: &SimRobot) -> Vec<f64> {
    let dt = r.settings().dt_s;
    r.wheel_colliders
        .iter()
        .map(|c| r.pair_impulse(r.ground, *c).normal_n_s / dt)
        .collect()
}

/// A cylinder's line contact (three points per wheel, off the vertical
/// below the axle) is not modelled: placing one is refused, not guessed.
#[test]
fn cylinder_wheels_are_refused_with_the_way_out() {
    let mut r = robot(
        &settings(RootMode::HeldLevel, WheelShape::Cylinder),
        CONFIGS[0],
    );
    let e = r.place_at_rest().unwrap_err().to_string();
    assert!(e.contains("cylinder") && e.contains("settle"), "{e}");
}

/// Each wheel's load in a placement record (N), summing its points.
fn record_loads_n(rec: &RestRecord) -> Vec<f64> {
    (0..3)
        .map(|w| {
            rec.contacts
                .iter()
                .filter(|c| c.wheel == w)
                .map(|c| c.normal_force_n)
                .sum()
        })
        .collect()
}

fn weight_n() -> f64 {
    let p = RobotParams::default();
    (p.platform_mass_kg + 3.0 * (p.link_mass_kg + p.wheel_mass_kg)) * 9.81
}

#[test]
fn held_level_placement_is_where_a_long_settle_ends() {
    for phi in CONFIGS {
        let s = settings(RootMode::HeldLevel, WheelShape::Ball);
        let mut placed = robot(&s, phi);
        let rec = placed.place_at_rest().unwrap();
        let mut settled = robot(&s, phi);
        settled.run_for(2.0).unwrap();
        let dz = placed.state().position_m[2] - settled.state().position_m[2];
        assert!(dz.abs() <= DEPTH_TOL_M, "{phi:?}: depth off by {dz:e} m");
        for (f, g) in record_loads_n(&rec).iter().zip(wheel_loads_n(&settled)) {
            assert!(
                ((f - g) / g).abs() <= LOAD_REL_TOL,
                "{phi:?}: load {f} N placed, {g} N settled"
            );
        }
    }
}

/// Held level, every ground point's projected mass is the whole robot's
/// (only the height moves a point vertically, and it moves all seven
/// bodies alike), so each carries a third of the weight and sinks to
/// `g/(3ω²)`, `ω` the ground's contact frequency (Rapier's static contact
/// softness): the engine's soft contact at rest is a spring `r·ω²`.
#[test]
fn held_level_the_rest_depth_is_the_contact_springs() {
    let s = settings(RootMode::HeldLevel, WheelShape::Ball);
    let mut r = robot(&s, CONFIGS[1]);
    let omega = 2.0
        * std::f64::consts::PI
        * r.world
            .integration_parameters
            .static_contact_softness
            .natural_frequency;
    let rec = r.place_at_rest().unwrap();
    let mass = weight_n() / 9.81;
    for c in &rec.contacts {
        assert!(
            ((c.projected_mass_kg - mass) / mass).abs() <= 1e-12,
            "{c:?}"
        );
        assert!(
            ((c.normal_force_n - weight_n() / 3.0) / weight_n()).abs() <= 1e-12,
            "{c:?}"
        );
        let depth = 9.81 / (3.0 * omega * omega);
        assert!(
            ((c.penetration_m - depth) / depth).abs() <= 1e-12,
            "{c:?} vs {depth}"
        );
    }
    assert!((rec.platform_drop_m - 9.81 / (3.0 * omega * omega)).abs() <= DEPTH_TOL_M);
}

/// With a free root the loads are the statics of three supports: they sum
/// to the weight and have no moment about the robot's centre of mass.
#[test]
fn free_root_the_wheels_carry_the_weight_with_no_moment() {
    let params = RobotParams::default();
    for phi in CONFIGS {
        let mut r = robot(&settings(RootMode::Free, WheelShape::Ball), phi);
        let (platform, links, wheels) = r.body_poses();
        let mut com = platform.translation * params.platform_mass_kg;
        for i in 0..3 {
            com += links[i].translation * params.link_mass_kg
                + wheels[i].translation * params.wheel_mass_kg;
        }
        com /= weight_n() / 9.81;
        let loads = record_loads_n(&r.place_at_rest().unwrap());
        let total: f64 = loads.iter().sum();
        assert!(
            (total - weight_n()).abs() <= STATICS_TOL,
            "{phi:?}: {total} N"
        );
        let (mut mx, mut my) = (0.0, 0.0);
        for (w, f) in wheels.iter().zip(&loads) {
            mx += (w.translation.y - com.y) * f;
            my -= (w.translation.x - com.x) * f;
        }
        assert!(
            mx.abs() <= STATICS_TOL && my.abs() <= STATICS_TOL,
            "{phi:?}: moment ({mx}, {my}) N·m"
        );
        assert!(loads.iter().all(|f| *f > 0.0), "{phi:?}: {loads:?}");
    }
}

/// The warm start leaves the robot at rest with the resting impulses: the
/// next step neither moves it nor changes its loads, and the clock has not
/// advanced.
#[test]
fn after_placement_a_step_at_rest_changes_nothing() {
    for root in [RootMode::HeldLevel, RootMode::Free] {
        for phi in CONFIGS {
            let mut r = robot(&settings(root, WheelShape::Ball), phi);
            let rec = r.place_at_rest().unwrap();
            assert_eq!(r.time_s(), 0.0);
            let before = r.state().position_m;
            r.step().unwrap();
            let after = r.state().position_m;
            let drift = (0..3)
                .map(|i| (after[i] - before[i]).abs())
                .fold(0.0, f64::max);
            let bound = match root {
                RootMode::HeldLevel => WARM_STEP_DRIFT_M,
                RootMode::Free => WARM_STEP_DRIFT_FREE_M,
            };
            assert!(drift <= bound, "{root:?} {phi:?}: moved {drift:e} m");
            for (f, g) in record_loads_n(&rec).iter().zip(wheel_loads_n(&r)) {
                assert!(
                    ((f - g) / f).abs() <= WARM_LOAD_REL_TOL,
                    "{root:?} {phi:?}: {f} N vs {g} N"
                );
            }
        }
    }
}
